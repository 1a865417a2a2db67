//! The study file (`studies/NAME.toml`): typed, validated, with errors that
//! name the file, the field and the line.
//!
//! The top level is the same for every study:
//!
//! - `[study]`: name, model, design, sample size, episodes per run, seed and
//!   the conditions (`[study.conditions]`: factor, levels, baseline, the rows
//!   of the counterbalancing Latin square);
//! - `[questionnaires.NAME]`: every questionnaire (scale, items with reverse
//!   keying, categories, composite);
//! - `[analysis]`: the analysis plan (design, factor, levels, metrics,
//!   correlations, correlation matrix);
//! - one table named after the model with everything model-specific
//!   (`[NAME]` for `model = "NAME"`), parsed and validated by the model
//!   itself ([`model::ModelSchema`]; the models are listed in
//!   `crate::models::registry`, which hands them to [`parse_study`]).
//! - `[check]` (optional): the tolerance policy of `study check`
//!   ([`tolerance::Tolerance`]);
//! - `[profile.NAME]` (optional): named variants of the file whose tables
//!   override the file's when selected (`--profile NAME`, [`profile`]);
//! - `extends = "PATH"` (optional): the file is the file at PATH (relative
//!   to its folder) with its own values merged over it ([`extends`]).
//!
//! [`schema`] derives the JSON Schema of all of it from the same types
//! (`study schema`).
//!
//! Unknown keys anywhere are errors (`deny_unknown_fields`), with the closest
//! known key suggested ([`crate::data::suggest`]). After parsing, [`StudyFile::validate`]
//! checks ranges and consistency (ε in [0, 1], decay in [0, 1), 1 ≤ n ≤
//! [`MAX_PARTICIPANTS`], the Latin square is a balanced one, the analysis
//! names existing metrics, …) and names the offending field with its line.
//!
//! The raw texts are kept ([`StudyFile::sources`]) so a report can record a
//! hash of exactly the bytes that produced it ([`StudyFile::sha256`]).

mod analysis;
mod error;
pub mod extends;
mod extras;
pub mod factors;
mod locate;
pub mod model;
mod origin;
pub mod profile;
pub mod schema;
pub mod shipped;
pub(crate) mod tolerance;

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::data::{input_file, suggest};

pub use analysis::{AnalysisSection, FactorialSection};
pub use error::{ConfigError, Location};
pub use factors::StudyFactor;
pub use locate::line_column;
pub use model::{ModelCatalog, ModelSchema, ModelTable, TableBox};
pub use origin::StudySource;

/// The most participants a study file may ask for: a larger cohort is
/// almost certainly a typo (and would not fit in memory).
pub const MAX_PARTICIPANTS: usize = 1_000_000;

/// The largest absolute value of either end of a questionnaire's scale.
pub const MAX_SCALE_END: i64 = 1000;

/// The most episodes per run a study file may ask for.
pub const MAX_EPISODES: usize = 100_000;

/// The largest magnitude of a model's rewards, times and initial Q-values: far beyond
/// any study's, and small enough that sums over [`MAX_EPISODES`] episodes and the
/// Q-learning updates stay finite (a time limit of 1e308 s made every reward infinite).
pub const MAX_MAGNITUDE: f64 = 1e9;

/// `" (did you mean \"NAME\"?)"` for the candidate closest to `word`, or
/// nothing ([`suggest::closest`]).
pub(crate) fn did_you_mean<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> String {
    suggest::closest(word, candidates).map(|c| format!(" (did you mean \"{c}\"?)")).unwrap_or_default()
}

/// The top-level tables every study file has, in the order messages list
/// them; the models' tables come between `analysis` and `check`.
const COMMON_TABLES: [&str; 4] = ["study", "questionnaires", "analysis", "check"];

/// A parsed and validated study file.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyFile {
    /// What is studied and how participants are allocated.
    pub study: StudySection,
    /// Questionnaires by name (`[questionnaires.NAME]`).
    pub questionnaires: BTreeMap<String, Questionnaire>,
    /// The analysis plan.
    pub analysis: AnalysisSection,
    /// The tolerance policy of `study check` (`[check]`); the defaults when absent.
    pub check: Option<tolerance::Tolerance>,
    /// The models' tables present in the file, by model name
    /// ([`StudyFile::model_table`]).
    tables: BTreeMap<&'static str, TableBox>,
    /// The files the study came from and their exact texts: the study file
    /// first, then the file it extends, and so on ([`extends`]).
    sources: Vec<StudySource>,
    /// The models the file was parsed against.
    catalog: model::CatalogRef,
    /// The profile applied (`[profile.NAME]`, [`profile`]), if any.
    profile: Option<String>,
    /// The names of the file's profiles, in order.
    profiles: Vec<String>,
}

