//! Simulation of study cohorts.
//!
//! - [`engine`]: the cohort runner (participants in parallel, results in
//!   participant order) and the seeding of every random stream;
//! - [`emotions`]: pointing and feedback emotions of a learning robot;
//! - [`footprint`]: the memory a simulation will hold, checked before it runs;
//! - [`learner`]: tabular Q-learning with phase-restricted actions, ε
//!   schedules, ε-greedy choice and end-of-episode experience replay;
//! - [`policy_metrics`]: entropy, Q-gap, convergence and action consistency of
//!   Q-table snapshots;
//! - [`likert`]: questionnaire responders with response styles;
//! - [`questionnaire`]: a questionnaire resolved for answering and scoring;
//! - [`random`]: the few distributions the models draw from;
//! - [`world2d`]: a continuous 2-D world (walls, discs, ray casts, collisions,
//!   differential drive) for small mobile robots;
//! - [`qnet`]: a one-hidden-layer network as a Q-value approximator and
//!   Boltzmann selection.
//!
//! These are the parts every study model shares; the models themselves (one
//! folder each, with their study-file table, simulation and report figures)
//! are in `crate::models`. Every model produces plain row structs
//! (`serde::Serialize`), in a deterministic order that does not depend on the
//! number of threads.

pub mod emotions;
pub mod engine;
pub mod footprint;
pub mod learner;
pub(crate) mod likert;
pub mod policy_metrics;
pub mod qnet;
pub(crate) mod questionnaire;
pub mod random;
pub(crate) mod world2d;

/// `e` with a [`SimError::Parameter`] turned into the study file's error about that
/// field, at its line (other errors unchanged).
pub(crate) fn located(file: &crate::config::StudyFile, e: SimError) -> SimError {
    match e {
        SimError::Parameter { field, message } => SimError::Config(file.invalid(field, message)),
        other => other,
    }
}

/// Errors of a simulation.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// The study file does not describe what the simulator needs (the error names
    /// the file, the field and its line).
    #[error(transparent)]
    Config(#[from] crate::config::ConfigError),
    /// The study file is for another model.
    #[error("the study uses model \"{found}\", this simulator runs \"{expected}\"")]
    WrongModel {
        /// Model the simulator runs.
        expected: &'static str,
        /// Model the study file names.
        found: String,
    },
    /// An argument of the call is out of range (e.g. n = 0, threads = 0).
    #[error("invalid argument: {0}")]
    InvalidArgument(String),
    /// Too many threads, or a pool that could not be built (zero threads
    /// are an [`SimError::InvalidArgument`]).
    #[error(transparent)]
    Pool(crate::shared::pool::PoolError),
    /// The simulation would not fit in memory (the message says what fits).
    #[error("{0}")]
    Memory(String),
    /// A parameter passed validation but a distribution rejected it.
    #[error("model parameter `{field}`: {message}")]
    Parameter {
        /// Dotted path of the parameter in the study file.
        field: String,
        /// What the distribution reported.
        message: String,
    },
}

impl From<crate::shared::pool::PoolError> for SimError {
    /// Zero threads is an invalid argument of the simulators, as n = 0 is.
    fn from(e: crate::shared::pool::PoolError) -> Self {
        match e {
            crate::shared::pool::PoolError::Zero => SimError::InvalidArgument(crate::shared::pool::ZERO_THREADS.into()),
            e => SimError::Pool(e),
        }
    }
}
