//! Kinds without a test: descriptive statistics of a metric at a level,
//! Cronbach's α of a scale (Cronbach 1951, with Feldt's interval) and the
//! count of an interaction pattern at a level. They have no statistic and
//! no p-value; α and the mean are their estimates.

use std::collections::{HashMap, HashSet};

use serde_json::Value;

use serde::{Deserialize, Serialize};

use super::contract::{Kind, Named};
use super::table::{at, ci, conf, count, has, of, Align, KindTable, Section, TableContext};
use super::typed::{self, KindRecord};
use super::Record;
use crate::stats::apa::fmt_fixed;
use crate::stats::descriptive::Descriptives;
use crate::stats::reliability::CronbachAlpha;

/// Descriptive statistics of one metric at one level: `{"test":
/// "descriptives", "metric", "level", …the fields of [`Descriptives`]…}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DescriptivesRecord {
    pub metric: String,
    pub level: String,
    #[serde(flatten)]
    pub result: Descriptives,
}

impl KindRecord for DescriptivesRecord {
    const KIND: &'static Kind = &DESCRIPTIVES;
}

/// Cronbach's α over a set of items: `{"test": "cronbach_alpha", "scale"
/// (when named), "items", "reversed" (when any), …the fields of
/// [`CronbachAlpha`]…}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CronbachAlphaRecord {
    /// The scale's name (`--scale NAME=…`), absent for `--items`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scale: Option<String>,
    pub items: Vec<String>,
    /// The reverse-keyed items, absent when none is.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub reversed: Vec<String>,
    #[serde(flatten)]
    pub result: CronbachAlpha,
}

impl KindRecord for CronbachAlphaRecord {
    const KIND: &'static Kind = &CRONBACH_ALPHA;
}

/// Descriptive statistics of one metric at one level (t-based CI of the mean).
pub static DESCRIPTIVES: Kind = Kind {
    name: "descriptives",
    method: "Descriptive statistics",
    statistic: None,
    df: &[],
    p: None,
    effect: Some(Named { label: "M", field: "mean" }),
    ci: Some(["ci_low", "ci_high"]),
    alternative: None,
    alternative_field: None,
    identity: &["metric", "level"],
    apa: None,
    omnibus: false,
    read: typed::read::<DescriptivesRecord>,
};

/// Cronbach's α over a set of items.
pub static CRONBACH_ALPHA: Kind = Kind {
    name: "cronbach_alpha",
    method: "Cronbach's alpha (Feldt interval)",
    statistic: None,
    df: &[],
    p: None,
    effect: Some(Named { label: "α", field: "alpha" }),
    ci: Some(["ci_low", "ci_high"]),
    alternative: None,
    alternative_field: None,
    identity: &["items"],
    apa: None,
    omnibus: false,
    read: typed::read::<CronbachAlphaRecord>,
};

/// How often an observable event (interaction pattern) occurred at a level.
pub static INTERACTION_PATTERN: Kind = Kind {
    name: "interaction_pattern",
    method: "Count of an interaction pattern",
    statistic: None,
    df: &[],
    p: None,
    effect: Some(Named { label: "count", field: "count" }),
    ci: None,
    alternative: None,
    alternative_field: None,
    identity: &["level", "pattern"],
    apa: None,
    omnibus: false,
    read: typed::read::<PatternRecord>,
};

/// How often an interaction pattern occurred at a level: `{"test":
/// "interaction_pattern", "level", "pattern", "count"}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PatternRecord {
    pub level: String,
    /// The pattern's code (labels in [`TableContext::pattern`]).
    pub pattern: String,
    pub count: usize,
}

impl KindRecord for PatternRecord {
    const KIND: &'static Kind = &INTERACTION_PATTERN;
}

/// The strings of the list field `key` of a record (empty when absent).
fn strings(x: &Record, key: &str) -> Vec<String> {
    x.fields
        .get(key)
        .and_then(Value::as_array)
        .map(|v| v.iter().filter_map(|s| s.as_str().map(str::to_string)).collect())
        .unwrap_or_default()
}

/// The report's reliability tables: α per scale, then per scale its item
/// statistics.
pub fn tabulate_reliability(records: &[Record], _: &TableContext) -> Option<Section> {
    if !has(records, &CRONBACH_ALPHA) {
        return None;
    }
    let (l, r) = (Align::Left, Align::Right);
    let recs: Vec<&Record> = of(records, &CRONBACH_ALPHA).collect();
    let rows = recs
        .iter()
        .map(|x| {
            vec![
                strings(x, "items").join(", "),
                count(x.num("k")),
                count(x.num("n")),
                fmt_fixed(x.num("alpha"), 3),
                fmt_fixed(x.num("alpha_std"), 3),
                ci(x.num("ci_low"), x.num("ci_high")),
            ]
        })
        .collect();
    let mut tables = vec![KindTable::new(
        &["cronbach_alpha"],
        "Internal consistency (Cronbach's α) of the questionnaire items.",
        &["Items", "k", "n", "α", "α (standardised)", "95 % CI (Feldt)"],
        &[l, r, r, r, r, r],
        rows,
        "",
    )];
    for x in recs {
        let items = strings(x, "items");
        let list = |key: &str| -> Vec<f64> {
            x.fields
                .get(key)
                .and_then(Value::as_array)
                .map(|v| v.iter().map(|n| n.as_f64().unwrap_or(f64::NAN)).collect())
                .unwrap_or_default()
        };
        let (deleted, total) = (list("alpha_if_deleted"), list("item_total_corrected"));
        if deleted.is_empty() && total.is_empty() {
            continue;
        }
        let rows = items
            .iter()
            .enumerate()
            .map(|(i, it)| {
                vec![
                    it.clone(),
                    total.get(i).map(|v| fmt_fixed(*v, 3)).unwrap_or_else(|| "NA".into()),
                    deleted.get(i).map(|v| fmt_fixed(*v, 3)).unwrap_or_else(|| "NA".into()),
                ]
            })
            .collect();
        tables.push(KindTable::new(
            &["cronbach_alpha"],
            format!("Item statistics of the scale {}.", items.join(", ")),
            &["Item", "Corrected item–total r", "α if item deleted"],
            &[l, r, r],
            rows,
            "",
        ));
    }
    Some(Section { heading: "Reliability", tables })
}