/// `[study]`: the design common to every model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct StudySection {
    /// Short name, used for the report folder.
    pub name: String,
    /// Which model runs the study (one of the catalog's, see [`model`]).
    pub model: String,
    /// Human-readable title.
    #[serde(default)]
    pub title: Option<String>,
    /// The publication the study reproduces.
    #[serde(default)]
    pub reference: Option<String>,
    /// Within or between participants.
    pub design: Design,
    /// Number of participants.
    pub n: usize,
    /// Episodes (trials) per run; each participant does one run per condition.
    pub episodes: usize,
    /// Seed of every random stream of the simulation.
    pub seed: u64,
    /// The baseline `study check` compares the results with, relative to the
    /// study file's folder (default `tests/baselines/NAME.json`, relative to
    /// the working folder).
    #[serde(default)]
    pub baseline: Option<PathBuf>,
    /// The conditions and their order (one factor; or `factors`).
    #[serde(default)]
    pub conditions: Conditions,
    /// The manipulated factors of a model that simulates several
    /// (`[[study.factors]]`, instead of `conditions`; [`factors`]). Read
    /// either through [`StudySection::factors`].
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub factors: Vec<StudyFactor>,
}

pub use crate::data::Design;

/// `[study.conditions]`: the factor, its levels and their order.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Conditions {
    /// Name of the factor (the column of the runs table).
    pub factor: String,
    /// Levels compared in the analysis.
    pub levels: Vec<String>,
    /// A level every participant does first and that is not counterbalanced.
    #[serde(default)]
    pub baseline: Option<String>,
    /// Rows of the Latin square: participant `i` follows row `i mod rows`
    /// (after the baseline). Required for within designs.
    #[serde(default)]
    pub latin_square: Option<Vec<Vec<String>>>,
}

/// `[questionnaires.NAME]`: a questionnaire answered after each run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Questionnaire {
    /// Lowest and highest answer of the rating scale, e.g. `[1, 7]`.
    pub scale: [i64; 2],
    /// `agreement` (Likert agreement items, subject to acquiescence) or
    /// `bipolar` (ratings between two named poles).
    pub kind: ResponseKind,
    /// Labels of the scale points, lowest first (documentation only).
    #[serde(default)]
    pub anchors: Vec<String>,
    /// The items, in presentation order.
    pub items: Vec<Item>,
    /// Name of the composite (mean of all items after reverse scoring).
    #[serde(default)]
    pub composite: Option<String>,
    /// Category (subscale) scores: means of the listed items after reverse scoring.
    #[serde(default)]
    pub categories: Vec<Category>,
}

/// How a questionnaire is answered.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum ResponseKind {
    /// Agreement with a statement (acquiescence applies).
    Agreement,
    /// A rating between two poles (no acquiescence).
    Bipolar,
}

/// One questionnaire item.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Item {
    /// Identifier used in the items table.
    pub id: String,
    /// The statement shown to the participant.
    pub text: String,
    /// Reverse-keyed: scored as `min + max − answer`.
    #[serde(default)]
    pub reverse: bool,
}

/// A category (subscale) of a questionnaire.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Category {
    /// Score name (snake_case).
    pub name: String,
    /// Item ids averaged into the score.
    pub items: Vec<String>,
}

/// Reads, parses and validates the study file at `path` against the models
/// of `catalog`.
///
/// Errors: [`ConfigError::Io`] when the file cannot be read (it is not a
/// regular file, is larger than 4 MiB, compressed, or not UTF-8 text),
/// [`ConfigError::Parse`] for TOML syntax, unknown keys, missing keys and
/// wrong types (with line and column), [`ConfigError::Invalid`] for values
/// out of range or inconsistent (with the field and its line).
///
/// When nothing is at `path` and it is a bare name (`handover`,
/// `handover.toml`, `studies/handover.toml`), the embedded copy of the
/// catalog's shipped study of that name is read ([`shipped`]);
/// [`ConfigError::NotFound`] when there is none, listing the shipped studies.
/// A file that extends another ([`extends`]) is read with its bases.
pub fn load_study(path: &Path, catalog: &'static dyn ModelCatalog) -> Result<StudyFile, ConfigError> {
    load_study_profile(path, None, catalog)
}

/// [`load_study`] with the file's profile `profile` applied ([`profile`];
/// `None`: the file as it is).
pub fn load_study_profile(
    path: &Path,
    profile: Option<&str>,
    catalog: &'static dyn ModelCatalog,
) -> Result<StudyFile, ConfigError> {
    if let Some(study) = shipped::embedded_for(path, catalog) {
        let own = StudySource { path: path.to_path_buf(), text: study.text.to_string() };
        return parse_study_sources(extends::chain(own, extends::Reader::Shipped(catalog))?, profile, catalog);
    }
    let text = input_file::read_text(path, input_file::STUDY_FILE).map_err(|e| match e.problem {
        input_file::Problem::Missing => shipped::not_found(path, catalog),
        _ => ConfigError::Io(e),
    })?;
    parse_study_profile(&text, path, profile, catalog)
}

