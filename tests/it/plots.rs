//! Figure kinds of `study::report::plots`: each writes a decodable PNG of the
//! requested size with real content, keeps condition colours fixed by the
//! run's condition list, and rejects bad input with an error.

use std::path::{Path, PathBuf};

use study::report::plots::box_plot::CategorySeries;
use study::report::plots::*;

use crate::common;
use common::{decode, Png};

const CONDITIONS: [&str; 4] = ["patient", "impatient", "leader", "follower"];
/// Okabe–Ito colours of the four conditions above, in order.
const BLUE: [u8; 3] = [0x00, 0x72, 0xB2];
const ORANGE: [u8; 3] = [0xE6, 0x9F, 0x00];
const GREEN: [u8; 3] = [0x00, 0x9E, 0x73];
const VERMILLION: [u8; 3] = [0xD5, 0x5E, 0x00];

fn out_dir(test: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("plots").join(test);
    std::fs::create_dir_all(&dir).expect("create test output folder");
    dir
}

fn style() -> FigureStyle {
    FigureStyle::new(&CONDITIONS).expect("valid conditions")
}

/// The checks every figure must pass: stated size, many colours, a sane
/// share of non-background pixels, and a rendered title (dark pixels in the
/// top band).
fn assert_figure(path: &Path, width: u32, height: u32) -> Png {
    let png = decode(path);
    assert_eq!((png.width, png.height), (width, height), "figure size");
    let colours = png.distinct_colours();
    assert!(colours >= 20, "only {colours} distinct colours");
    let ink = png.ink_share();
    assert!((0.03..0.75).contains(&ink), "non-background share {ink}");
    let title_band = png.dark_in_rows(0, height / 12);
    assert!(title_band > 500, "title not drawn ({title_band} dark pixels)");
    png
}

fn stability() -> Vec<Series> {
    vec![
        Series::new("patient", vec![0.55, 0.62, 0.48, 0.71, 0.5, 0.66, 0.59, 0.44, 0.8, 0.57]),
        Series::new("impatient", vec![0.35, 0.41, 0.3, 0.52, 0.47, 0.2, 0.38, 0.44, 0.9, 0.4]),
        Series::new("leader", vec![0.4, 0.45, 0.33, 0.5, 0.29, 0.48, 0.37, 0.42, 0.36, 0.52]),
        Series::new("follower", vec![0.65, 0.8, 0.55, 1.0, 0.6, 0.72, 0.5, 0.68, 0.3, 0.77]),
    ]
}

fn box_fig() -> BoxPlot {
    BoxPlot {
        labels: Labels::new("Stability by robot personality", "Robot personality", "Stability (proportion)"),
        series: stability(),
        profiles: false,
    }
}

#[test]
fn box_plot_writes_figure_with_condition_colours() {
    let path = out_dir("box").join("stability.png");
    box_plot(&path, &style(), &box_fig()).unwrap();
    let png = assert_figure(&path, 1600, 1000);
    for c in [BLUE, ORANGE, GREEN, VERMILLION] {
        assert!(png.near(c, 30) > 200, "condition colour {c:?} missing");
    }
}

#[test]
fn box_plot_is_deterministic() {
    let dir = out_dir("box_determinism");
    let (a, b) = (dir.join("a.png"), dir.join("b.png"));
    box_plot(&a, &style(), &box_fig()).unwrap();
    box_plot(&b, &style(), &box_fig()).unwrap();
    assert_eq!(std::fs::read(a).unwrap(), std::fs::read(b).unwrap());
}

#[test]
fn box_stats_match_r_quantile_type7() {
    // R: quantile(c(0.35, 0.41, 0.3, 0.52, 0.47, 0.2, 0.38, 0.44, 0.9, 0.4))
    //    -> 0.2 0.3575 0.405 0.4625 0.9 (type 7);
    // matplotlib.cbook.boxplot_stats (seaborn's box plot) on the same data:
    //    whislo 0.2, whishi 0.52, fliers [0.9] (upper fence 0.4625 + 1.5 × 0.105 = 0.62).
    let st = box_stats(&stability()[1].values).unwrap();
    assert!((st.q1 - 0.3575).abs() < 1e-12, "q1 {}", st.q1);
    assert!((st.median - 0.405).abs() < 1e-12, "median {}", st.median);
    assert!((st.q3 - 0.4625).abs() < 1e-12, "q3 {}", st.q3);
    assert_eq!(st.whisker_high, 0.52);
    assert_eq!(st.whisker_low, 0.2);
    assert_eq!(st.max, 0.9);
}

