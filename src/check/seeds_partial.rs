//! Partial results of one shard of `study check --seeds`, as a file that
//! the shards of a cluster job array write into a shared folder and
//! `study merge` adds up.
//!
//! Shard I of N analyses the seeds at positions p ≡ I (mod N) of the seed
//! list and writes `seeds-shard-I-of-N.part`: one JSON document
//! ([`SeedsPartial`]) with the sweep ([`SeedsMeta`]: study, its hash, the
//! profile, n and the whole seed list) and, per seed of the shard, its
//! observations ([`Observation`]: key, statistic and p-value, exact: JSON
//! numbers are written and read back as the same `f64`) or its error. The
//! merge puts the seeds back in list order and feeds them to the same
//! [`super::seeds::Summary`] as an unsharded run, so `seeds.csv` and the
//! printed summary are the same bytes.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::seeds::Observation;

/// The `format` field of a partial file.
pub const FORMAT: &str = "study-seeds-partial";
/// Version of the layout.
pub const VERSION: u32 = 1;
/// The start of every partial file's name.
pub const PREFIX: &str = "seeds-shard-";

/// What identifies a `--seeds` sweep: shards merge only when all of it agrees.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SeedsMeta {
    /// `study.name`.
    pub study: String,
    /// The study file's model.
    pub model: String,
    /// SHA-256 of the study file's text.
    pub study_sha256: String,
    /// The profile applied, if any.
    pub profile: Option<String>,
    /// Participants per seed.
    pub n: usize,
    /// Every seed of the sweep, in order.
    pub seeds: Vec<u64>,
}

/// What one seed gave: its observations, or the error that left it out.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SeedOutcome {
    /// Position of the seed in [`SeedsMeta::seeds`].
    pub position: usize,
    /// The seed.
    pub seed: u64,
    /// The results with a p-value (empty for a failed seed).
    pub observations: Vec<Observation>,
    /// Why the seed failed, if it did.
    pub error: Option<String>,
}

/// A partial file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SeedsPartial {
    /// [`FORMAT`].
    pub format: String,
    /// [`VERSION`].
    pub version: u32,
    /// The sweep.
    pub meta: SeedsMeta,
    /// This shard's number, `< count`.
    pub index: usize,
    /// The number of shards.
    pub count: usize,
    /// The shard's seeds, in list order.
    pub outcomes: Vec<SeedOutcome>,
}

/// The file name of shard `index` of `count`.
pub fn file_name(index: usize, count: usize) -> String {
    format!("{PREFIX}{index}-of-{count}.part")
}

/// The positions of the seed list (of `len` seeds) that shard `index` of
/// `count` analyses: p ≡ index (mod count).
pub fn positions(index: usize, count: usize, len: usize) -> impl Iterator<Item = usize> {
    (index..len).step_by(count.max(1))
}

/// The file's bytes: the document as JSON and a newline.
pub fn encode(partial: &SeedsPartial) -> Result<Vec<u8>, String> {
    let mut bytes = serde_json::to_vec(partial).map_err(|e| format!("partial seeds results: {e}"))?;
    bytes.push(b'\n');
    Ok(bytes)
}

/// Reads a partial file's bytes; the error says what is wrong.
pub fn decode(bytes: &[u8]) -> Result<SeedsPartial, String> {
    let partial: SeedsPartial = serde_json::from_slice(bytes)
        .map_err(|e| format!("not a partial file of study check --seeds of this version: {e}"))?;
    if partial.format != FORMAT || partial.version != VERSION {
        return Err(format!(
            "not a partial file of study check --seeds of this version (format '{}' version {})",
            partial.format, partial.version
        ));
    }
    if partial.count == 0 || partial.index >= partial.count || partial.count > partial.meta.seeds.len() {
        return Err(format!(
            "shard {}/{} of {} seeds does not exist (the index must be below the number of shards, at most one per seed)",
            partial.index,
            partial.count,
            partial.meta.seeds.len()
        ));
    }
    let expected: Vec<usize> = positions(partial.index, partial.count, partial.meta.seeds.len()).collect();
    let held: Vec<usize> = partial.outcomes.iter().map(|o| o.position).collect();
    let seeds_match = partial.outcomes.iter().all(|o| partial.meta.seeds.get(o.position) == Some(&o.seed));
    if held != expected || !seeds_match {
        return Err("the partial results do not hold exactly the seeds of the shard".into());
    }
    Ok(partial)
}