/// Parses and validates study-file `text` against the models of `catalog`;
/// `path` is used in messages, and to find the file the text extends
/// ([`extends`], relative to `path`'s folder).
///
/// The top-level keys are read in the order the TOML parser holds them
/// (sorted by name), so of several errors the same one is reported as by a
/// derived `serde` struct with `deny_unknown_fields`: the common tables are
/// deserialised by their types, a model's table by its [`ModelSchema`], and
/// any other key is an unknown field (with the closest known name suggested).
pub fn parse_study(text: &str, path: &Path, catalog: &'static dyn ModelCatalog) -> Result<StudyFile, ConfigError> {
    parse_study_profile(text, path, None, catalog)
}

/// [`parse_study`] with the file's profile `profile` applied first
/// ([`profile::apply`]; `None`: the `[profile]` table is set aside).
pub fn parse_study_profile(
    text: &str,
    path: &Path,
    profile: Option<&str>,
    catalog: &'static dyn ModelCatalog,
) -> Result<StudyFile, ConfigError> {
    let own = StudySource { path: path.to_path_buf(), text: text.to_string() };
    parse_study_sources(extends::chain(own, extends::Reader::Disk)?, profile, catalog)
}

/// Parses and validates the study made of `files` (the study file first,
/// then the file it extends, and so on, as [`StudyFile::sources`] lists
/// them), with the profile `profile` applied: nothing is read from disk.
pub fn parse_study_sources(
    files: Vec<StudySource>,
    profile: Option<&str>,
    catalog: &'static dyn ModelCatalog,
) -> Result<StudyFile, ConfigError> {
    use toml::de::ValueDeserializer;
    if files.is_empty() {
        return Err(ConfigError::NotFound { path: PathBuf::new(), message: "no study file was given".into() });
    }
    let origin = origin::Origin::new(&files);
    let toml_err = |e: toml::de::Error| origin.toml_error(&e);
    let (mut root, root_span) = extends::merged(&origin)?;
    let profiles = profile::apply(&mut root, profile, &origin)?;
    let (mut study, mut questionnaires, mut analysis, mut check) = (None, None, None, None);
    let mut tables = BTreeMap::new();
    for (key, value) in root {
        let name: &str = key.get_ref();
        if name == "analysis" {
            analysis = Some(analysis::parse(value, &origin)?);
            continue;
        }
        let value = ValueDeserializer::from(value);
        match name {
            "study" => study = Some(StudySection::deserialize(value).map_err(toml_err)?),
            "questionnaires" => questionnaires = Some(BTreeMap::deserialize(value).map_err(toml_err)?),
            "check" => check = Option::<tolerance::Tolerance>::deserialize(value).map_err(toml_err)?,
            name => match catalog.schema(name) {
                Some(schema) => {
                    tables.insert(schema.name(), schema.parse_table(value).map_err(toml_err)?);
                }
                None => {
                    let mut expected: Vec<&str> = COMMON_TABLES[..3].to_vec();
                    expected.extend(catalog.names());
                    expected.extend([COMMON_TABLES[3], profile::KEY, extends::KEY]);
                    let message = format!("unknown field `{name}`, {}", one_of(&expected));
                    return Err(origin.parse_at(key.span(), message));
                }
            },
        }
    }
    let missing = |field: &str| origin.parse_at(root_span.clone(), format!("missing field `{field}`"));
    let study = study.ok_or_else(|| missing("study"))?;
    let analysis = analysis.ok_or_else(|| missing("analysis"))?;
    let file = StudyFile {
        study,
        questionnaires: questionnaires.unwrap_or_default(),
        analysis,
        check,
        tables,
        sources: files,
        catalog: model::CatalogRef(Some(catalog)),
        profile: profile.map(str::to_string),
        profiles,
    };
    file.validate()?;
    Ok(file)
}

/// serde's wording of the expected names of an unknown field: "expected `a`",
/// "expected `a` or `b`", "expected one of `a`, `b`, `c`".
fn one_of(names: &[&str]) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
    match quoted.as_slice() {
        [] => "there are no fields".to_string(),
        [a] => format!("expected {a}"),
        [a, b] => format!("expected {a} or {b}"),
        _ => format!("expected one of {}", quoted.join(", ")),
    }
}

impl StudyFile {
    /// The exact text of the study file itself (without the files it
    /// extends: [`StudyFile::sources`]).
    pub fn source_text(&self) -> &str {
        &self.sources[0].text
    }

    /// The path the file was read from (as given to [`load_study`]).
    pub fn source_path(&self) -> &Path {
        &self.sources[0].path
    }

    /// The files the study came from: the study file first, then the file
    /// it extends, that file's base, and so on (one file without `extends`).
    pub fn sources(&self) -> &[StudySource] {
        &self.sources
    }

