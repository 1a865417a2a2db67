//! A 2 × 2 × 2 design through `study analyze`: the ANOVA has every effect
//! up to the three-way interaction, and the interaction plot of each metric
//! is one figure with a panel per level of the third factor (not one figure
//! per level).

use std::fmt::Write as _;

use serde_json::Value;

use crate::common::{study, SplitMix64};

#[test]
fn a_third_factor_is_one_interaction_figure_with_a_panel_per_level() {
    let tmp = tempfile::tempdir().unwrap();
    let mut rng = SplitMix64(20261217);
    let mut csv = String::from("participant,group,noise,angle,y\n");
    for s in 0..16 {
        let group = if s % 2 == 0 { "robot" } else { "human" };
        for noise in ["quiet", "loud"] {
            for angle in ["front", "side"] {
                let effect = if noise == "loud" && angle == "side" { 2.0 } else { 0.0 };
                let y = 10.0 + effect + if group == "robot" { 1.0 } else { 0.0 } + 3.0 * rng.unit();
                writeln!(csv, "P{s:02},{group},{noise},{angle},{y:.3}").unwrap();
            }
        }
    }
    let data = tmp.path().join("three.csv");
    std::fs::write(&data, csv).unwrap();
    let out = tmp.path().join("out");
    let o = study(&[
        "analyze",
        data.to_str().unwrap(),
        "--subject",
        "participant",
        "--within",
        "noise,angle",
        "--between",
        "group",
        "--metrics",
        "y",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let res: Value = serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    let effects: Vec<&str> = res["analyses"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|r| r["test"] == "factorial_anova")
        .map(|r| r["effect"].as_str().unwrap())
        .collect();
    assert_eq!(effects.len(), 7, "{effects:?}");
    assert!(effects.contains(&"group:noise:angle"), "{effects:?}");
    let figures: Vec<String> = std::fs::read_dir(out.join("figures"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .filter(|f| f.starts_with("interaction"))
        .collect();
    assert_eq!(figures, ["interaction_y.png"], "one figure with panels");
    let png = std::fs::read(out.join("figures/interaction_y.png")).unwrap();
    assert_eq!(&png[..4], b"\x89PNG");
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("one panel per level of"), "{md}");
    assert_eq!(md.matches("figures/interaction_").count(), 1, "{md}");
}
