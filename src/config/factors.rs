//! `[[study.factors]]`: the manipulated factors of a study whose model
//! simulates several (each within or between participants with its levels),
//! the successor of the one-factor `[study.conditions]`. A model reads either
//! through one accessor, [`super::StudySection::factors`], which gives
//! `[study.conditions]` as a one-element list.
//!
//! ```toml
//! [[study.factors]]
//! name = "gaze"
//! design = "between"
//! levels = ["none", "mutual"]
//!
//! [[study.factors]]
//! name = "undo"
//! design = "between"
//! levels = ["off", "on"]
//! ```
//!
//! The counterbalancing belongs to the within factors: a within factor may
//! give the rows of its balanced Latin square (`latin_square`), a between
//! factor may not.

use std::collections::BTreeSet;

use serde::{Deserialize, Serialize};

use super::{check_latin_square, Checker, ConfigError, Design, StudySection};

/// One manipulated factor (`[[study.factors]]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct StudyFactor {
    /// Name of the factor (its column in the analysed table).
    pub name: String,
    /// Within or between participants.
    pub design: Design,
    /// Its levels, in order.
    pub levels: Vec<String>,
    /// Rows of the balanced Latin square the levels of a within factor are
    /// presented in (participant `i` follows row `i mod rows`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub latin_square: Option<Vec<Vec<String>>>,
}

impl StudySection {
    /// The study's manipulated factors: `[[study.factors]]`, or
    /// `[study.conditions]` as one factor of `[study] design` (its baseline
    /// is not a level of the factor; [`super::StudyFile::sequence`] puts it
    /// first).
    pub fn factors(&self) -> Vec<StudyFactor> {
        if !self.factors.is_empty() {
            return self.factors.clone();
        }
        let c = &self.conditions;
        vec![StudyFactor {
            name: c.factor.clone(),
            design: self.design,
            levels: c.levels.clone(),
            latin_square: c.latin_square.clone(),
        }]
    }

    /// The factor called `name`, if the study manipulates it.
    pub fn factor(&self, name: &str) -> Option<StudyFactor> {
        self.factors().into_iter().find(|f| f.name == name)
    }

    /// Whether the study declares `[[study.factors]]` (else `[study.conditions]`).
    pub fn has_factor_list(&self) -> bool {
        !self.factors.is_empty()
    }

    /// The groups of participants a between comparison sets side by side:
    /// the cells of the between factors (1 when no factor varies between
    /// participants).
    pub fn between_groups(&self) -> usize {
        self.factors().iter().filter(|f| f.design == Design::Between).map(|f| f.levels.len()).product()
    }

    /// The fewest participants that give every between group at least two
    /// (allocation in permuted blocks gives each ⌊n / groups⌋ or one more),
    /// without which no variance, t-test or ANOVA is defined; a within
    /// comparison needs two participants too.
    pub fn min_participants(&self) -> usize {
        2 * self.between_groups().max(1)
    }

    /// Why [`Self::min_participants`] is what it is, for a message.
    pub fn min_participants_reason(&self) -> String {
        match self.between_groups() {
            0 | 1 => "a within comparison needs at least 2 participants".into(),
            groups => {
                format!("a between comparison needs at least 2 participants in each of the study's {groups} groups")
            }
        }
    }
}

/// Checks `[[study.factors]]`: not beside `[study.conditions]`; names
/// non-empty and unique; at least two levels, none empty or repeated; a
/// Latin square for within factors only, balanced; `study.design` is
/// `within` exactly when a factor is.
pub(super) fn validate(ck: &Checker<'_>, study: &StudySection, conditions_given: bool) -> Result<(), ConfigError> {
    if conditions_given {
        return Err(ck.err(
            "study.factors",
            "give either [study.conditions] (one factor) or [[study.factors]] (several), not both",
        ));
    }
    let mut names = BTreeSet::new();
    for (i, f) in study.factors.iter().enumerate() {
        let field = |what: &str| format!("study.factors[{i}].{what}");
        if f.name.trim().is_empty() {
            return Err(ck.err(field("name"), "must not be empty"));
        }
        if !names.insert(f.name.as_str()) {
            return Err(ck.err(field("name"), format!("factor \"{}\" is declared twice", f.name)));
        }
        if f.levels.len() < 2 {
            return Err(ck.err(field("levels"), format!("factor \"{}\" needs at least two levels", f.name)));
        }
        let mut seen = BTreeSet::new();
        for (j, l) in f.levels.iter().enumerate() {
            if l.trim().is_empty() || !seen.insert(l.as_str()) {
                return Err(ck.err(format!("{}[{j}]", field("levels")), format!("level \"{l}\" is empty or repeated")));
            }
        }
        match (f.design, &f.latin_square) {
            (Design::Within, Some(rows)) => check_latin_square(ck, &field("latin_square"), &f.levels, rows)?,
            (Design::Between, Some(_)) => {
                return Err(ck.err(
                    field("latin_square"),
                    "a between factor allocates one level per participant; the Latin square belongs to within factors",
                ))
            }
            _ => {}
        }
    }
    let within = study.factors.iter().any(|f| f.design == Design::Within);
    super::per_group(ck, study, "cells of the between factors")?;
    let expected = if within { Design::Within } else { Design::Between };
    if study.design != expected {
        return Err(ck.err(
            "study.design",
            if within {
                "must be \"within\": a factor of [[study.factors]] varies within participants"
            } else {
                "must be \"between\": every factor of [[study.factors]] varies between participants"
            },
        ));
    }
    Ok(())
}
