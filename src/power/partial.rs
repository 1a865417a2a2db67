//! Partial results of one shard of a sweep, as a file that shards of a
//! cluster job array write and `study power --merge` adds up.
//!
//! File layout (`power-shard-I-of-N.part`, little-endian):
//!
//! ```text
//! "STUDY-POWER-PARTIAL\n"        20 bytes, the format's magic
//! header length L                u64
//! header                         L bytes of JSON: PartialHeader (the sweep,
//!                                the shard, the tests and the raw counts)
//! body                           per cohort size (header order), per test
//!                                (header order): the shard's effect sizes,
//!                                then its statistics, one f32 per
//!                                replication in replication order
//! ```
//!
//! The counts (replications, significant, failed) are exact integers and
//! the effect sizes and statistics are the very `f32` values an unsharded
//! run keeps, so merged shards give exactly the unsharded result.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::fast::PowerTest;
use super::sweep::{Shard, Sweep, Tally, MAX_N, MAX_REPS};
use crate::data::{input_file, Design};
use crate::power::error::{PowerError, PowerResult};

/// The first bytes of a partial file.
pub const MAGIC: &[u8; 20] = b"STUDY-POWER-PARTIAL\n";
/// Version of the layout described in the module docs.
pub const VERSION: u32 = 1;
/// Extension of partial files.
pub const EXTENSION: &str = "part";

/// What identifies a sweep: shards merge only when all of this agrees.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepMeta {
    /// `study.name` of the study file.
    pub study: String,
    /// The study file's model.
    pub model: String,
    /// SHA-256 of the study file's text.
    pub study_sha256: String,
    /// The design analysed.
    pub design: Design,
    /// The levels, in analysis order.
    pub levels: Vec<String>,
    /// The sweep's seed.
    pub seed: u64,
    /// Cohort sizes, in output order.
    pub ns: Vec<usize>,
    /// Replications per cohort size (of the whole sweep).
    pub reps: usize,
    /// Significance level.
    pub alpha: f64,
    /// The study file's profile applied, if any (absent without one).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub profile: Option<String>,
    /// The factors of a design of several factors, each as `name (within)`
    /// or `name (between)` (absent for one factor, whose `levels` say it).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub factors: Vec<String>,
}

/// The counts of one cohort size in one shard.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TallyCounts {
    /// Cohort size.
    pub n: usize,
    /// Replications this shard ran.
    pub replications: usize,
    /// Per test: replications with p < α.
    pub significant: Vec<u64>,
    /// Per test: replications where the test could not be computed.
    pub failed: Vec<u64>,
}

/// The JSON header of a partial file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PartialHeader {
    /// Always `"study-power-partial"`.
    pub format: String,
    /// [`VERSION`].
    pub version: u32,
    /// The sweep.
    pub sweep: SweepMeta,
    /// Which shard this is.
    pub shard: Shard,
    /// The tests, in output order.
    pub tests: Vec<PowerTest>,
    /// Counts per cohort size.
    pub tallies: Vec<TallyCounts>,
}

/// The file name of shard `shard`'s partial results.
pub fn file_name(shard: Shard) -> String {
    format!("power-shard-{}-of-{}.{EXTENSION}", shard.index, shard.count)
}

/// Encodes a shard's results as a partial file.
pub fn encode(meta: &SweepMeta, shard: Shard, sweep: &Sweep) -> PowerResult<Vec<u8>> {
    let header = PartialHeader {
        format: "study-power-partial".into(),
        version: VERSION,
        sweep: meta.clone(),
        shard,
        tests: sweep.tests.clone(),
        tallies: sweep
            .tallies
            .iter()
            .map(|t| TallyCounts {
                n: t.n,
                replications: t.replications,
                significant: t.significant.clone(),
                failed: t.failed.clone(),
            })
            .collect(),
    };
    let json = serde_json::to_vec(&header).map_err(|e| PowerError::Internal(format!("partial results: {e}")))?;
    let values: usize = sweep.tallies.iter().map(|t| 2 * t.replications * sweep.tests.len()).sum();
    let mut out = Vec::with_capacity(MAGIC.len() + 8 + json.len() + 4 * values);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&(json.len() as u64).to_le_bytes());
    out.extend_from_slice(&json);
    for tally in &sweep.tallies {
        for (effects, statistics) in tally.effects.iter().zip(&tally.statistics) {
            for v in effects.iter().chain(statistics) {
                out.extend_from_slice(&v.to_le_bytes());
            }
        }
    }
    Ok(out)
}