    /// The files the study extends ([`StudyFile::sources`] after the first).
    pub fn bases(&self) -> &[StudySource] {
        &self.sources[1..]
    }

    /// SHA-256 (hex) identifying the study's bytes: of the study file's
    /// text alone when it extends nothing; otherwise of the texts of all
    /// its files, the study file first, each followed by a NUL byte (paths
    /// left out, so moving the folder keeps it).
    pub fn sha256(&self) -> String {
        if self.sources.len() == 1 {
            return crate::data::digest::sha256_hex(self.sources[0].text.as_bytes());
        }
        let mut bytes = Vec::new();
        for file in &self.sources {
            bytes.extend_from_slice(file.text.as_bytes());
            bytes.push(0);
        }
        crate::data::digest::sha256_hex(&bytes)
    }

    /// The same study with profile `profile` applied (`None`: none), parsed
    /// again from the texts it was read from ([`parse_study_sources`]).
    pub fn with_profile(&self, profile: Option<&str>) -> Result<StudyFile, ConfigError> {
        let catalog = self.catalog.0.ok_or_else(|| ConfigError::NotFound {
            path: self.source_path().to_path_buf(),
            message: "the study was not parsed against a catalog of models".into(),
        })?;
        parse_study_sources(self.sources.clone(), profile, catalog)
    }

    /// A semantic error about `field` of this study (a value the model
    /// refuses when it builds its simulation), located where the field is
    /// written: in the applied profile, the study file or a file it extends.
    pub fn invalid(&self, field: impl Into<String>, message: impl Into<String>) -> ConfigError {
        self.checker().err(field, message)
    }

