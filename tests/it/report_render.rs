//! The rendered report of a run, driven as a user runs it: `study run` and
//! `study analyze` write figures, `report.md` and `index.html` into the
//! report folder, and `study report DIR` renders them again from the
//! folder's files alone.
//!
//! Checked here: every figure is a PNG of at least 1600 × 1000 px with real
//! content and the run's condition colours; the HTML references only files
//! that exist and shows every analysis kind of `results.json`; every note of
//! `results.json` is in both reports; re-rendering gives the same bytes; a
//! folder that is not a report or holds a corrupt `results.json` is refused
//! with exit code 2 and left unchanged.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

use crate::common;
use common::{analyze_args, decode, files as snapshot};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn study(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_study")).current_dir(root()).args(args).output().expect("the binary runs")
}

fn ok(o: &Output) {
    assert!(
        o.status.success(),
        "exit {:?}\nstdout: {}\nstderr: {}",
        o.status.code(),
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}

fn run_handover(out: &Path) {
    ok(&study(&["run", "studies/handover.toml", "--out", out.to_str().unwrap(), "--quiet"]));
}

fn analyze_between2(out: &Path) {
    let data = root().join("tests/fixtures/cli/between2.csv");
    let mut args = analyze_args(data.to_str().unwrap(), "between", "participant", "condition", "meets");
    args.extend(["--items", "ec1,ec2,ec3,ec4,ec5", "--out", out.to_str().unwrap(), "--quiet"]);
    ok(&study(&args));
}

fn results(dir: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("results.json")).unwrap()).unwrap()
}

/// The rendered outputs only: figures and the two reports.
fn rendered(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    snapshot(dir)
        .into_iter()
        .filter(|(p, _)| p.starts_with("figures") || p == Path::new("report.md") || p == Path::new("index.html"))
        .collect()
}

/// Okabe–Ito colours of the first and second condition of a run.
const FIRST: [u8; 3] = [0x00, 0x72, 0xB2];
const SECOND: [u8; 3] = [0xE6, 0x9F, 0x00];

/// The figure files under `dir/figures`.
fn figures(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir.join("figures")).unwrap().map(|e| e.unwrap().path()).collect();
    v.sort();
    v
}

fn check_figures(dir: &Path) {
    let figs = figures(dir);
    assert!(!figs.is_empty(), "no figures in {}", dir.display());
    for f in &figs {
        assert_eq!(f.extension().and_then(|e| e.to_str()), Some("png"), "{}", f.display());
        let png = decode(f);
        assert!(png.width >= 1600 && png.height >= 1000, "{}: {}×{}", f.display(), png.width, png.height);
        assert!(png.distinct_colours() >= 8, "{}: only {} colours", f.display(), png.distinct_colours());
        let ink = png.ink_share();
        assert!(ink > 0.02 && ink < 0.9, "{}: ink share {ink}", f.display());
        // every figure but the heat map colours its conditions with the run's palette
        // (drawn at 85–90 % opacity on white, hence the tolerance)
        if !f.ends_with("correlation_heatmap.png") {
            assert!(png.near(FIRST, 30) >= 40, "{}: first condition colour missing", f.display());
            assert!(png.near(SECOND, 30) >= 40, "{}: second condition colour missing", f.display());
        }
    }
}

/// `src` and `href` values of `html`.
fn references(html: &str) -> Vec<String> {
    let mut out = Vec::new();
    for attr in ["src=\"", "href=\""] {
        let mut rest = html;
        while let Some(i) = rest.find(attr) {
            rest = &rest[i + attr.len()..];
            let end = rest.find('"').expect("closed attribute");
            // an embedded figure is named by its data-file attribute
            if !rest.starts_with("data:") {
                out.push(rest[..end].to_string());
            }
            rest = &rest[end..];
        }
    }
    let mut rest = html;
    while let Some(i) = rest.find("data-file=\"") {
        rest = &rest[i + 11..];
        let end = rest.find('"').expect("closed attribute");
        out.push(rest[..end].to_string());
        rest = &rest[end..];
    }
    out
}