/// Puts the shards `parts` (each with the path it was read from) back
/// together: they must come from one sweep and be exactly the shards
/// 0 … N−1 of one split, each once. Returns the sweep and every seed's
/// outcome in list order.
pub fn merge(parts: Vec<(PathBuf, SeedsPartial)>) -> Result<(SeedsMeta, Vec<SeedOutcome>), String> {
    let Some((first_path, first)) = parts.first() else {
        return Err("no partial results of study check --seeds to merge".into());
    };
    let (first_path, meta, count) = (first_path.clone(), first.meta.clone(), first.count);
    let mut seen: Vec<Option<&Path>> = vec![None; count];
    for (path, part) in &parts {
        let differs = |what: &str| {
            format!(
                "{} and {} come from different sweeps ({what} differ); merge the shards of one run only",
                first_path.display(),
                path.display()
            )
        };
        if part.meta.study_sha256 != meta.study_sha256 {
            return Err(differs("the study files"));
        }
        if part.meta != meta {
            return Err(differs("the profiles, n or the seeds"));
        }
        if part.count != count {
            return Err(differs("the numbers of shards"));
        }
        if let Some(other) = seen[part.index] {
            return Err(format!(
                "shard {}/{count} is given twice: {} and {}",
                part.index,
                other.display(),
                path.display()
            ));
        }
        seen[part.index] = Some(path);
    }
    let missing: Vec<String> =
        seen.iter().enumerate().filter(|(_, s)| s.is_none()).map(|(i, _)| format!("{i}/{count}")).collect();
    if !missing.is_empty() {
        return Err(format!("shards missing from the merge: {}", missing.join(", ")));
    }
    let mut outcomes: Vec<SeedOutcome> = parts.into_iter().flat_map(|(_, part)| part.outcomes).collect();
    outcomes.sort_by_key(|o| o.position);
    Ok((meta, outcomes))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn part(index: usize, count: usize, seeds: &[u64]) -> SeedsPartial {
        let meta = SeedsMeta {
            study: "s".into(),
            model: "m".into(),
            study_sha256: "00".into(),
            profile: None,
            n: 4,
            seeds: seeds.to_vec(),
        };
        let outcomes = positions(index, count, seeds.len())
            .map(|position| SeedOutcome {
                position,
                seed: seeds[position],
                observations: vec![Observation {
                    key: "k".into(),
                    label: "k".into(),
                    statistic: "F".into(),
                    p_field: "p".into(),
                    stat: Some(0.1 + position as f64 / 3.0),
                    p: None,
                }],
                error: None,
            })
            .collect();
        SeedsPartial { format: FORMAT.into(), version: VERSION, meta, index, count, outcomes }
    }

    #[test]
    fn shards_round_trip_and_merge_in_seed_order() {
        let seeds = [7, 3, 9, 11, 2];
        let parts: Vec<(PathBuf, SeedsPartial)> = (0..2)
            .map(|i| {
                let bytes = encode(&part(i, 2, &seeds)).expect("encodes");
                (PathBuf::from(file_name(i, 2)), decode(&bytes).expect("decodes"))
            })
            .collect();
        assert_eq!(parts[1].1, part(1, 2, &seeds), "every bit of the values comes back");
        let (meta, outcomes) = merge(parts.clone()).expect("merges");
        assert_eq!(meta.seeds, seeds);
        assert_eq!(outcomes.iter().map(|o| o.seed).collect::<Vec<_>>(), seeds);
        let e = merge(vec![parts[0].clone()]).unwrap_err();
        assert!(e.contains("missing") && e.contains("1/2"), "{e}");
        let e = merge(vec![parts[0].clone(), parts[0].clone()]).unwrap_err();
        assert!(e.contains("twice"), "{e}");
        let mut other = parts[1].clone();
        other.1.meta.n = 5;
        assert!(merge(vec![parts[0].clone(), other]).unwrap_err().contains("different sweeps"));
        let mut short = part(0, 2, &seeds);
        short.outcomes.pop();
        assert!(decode(&encode(&short).expect("encodes")).unwrap_err().contains("exactly the seeds"));
        assert!(decode(b"{}").is_err());
    }
}