    fn checker(&self) -> Checker<'_> {
        Checker { origin: origin::Origin::new(&self.sources), profile: self.profile.as_deref() }
    }

    /// The profile applied to the file (`--profile NAME`), if any.
    pub fn profile(&self) -> Option<&str> {
        self.profile.as_deref()
    }

    /// The names of the file's profiles (`[profile.NAME]`), in order.
    pub fn profiles(&self) -> &[String] {
        &self.profiles
    }

    /// The levels in the order participant `participant` experiences them:
    /// the baseline (if any) first, then row `participant mod rows` of the
    /// Latin square. Between designs have no sequence (empty).
    pub fn sequence(&self, participant: usize) -> Vec<&str> {
        let c = &self.study.conditions;
        let mut out: Vec<&str> = Vec::new();
        if let Some(b) = &c.baseline {
            out.push(b);
        }
        if let Some(rows) = &c.latin_square {
            if !rows.is_empty() {
                out.extend(rows[participant % rows.len()].iter().map(String::as_str));
            }
        }
        out
    }

    /// Checks every range and cross-reference; called by [`parse_study`].
    pub fn validate(&self) -> Result<(), ConfigError> {
        let ck = self.checker();
        self.validate_study(&ck)?;
        if let Some(check) = &self.check {
            check.validate().map_err(|(field, message)| ck.err(field, message))?;
        }
        for (name, q) in &self.questionnaires {
            validate_questionnaire(&ck, name, q)?;
        }
        let names = self.catalog.0.map(|c| c.names()).unwrap_or_default();
        match self.schema() {
            Some(schema) => {
                let name = schema.name();
                match self.tables.get(name) {
                    Some(table) => table.validate(&ck, self)?,
                    None => return Err(ck.err(name, format!("`study.model = \"{name}\"` needs a [{name}] table"))),
                }
            }
            None => {
                let other = &self.study.model;
                return Err(ck.err(
                    "study.model",
                    format!(
                        "unknown model \"{other}\"{}; known models: {}",
                        did_you_mean(other, names.iter().copied()),
                        names.join(", ")
                    ),
                ));
            }
        }
        for name in self.tables.keys() {
            if *name != self.study.model {
                return Err(ck.err(*name, format!("a [{name}] table is only allowed with `study.model = \"{name}\"`")));
            }
        }
        self.validate_analysis(&ck)
    }

    fn validate_study(&self, ck: &Checker<'_>) -> Result<(), ConfigError> {
        let s = &self.study;
        if s.name.trim().is_empty() {
            return Err(ck.err("study.name", "must not be empty"));
        }
        if !is_folder_name(&s.name) {
            return Err(ck.err(
                "study.name",
                format!(
                    "must be one folder name (the report goes to reports/NAME): no '/', '\\', '..' or absolute path, got \"{}\"",
                    s.name
                ),
            ));
        }
        if s.n < 1 {
            return Err(ck.err("study.n", "the number of participants must be at least 1"));
        }
        if s.n > MAX_PARTICIPANTS {
            return Err(
                ck.err("study.n", format!("at most {MAX_PARTICIPANTS} participants can be simulated, got {}", s.n))
            );
        }
        if s.baseline.as_ref().is_some_and(|b| b.as_os_str().is_empty()) {
            return Err(ck.err("study.baseline", "must not be empty"));
        }
        if s.episodes < 1 {
            return Err(ck.err("study.episodes", "the number of episodes per run must be at least 1"));
        }
        if s.episodes > MAX_EPISODES {
            return Err(
                ck.err("study.episodes", format!("at most {MAX_EPISODES} episodes per run, got {}", s.episodes))
            );
        }
        let c = &s.conditions;
        let conditions_given =
            !c.factor.is_empty() || !c.levels.is_empty() || c.baseline.is_some() || c.latin_square.is_some();
        if !s.factors.is_empty() {
            return factors::validate(ck, s, conditions_given);
        }
        if !conditions_given {
            return Err(ck.err(
                "study.conditions",
                "missing: give [study.conditions] (one factor) or [[study.factors]] (several factors)",
            ));
        }
        if c.factor.trim().is_empty() {
            return Err(ck.err("study.conditions.factor", "must not be empty"));
        }
        if c.levels.is_empty() {
            return Err(ck.err("study.conditions.levels", "at least one level is needed"));
        }
        let mut seen = BTreeSet::new();
        for (i, l) in c.levels.iter().enumerate() {
            if l.trim().is_empty() || !seen.insert(l.as_str()) {
                return Err(
                    ck.err(format!("study.conditions.levels[{i}]"), format!("level \"{l}\" is empty or repeated"))
                );
            }
        }
        if let Some(b) = &c.baseline {
            if c.levels.contains(b) {
                return Err(ck.err(
                    "study.conditions.baseline",
                    format!("the baseline \"{b}\" must not also be a counterbalanced level"),
                ));
            }
        }
        match (s.design, &c.latin_square) {
            (Design::Within, None) => Err(ck.err(
                "study.conditions.latin_square",
                "a within design needs the rows of a balanced Latin square over the levels",
            )),
            (Design::Within, Some(rows)) => {
                check_latin_square(ck, "study.conditions.latin_square", &c.levels, rows)?;
                per_group(ck, s, "levels")
            }
            (Design::Between, Some(_)) => Err(ck.err(
                "study.conditions.latin_square",
                "a between design allocates one level per participant; remove the Latin square",
            )),
            (Design::Between, None) => per_group(ck, s, "levels"),
        }
    }

    /// `[analysis] survival` and `binary` ([`crate::analysis::survival`]):
    /// a between design, and columns of the model's analysed table.
    fn validate_outcomes(&self, ck: &Checker<'_>, known: &[&str]) -> Result<(), ConfigError> {
        let a = &self.analysis;
        if let Some((field, message)) = crate::analysis::survival::fault(a) {
            return Err(ck.err(format!("analysis.{field}"), message));
        }
        for (field, name) in crate::analysis::survival::named_columns(a) {
            if !known.contains(&name) {
                return Err(ck.err(
                    format!("analysis.{field}"),
                    format!(
                        "unknown column \"{name}\"{}; the {} model has: {}",
                        did_you_mean(name, known.iter().copied()),
                        self.study.model,
                        known.join(", ")
                    ),
                ));
            }
        }
        Ok(())
    }

    fn validate_analysis(&self, ck: &Checker<'_>) -> Result<(), ConfigError> {
        if let Some(section) = self.analysis.factorial_section() {
            return analysis::validate(self, ck, section);
        }
        let a = &self.analysis;
        // With [[study.factors]], the one-factor analysis of one of them.
        let listed;
        let (design, c) = if self.study.has_factor_list() {
            let names: Vec<String> = self.study.factors.iter().map(|f| f.name.clone()).collect();
            let Some(f) = self.study.factor(&a.factor) else {
                return Err(ck.err(
                    "analysis.factor",
                    format!(
                        "\"{}\" is not one of [[study.factors]]{}; they are: {}",
                        a.factor,
                        did_you_mean(&a.factor, names.iter().map(String::as_str)),
                        names.join(", ")
                    ),
                ));
            };
            listed = Conditions { factor: f.name, levels: f.levels, baseline: None, latin_square: None };
            (f.design, &listed)
        } else {
            (self.study.design, &self.study.conditions)
        };
        if a.design != design {
            return Err(ck.err("analysis.design", "must equal `study.design`"));
        }
        if a.factor != c.factor {
            return Err(ck.err("analysis.factor", format!("must equal `study.conditions.factor` (\"{}\")", c.factor)));
        }
        if a.subject.trim().is_empty() {
            return Err(ck.err("analysis.subject", "must not be empty"));
        }
        let levels = a.levels.as_deref().unwrap_or(&c.levels);
        if levels.len() < 2 {
            return Err(ck.err("analysis.levels", "at least two levels are needed for a comparison"));
        }
        if levels.len() > crate::analysis::plan::MAX_LEVELS {
            return Err(ck.err(
                "analysis.levels",
                format!(
                    "{} levels; at most {} levels of a factor can be analysed",
                    levels.len(),
                    crate::analysis::plan::MAX_LEVELS
                ),
            ));
        }
        let all_levels = || c.levels.iter().chain(c.baseline.iter()).map(String::as_str);
        for (field, list) in [("analysis.levels", levels), ("analysis.describe_levels", a.describe_levels.as_slice())] {
            for (i, l) in list.iter().enumerate() {
                if !c.levels.contains(l) && c.baseline.as_ref() != Some(l) {
                    return Err(ck.err(
                        format!("{field}[{i}]"),
                        format!("\"{l}\" is not a level of the study{}", did_you_mean(l, all_levels())),
                    ));
                }
                if list[..i].contains(l) {
                    return Err(ck.err(format!("{field}[{i}]"), format!("\"{l}\" is listed twice")));
                }
            }
        }
        if let Some((i, l)) = a.describe_levels.iter().enumerate().find(|(_, l)| levels.contains(l)) {
            return Err(ck.err(
                format!("analysis.describe_levels[{i}]"),
                format!("\"{l}\" is already compared (in `analysis.levels`); list it in one of the two"),
            ));
        }
        let subject = self.subject_column();
        if !subject.is_empty() && a.subject != subject {
            return Err(ck.err(
                "analysis.subject",
                format!(
                    "the {} model names participants in column \"{subject}\", got \"{}\"",
                    self.study.model, a.subject
                ),
            ));
        }
        let known = self.metric_columns();
        if a.metrics.is_empty() && !crate::analysis::survival::asked(a) {
            return Err(ck.err("analysis.metrics", "at least one metric is needed"));
        }
        self.validate_outcomes(ck, known)?;
        for (i, m) in a.metrics.iter().enumerate() {
            if !known.contains(&m.as_str()) {
                return Err(ck.err(
                    format!("analysis.metrics[{i}]"),
                    format!(
                        "unknown metric \"{m}\"{}; the {} model has: {}",
                        did_you_mean(m, known.iter().copied()),
                        self.study.model,
                        known.join(", ")
                    ),
                ));
            }
        }
        for (i, (x, y)) in a.correlate.iter().enumerate() {
            for (j, name) in [x, y].into_iter().enumerate() {
                if !known.contains(&name.as_str()) {
                    return Err(ck.err(
                        format!("analysis.correlate[{i}][{j}]"),
                        format!("unknown metric \"{name}\"{}", did_you_mean(name, known.iter().copied())),
                    ));
                }
            }
        }
        // Repeats, a correlation with itself, one item, the confidence level: the
        // checks `study analyze` makes on its command line too.
        match a.fault() {
            Some(fault) => Err(ck.err(format!("analysis.{}", fault.field()), fault.message())),
            None => Ok(()),
        }
    }

    /// The study-file side of the file's model (`None` for a model the
    /// catalog does not know, which [`StudyFile::validate`] refuses).
    pub fn schema(&self) -> Option<&'static dyn ModelSchema> {
        self.catalog.0.and_then(|c| c.schema(&self.study.model))
    }

    /// The model's own table (`[NAME]` of `model = "NAME"`) as `T`: `None`
    /// when the file's model has no table of that type.
    pub fn model_table<T: 'static>(&self) -> Option<&T> {
        self.tables.get(self.study.model.as_str()).and_then(TableBox::get)
    }

    /// [`StudyFile::model_table`], mutable (to derive a variant of a study;
    /// [`StudyFile::validate`] checks it again).
    pub fn model_table_mut<T: 'static>(&mut self) -> Option<&mut T> {
        self.tables.get_mut(self.study.model.as_str()).and_then(TableBox::get_mut)
    }

    /// Metric columns of the model's analysed table (e.g. the runs table of
    /// handover): what `[analysis] metrics` may name.
    pub fn metric_columns(&self) -> &'static [&'static str] {
        self.schema().map_or(&[], |s| s.metric_columns())
    }

    /// The column naming the participant in the model's analysed table:
    /// what `[analysis] subject` must be (empty for an unknown model).
    pub fn subject_column(&self) -> &'static str {
        self.schema().map_or("", |s| s.subject_column())
    }
}