/// Kinds listed in the `data-tests` attributes of `html`.
fn table_kinds(html: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = html;
    while let Some(i) = rest.find("data-tests=\"") {
        rest = &rest[i + 12..];
        let end = rest.find('"').unwrap();
        out.extend(rest[..end].split_whitespace().map(str::to_string));
        rest = &rest[end..];
    }
    out
}

fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

fn check_reports(dir: &Path) {
    let html = std::fs::read_to_string(dir.join("index.html")).expect("index.html written");
    let md = std::fs::read_to_string(dir.join("report.md")).expect("report.md written");
    assert!(html.starts_with("<!DOCTYPE html>") && html.contains("<style>"), "self-contained HTML with inline CSS");
    assert!(!html.contains("<script") && !html.contains("<link"), "no scripts, no external style sheets");
    // every referenced file exists, every figure is referenced
    let refs = references(&html);
    for r in &refs {
        if let Some(anchor) = r.strip_prefix('#') {
            assert!(html.contains(&format!("id=\"{anchor}\"")), "anchor {r} missing");
            continue;
        }
        assert!(!r.contains("://") && !r.starts_with('/'), "{r} is not a relative path");
        assert!(dir.join(r).is_file(), "index.html references {r}, which does not exist");
    }
    for f in figures(dir) {
        let rel = format!("figures/{}", f.file_name().unwrap().to_string_lossy());
        assert!(refs.contains(&rel), "{rel} is not shown in index.html");
        // the <img> states the PNG's real size
        let png = decode(&f);
        let tag = format!("data-file=\"{rel}\"");
        let at = html.find(&tag).unwrap();
        let at = html[..at].rfind("<img").unwrap();
        assert!(html[at..].starts_with("<img src=\"data:image/png;base64,"), "the figure is embedded");
        let end = at + html[at..].find('>').unwrap();
        let img = &html[at..end];
        let size = format!("width=\"{}\" height=\"{}\"", png.width, png.height);
        assert!(img.contains(&size), "{img} does not say {size}");
        assert!(md.contains(&format!("]({rel})")), "{rel} is not shown in report.md");
    }
    // every analysis kind of results.json has a table
    let res = results(dir);
    let kinds = table_kinds(&html);
    for r in res["analyses"].as_array().unwrap() {
        let t = r["test"].as_str().unwrap();
        assert!(kinds.iter().any(|k| k == t), "no table for '{t}' in index.html (tables: {kinds:?})");
    }
    // every note, under a visible heading
    assert!(html.contains("<h2 id=\"notes\">Notes</h2>") && md.contains("## Notes"));
    for n in res["notes"].as_array().unwrap() {
        let n = n.as_str().unwrap();
        assert!(html.contains(&html_escape(n)), "note missing from index.html: {n}");
        assert!(md.replace('\\', "").contains(n), "note missing from report.md: {n}");
    }
    // run information
    for key in ["seed", "study_sha256", "version"] {
        if let Some(v) = res["run"].get(key) {
            let v = v.as_str().map(str::to_string).unwrap_or_else(|| v.to_string());
            assert!(html.contains(&v) && md.contains(&v), "{key} {v} missing from the reports");
        }
    }
    for level in res["levels"].as_array().unwrap() {
        assert!(md.contains(level.as_str().unwrap()));
    }
}