/// Decodes a partial file read from `path` (named in errors).
pub fn decode(bytes: &[u8], path: &Path) -> PowerResult<(PartialHeader, Sweep)> {
    let bad = |what: &str| PowerError::data(path, format!("not a partial power file of this version: {what}"));
    let rest = bytes.strip_prefix(MAGIC.as_slice()).ok_or_else(|| bad("it does not start with the format's magic"))?;
    let (len, rest) = rest.split_first_chunk::<8>().ok_or_else(|| bad("it ends inside the header length"))?;
    let len = usize::try_from(u64::from_le_bytes(*len)).map_err(|_| bad("the header length is too large"))?;
    if rest.len() < len {
        return Err(bad("it ends inside the header"));
    }
    let (json, mut body) = rest.split_at(len);
    let header: PartialHeader =
        serde_json::from_slice(json).map_err(|e| PowerError::data(path, format!("partial power file header: {e}")))?;
    if header.format != "study-power-partial" || header.version != VERSION {
        return Err(bad(&format!("format '{}' version {}", header.format, header.version)));
    }
    // the counts are checked before anything is allocated by them
    check_header(&header, path)?;
    let tests = header.tests.len();
    let mut tallies = Vec::with_capacity(header.tallies.len());
    for counts in &header.tallies {
        if counts.significant.len() != tests || counts.failed.len() != tests {
            return Err(bad("the counts do not match the tests"));
        }
        let mut tally = Tally::new(counts.n, tests);
        tally.replications = counts.replications;
        tally.significant.clone_from(&counts.significant);
        tally.failed.clone_from(&counts.failed);
        let r = counts.replications;
        let mut take = |out: &mut Vec<f32>| -> PowerResult<()> {
            let bytes_needed = r.checked_mul(4).ok_or_else(|| bad("too many replications"))?;
            if body.len() < bytes_needed {
                return Err(bad("it ends inside the values"));
            }
            let (chunk, rest) = body.split_at(bytes_needed);
            out.extend(chunk.chunks_exact(4).map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]])));
            body = rest;
            Ok(())
        };
        for t in 0..tests {
            take(&mut tally.effects[t])?;
            take(&mut tally.statistics[t])?;
        }
        tallies.push(tally);
    }
    if !body.is_empty() {
        return Err(bad("it has bytes after the values"));
    }
    let sweep = Sweep { tests: header.tests.clone(), tallies };
    Ok((header, sweep))
}

/// The partial files named by `inputs`: a file is taken as it is, a folder
/// contributes every `*.part` file in it (sorted by name).
pub fn find_partials(inputs: &[PathBuf]) -> PowerResult<Vec<PathBuf>> {
    let mut files = Vec::new();
    for input in inputs {
        if input.is_dir() {
            let mut found: Vec<PathBuf> = std::fs::read_dir(input)
                .map_err(|e| PowerError::io(input, e))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                // Anything but a folder: a FIFO or a dangling link named
                // `*.part` is named by the read instead of skipped.
                .filter(|p| !p.is_dir() && p.extension().is_some_and(|x| x == EXTENSION))
                .collect();
            if found.is_empty() {
                return Err(PowerError::Invalid(format!(
                    "{}: no partial results (*.{EXTENSION}) in this folder; pass the --out folders of the shards (`--shard` runs)",
                    input.display()
                )));
            }
            found.sort();
            files.extend(found);
        } else if input_file::exists(input, input_file::PARTIAL)? {
            // A file, or something the read names (a FIFO, a device).
            files.push(input.clone());
        } else {
            return Err(PowerError::io(
                input,
                std::io::Error::new(std::io::ErrorKind::NotFound, "no such file or folder"),
            ));
        }
    }
    Ok(files)
}

/// Checks the counts of a header that size what a merge allocates: the
/// replications (at most [`MAX_REPS`]), the cohort sizes (at most
/// [`MAX_N`] each), and the shards (at least one, at most one per
/// replication, the index below the count).
fn check_header(header: &PartialHeader, path: &Path) -> PowerResult<()> {
    let bad = |what: String| PowerError::data(path, format!("not a partial power file of this version: {what}"));
    let sweep = &header.sweep;
    if sweep.reps == 0 || sweep.reps > MAX_REPS {
        return Err(bad(format!("{} replications (1 to {MAX_REPS} are possible)", sweep.reps)));
    }
    if let Some(n) = sweep.ns.iter().find(|&&n| n > MAX_N) {
        return Err(bad(format!("cohort size {n} (at most {MAX_N})")));
    }
    let shard = header.shard;
    if shard.count == 0 || shard.index >= shard.count || shard.count > sweep.reps {
        return Err(bad(format!(
            "shard {}/{} of {} replications (the index must be below the number of shards, which is at most the replications)",
            shard.index, shard.count, sweep.reps
        )));
    }
    Ok(())
}