/// Checks that `rows` is a balanced Latin square over `levels`: every row a
/// permutation of the levels, every level equally often in every column, and
/// every ordered pair of different levels equally often in adjacent
/// positions (first-order carry-over balance; Williams, 1949, Aust. J. Sci.
/// Res. A2, 149–168). For an even number of levels one square of k rows
/// suffices; for an odd number, 2k rows are needed.
fn check_latin_square(
    ck: &Checker<'_>,
    field: &str,
    levels: &[String],
    rows: &[Vec<String>],
) -> Result<(), ConfigError> {
    let k = levels.len();
    if rows.is_empty() || !rows.len().is_multiple_of(k) {
        return Err(ck.err(
            field,
            format!("needs a multiple of {k} rows (one per sequence of a balanced square), got {}", rows.len()),
        ));
    }
    let index = |name: &str| levels.iter().position(|l| l == name);
    let reps = rows.len() / k;
    let mut column_counts = vec![0usize; k * k];
    let mut pair_counts = vec![0usize; k * k];
    for (r, row) in rows.iter().enumerate() {
        if row.len() != k {
            return Err(
                ck.err(format!("{field}[{r}]"), format!("has {} entries, expected one per level ({k})", row.len()))
            );
        }
        let mut seen = vec![false; k];
        let mut prev: Option<usize> = None;
        for (c, name) in row.iter().enumerate() {
            let Some(i) = index(name) else {
                return Err(ck.err(
                    format!("{field}[{r}][{c}]"),
                    format!(
                        "\"{name}\" is not one of the levels{}",
                        did_you_mean(name, levels.iter().map(String::as_str))
                    ),
                ));
            };
            if seen[i] {
                return Err(ck.err(format!("{field}[{r}]"), format!("\"{name}\" appears twice in the row")));
            }
            seen[i] = true;
            column_counts[c * k + i] += 1;
            if let Some(p) = prev {
                pair_counts[p * k + i] += 1;
            }
            prev = Some(i);
        }
    }
    for c in 0..k {
        for i in 0..k {
            if column_counts[c * k + i] != reps {
                return Err(ck.err(
                    field,
                    format!(
                        "not a Latin square: \"{}\" is {} time(s) in position {} (expected {reps})",
                        levels[i],
                        column_counts[c * k + i],
                        c + 1
                    ),
                ));
            }
        }
    }
    if k > 1 {
        for a in 0..k {
            for b in 0..k {
                if a != b && pair_counts[a * k + b] != reps {
                    return Err(ck.err(
                        field,
                        format!(
                            "not balanced: \"{}\" directly precedes \"{}\" {} time(s) (a balanced square has every ordered pair {reps} time(s))",
                            levels[a], levels[b], pair_counts[a * k + b]
                        ),
                    ));
                }
            }
        }
    }
    Ok(())
}

