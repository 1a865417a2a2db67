//! One simulated cohort as long-format data, for the power sweep: the model
//! runs with its heavy tables switched off (only the analysed rows are
//! produced), participants one after the other on the calling thread, and
//! the analysed rows go straight into [`LongData`] (see [`super::rows`]).
//!
//! The analysed table is the one `study run` analyses: `runs` for the
//! handover model, `participants` for the transparency model. Switching the
//! other tables off does not change the random draws, so a cohort gives the
//! same analysed rows here as in `study run` with the same seed and n.

use crate::analysis::AnalysisPlan;
use crate::config::StudyFile;
use crate::data::LongData;
use crate::power::error::{PowerError, PowerResult};
use crate::sim::handover::{self, HandoverStudy};
use crate::sim::transparency::{self, TransparencyStudy};

use super::rows::{RowReader, RowSpec};

/// A study model ready to simulate cohorts for the power sweep.
#[derive(Debug, Clone)]
pub enum CohortModel {
    /// The handover model (analysed table: runs).
    Handover(Box<HandoverStudy>),
    /// The transparency model (analysed table: participants).
    Transparency(Box<TransparencyStudy>),
}

impl CohortModel {
    /// Resolves the study file's model and switches off every table but the
    /// analysed one (`set_output`).
    pub fn from_file(file: &StudyFile) -> PowerResult<CohortModel> {
        match file.study.model.as_str() {
            "handover" => {
                let mut study = HandoverStudy::from_file(file)?;
                study.set_output(crate::config::handover::OutputConfig {
                    episodes: false,
                    items: false,
                    episode_metrics: false,
                    qtables: crate::config::handover::QTableSnapshots::None,
                    qtable_entries: crate::config::handover::QTableEntries::Valid,
                });
                Ok(CohortModel::Handover(Box::new(study)))
            }
            "transparency" => {
                let mut study = TransparencyStudy::from_file(file)?;
                study.set_output(crate::config::transparency::OutputConfig { attempts: false, items: false });
                Ok(CohortModel::Transparency(Box::new(study)))
            }
            other => Err(PowerError::Invalid(format!(
                "{}: no simulator for model \"{other}\"",
                file.source_path().display()
            ))),
        }
    }

    /// The name of the analysed table (as in `study run`'s `data/` folder).
    pub fn analysis_table(&self) -> &'static str {
        match self {
            CohortModel::Handover(_) => "runs",
            CohortModel::Transparency(_) => "participants",
        }
    }

    /// What one simulated cohort member holds in memory with the heavy tables
    /// switched off ([`crate::sim::footprint`]).
    pub fn footprint(&self) -> crate::sim::footprint::Footprint {
        match self {
            CohortModel::Handover(study) => study.footprint(),
            CohortModel::Transparency(study) => study.footprint(),
        }
    }

    /// A reader of the analysed rows for `plan`, keeping `levels` in that order.
    pub fn reader(&self, plan: &AnalysisPlan, levels: &[String]) -> RowReader {
        let spec = RowSpec {
            subject: plan.subject.clone(),
            factor: plan.factor.clone(),
            columns: super::fast::columns(plan),
            levels: levels.to_vec(),
            design: plan.design,
        };
        RowReader::new(spec, format!("simulated table '{}'", self.analysis_table()))
    }

    /// Simulates `n` participants with `seed` on the calling thread and
    /// returns the analysed rows as long-format data.
    pub fn long_data(&self, seed: u64, n: usize, reader: &mut RowReader) -> PowerResult<LongData> {
        if n == 0 {
            return Err(PowerError::Invalid("a cohort needs at least 1 participant".into()));
        }
        match self {
            CohortModel::Handover(study) => {
                let mut runs = Vec::with_capacity(n * study.sequences.first().map_or(1, Vec::len));
                for p in 0..n {
                    runs.extend(handover::simulate_participant(study, seed, p).runs);
                }
                reader.long_data(&runs)
            }
            CohortModel::Transparency(study) => {
                let rows: Vec<_> =
                    (0..n).map(|p| transparency::simulate_participant(study, seed, p).participant).collect();
                reader.long_data(&rows)
            }
        }
    }
}