#[test]
fn handover_run_renders_every_figure_and_both_reports() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("ho");
    run_handover(&out);
    check_figures(&out);
    check_reports(&out);
    let res = results(&out);
    let names: Vec<String> =
        figures(&out).iter().map(|p| p.file_stem().unwrap().to_string_lossy().into_owned()).collect();
    // a box plot per metric, and the figures the tables allow
    for m in res["metrics"].as_array().unwrap() {
        let want = format!("box_{}", m.as_str().unwrap());
        assert!(names.contains(&want), "{want} missing: {names:?}");
    }
    for want in [
        "scatter_stability_performance_rate",
        "correlation_heatmap",
        "perceived_personality",
        "cumulative_reward_split",
        "episodes_entropy",
        "episodes_qgap",
        "episodes_convergence",
        "episodes_action_consistency",
        "episodes_success",
        "episodes_reward",
        "scatter_entropy_qgap",
        "interaction_patterns",
    ] {
        assert!(names.contains(&want.to_string()), "{want} missing: {names:?}");
    }
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("| Metric | df (GG) | MSE | F | p | Sig. |"), "table III layout");
    assert!(!md.contains("Figures not drawn"), "every handover figure is drawn");
    assert!(!md.contains(" points per "), "with 15 participants every point is drawn");
    // the paper-style strings come from results.json
    let pearson = res["analyses"].as_array().unwrap().iter().find(|r| r["test"] == "pearson").unwrap();
    let r = format!("{:.3}", pearson["r"].as_f64().unwrap());
    assert!(md.contains(&r), "Pearson r {r} in the correlation table");
}

#[test]
fn report_command_rerenders_the_same_bytes() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("ho");
    run_handover(&out);
    let before = snapshot(&out);
    // stale and missing outputs are replaced, inputs are untouched
    std::fs::write(out.join("figures/stale.png"), b"not a figure").unwrap();
    // a figure an earlier rendering wrote (the marker lists it), no longer drawn
    let marker = out.join(".study-report");
    let listed = std::fs::read_to_string(&marker).unwrap() + "figures/stale.png\n";
    std::fs::write(&marker, listed).unwrap();
    std::fs::remove_file(out.join("report.md")).unwrap();
    let o = study(&["report", out.to_str().unwrap()]);
    ok(&o);
    assert!(String::from_utf8_lossy(&o.stdout).contains("figure"), "prints what it rendered");
    let after = snapshot(&out);
    assert_eq!(before.keys().collect::<Vec<_>>(), after.keys().collect::<Vec<_>>(), "same files");
    for (path, bytes) in &before {
        assert!(after[path] == *bytes, "{} changed on re-rendering", path.display());
    }
    // and a second rendering of the same folder is identical again
    let first = rendered(&out);
    ok(&study(&["report", out.to_str().unwrap(), "--quiet"]));
    assert!(first == rendered(&out), "second re-rendering differs");
    // no staging folder is left behind
    let leftovers: Vec<_> = std::fs::read_dir(tmp.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(leftovers.len(), 1, "{leftovers:?}");
}

#[test]
fn between_analysis_renders_and_rerenders() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("b2");
    analyze_between2(&out);
    check_figures(&out);
    check_reports(&out);
    let names: Vec<String> =
        figures(&out).iter().map(|p| p.file_stem().unwrap().to_string_lossy().into_owned()).collect();
    assert!(names.contains(&"box_meets".to_string()) && names.contains(&"means_meets".to_string()), "{names:?}");
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    // the APA string of the Welch test, with the minus sign
    let res = results(&out);
    let welch = res["analyses"].as_array().unwrap().iter().find(|r| r["test"] == "welch_t").unwrap();
    let t = welch["t"].as_f64().unwrap();
    let apa = format!("t({:.2}) = \u{2212}{:.2}", welch["df"].as_f64().unwrap(), t.abs());
    assert!(t < 0.0 && html.contains(&apa), "{apa} in index.html");
    assert!(html.contains("Cronbach"), "the α table");
    let before = rendered(&out);
    ok(&study(&["report", out.to_str().unwrap(), "--quiet"]));
    assert!(before == rendered(&out), "re-rendering is byte-identical");
}