fn validate_questionnaire(ck: &Checker<'_>, name: &str, q: &Questionnaire) -> Result<(), ConfigError> {
    let base = format!("questionnaires.{name}");
    if q.scale[0] >= q.scale[1] {
        return Err(ck.err(
            format!("{base}.scale"),
            format!("needs [lowest, highest] with lowest < highest, got {:?}", q.scale),
        ));
    }
    // Both ends are bounded, so the number of points cannot overflow below.
    if q.scale[0] < -MAX_SCALE_END || q.scale[1] > MAX_SCALE_END {
        return Err(ck.err(
            format!("{base}.scale"),
            format!("the ends of a rating scale must be within ±{MAX_SCALE_END}, got {:?}", q.scale),
        ));
    }
    if !q.anchors.is_empty() && q.anchors.len() as i64 != q.scale[1] - q.scale[0] + 1 {
        return Err(ck.err(format!("{base}.anchors"), "needs one label per scale point"));
    }
    if q.items.is_empty() {
        return Err(ck.err(format!("{base}.items"), "at least one item is needed"));
    }
    let mut ids = BTreeSet::new();
    for (i, item) in q.items.iter().enumerate() {
        if item.id.trim().is_empty() || !ids.insert(item.id.as_str()) {
            return Err(
                ck.err(format!("{base}.items[{i}].id"), format!("item id \"{}\" is empty or repeated", item.id))
            );
        }
    }
    for (c, cat) in q.categories.iter().enumerate() {
        if cat.name.trim().is_empty() {
            return Err(ck.err(format!("{base}.categories[{c}].name"), "must not be empty"));
        }
        if cat.items.is_empty() {
            return Err(ck.err(format!("{base}.categories[{c}].items"), "at least one item is needed"));
        }
        for (j, id) in cat.items.iter().enumerate() {
            if !ids.contains(id.as_str()) {
                return Err(ck.err(format!("{base}.categories[{c}].items[{j}]"), format!("no item with id \"{id}\"")));
            }
        }
    }
    Ok(())
}

/// `study.n` is at least [`StudySection::min_participants`]: two in every
/// between group (`what`: its levels, or the cells of its between factors),
/// two for a within comparison.
fn per_group(ck: &Checker<'_>, study: &StudySection, what: &str) -> Result<(), ConfigError> {
    let (n, least) = (study.n, study.min_participants());
    if n >= least {
        return Ok(());
    }
    let message = match study.between_groups() {
        0 | 1 => format!("{n} participant: {}: set n to at least {least}", study.min_participants_reason()),
        groups => format!(
            "{n} participants over {groups} {what} leave a group with fewer than 2, and a between comparison needs \
             at least 2 in each: set n to at least {least}"
        ),
    };
    Err(ck.err("study.n", message))
}

