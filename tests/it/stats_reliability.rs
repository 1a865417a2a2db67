//! Cronbach's α against R `psych::alpha` (α, standardised α, α if deleted, r.drop) and
//! pingouin's Feldt interval, from tests/fixtures/reliability.json (written by
//! tests/reference/reliability.py). Tolerance: relative 1e-10 on every value.

use crate::common;
use common::{num, vec_f64};
use proptest::prelude::*;
use serde_json::Value;
use study::stats::reliability::{cronbach_alpha, reverse_key};
use study::stats::StatsError;

const STAT_REL: f64 = 1e-10;

fn fixture() -> Value {
    common::fixture_json("reliability.json")
}

fn check(name: &str, what: &str, actual: f64, expected: f64, max: &mut f64) {
    let e = if expected == 0.0 { actual.abs() } else { (actual - expected).abs() / expected.abs() };
    *max = max.max(e);
    assert!(e <= STAT_REL, "{name}: {what} = {actual:e}, expected {expected:e} (rel err {e:e})");
}

#[test]
fn alpha_matches_psych_and_pingouin() {
    let fx = fixture();
    let cases = fx["cases"].as_array().unwrap();
    let (mut max_alpha, mut max_ci, mut max_items) = (0.0_f64, 0.0_f64, 0.0_f64);
    for case in cases {
        let name = case["name"].as_str().unwrap();
        let scale = vec_f64(&case["scale"]);
        let mut items: Vec<Vec<f64>> = case["items"].as_array().unwrap().iter().map(vec_f64).collect();
        for j in case["reverse"].as_array().unwrap() {
            let j = j.as_u64().unwrap() as usize;
            items[j] = reverse_key(&items[j], scale[0], scale[1]);
        }
        let refs: Vec<&[f64]> = items.iter().map(|v| v.as_slice()).collect();
        let res = cronbach_alpha(&refs, num(case, "conf_level")).unwrap();
        let exp = &case["expected"];
        assert_eq!(res.k as u64, exp["k"].as_u64().unwrap(), "{name}: k");
        assert_eq!(res.n as u64, exp["n"].as_u64().unwrap(), "{name}: n");
        check(name, "alpha", res.alpha, num(exp, "alpha"), &mut max_alpha);
        check(name, "alpha (pingouin)", res.alpha, num(exp, "pingouin_alpha"), &mut max_alpha);
        check(name, "alpha_std", res.alpha_std, num(exp, "alpha_std"), &mut max_alpha);
        check(name, "ci_low", res.ci_low, num(exp, "ci_low"), &mut max_ci);
        check(name, "ci_high", res.ci_high, num(exp, "ci_high"), &mut max_ci);
        let rounded = vec_f64(&exp["pingouin_ci_rounded"]);
        assert!((res.ci_low - rounded[0]).abs() <= 0.0005 + 1e-12, "{name}: pingouin rounded ci_low");
        assert!((res.ci_high - rounded[1]).abs() <= 0.0005 + 1e-12, "{name}: pingouin rounded ci_high");
        let aid = vec_f64(&exp["alpha_if_deleted"]);
        assert_eq!(res.alpha_if_deleted.len(), aid.len(), "{name}: alpha_if_deleted length");
        for (i, (&a, &e)) in res.alpha_if_deleted.iter().zip(&aid).enumerate() {
            check(name, &format!("alpha_if_deleted[{i}]"), a, e, &mut max_items);
        }
        let itc = vec_f64(&exp["item_total_corrected"]);
        assert_eq!(res.item_total_corrected.len(), itc.len());
        for (i, (&a, &e)) in res.item_total_corrected.iter().zip(&itc).enumerate() {
            check(name, &format!("item_total_corrected[{i}]"), a, e, &mut max_items);
        }
    }
    assert!(cases.len() >= 10);
    println!(
        "reliability: {} cases, max rel err alpha/alpha_std {max_alpha:e}, CI {max_ci:e}, per-item {max_items:e}",
        cases.len()
    );
}

