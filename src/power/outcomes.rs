//! The power sweep's hook of the times to an event and binary outcomes
//! ([`crate::analysis::survival`]): the log-rank test of every `survival`
//! entry and, of every `binary` column, Fisher's exact test (a grouping of
//! two groups) and Pearson's χ², per grouping as `study run` reports them —
//! the plan's factor in the one-factor form; each between factor, then
//! their cells, in the form of several factors
//! ([`crate::config::FactorialSection::outcome_groupings`]).
//!
//! A cohort's analysed table is analysed by the run's own code
//! ([`run_groupings`], with the run's plan and groupings) and each tracked
//! record read through its kind's contract ([`Kind::summary_from`]):
//!
//! | kind | `a` | p | effect | statistic |
//! |---|---|---|---|---|
//! | `logrank` | the grouping (`gaze`, `gaze × undo`) | `p` | — | χ² |
//! | `fisher_exact` | the grouping | `p` | conditional MLE odds ratio | odds ratio |
//! | `chi_square` | the grouping | `p` | Cramér's V | χ² |
//!
//! with `metric` the time column (log-rank) or the binary column and `b`
//! empty. Which groupings have two groups (hence a Fisher test) is read
//! from the first cohort of the sweep (replication 0 of its first size,
//! the same in every shard), whose analysis also checks the columns: a time
//! below 0 or an outcome that is not 0/1 there is an error. On a later
//! cohort a test the run would not report (say a log-rank test with no
//! event) counts as failed, hence not significant; if the cohort's outcome
//! analysis fails as a whole every outcome test does.

use serde_json::{Map, Value};

use super::fast::{Outcome, PowerTest};
use crate::analysis::design::readable;
use crate::analysis::kinds::contingency::{CHI_SQUARE, FISHER_EXACT};
use crate::analysis::kinds::survival::LOGRANK;
use crate::analysis::kinds::Kind;
use crate::analysis::survival::{factor_groupings, run_groupings, Grouping};
use crate::analysis::{AnalysisOutput, AnalysisPlan};
use crate::config::StudyFile;
use crate::data::Table;
use crate::power::error::PowerResult;

/// The kinds tracked here.
const KINDS: [&Kind; 3] = [&LOGRANK, &FISHER_EXACT, &CHI_SQUARE];

/// The outcome tests of a study's plan: the plan `study run` runs them
/// with and the factors they are grouped by.
#[derive(Debug, Clone)]
pub struct OutcomeTests {
    plan: AnalysisPlan,
    factors: Vec<(String, Option<Vec<String>>)>,
}

impl OutcomeTests {
    /// The outcome tests of the study in `file`, `None` when its plan asks
    /// for none (or is a one-factor within plan, whose binary columns the
    /// fast path tracks).
    pub fn of_file(file: &StudyFile) -> Option<OutcomeTests> {
        let common = &file.analysis;
        match file.analysis.factorial_section() {
            Some(section) => {
                let plan = section.outcome_plan(common)?;
                let factors = section
                    .between_levels()
                    .into_iter()
                    .map(|(name, levels)| (name.to_string(), levels.map(<[String]>::to_vec)))
                    .collect();
                Some(OutcomeTests { plan, factors })
            }
            // a within design's binary columns are compared on the pairs (`crate::analysis::binary_within`)
            None if crate::analysis::survival::asked(common) && common.design == crate::data::Design::Between => {
                Some(OutcomeTests {
                    plan: (**common).clone(),
                    factors: vec![(common.factor.clone(), common.levels.clone())],
                })
            }
            None => None,
        }
    }

    /// The groupings of `table` ([`factor_groupings`] of the plan's factors).
    fn groupings(&self, table: &Table) -> PowerResult<Vec<Grouping>> {
        let factors: Vec<(&str, Option<&[String]>)> =
            self.factors.iter().map(|(name, levels)| (name.as_str(), levels.as_deref())).collect();
        Ok(factor_groupings(table, &factors)?)
    }

    /// The records of the outcome tests on `table`, as `study run` makes them.
    fn analyse(&self, table: &Table) -> PowerResult<AnalysisOutput> {
        let groupings = self.groupings(table)?;
        let mut output = AnalysisOutput {
            design: self.plan.design,
            subject: self.plan.subject.clone(),
            factor: self.plan.factor.clone(),
            metrics: Vec::new(),
            table: None,
            levels: Vec::new(),
            n_subjects: 0,
            analyses: Vec::new(),
            notes: Vec::new(),
            factors: Vec::new(),
        };
        run_groupings(table, &self.plan, &groupings, &mut output)?;
        Ok(output)
    }

    /// The tracked tests, in the order [`OutcomeTests::evaluate`] fills
    /// them: per `survival` entry and grouping its log-rank test, then per
    /// `binary` column and grouping Fisher's exact test (two groups in
    /// `first`) and χ². `first` is the sweep's first cohort; its analysis
    /// must succeed (see the module docs).
    pub fn tests(&self, first: &Table) -> PowerResult<Vec<PowerTest>> {
        self.analyse(first)?;
        let groupings = self.groupings(first)?;
        let test = |analysis: &'static Kind, metric: &str, g: &Grouping| PowerTest {
            analysis,
            metric: metric.to_string(),
            a: readable(&g.name),
            b: String::new(),
        };
        let mut tests = Vec::new();
        for spec in &self.plan.survival {
            tests.extend(groupings.iter().map(|g| test(&LOGRANK, &spec.time, g)));
        }
        for column in &self.plan.binary {
            for g in &groupings {
                if g.labels.len() == 2 {
                    tests.push(test(&FISHER_EXACT, column, g));
                }
                tests.push(test(&CHI_SQUARE, column, g));
            }
        }
        Ok(tests)
    }

    /// Appends the outcomes of `tests` (from [`OutcomeTests::tests`]) on
    /// `table` to `out`: each test's record read through its kind's
    /// contract, [`Outcome::FAILED`] where the run reports no such record.
    pub fn evaluate(&self, table: &Table, tests: &[PowerTest], out: &mut Vec<Outcome>) {
        let Ok(output) = self.analyse(table) else {
            out.extend(std::iter::repeat_n(Outcome::FAILED, tests.len()));
            return;
        };
        let records: Vec<(&'static Kind, Map<String, Value>)> = output
            .analyses
            .iter()
            .filter(|r| KINDS.contains(&r.kind()))
            .filter_map(|r| match serde_json::to_value(r) {
                Ok(Value::Object(fields)) => Some((r.kind(), fields)),
                _ => None,
            })
            .collect();
        fn text<'a>(fields: &'a Map<String, Value>, name: &str) -> Option<&'a str> {
            fields.get(name).and_then(Value::as_str)
        }
        for t in tests {
            let found = records.iter().find(|(kind, fields)| {
                *kind == t.analysis
                    && text(fields, "metric") == Some(t.metric.as_str())
                    && text(fields, "effect").map(readable).as_deref() == Some(t.a.as_str())
            });
            out.push(match found {
                Some((kind, fields)) => Outcome::of(kind.summary_from(fields)),
                None => Outcome::FAILED,
            });
        }
    }
}