/// Builds located [`ConfigError::Invalid`] errors and checks common ranges.
pub struct Checker<'a> {
    /// The study's files: a field is located in the first that writes it.
    origin: origin::Origin<'a>,
    /// The profile applied: a field it sets is named and located in it.
    profile: Option<&'a str>,
}

impl Checker<'_> {
    /// An error about `field`; when the applied profile sets it, about
    /// `profile.NAME.field` (where its line is). The value is the one of
    /// the nearest file that writes it (the study file, then the file it
    /// extends, …; a profile's value before any file's), so that file is
    /// named, with the line.
    pub(crate) fn err(&self, field: impl Into<String>, message: impl Into<String>) -> ConfigError {
        let field = field.into();
        if let Some(name) = self.profile {
            let overridden = format!("{}.{name}.{field}", profile::KEY);
            if let Some(file) = self.origin.writer_of(&overridden) {
                return ConfigError::invalid(&file.path, &file.text, overridden, message);
            }
        }
        self.origin.invalid(field, message)
    }

    /// `value` must be finite and in `[lo, hi]`.
    pub(crate) fn closed(&self, field: &str, value: f64, lo: f64, hi: f64) -> Result<(), ConfigError> {
        if value.is_finite() && value >= lo && value <= hi {
            Ok(())
        } else {
            Err(self.err(field, format!("must be in [{lo}, {hi}], got {value}")))
        }
    }

    /// `value` must be finite and in `[lo, hi)`.
    pub(crate) fn half_open(&self, field: &str, value: f64, lo: f64, hi: f64) -> Result<(), ConfigError> {
        if value.is_finite() && value >= lo && value < hi {
            Ok(())
        } else {
            Err(self.err(field, format!("must be in [{lo}, {hi}), got {value}")))
        }
    }

    /// `value` must be a probability.
    pub(crate) fn probability(&self, field: &str, value: f64) -> Result<(), ConfigError> {
        self.closed(field, value, 0.0, 1.0)
    }

    /// `value` must be finite and > 0.
    pub(crate) fn positive(&self, field: &str, value: f64) -> Result<(), ConfigError> {
        if value.is_finite() && value > 0.0 {
            Ok(())
        } else {
            Err(self.err(field, format!("must be a finite number > 0, got {value}")))
        }
    }

    /// `value` must be in the open interval (0, 1) (a Beta mean).
    pub(crate) fn open_unit(&self, field: &str, value: f64) -> Result<(), ConfigError> {
        if value.is_finite() && value > 0.0 && value < 1.0 {
            Ok(())
        } else {
            Err(self.err(field, format!("must be in (0, 1), got {value}")))
        }
    }

    /// `value` must be finite and ≥ 0.
    pub(crate) fn non_negative(&self, field: &str, value: f64) -> Result<(), ConfigError> {
        if value.is_finite() && value >= 0.0 {
            Ok(())
        } else {
            Err(self.err(field, format!("must be a finite number ≥ 0, got {value}")))
        }
    }

    /// `value` must be finite with |value| ≤ [`MAX_MAGNITUDE`].
    pub(crate) fn magnitude(&self, field: &str, value: f64) -> Result<(), ConfigError> {
        self.finite(field, value)?;
        if value.abs() <= MAX_MAGNITUDE {
            Ok(())
        } else {
            Err(self.err(
                field,
                format!("must be within ±{MAX_MAGNITUDE:e} (larger values overflow the rewards and Q-values), got {value:e}"),
            ))
        }
    }

    /// `value` must be finite.
    pub(crate) fn finite(&self, field: &str, value: f64) -> Result<(), ConfigError> {
        if value.is_finite() {
            Ok(())
        } else {
            Err(self.err(field, format!("must be a finite number, got {value}")))
        }
    }

    /// A vector of preference weights: the given length, every weight finite
    /// and ≥ 0, at least one > 0.
    pub(crate) fn weights(&self, field: &str, values: &[f64], len: usize) -> Result<(), ConfigError> {
        if values.len() != len {
            return Err(self.err(field, format!("needs {len} weights, got {}", values.len())));
        }
        for (i, v) in values.iter().enumerate() {
            if !(v.is_finite() && *v >= 0.0) {
                return Err(self.err(format!("{field}[{i}]"), format!("weights must be finite and ≥ 0, got {v}")));
            }
        }
        if values.iter().sum::<f64>() <= 0.0 {
            return Err(self.err(field, "at least one weight must be > 0"));
        }
        Ok(())
    }
}

/// Whether `name` is one path component that names a folder inside
/// another: not empty, not `.` or `..`, without `/`, `\` or a NUL byte.
/// `[study] name` must be one, as it names the folder `reports/NAME`.
pub fn is_folder_name(name: &str) -> bool {
    !name.is_empty() && name != "." && name != ".." && !name.contains(['/', '\\', '\0'])
}
