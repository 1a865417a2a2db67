//! The study files shipped in `studies/`, embedded in the library so the
//! defaults live in exactly one place (the TOML files themselves) and an
//! installed binary can run them from any folder.
//!
//! A study named on the command line is found by [`locate`] and read by
//! [`crate::config::load_study`]:
//!
//! 1. a path that exists is always the file read;
//! 2. otherwise a bare name `NAME` is looked up as `NAME.toml` (the copy
//!    `study init` writes), then `NAME` or `NAME.toml` as `studies/NAME.toml`
//!    under the working folder (the repository's copy);
//! 3. otherwise a bare name, or `studies/NAME.toml`, names the embedded copy
//!    of the shipped study of that name;
//! 4. anything else is a missing file, and the message lists the shipped
//!    studies with the closest name.

use std::path::{Component, Path, PathBuf};

use super::{extends, parse_study_sources, ConfigError, ModelCatalog, StudyFile, StudySource};

/// One shipped study: its name (the file stem in `studies/`) and its text.
/// Each model's folder lists its own ([`ModelCatalog::shipped`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shipped {
    /// The name the study is called by (`handover` for `studies/handover.toml`).
    pub name: &'static str,
    /// The exact text of `studies/NAME.toml`.
    pub text: &'static str,
}

impl Shipped {
    /// The path the shipped file has in the repository (`studies/NAME.toml`).
    pub fn path(&self) -> PathBuf {
        Path::new("studies").join(format!("{}.toml", self.name))
    }

    /// The study, parsed and validated against `catalog`; messages name
    /// `studies/NAME.toml`. A study that extends another extends a shipped
    /// one ([`super::extends`]).
    pub fn parse(&self, catalog: &'static dyn ModelCatalog) -> Result<StudyFile, ConfigError> {
        let own = StudySource { path: self.path(), text: self.text.to_string() };
        parse_study_sources(extends::chain(own, extends::Reader::Shipped(catalog))?, None, catalog)
    }
}

/// The shipped study called `name` in `catalog`, if there is one.
pub fn by_name(name: &str, catalog: &dyn ModelCatalog) -> Option<Shipped> {
    catalog.shipped().into_iter().find(|s| s.name == name)
}

/// The names of the shipped studies, comma-separated (for messages).
pub fn names(catalog: &dyn ModelCatalog) -> String {
    catalog.shipped().iter().map(|s| s.name).collect::<Vec<_>>().join(", ")
}

/// The study name a command-line argument can stand for: `NAME`,
/// `NAME.toml` or `studies/NAME.toml` (relative, no other folder). `None`
/// for any other path.
pub fn name_in(arg: &Path) -> Option<String> {
    let parts: Vec<Component<'_>> = arg.components().collect();
    let file = match parts.as_slice() {
        [Component::Normal(file)] => file,
        [Component::Normal(dir), Component::Normal(file)] if *dir == "studies" => file,
        _ => return None,
    };
    let file = file.to_str()?;
    let stem = file.strip_suffix(".toml").unwrap_or(file);
    (!stem.is_empty()).then(|| stem.to_string())
}

/// The file a study argument names (steps 1 and 2 of the module's rule):
/// `arg` itself when anything is there; `NAME.toml` for a bare `NAME`, then
/// `studies/NAME.toml`, when that file exists; otherwise `arg` unchanged, which
/// [`crate::config::load_study`] then reads as the embedded shipped study
/// of that name, or reports as missing.
pub fn locate(arg: &Path) -> PathBuf {
    if arg.symlink_metadata().is_ok() {
        return arg.to_path_buf();
    }
    if let Some(name) = name_in(arg) {
        // `study init NAME` writes NAME.toml here: a bare NAME runs that copy.
        let here = arg.with_extension("toml");
        if arg.extension().is_none() && here.symlink_metadata().is_ok() {
            return here;
        }
        let in_repo = Path::new("studies").join(format!("{name}.toml"));
        if in_repo.symlink_metadata().is_ok() {
            return in_repo;
        }
    }
    arg.to_path_buf()
}

/// The embedded study `arg` stands for when nothing is at `arg` (step 3).
pub(crate) fn embedded_for(arg: &Path, catalog: &dyn ModelCatalog) -> Option<Shipped> {
    if arg.symlink_metadata().is_ok() {
        return None;
    }
    name_in(arg).and_then(|name| by_name(&name, catalog))
}

/// The message for a study argument that names neither a file nor a
/// shipped study: the shipped names, and the closest one.
pub(crate) fn not_found(arg: &Path, catalog: &dyn ModelCatalog) -> ConfigError {
    let shipped = catalog.shipped();
    let suggestion =
        name_in(arg).map(|name| super::did_you_mean(&name, shipped.iter().map(|s| s.name))).unwrap_or_default();
    ConfigError::NotFound {
        path: arg.to_path_buf(),
        message: format!("cannot read the study file: no such file, and no shipped study of that name{suggestion}; shipped studies: {}", names(catalog)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bare_names_and_the_studies_folder_stand_for_a_study_name() {
        assert_eq!(name_in(Path::new("handover")).as_deref(), Some("handover"));
        assert_eq!(name_in(Path::new("handover.toml")).as_deref(), Some("handover"));
        assert_eq!(name_in(Path::new("studies/handover.toml")).as_deref(), Some("handover"));
        assert_eq!(name_in(Path::new("elsewhere/handover.toml")), None);
        assert_eq!(name_in(Path::new("/studies/handover.toml")), None);
        assert_eq!(name_in(Path::new("../handover.toml")), None);
        assert_eq!(name_in(Path::new(".toml")), None);
    }
}