/// Adds up the partial files `files`: they must come from the same sweep
/// (same study file, seed, sizes, replications, α and tests) and be exactly
/// the shards 0 … N−1 of one split, each once.
pub fn merge(files: &[PathBuf]) -> PowerResult<(SweepMeta, Sweep)> {
    let mut parts = Vec::with_capacity(files.len());
    for path in files {
        let bytes = input_file::read_bytes(path, input_file::PARTIAL)?;
        let (header, sweep) = decode(&bytes, path)?;
        parts.push((path.clone(), header, sweep));
    }
    let Some((first_path, first, _)) = parts.first() else {
        return Err(PowerError::Invalid("--merge needs at least one folder or file of partial results".into()));
    };
    let (first_path, meta, tests, count) =
        (first_path.clone(), first.sweep.clone(), first.tests.clone(), first.shard.count);
    let mut seen: Vec<Option<PathBuf>> = vec![None; count];
    for (path, header, sweep) in &parts {
        let differs = |what: &str| {
            PowerError::Invalid(format!(
                "{} and {} come from different sweeps ({what} differ); merge the shards of one run only",
                first_path.display(),
                path.display()
            ))
        };
        if header.sweep.study_sha256 != meta.study_sha256 {
            return Err(differs("the study files"));
        }
        if header.sweep != meta {
            return Err(differs("seed, cohort sizes, replications or alpha"));
        }
        if header.tests != tests {
            return Err(differs("the tests"));
        }
        if header.shard.count != count {
            return Err(differs("the numbers of shards"));
        }
        header.shard.check()?;
        let slot = &mut seen[header.shard.index];
        if let Some(other) = slot {
            return Err(PowerError::Invalid(format!(
                "shard {}/{count} is given twice: {} and {}",
                header.shard.index,
                other.display(),
                path.display()
            )));
        }
        *slot = Some(path.clone());
        let expected = header.shard.len(meta.reps);
        if sweep.tallies.len() != meta.ns.len()
            || sweep.tallies.iter().zip(&meta.ns).any(|(t, &n)| t.n != n || t.replications != expected)
        {
            return Err(PowerError::data(path, "the partial results do not hold every replication of the shard"));
        }
    }
    let missing: Vec<String> =
        seen.iter().enumerate().filter(|(_, s)| s.is_none()).map(|(i, _)| format!("{i}/{count}")).collect();
    if !missing.is_empty() {
        return Err(PowerError::Invalid(format!("shards missing from the merge: {}", missing.join(", "))));
    }
    parts.sort_by_key(|(_, h, _)| h.shard.index);
    let mut total =
        Sweep { tests: tests.clone(), tallies: meta.ns.iter().map(|&n| Tally::new(n, tests.len())).collect() };
    for (_, _, sweep) in parts {
        for (mine, theirs) in total.tallies.iter_mut().zip(sweep.tallies) {
            mine.absorb(theirs)?;
        }
    }
    Ok((meta, total))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sweep(values: &[f32]) -> Sweep {
        let test = PowerTest {
            analysis: &crate::analysis::kinds::anova::RM_ANOVA,
            metric: "x".into(),
            a: String::new(),
            b: String::new(),
        };
        let mut tally = Tally::new(10, 1);
        tally.replications = values.len();
        tally.significant = vec![1];
        tally.effects = vec![values.to_vec()];
        tally.statistics = vec![values.iter().map(|v| v * 2.0).collect()];
        Sweep { tests: vec![test], tallies: vec![tally] }
    }

    fn meta() -> SweepMeta {
        SweepMeta {
            study: "s".into(),
            model: "m".into(),
            study_sha256: "00".into(),
            design: Design::Within,
            levels: vec!["a".into(), "b".into()],
            seed: 1,
            ns: vec![10],
            reps: 3,
            alpha: 0.05,
            profile: None,
            factors: Vec::new(),
        }
    }

    #[test]
    fn round_trip_keeps_every_bit() {
        let s = sweep(&[0.25, f32::NAN, -1.5e-20]);
        let bytes = encode(&meta(), Shard::WHOLE, &s).expect("encodes");
        let (header, back) = decode(&bytes, Path::new("x.part")).expect("decodes");
        assert_eq!(header.shard, Shard::WHOLE);
        assert_eq!(back.tallies[0].effects[0][0], 0.25);
        assert!(back.tallies[0].effects[0][1].is_nan());
        assert_eq!(back.tallies[0].statistics[0][2], -3e-20);
        assert!(decode(&bytes[..bytes.len() - 1], Path::new("x.part")).is_err());
        let mut longer = bytes.clone();
        longer.push(0);
        assert!(decode(&longer, Path::new("x.part")).is_err());
        assert!(decode(b"hello", Path::new("x.part")).is_err());
    }
}
