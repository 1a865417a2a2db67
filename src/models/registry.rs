//! The registry: finding the study models of the one list in [`super`]
//! (`study_models!`, a line per model) by the name a study file or a report
//! gives, and handing them to the layers below.

use std::path::Path;

use super::{ModelReport, StudyModel, MODELS};
use crate::config::shipped::Shipped;
use crate::config::{ConfigError, ModelCatalog, ModelSchema, StudyFile};
use crate::sim::footprint::Footprint;
use crate::sim::SimError;

/// Every model, in order.
pub fn models() -> &'static [&'static dyn StudyModel] {
    MODELS
}

/// The model called `name`.
pub fn find(name: &str) -> Option<&'static dyn StudyModel> {
    MODELS.iter().copied().find(|m| m.name() == name)
}

/// What the report knows of every model (it picks the one a run names).
pub fn reports() -> Vec<&'static ModelReport> {
    MODELS.iter().map(|m| m.report()).collect()
}

/// The models as the study-file parser sees them.
#[derive(Debug)]
pub struct Catalog;

impl ModelCatalog for Catalog {
    fn schemas(&self) -> Vec<&'static dyn ModelSchema> {
        MODELS.iter().map(|&m| m as &'static dyn ModelSchema).collect()
    }

    fn shipped(&self) -> Vec<Shipped> {
        MODELS.iter().flat_map(|m| m.shipped().iter().copied()).collect()
    }
}

/// Every model's shipped study files, in model order.
pub fn shipped() -> Vec<Shipped> {
    CATALOG.shipped()
}

/// The catalog of [`MODELS`].
pub static CATALOG: Catalog = Catalog;

/// Reads, parses and validates the study file at `path`
/// ([`crate::config::load_study`] with the registry's models).
pub fn load_study(path: &Path) -> Result<StudyFile, ConfigError> {
    crate::config::load_study(path, &CATALOG)
}

/// [`load_study`] with the file's profile `profile` applied
/// ([`crate::config::profile`]; `None`: the file as it is).
pub fn load_study_profile(path: &Path, profile: Option<&str>) -> Result<StudyFile, ConfigError> {
    crate::config::load_study_profile(path, profile, &CATALOG)
}

/// [`parse_study`] with the file's profile `profile` applied.
pub fn parse_study_profile(text: &str, path: &Path, profile: Option<&str>) -> Result<StudyFile, ConfigError> {
    crate::config::parse_study_profile(text, path, profile, &CATALOG)
}

/// [`crate::config::parse_study_sources`] with the registry's models: the
/// study made of `files` (the study file first, then its bases).
pub fn parse_study_sources(
    files: Vec<crate::config::StudySource>,
    profile: Option<&str>,
) -> Result<StudyFile, ConfigError> {
    crate::config::parse_study_sources(files, profile, &CATALOG)
}

/// The JSON Schema of the study file with the registry's models
/// ([`crate::config::schema`]), as `study schema` prints it.
pub fn study_schema_text() -> String {
    crate::config::schema::study_schema_text(&CATALOG)
}

/// Parses and validates study-file `text`; `path` is only used in messages
/// ([`crate::config::parse_study`] with the registry's models).
pub fn parse_study(text: &str, path: &Path) -> Result<StudyFile, ConfigError> {
    crate::config::parse_study(text, path, &CATALOG)
}

/// Builds the simulator of the study in `file` without running it and
/// returns what one participant holds in memory ([`StudyModel::footprint`];
/// `None` for a model the registry does not have, which validation refuses).
pub fn check_study(file: &StudyFile) -> Result<Option<Footprint>, SimError> {
    find(&file.study.model).map(|m| m.footprint(file)).transpose()
}

/// The study's model ready for the power sweep and `check --seeds`
/// ([`StudyModel::power_cohort`]).
pub fn power_cohort(file: &StudyFile) -> crate::error::StudyResult<crate::power::PowerCohort> {
    let model = find(&file.study.model).ok_or_else(|| {
        crate::error::StudyError::Usage(format!(
            "{}: no simulator for model \"{}\"",
            file.source_path().display(),
            file.study.model
        ))
    })?;
    Ok(model.power_cohort(file)?)
}