#[test]
fn invalid_inputs_are_errors() {
    let a = [1.0, 2.0, 3.0, 4.0];
    let b = [2.0, 2.0, 4.0, 3.0];
    assert!(matches!(cronbach_alpha(&[&a], 0.95), Err(StatsError::TooFewGroups { .. })));
    assert!(matches!(cronbach_alpha(&[&a, &b[..3]], 0.95), Err(StatsError::LengthMismatch { .. })));
    assert!(matches!(cronbach_alpha(&[&a, &[1.0, f64::NAN, 2.0, 3.0]], 0.95), Err(StatsError::NonFinite { .. })));
    assert!(matches!(cronbach_alpha(&[&a, &[3.0; 4]], 0.95), Err(StatsError::ZeroVariance { .. })));
    assert!(matches!(cronbach_alpha(&[&a, &b], 0.0), Err(StatsError::InvalidArgument(_))));
    // Totals constant: item 2 is item 1 reverse-keyed.
    let r = reverse_key(&a, 1.0, 4.0);
    assert!(matches!(cronbach_alpha(&[&a, &r], 0.95), Err(StatsError::ZeroVariance { .. })));
}

fn likert_items() -> impl Strategy<Value = Vec<Vec<f64>>> {
    (3usize..7, 4usize..30)
        .prop_flat_map(|(k, n)| prop::collection::vec(prop::collection::vec(1u8..=5, n), k))
        .prop_map(|items| {
            items.into_iter().map(|v| v.into_iter().map(f64::from).collect::<Vec<f64>>()).collect::<Vec<_>>()
        })
        .prop_filter("items and every leave-one-out total vary", |items: &Vec<Vec<f64>>| {
            let n = items[0].len();
            let varies = |v: &[f64]| v.iter().any(|&x| x != v[0]);
            items.iter().all(|v| varies(v))
                && (0..items.len()).all(|skip| {
                    let t: Vec<f64> = (0..n)
                        .map(|i| items.iter().enumerate().filter(|(j, _)| *j != skip).map(|(_, v)| v[i]).sum())
                        .collect();
                    varies(&t)
                })
        })
}

proptest! {
    #[test]
    fn alpha_unchanged_by_item_order(items in likert_items(), seed in any::<u64>()) {
        let k = items.len();
        let mut order: Vec<usize> = (0..k).collect();
        order.sort_by_key(|&i| (i as u64 + 1).wrapping_mul(seed | 1).rotate_left(17) ^ seed);
        let refs: Vec<&[f64]> = items.iter().map(|v| v.as_slice()).collect();
        let perm: Vec<&[f64]> = order.iter().map(|&i| items[i].as_slice()).collect();
        let a = cronbach_alpha(&refs, 0.95).unwrap();
        let b = cronbach_alpha(&perm, 0.95).unwrap();
        let tol = |x: f64| 1e-12 * (1.0 + x.abs());
        prop_assert!((a.alpha - b.alpha).abs() <= tol(a.alpha));
        prop_assert!((a.alpha_std - b.alpha_std).abs() <= tol(a.alpha_std));
        prop_assert!((a.ci_low - b.ci_low).abs() <= tol(a.ci_low));
        prop_assert!((a.ci_high - b.ci_high).abs() <= tol(a.ci_high));
        for (pos, &i) in order.iter().enumerate() {
            prop_assert!((b.alpha_if_deleted[pos] - a.alpha_if_deleted[i]).abs() <= tol(a.alpha_if_deleted[i]));
            prop_assert!((b.item_total_corrected[pos] - a.item_total_corrected[i]).abs() <= 1e-12);
        }
    }

    #[test]
    fn reverse_key_is_an_involution(v in prop::collection::vec(1u8..=7, 0..20)) {
        let v: Vec<f64> = v.into_iter().map(f64::from).collect();
        prop_assert_eq!(reverse_key(&reverse_key(&v, 1.0, 7.0), 1.0, 7.0), v);
    }
}