#[test]
fn grouped_box_plot_writes_figure() {
    let path = out_dir("box_grouped").join("reward.png");
    let series = CONDITIONS
        .iter()
        .enumerate()
        .map(|(k, c)| CategorySeries {
            label: c.to_string(),
            values: vec![
                (0..12).map(|i| 500.0 + 90.0 * i as f64 + 40.0 * k as f64).collect(),
                (0..12).map(|i| -200.0 - 25.0 * i as f64).collect(),
            ],
        })
        .collect();
    let fig = GroupedBoxPlot {
        labels: Labels::new("Cumulative reward", "Reward sign", "Cumulative reward (points)"),
        categories: vec!["Positive rewards".into(), "Negative rewards".into()],
        series,
    };
    grouped_box_plot(&path, &style(), &fig).unwrap();
    let png = assert_figure(&path, 1600, 1000);
    assert!(png.near(GREEN, 30) > 200);
}

fn episodes() -> EpisodePlot {
    let series = CONDITIONS
        .iter()
        .enumerate()
        .map(|(k, c)| EpisodeSeries {
            label: c.to_string(),
            points: (1..=11)
                .map(|e| {
                    let m = 0.85 + 0.01 * e as f64 - 0.02 * k as f64;
                    EpisodePoint { episode: e as f64, mean: m, ci_low: m - 0.03, ci_high: m + 0.03 }
                })
                .collect(),
        })
        .collect();
    EpisodePlot {
        labels: Labels::new("Action consistency over episodes", "Episode", "Action consistency (proportion)"),
        series,
    }
}

#[test]
fn episode_plot_writes_figure() {
    let path = out_dir("episodes").join("consistency.png");
    episode_plot(&path, &style(), &episodes()).unwrap();
    let png = assert_figure(&path, 1600, 1000);
    for c in [BLUE, ORANGE, GREEN, VERMILLION] {
        assert!(png.near(c, 30) > 200, "line colour {c:?} missing");
    }
}

fn scatter() -> ScatterPlot {
    let mut points = Vec::new();
    for (k, s) in stability().iter().enumerate() {
        for (i, &x) in s.values.iter().enumerate() {
            points.push(ScatterPoint {
                condition: CONDITIONS[k].into(),
                x,
                y: 0.3 + 0.5 * x + 0.02 * (i as f64 - 4.5),
            });
        }
    }
    let band = (0..=20)
        .map(|i| {
            let x = 0.2 + 0.04 * i as f64;
            let fit = 0.3 + 0.5 * x;
            let half = 0.03 + 0.05 * (x - 0.55).abs();
            BandSample { x, fit, lower: fit - half, upper: fit + half }
        })
        .collect();
    ScatterPlot {
        labels: Labels::new("Performance vs stability", "Stability (proportion)", "Mean performance rate (proportion)"),
        points,
        band,
        annotation: "r = 0.72, ρ = 0.73".into(),
        fit_label: "Least-squares fit, 95 % CI".into(),
    }
}

#[test]
fn scatter_plot_writes_figure() {
    let path = out_dir("scatter").join("mpr_stability.png");
    scatter_plot(&path, &style(), &scatter()).unwrap();
    let png = assert_figure(&path, 1600, 1000);
    assert!(png.near(VERMILLION, 30) > 200);
}