#[test]
fn transparency_run_gets_its_model_figures() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("tr");
    ok(&study(&["run", "studies/transparency.toml", "--out", out.to_str().unwrap(), "--quiet"]));
    check_figures(&out);
    check_reports(&out);
    let names: Vec<String> =
        figures(&out).iter().map(|p| p.file_stem().unwrap().to_string_lossy().into_owned()).collect();
    for want in ["answers_believed_learned_answer", "answers_understood_next_move_answer", "feedback_per_condition"] {
        assert!(names.contains(&want.to_string()), "{want} missing: {names:?}");
    }
    assert!(names.iter().any(|n| n.starts_with("means_") && n.contains("meets_expectations")), "{names:?}");
}

#[test]
fn a_missing_table_skips_its_figures_with_a_note() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("ho");
    run_handover(&out);
    std::fs::remove_file(out.join("data/episode_metrics.csv")).unwrap();
    ok(&study(&["report", out.to_str().unwrap(), "--quiet"]));
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("### Figures not drawn"), "a visible list of skipped figures");
    assert!(md.contains("data/episode_metrics.csv"), "the note names the missing table");
    assert!(!out.join("figures/episodes_entropy.png").exists(), "its figures are gone");
    assert!(out.join("figures/episodes_success.png").exists(), "figures from other tables stay");
    check_reports(&out);
}

fn refused(dir: &Path, what: &str) -> String {
    let before = snapshot(dir);
    let o = study(&["report", dir.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{what}: exit code");
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(err.starts_with("error: ") && !err.contains("panicked"), "{what}: {err}");
    assert_eq!(before, snapshot(dir), "{what}: the folder changed");
    let parent = dir.parent().unwrap();
    let staging: Vec<_> = std::fs::read_dir(parent)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".partial-"))
        .collect();
    assert!(staging.is_empty(), "{what}: staging folder left behind: {staging:?}");
    err
}

