//! `study run --shard I/N`: one slice of a study's participants (or
//! trials), written as partial results into the folder the shards share;
//! and the merge of the slices into exactly the report of the unsharded run.
//!
//! Shard I of N simulates the consecutive units ⌊I·n/N⌋ … ⌊(I+1)·n/N⌋ − 1
//! ([`crate::models::StudyModel::simulate_range`]; every unit draws only
//! from its own random streams, so it is the same in a slice as in the
//! whole cohort) and writes `run-shard-I-of-N.part`:
//!
//! ```text
//! "STUDY-RUN-PARTIAL\n"   18 bytes, the format's magic
//! header length L         u64, little-endian
//! header                  L bytes of JSON: RunPartialHeader (the study file's
//!                         text, profile, seed, n, the shard, the tables)
//! body                    the shard's rows of each table, in header order
//!                         ([`crate::data::frame_codec`], lossless)
//! ```
//!
//! The merge parses the study file's text again (with the profile), stacks
//! the shards' tables in shard order and goes on exactly as `study run`
//! after its simulation ([`super::run::finish_run`]).

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::run::{finish_run, RunOptions, RunReport, SimulatedTables};
use crate::config::{StudyFile, StudySource};
use crate::data::frame_codec::{encode_frame, stack, FrameReader};
use crate::data::input_file;
use crate::error::{StudyError, StudyResult};
use crate::models::registry;
use crate::power::Shard;
use crate::report::ownership::add_file;
use crate::report::StagedDir;

/// The first bytes of a partial file.
pub const MAGIC: &[u8; 18] = b"STUDY-RUN-PARTIAL\n";
/// The `format` field of the header.
pub const FORMAT: &str = "study-run-partial";
/// Version of the layout in the module docs.
pub const VERSION: u32 = 1;
/// The start of every partial file's name.
pub const PREFIX: &str = "run-shard-";

/// The JSON header of a partial file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunPartialHeader {
    /// [`FORMAT`].
    pub format: String,
    /// [`VERSION`].
    pub version: u32,
    /// `study.name`.
    pub study: String,
    /// The study file as `study run` was given it (recorded in results.json).
    pub input: String,
    /// The study file's exact text.
    pub study_text: String,
    /// SHA-256 of the study's texts ([`StudyFile::sha256`]).
    pub study_sha256: String,
    /// The files the study file extends, nearest first, with their texts
    /// (none without `extends`): the merge parses the study from these and
    /// `study_text`, not from the files as they are by then.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub study_bases: Vec<StudySource>,
    /// The profile applied, if any.
    pub profile: Option<String>,
    /// The seed of the cohort.
    pub seed: u64,
    /// The size of the whole cohort.
    pub n: usize,
    /// This shard's number.
    pub index: usize,
    /// The number of shards.
    pub count: usize,
    /// The units this shard simulated: `[first, end)`.
    pub units: [usize; 2],
    /// The tables, in the order they are written.
    pub tables: Vec<String>,
    /// The analysed table.
    pub analysis_table: String,
    /// The table with the events, if any.
    pub events_table: Option<String>,
}

/// The units ⌊I·n/N⌋ … ⌊(I+1)·n/N⌋ − 1 of shard I of N.
pub fn units(shard: Shard, n: usize) -> std::ops::Range<usize> {
    let at = |i: usize| ((i as u128 * n as u128) / shard.count.max(1) as u128) as usize;
    at(shard.index)..at(shard.index + 1)
}

/// The file name of shard `shard`'s partial results.
pub fn file_name(shard: Shard) -> String {
    format!("{PREFIX}{}-of-{}.part", shard.index, shard.count)
}

/// The default folder the shards of a study share: `reports/<study>-shards`.
pub fn default_shard_dir(file: &StudyFile) -> PathBuf {
    Path::new("reports").join(format!("{}-shards", file.study.name))
}