fn heatmap() -> CorrelationHeatmap {
    let variables: Vec<String> = ["Mean performance rate", "Stability", "Strategy changes", "Avg entropy"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    let r = vec![
        vec![1.0, 0.724, -0.724, -0.716],
        vec![0.724, 1.0, -1.0, -0.312],
        vec![-0.724, -1.0, 1.0, 0.312],
        vec![-0.716, -0.312, 0.312, 1.0],
    ];
    let p = vec![
        vec![0.0, 1e-6, 1e-6, 1e-6],
        vec![1e-6, 0.0, 0.0, 0.02],
        vec![1e-6, 0.0, 0.0, 0.02],
        vec![1e-6, 0.02, 0.02, 0.0],
    ];
    CorrelationHeatmap { title: "Correlation matrix".into(), variables, r, p: Some(p), scale_label: "Pearson r".into() }
}

#[test]
fn heatmap_writes_figure_with_diverging_scale() {
    let path = out_dir("heatmap").join("corr.png");
    correlation_heatmap(&path, &style(), &heatmap()).unwrap();
    let png = assert_figure(&path, 1600, 1000);
    // r = +1 cells are ColorBrewer RdBu's darkest red, r = −1 its darkest blue
    assert!(png.near([0x67, 0x00, 0x1F], 6) > 2000, "dark red cells missing");
    assert!(png.near([0x05, 0x30, 0x61], 6) > 2000, "dark blue cells missing");
}

fn personality() -> PersonalityPlot {
    let pt =
        |c: &str, x: f64, y: f64| PersonalityPoint { condition: c.into(), x, y, x_half_width: 0.3, y_half_width: 0.25 };
    PersonalityPlot {
        labels: Labels::new("Perceived personality", "Patient (−3) … impatient (+3)", "Follower (−3) … leader (+3)"),
        points: vec![
            pt("patient", -0.9, -0.3),
            pt("impatient", 0.2, 0.2),
            pt("leader", -0.4, 0.05),
            pt("follower", -0.35, -0.05),
        ],
        x_range: Some((-3.0, 3.0)),
        y_range: Some((-3.0, 3.0)),
        error_label: "Error bars: ± 1 SE".into(),
    }
}

#[test]
fn personality_plot_writes_figure() {
    let path = out_dir("personality").join("perceived.png");
    personality_plot(&path, &style(), &personality()).unwrap();
    let png = assert_figure(&path, 1600, 1000);
    assert!(png.near(ORANGE, 30) > 200);
}

fn shares() -> ShareBars {
    ShareBars {
        labels: Labels::new("Did the robot learn from your feedback?", "Answer", "Share of participants (%)"),
        categories: vec!["Yes".into(), "Unsure".into(), "No".into()],
        series: vec![Series::new("C1", vec![50.0, 28.6, 21.4]), Series::new("C2", vec![75.0, 7.1, 17.9])],
    }
}

fn two_conditions() -> FigureStyle {
    FigureStyle::new(&["C1", "C2"]).unwrap()
}

#[test]
fn share_bars_write_figure() {
    let path = out_dir("shares").join("learned.png");
    share_bars(&path, &two_conditions(), &shares()).unwrap();
    let png = assert_figure(&path, 1600, 1000);
    assert!(png.near(BLUE, 30) > 5000 && png.near(ORANGE, 30) > 5000);
}

fn means() -> MeanBars {
    MeanBars {
        labels: Labels::new("Reward given to the robot", "Condition", "Mean reward (−3 … 3)"),
        categories: vec!["Reward".into()],
        series: vec![
            MeanCiSeries { label: "C1".into(), values: vec![MeanCi { mean: 0.09, ci_low: -0.5, ci_high: 0.68 }] },
            MeanCiSeries { label: "C2".into(), values: vec![MeanCi { mean: 0.93, ci_low: 0.35, ci_high: 1.5 }] },
        ],
        error_label: "Error bars: 95 % CI".into(),
        baseline: 0.0,
    }
}

#[test]
fn mean_bars_write_figure() {
    let path = out_dir("means").join("reward.png");
    mean_bars(&path, &two_conditions(), &means()).unwrap();
    let png = assert_figure(&path, 1600, 1000);
    assert!(png.near(ORANGE, 30) > 5000);
}

fn patterns() -> PatternCounts {
    PatternCounts {
        labels: Labels::new("Interaction patterns", "Occurrences (count)", "Pattern"),
        patterns: vec!["Human takes object from robot with force".into(), "Robot drops object".into()],
        series: vec![
            Series::new("follower", vec![17.0, 9.0]),
            Series::new("leader", vec![18.0, 14.0]),
            Series::new("impatient", vec![13.0, 36.0]),
            Series::new("patient", vec![47.0, 2.0]),
        ],
    }
}

#[test]
fn pattern_counts_write_figure() {
    let path = out_dir("patterns").join("table_v.png");
    pattern_counts(&path, &style(), &patterns()).unwrap();
    let png = assert_figure(&path, 1600, 1000);
    for c in [BLUE, ORANGE, GREEN, VERMILLION] {
        assert!(png.near(c, 30) > 1000, "bar colour {c:?} missing");
    }
}

#[test]
fn colour_follows_the_run_condition_list_not_the_figure() {
    // Only "leader" is drawn; it keeps its third Okabe–Ito colour (green) and
    // the colours of the absent conditions do not appear.
    let path = out_dir("colour").join("leader_only.png");
    let fig = BoxPlot {
        labels: Labels::new("Leader only", "Robot personality", "Stability (proportion)"),
        series: vec![stability()[2].clone()],
        profiles: false,
    };
    box_plot(&path, &style(), &fig).unwrap();
    let png = decode(&path);
    assert!(png.near(GREEN, 30) > 200);
    assert_eq!(png.near(BLUE, 30), 0);
    assert_eq!(png.near(ORANGE, 30), 0);
    assert_eq!(png.near(VERMILLION, 30), 0);
}

#[test]
fn larger_size_is_honoured_and_smaller_rejected() {
    let big = style().with_size(2400, 1500).unwrap();
    let path = out_dir("size").join("big.png");
    episode_plot(&path, &big, &episodes()).unwrap();
    assert_figure(&path, 2400, 1500);
    assert!(matches!(style().with_size(1200, 800), Err(PlotError::InvalidArgument(_))));
    assert!(matches!(style().with_size(1600, 999), Err(PlotError::InvalidArgument(_))));
}

#[test]
fn style_rejects_duplicate_and_empty_conditions() {
    assert!(FigureStyle::new(&["a", "a"]).is_err());
    assert!(FigureStyle::new(&["a", " "]).is_err());
    assert!(FigureStyle::new::<&str>(&[]).is_ok());
}

fn is_empty(e: PlotError) -> bool {
    matches!(e, PlotError::Empty { .. })
}

fn is_non_finite(e: PlotError) -> bool {
    matches!(e, PlotError::NonFinite { .. })
}

#[test]
fn every_kind_rejects_empty_input() {
    let dir = out_dir("errors_empty");
    let p = dir.join("x.png");
    let s = style();
    let mut f = box_fig();
    f.series.clear();
    assert!(is_empty(box_plot(&p, &s, &f).unwrap_err()));
    let mut f = box_fig();
    f.series[0].values.clear();
    assert!(is_empty(box_plot(&p, &s, &f).unwrap_err()));
    let g = GroupedBoxPlot { labels: box_fig().labels, categories: vec!["a".into()], series: vec![] };
    assert!(is_empty(grouped_box_plot(&p, &s, &g).unwrap_err()));
    let mut f = episodes();
    f.series[1].points.clear();
    assert!(is_empty(episode_plot(&p, &s, &f).unwrap_err()));
    let mut f = scatter();
    f.points.clear();
    assert!(is_empty(scatter_plot(&p, &s, &f).unwrap_err()));
    let mut f = heatmap();
    f.variables.clear();
    f.r.clear();
    f.p = None;
    assert!(is_empty(correlation_heatmap(&p, &s, &f).unwrap_err()));
    let mut f = personality();
    f.points.clear();
    assert!(is_empty(personality_plot(&p, &s, &f).unwrap_err()));
    let mut f = shares();
    f.categories.clear();
    assert!(is_empty(share_bars(&p, &two_conditions(), &f).unwrap_err()));
    let mut f = means();
    f.series.clear();
    assert!(is_empty(mean_bars(&p, &two_conditions(), &f).unwrap_err()));
    let mut f = patterns();
    f.patterns.clear();
    assert!(is_empty(pattern_counts(&p, &s, &f).unwrap_err()));
    assert!(!p.exists(), "no file is written for rejected input");
}

#[test]
fn every_kind_rejects_non_finite_input() {
    let dir = out_dir("errors_nan");
    let p = dir.join("x.png");
    let s = style();
    let mut f = box_fig();
    f.series[2].values[3] = f64::NAN;
    assert!(is_non_finite(box_plot(&p, &s, &f).unwrap_err()));
    let g = GroupedBoxPlot {
        labels: box_fig().labels,
        categories: vec!["a".into()],
        series: vec![CategorySeries { label: "leader".into(), values: vec![vec![1.0, f64::INFINITY]] }],
    };
    assert!(is_non_finite(grouped_box_plot(&p, &s, &g).unwrap_err()));
    let mut f = episodes();
    f.series[0].points[4].ci_high = f64::INFINITY;
    assert!(is_non_finite(episode_plot(&p, &s, &f).unwrap_err()));
    let mut f = scatter();
    f.points[7].y = f64::NAN;
    assert!(is_non_finite(scatter_plot(&p, &s, &f).unwrap_err()));
    let mut f = scatter();
    f.band[3].lower = f64::NEG_INFINITY;
    assert!(is_non_finite(scatter_plot(&p, &s, &f).unwrap_err()));
    let mut f = heatmap();
    f.r[1][2] = f64::NAN;
    assert!(is_non_finite(correlation_heatmap(&p, &s, &f).unwrap_err()));
    let mut f = personality();
    f.points[0].y_half_width = f64::NAN;
    assert!(is_non_finite(personality_plot(&p, &s, &f).unwrap_err()));
    let mut f = shares();
    f.series[1].values[0] = f64::NAN;
    assert!(is_non_finite(share_bars(&p, &two_conditions(), &f).unwrap_err()));
    let mut f = means();
    f.series[0].values[0].mean = f64::NAN;
    assert!(is_non_finite(mean_bars(&p, &two_conditions(), &f).unwrap_err()));
    let mut f = patterns();
    f.series[0].values[1] = f64::INFINITY;
    assert!(is_non_finite(pattern_counts(&p, &s, &f).unwrap_err()));
    assert!(!p.exists(), "no file is written for rejected input");
}

#[test]
fn mismatched_and_out_of_domain_input_is_rejected() {
    let dir = out_dir("errors_domain");
    let p = dir.join("x.png");
    let s = style();
    let mut f = shares();
    f.series[0].values.pop();
    assert!(matches!(share_bars(&p, &two_conditions(), &f), Err(PlotError::LengthMismatch { .. })));
    let mut f = shares();
    f.series[0].values[0] = 120.0;
    assert!(matches!(share_bars(&p, &two_conditions(), &f), Err(PlotError::InvalidArgument(_))));
    let mut f = heatmap();
    f.r[0].pop();
    assert!(matches!(correlation_heatmap(&p, &s, &f), Err(PlotError::LengthMismatch { .. })));
    let mut f = heatmap();
    f.r[0][1] = 1.5;
    assert!(matches!(correlation_heatmap(&p, &s, &f), Err(PlotError::InvalidArgument(_))));
    let mut f = episodes();
    f.series[0].points[0].ci_low = 2.0;
    assert!(matches!(episode_plot(&p, &s, &f), Err(PlotError::InvalidArgument(_))));
    let mut f = episodes();
    f.series[0].points[1].episode = 1.0;
    assert!(matches!(episode_plot(&p, &s, &f), Err(PlotError::InvalidArgument(_))));
    let mut f = means();
    f.series[1].values[0].ci_low = 3.0;
    assert!(matches!(mean_bars(&p, &two_conditions(), &f), Err(PlotError::InvalidArgument(_))));
    let mut f = patterns();
    f.series[0].values[0] = -1.0;
    assert!(matches!(pattern_counts(&p, &s, &f), Err(PlotError::InvalidArgument(_))));
    let mut f = box_fig();
    f.series[0].label = "unknown".into();
    assert!(matches!(box_plot(&p, &s, &f), Err(PlotError::UnknownCondition(_))));
    let mut f = box_fig();
    f.series[1].label = "patient".into();
    assert!(matches!(box_plot(&p, &s, &f), Err(PlotError::InvalidArgument(_))));
    assert!(!p.exists());
}

#[test]
fn bad_paths_are_errors() {
    let dir = out_dir("errors_path");
    assert!(matches!(box_plot(&dir.join("figure.jpg"), &style(), &box_fig()), Err(PlotError::InvalidArgument(_))));
    assert!(matches!(box_plot(&dir.join("missing").join("figure.png"), &style(), &box_fig()), Err(PlotError::Io(_))));
}

#[test]
fn degenerate_but_valid_input_draws() {
    // a single observation, identical values, one episode, one point
    let dir = out_dir("degenerate");
    let s = style();
    let f = BoxPlot {
        labels: Labels::new("One value", "", ""),
        series: vec![Series::new("patient", vec![0.5]), Series::new("leader", vec![2.0, 2.0, 2.0])],
        profiles: false,
    };
    box_plot(&dir.join("box.png"), &s, &f).unwrap();
    let f = EpisodePlot {
        labels: Labels::new("One episode", "Episode", "Metric (unit)"),
        series: vec![EpisodeSeries {
            label: "follower".into(),
            points: vec![EpisodePoint { episode: 3.0, mean: 1.0, ci_low: 1.0, ci_high: 1.0 }],
        }],
    };
    episode_plot(&dir.join("episode.png"), &s, &f).unwrap();
    let f = ScatterPlot {
        labels: Labels::new("One point", "x (unit)", "y (unit)"),
        points: vec![ScatterPoint { condition: "leader".into(), x: 1.0, y: 1.0 }],
        band: vec![],
        annotation: String::new(),
        fit_label: String::new(),
    };
    scatter_plot(&dir.join("scatter.png"), &s, &f).unwrap();
    for name in ["box.png", "episode.png", "scatter.png"] {
        let png = decode(&dir.join(name));
        assert_eq!((png.width, png.height), (1600, 1000));
        assert!(png.ink_share() > 0.01, "{name} is blank");
    }
}

#[test]
fn profile_lines_join_paired_values_only() {
    let dir = out_dir("box_profiles");
    let (plain, joined, unequal, unequal_plain) =
        (dir.join("plain.png"), dir.join("joined.png"), dir.join("unequal.png"), dir.join("unequal_plain.png"));
    box_plot(&plain, &style(), &box_fig()).unwrap();
    box_plot(&joined, &style(), &BoxPlot { profiles: true, ..box_fig() }).unwrap();
    let (a, b) = (decode(&plain), decode(&joined));
    // the grey of the lines appears only where profiles are drawn
    let grey = [0xB8, 0xB8, 0xB8];
    assert!(
        b.near(grey, 40) > a.near(grey, 40) + 2000,
        "no profile lines: {} vs {}",
        b.near(grey, 40),
        a.near(grey, 40)
    );
    // series of different lengths are not one participant's values: no lines
    let mut series = stability();
    series[1].values.pop();
    let fig = BoxPlot { labels: box_fig().labels, series, profiles: true };
    box_plot(&unequal, &style(), &fig).unwrap();
    box_plot(&unequal_plain, &style(), &BoxPlot { profiles: false, ..fig }).unwrap();
    assert_eq!(std::fs::read(unequal).unwrap(), std::fs::read(unequal_plain).unwrap());
}

#[test]
fn large_heatmap_drops_cell_text_and_thins_labels() {
    let n = 90;
    let r: Vec<Vec<f64>> = (0..n)
        .map(|i| (0..n).map(|j| if i == j { 1.0 } else { ((i * 7 + j * 3) % 19) as f64 / 19.0 - 0.5 }).collect())
        .collect();
    let r: Vec<Vec<f64>> = (0..n).map(|i| (0..n).map(|j| if i < j { r[i][j] } else { r[j][i] }).collect()).collect();
    let fig = CorrelationHeatmap {
        title: "Ninety metrics".into(),
        variables: (0..n).map(|i| format!("metric_{i}")).collect(),
        r,
        p: None,
        scale_label: "Pearson r".into(),
    };
    let style = style().with_size(FigureStyle::MIN_WIDTH, 1800).unwrap();
    let path = out_dir("heatmap_large").join("ninety.png");
    correlation_heatmap(&path, &style, &fig).unwrap();
    assert_figure(&path, FigureStyle::MIN_WIDTH, 1800);
    assert_eq!(heatmap::label_step(n), 3);
    assert_eq!(heatmap::label_step(40), 1);
}
