//! `study check --seeds … --shard I/N`: one slice of a seed sweep, written
//! as partial results into the folder the shards share; and the merge of
//! the slices into exactly the `seeds.csv` and summary of the unsharded
//! sweep ([`crate::check::seeds_partial`]).

use std::path::{Path, PathBuf};

use super::check::{analyse_seeds, seeds_report, SeedsOptions, SeedsReport, SeedsTally};
use crate::check::seeds::{observations, Summary};
use crate::check::seeds_partial::{self, SeedOutcome, SeedsMeta, SeedsPartial};
use crate::config::StudyFile;
use crate::data::input_file;
use crate::error::{StudyError, StudyResult};
use crate::power::Shard;
use crate::report::ownership::add_file;

/// Runs shard `shard` of the sweep `options` asks for on `file` and writes
/// `options.out/seeds-shard-I-of-N.part`.
pub(crate) fn run_shard(options: &SeedsOptions, file: &StudyFile, shard: Shard) -> StudyResult<SeedsReport> {
    let out = options.out.as_ref().ok_or_else(|| {
        StudyError::Usage("--shard writes its partial results into the folder the shards share: give --out DIR".into())
    })?;
    let total = options.seeds.len();
    if shard.count > total {
        return Err(StudyError::Usage(format!(
            "--shard {}/{}: {} shards for {total} seeds; at most one shard per seed",
            shard.index, shard.count, shard.count
        )));
    }
    let positions: Vec<usize> = seeds_partial::positions(shard.index, shard.count, total).collect();
    let seeds: Vec<u64> = positions.iter().map(|&p| options.seeds[p]).collect();
    let mut outcomes = Vec::with_capacity(seeds.len());
    analyse_seeds(file, &seeds, options.threads, |seed, outcome| {
        let position = positions[outcomes.len()];
        outcomes.push(match outcome {
            Ok(doc) => SeedOutcome { position, seed, observations: observations(&doc), error: None },
            Err(e) => SeedOutcome { position, seed, observations: Vec::new(), error: Some(e.to_string()) },
        });
    })?;
    let meta = SeedsMeta {
        study: file.study.name.clone(),
        model: file.study.model.clone(),
        study_sha256: file.sha256(),
        profile: file.profile().map(str::to_string),
        n: file.study.n,
        seeds: options.seeds.clone(),
    };
    let failed = outcomes.iter().filter(|o| o.error.is_some()).count();
    let partial = SeedsPartial {
        format: seeds_partial::FORMAT.into(),
        version: seeds_partial::VERSION,
        meta,
        index: shard.index,
        count: shard.count,
        outcomes,
    };
    let bytes = seeds_partial::encode(&partial).map_err(StudyError::Internal)?;
    let name = seeds_partial::file_name(shard.index, shard.count);
    let path = add_file(out, &name, &bytes, false)?;
    let text = format!(
        "Shard {}/{} of the seeds of {}: {} of {total} seeds ({failed} failed).\n\
         Partial results written to {}; add the shards up with: study merge {}\n",
        shard.index,
        shard.count,
        file.study.name,
        seeds.len(),
        path.display(),
        out.display()
    );
    Ok(SeedsReport { rows: Vec::new(), failures: Vec::new(), csv: None, text })
}

/// Adds up the partial files `files` of one `--seeds` sweep into its
/// summary and `out/seeds.csv` (`out` defaults to the folder of the first
/// file): the same bytes as the unsharded sweep with that `--out`.
pub fn merge_seeds(files: &[PathBuf], out: Option<&Path>) -> StudyResult<SeedsReport> {
    let mut parts = Vec::with_capacity(files.len());
    for path in files {
        let bytes = input_file::read_bytes(path, input_file::PARTIAL)?;
        let part = seeds_partial::decode(&bytes).map_err(|e| StudyError::data(path, e))?;
        parts.push((path.clone(), part));
    }
    let (meta, outcomes): (SeedsMeta, Vec<SeedOutcome>) = seeds_partial::merge(parts).map_err(StudyError::Usage)?;
    let mut summary = Summary::new();
    let (mut analysed, mut failures) = (0usize, Vec::new());
    for outcome in outcomes {
        match outcome.error {
            Some(e) => failures.push((outcome.seed, e)),
            None => {
                summary.add_observations(outcome.observations);
                analysed += 1;
            }
        }
    }
    if analysed == 0 {
        if let Some((seed, e)) = failures.first() {
            return Err(StudyError::Usage(format!("every seed failed; seed {seed}: {e}")));
        }
    }
    let default_out = files.first().and_then(|f| f.parent()).map(Path::to_path_buf).unwrap_or_default();
    let out = out.map(Path::to_path_buf).unwrap_or(default_out);
    seeds_report(&meta.study, meta.n, SeedsTally { summary, analysed, failures }, Some(&out), files)
}