/// The report's table of interaction-pattern counts: patterns by level.
pub fn tabulate_patterns(records: &[Record], ctx: &TableContext) -> Option<Section> {
    if !has(records, &INTERACTION_PATTERN) {
        return None;
    }
    let (l, r) = (Align::Left, Align::Right);
    let recs: Vec<&PatternRecord> = records.iter().filter_map(Record::get).collect();
    let mut levels: Vec<String> = ctx.levels.to_vec();
    let mut known: HashSet<String> = levels.iter().cloned().collect();
    let mut codes: Vec<&str> = Vec::new();
    let mut seen_codes: HashSet<&str> = HashSet::new();
    let mut counts: HashMap<(&str, &str), f64> = HashMap::new();
    for x in &recs {
        let (lv, code) = (x.level.as_str(), x.pattern.as_str());
        if known.insert(lv.to_string()) {
            levels.push(lv.to_string());
        }
        if seen_codes.insert(code) {
            codes.push(code);
        }
        let count = counts.entry((code, lv)).or_insert(0.0);
        *count += x.count as f64;
    }
    let rows = codes
        .iter()
        .map(|c| {
            let mut row = vec![(ctx.pattern)(c)];
            for lv in &levels {
                row.push(fmt_fixed(counts.get(&(*c, lv.as_str())).copied().unwrap_or(0.0), 0));
            }
            row
        })
        .collect();
    let mut header = vec!["Interaction pattern".to_string()];
    header.extend(levels.iter().cloned());
    let header_refs: Vec<&str> = header.iter().map(String::as_str).collect();
    let mut align = vec![l];
    align.extend(std::iter::repeat_n(r, levels.len()));
    let table = KindTable::new(
        &["interaction_pattern"],
        format!(
            "How often each interaction pattern occurred per level of {} (counts over all episodes; layout of tables V and VIII).",
            ctx.factor
        ),
        &header_refs,
        &align,
        rows,
        "",
    );
    Some(Section { heading: "Interaction patterns", tables: vec![table] })
}

/// The report's descriptive statistics: grouped by metric (in order of
/// first appearance), analysed levels first, then levels only described.
pub fn tabulate_descriptives(records: &[Record], ctx: &TableContext) -> Option<Section> {
    if !has(records, &DESCRIPTIVES) {
        return None;
    }
    let (l, r) = (Align::Left, Align::Right);
    let c = conf(records, &DESCRIPTIVES);
    let recs: Vec<&Record> = of(records, &DESCRIPTIVES).collect();
    // maps, not searches: a report may hold thousands of levels
    let position: HashMap<&str, usize> = ctx.levels.iter().enumerate().map(|(i, l)| (l.as_str(), i)).collect();
    let mut metric_index: HashMap<&str, usize> = HashMap::new();
    let mut groups: Vec<Vec<&Record>> = Vec::new();
    for x in &recs {
        let i = *metric_index.entry(x.text("metric")).or_insert_with(|| {
            groups.push(Vec::new());
            groups.len() - 1
        });
        groups[i].push(x);
    }
    let rank = |x: &Record| position.get(x.text("level")).copied().unwrap_or(usize::MAX);
    let mut ordered: Vec<&Record> = Vec::with_capacity(recs.len());
    for mut group in groups {
        group.sort_by_key(|x| rank(x));
        ordered.extend(group);
    }
    let rows = ordered
        .iter()
        .map(|x| {
            let sd = x.num("sd");
            let r = if sd > 0.0 { sd } else { x.num("mean") };
            let level = x.text("level");
            let level =
                if position.contains_key(level) { level.to_string() } else { format!("{level} (described only)") };
            vec![
                (ctx.metric)(x.text("metric")),
                level,
                count(x.num("n")),
                at(x.num("mean"), r),
                at(sd, r),
                at(x.num("se"), r),
                at(x.num("median"), r),
                format!("[{}, {}]", at(x.num("q1"), r), at(x.num("q3"), r)),
                format!("{} – {}", at(x.num("min"), r), at(x.num("max"), r)),
                format!("[{}, {}]", at(x.num("ci_low"), r), at(x.num("ci_high"), r)),
            ]
        })
        .collect();
    let table = KindTable::new(
        &["descriptives"],
        format!("Descriptive statistics of each metric per level of {}.", ctx.factor),
        &["Metric", "Level", "n", "M", "SD", "SE", "Mdn", "[Q1, Q3]", "Min – max", &format!("{c} CI of M")],
        &[l, l, r, r, r, r, r, r, r, r],
        rows,
        "Quartiles of type 7 (R's default); the CI of the mean is t-based.",
    );
    Some(Section { heading: "Descriptive statistics", tables: vec![table] })
}