/// Simulates shard `shard` of the run `options` asks for (`file` loaded,
/// seed and n decided) and writes its partial file.
pub(crate) fn run_shard(
    options: &RunOptions,
    file: &StudyFile,
    seed: u64,
    n: usize,
    shard: Shard,
) -> StudyResult<RunReport> {
    if shard.count > n {
        return Err(StudyError::Usage(format!(
            "--shard {}/{}: {} shards for {n} units; at most one shard per unit",
            shard.index, shard.count, shard.count
        )));
    }
    let model = registry::find(&file.study.model).ok_or_else(|| {
        StudyError::Usage(format!("{}: no simulator for model \"{}\"", file.source_path().display(), file.study.model))
    })?;
    let range = units(shard, n);
    let simulated = model.simulate_range(file, seed, range.clone(), options.threads)?.ok_or_else(|| {
        StudyError::Usage(format!("the {} model's runs cannot be sharded; run it whole", file.study.model))
    })?;
    let header = RunPartialHeader {
        format: FORMAT.into(),
        version: VERSION,
        study: file.study.name.clone(),
        input: options.study.display().to_string(),
        study_text: file.source_text().to_string(),
        study_sha256: file.sha256(),
        study_bases: file.bases().to_vec(),
        profile: file.profile().map(str::to_string),
        seed,
        n,
        index: shard.index,
        count: shard.count,
        units: [range.start, range.end],
        tables: simulated.tables.iter().map(|(name, _)| name.to_string()).collect(),
        analysis_table: simulated.analysis_table.to_string(),
        events_table: simulated.events_table.map(str::to_string),
    };
    let json = serde_json::to_vec(&header).map_err(|e| StudyError::Internal(format!("partial run header: {e}")))?;
    let mut bytes = Vec::with_capacity(MAGIC.len() + 8 + json.len());
    bytes.extend_from_slice(MAGIC);
    bytes.extend_from_slice(&(json.len() as u64).to_le_bytes());
    bytes.extend_from_slice(&json);
    for (_, frame) in &simulated.tables {
        encode_frame(frame, &mut bytes).map_err(StudyError::Internal)?;
    }
    let out = options.out.clone().unwrap_or_else(|| default_shard_dir(file));
    let path = add_file(&out, &file_name(shard), &bytes, options.force)?;
    let summary = format!(
        "Shard {}/{} of {}: units {} to {} of {n}.\n\
         Partial results written to {}; add the shards up with: study merge {} [--out DIR]\n",
        shard.index,
        shard.count,
        file.study.name,
        range.start,
        range.end.saturating_sub(1),
        path.display(),
        out.display()
    );
    // A shard analyses nothing: its output holds the plan's names only.
    let plan = &file.analysis;
    let output = crate::analysis::AnalysisOutput {
        design: plan.design,
        subject: plan.subject.clone(),
        factor: plan.factor.clone(),
        metrics: plan.metrics.clone(),
        table: None,
        levels: Vec::new(),
        factors: Vec::new(),
        n_subjects: 0,
        analyses: Vec::new(),
        notes: Vec::new(),
    };
    Ok(RunReport { out, output, summary })
}

/// One decoded partial file: its header and the rest of its bytes.
fn decode(bytes: &[u8], path: &Path) -> StudyResult<(RunPartialHeader, Vec<u8>)> {
    let bad = |what: &str| StudyError::data(path, format!("not a partial file of study run of this version: {what}"));
    let rest = bytes.strip_prefix(MAGIC.as_slice()).ok_or_else(|| bad("it does not start with the format's magic"))?;
    let (len, rest) = rest.split_first_chunk::<8>().ok_or_else(|| bad("it ends inside the header length"))?;
    let len = usize::try_from(u64::from_le_bytes(*len)).map_err(|_| bad("the header length is too large"))?;
    if rest.len() < len {
        return Err(bad("it ends inside the header"));
    }
    let (json, body) = rest.split_at(len);
    let header: RunPartialHeader = serde_json::from_slice(json).map_err(|e| bad(&format!("header: {e}")))?;
    if header.format != FORMAT || header.version != VERSION {
        return Err(bad(&format!("format '{}' version {}", header.format, header.version)));
    }
    let shard = Shard { index: header.index, count: header.count };
    if shard.check().is_err() || header.count > header.n || units(shard, header.n) != (header.units[0]..header.units[1])
    {
        return Err(bad("its shard and units do not agree"));
    }
    Ok((header, body.to_vec()))
}

