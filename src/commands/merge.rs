//! `study merge DIR…`: adds up the partial results that the shards of a
//! sweep (`--shard I/N` or `--shard slurm`) wrote into a shared folder,
//! into exactly what the unsharded command writes.
//!
//! The kind of sweep is told by the partial files' names:
//! `power-shard-I-of-N.part` (`study power`, merged as `study power
//! --merge` does, report in `--out`, default `reports/<study>-power`) and
//! `seeds-shard-I-of-N.part` (`study check --seeds`, `seeds.csv` in `--out`,
//! default the shards' folder) and `run-shard-I-of-N.part` (`study run`,
//! the report in `--out`, default `reports/<study>`). A folder contributes every `*.part` file in
//! it; all of them must be of one kind.

use std::path::{Path, PathBuf};

use super::power::{power, PowerOptions};
use super::run_shard::{self, merge_run};
use super::seeds_shard::merge_seeds;
use crate::check::seeds_partial;
use crate::error::{StudyError, StudyResult};

/// What `study merge` is asked to do.
#[derive(Debug, Clone, Default)]
pub struct MergeOptions {
    /// Folders of partial files (or the files).
    pub inputs: Vec<PathBuf>,
    /// Where the merged output goes (see the module docs for the default).
    pub out: Option<PathBuf>,
    /// Replace `out` even if it is not a previous report (power).
    pub force: bool,
}

/// The kinds of partial files.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum PartKind {
    Power,
    Seeds,
    Run,
}

impl PartKind {
    fn of(path: &Path) -> Option<PartKind> {
        let name = path.file_name()?.to_str()?;
        if !name.ends_with(".part") {
            return None;
        }
        if name.starts_with("power-shard-") {
            Some(PartKind::Power)
        } else if name.starts_with(seeds_partial::PREFIX) {
            Some(PartKind::Seeds)
        } else if name.starts_with(run_shard::PREFIX) {
            Some(PartKind::Run)
        } else {
            None
        }
    }

    fn command(self) -> &'static str {
        match self {
            PartKind::Power => "study power --shard",
            PartKind::Seeds => "study check --seeds --shard",
            PartKind::Run => "study run --shard",
        }
    }
}

/// Merges as the module docs say; returns the text to print.
pub fn merge(options: &MergeOptions) -> StudyResult<String> {
    if options.inputs.is_empty() {
        return Err(StudyError::Usage("study merge needs the folder the shards wrote into".into()));
    }
    // every `*.part` file of a folder, sorted by name; a file as it is
    let files = crate::power::partial::find_partials(&options.inputs)?;
    let mut kind = None;
    for file in &files {
        let this = PartKind::of(file).ok_or_else(|| {
            StudyError::data(file, "is not a partial file of a shard (power-, seeds- or run-shard-I-of-N.part)")
        })?;
        match kind {
            None => kind = Some(this),
            Some(k) if k != this => {
                return Err(StudyError::Usage(format!(
                    "{} holds the shards of {} and of {}; merge one sweep at a time",
                    file.parent().unwrap_or(Path::new(".")).display(),
                    k.command(),
                    this.command()
                )))
            }
            Some(_) => {}
        }
    }
    match kind {
        Some(PartKind::Power) => {
            let report = power(&PowerOptions {
                merge: files,
                out: options.out.clone(),
                force: options.force,
                ..PowerOptions::default()
            })?;
            Ok(report.summary)
        }
        Some(PartKind::Seeds) => Ok(merge_seeds(&files, options.out.as_deref())?.text),
        Some(PartKind::Run) => {
            let report = merge_run(&files, options.out.as_deref(), options.force)?;
            Ok(format!("{}\nReport written to {}\n", report.summary, report.out.display()))
        }
        None => Err(StudyError::Usage("no partial results to merge".into())),
    }
}