#[test]
fn report_refuses_folders_that_are_not_reports() {
    let tmp = tempfile::tempdir().unwrap();
    // a folder with some files but no marker and no results.json
    let plain = tmp.path().join("plain");
    std::fs::create_dir_all(plain.join("data")).unwrap();
    std::fs::write(plain.join("notes.txt"), "mine").unwrap();
    let err = refused(&plain, "plain folder");
    assert!(err.contains("not a report folder"), "{err}");
    // a missing folder
    let o = study(&["report", tmp.path().join("missing").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no such folder"));
    // a file instead of a folder
    let file = tmp.path().join("file.txt");
    std::fs::write(&file, "x").unwrap();
    let o = study(&["report", file.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    // a report folder without results.json
    let out = tmp.path().join("ho");
    run_handover(&out);
    std::fs::rename(out.join("results.json"), tmp.path().join("results.json")).unwrap();
    let err = refused(&out, "no results.json");
    assert!(err.contains("results.json"), "{err}");
}

#[test]
fn report_refuses_a_corrupt_results_json() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("ho");
    run_handover(&out);
    let path = out.join("results.json");
    let good = std::fs::read_to_string(&path).unwrap();
    // truncated JSON
    std::fs::write(&path, &good[..good.len() / 2]).unwrap();
    let err = refused(&out, "truncated results.json");
    assert!(err.contains("results.json") && err.contains("not valid JSON"), "{err}");
    // valid JSON without the design
    let mut v: Value = serde_json::from_str(&good).unwrap();
    v.as_object_mut().unwrap().remove("design");
    std::fs::write(&path, serde_json::to_string(&v).unwrap()).unwrap();
    let err = refused(&out, "results.json without design");
    assert!(err.contains("design"), "{err}");
    // a record without its test key
    let mut v: Value = serde_json::from_str(&good).unwrap();
    v["analyses"][0].as_object_mut().unwrap().remove("test");
    std::fs::write(&path, serde_json::to_string(&v).unwrap()).unwrap();
    let err = refused(&out, "record without test");
    assert!(err.contains("analyses[0]"), "{err}");
}

#[test]
fn decimal_comma_data_give_the_same_figures() {
    let tmp = tempfile::tempdir().unwrap();
    let point = tmp.path().join("point");
    analyze_between2(&point);
    // the same data as a spreadsheet in a decimal-comma locale exports them
    let text = std::fs::read_to_string(root().join("tests/fixtures/cli/between2.csv")).unwrap();
    let semicolon: String = text.lines().map(|l| l.replace(',', ";").replace('.', ",") + "\n").collect();
    let data = tmp.path().join("between2_semicolon.csv");
    std::fs::write(&data, semicolon).unwrap();
    let comma = tmp.path().join("comma");
    let mut args = analyze_args(data.to_str().unwrap(), "between", "participant", "condition", "meets");
    args.extend(["--decimal-comma", "--items", "ec1,ec2,ec3,ec4,ec5", "--out", comma.to_str().unwrap(), "--quiet"]);
    ok(&study(&args));
    let md = std::fs::read_to_string(comma.join("report.md")).unwrap();
    assert!(!md.contains("Figures not drawn"), "{md}");
    let figs = |d: &Path| -> BTreeMap<PathBuf, Vec<u8>> {
        snapshot(d).into_iter().filter(|(p, _)| p.starts_with("figures")).collect()
    };
    assert!(figs(&point) == figs(&comma), "the figures differ between the two formats");
    // drawn from the table in memory, drawn again from the ';'-separated copy
    let before = rendered(&comma);
    ok(&study(&["report", comma.to_str().unwrap(), "--quiet"]));
    assert!(before == rendered(&comma), "re-rendering decimal-comma data is byte-identical");
}

/// Writes a within-design CSV of `subjects` participants × 4 levels with
/// two metrics whose values repeat (so the scatter plot spreads them).
fn write_large(path: &Path, subjects: usize) {
    use std::io::Write;
    let mut w = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
    writeln!(w, "participant,personality,performance_rate,stability").unwrap();
    let mut noise = common::SplitMix64(7);
    for p in 0..subjects {
        for (i, level) in ["patient", "impatient", "leader", "follower"].iter().enumerate() {
            let stability = (0.4 + 0.05 * i as f64 + 0.3 * noise.unit()).min(1.0);
            writeln!(w, "P{p:06},{level},{:.1},{stability:.3}", 50.0 + 30.0 * stability + 20.0 * noise.unit()).unwrap();
        }
    }
}

#[test]
fn a_large_input_draws_a_subsample_of_its_points_and_says_so() {
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("large.csv");
    write_large(&data, 12_500);
    let out = tmp.path().join("large");
    let mut args = common::analyze_within(data.to_str().unwrap(), "performance_rate,stability", out.to_str().unwrap());
    args.extend(["--correlate", "stability,performance_rate"]);
    ok(&study(&args));
    check_figures(&out);
    check_reports(&out);
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    // 12 500 values per level; at most 5000 points per box and per condition are drawn
    let captions: Vec<&str> = md.lines().filter(|l| l.starts_with("*Figure ")).collect();
    for (figure, note) in [
        ("figures/box_performance_rate.png", "Only 5000 of 12500 points per box shown"),
        ("figures/box_stability.png", "Only 5000 of 12500 points per box shown"),
        ("figures/scatter_stability_performance_rate.png", "Only 5000 of 12500 points per condition shown"),
    ] {
        assert!(out.join(figure).is_file(), "{figure} drawn");
        assert!(captions.iter().filter(|c| c.contains(note)).count() >= 1, "{note} missing: {captions:#?}");
        assert!(html.contains(note), "{note} missing from index.html");
    }
    assert_eq!(captions.iter().filter(|c| c.contains(" Only 5000 of ")).count(), 3, "no other figure subsamples");
    // the report re-rendered from the folder's files is the same bytes
    let before = rendered(&out);
    ok(&study(&["report", out.to_str().unwrap(), "--quiet"]));
    assert!(before == rendered(&out), "re-rendering a large input is byte-identical");
}