/// Adds up the partial files `files` of one sharded run into the report
/// the unsharded run writes, in `out` (default `reports/<study name>`).
pub fn merge_run(files: &[PathBuf], out: Option<&Path>, force: bool) -> StudyResult<RunReport> {
    let mut parts = Vec::with_capacity(files.len());
    for path in files {
        let bytes = input_file::read_bytes(path, input_file::PARTIAL)?;
        let (header, body) = decode(&bytes, path)?;
        parts.push((path.clone(), header, body));
    }
    let Some((first_path, first, _)) = parts.first() else {
        return Err(StudyError::Usage("no partial results of study run to merge".into()));
    };
    let (first_path, first) = (first_path.clone(), first.clone());
    let mut seen: Vec<Option<PathBuf>> = vec![None; first.count];
    for (path, header, _) in &parts {
        let same = RunPartialHeader { index: first.index, units: first.units, ..header.clone() };
        if same != first {
            return Err(StudyError::Usage(format!(
                "{} and {} come from different runs (the study files, profiles, seeds, n, shards or tables differ); \
                 merge the shards of one run only",
                first_path.display(),
                path.display()
            )));
        }
        if let Some(other) = &seen[header.index] {
            return Err(StudyError::Usage(format!(
                "shard {}/{} is given twice: {} and {}",
                header.index,
                header.count,
                other.display(),
                path.display()
            )));
        }
        seen[header.index] = Some(path.clone());
    }
    let missing: Vec<String> =
        seen.iter().enumerate().filter(|(_, s)| s.is_none()).map(|(i, _)| format!("{i}/{}", first.count)).collect();
    if !missing.is_empty() {
        return Err(StudyError::Usage(format!("shards missing from the merge: {}", missing.join(", "))));
    }
    parts.sort_by_key(|(_, h, _)| h.index);
    let mut sources = vec![StudySource { path: PathBuf::from(&first.input), text: first.study_text.clone() }];
    sources.extend(first.study_bases.iter().cloned());
    let file = registry::parse_study_sources(sources, first.profile.as_deref())?;
    // One list of frames per table, in shard order.
    let mut columns: Vec<Vec<_>> = vec![Vec::with_capacity(parts.len()); first.tables.len()];
    for (path, _, body) in &parts {
        let mut reader = FrameReader::new(body);
        for frames in columns.iter_mut() {
            frames.push(reader.frame().map_err(|e| StudyError::data(path, e))?);
        }
        if !reader.is_empty() {
            return Err(StudyError::data(path, "it has bytes after its tables"));
        }
    }
    let mut tables = Vec::with_capacity(first.tables.len());
    for (name, frames) in first.tables.iter().zip(columns) {
        let frame = stack(frames).map_err(|e| StudyError::data(&first_path, format!("table '{name}': {e}")))?;
        tables.push((static_name(name), frame));
    }
    let simulated = SimulatedTables {
        tables,
        analysis_table: static_name(&first.analysis_table),
        events_table: first.events_table.as_deref().map(static_name),
    };
    let out_dir = out.map(Path::to_path_buf).unwrap_or_else(|| super::run::default_out(&file));
    let staged = StagedDir::with_inputs(&out_dir, force, files)?;
    let options = RunOptions {
        study: PathBuf::from(&first.input),
        out: Some(out_dir),
        seed: Some(first.seed),
        n: Some(first.n),
        profile: first.profile.clone(),
        ..RunOptions::default()
    };
    finish_run(&options, &file, first.seed, first.n, staged, simulated, &|_| {})
}

/// A table's name for [`SimulatedTables`], which names tables as the
/// models do, with `'static` names: the few names of a merge are kept for
/// the rest of the process.
fn static_name(name: &str) -> &'static str {
    Box::leak(name.to_string().into_boxed_str())
}
