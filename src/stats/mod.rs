//! Statistical kernels: pure functions over slices that return one result
//! struct per test. No tables, no I/O, no printing: this is the layer other
//! code (the analysis plan, the power simulations) builds on, and the layer
//! the reference tests in `tests/` pin against R and SciPy.
//!
//! Every function validates its input and returns [`StatsError`] rather than
//! panicking or producing NaN silently.

mod common;
pub use common::*;

pub mod anova;
pub mod apa;
pub mod cluster;
pub mod contingency;
pub mod correlation;
pub mod descriptive;
pub mod distributions;
pub mod factorial;
pub mod games_howell;
pub mod icc;
pub mod nonparametric;
pub mod normality;
pub mod omega;
pub mod pairwise;
pub mod proportion;
pub(crate) mod ranks;
pub mod regression;
pub mod reliability;
pub mod rm_anova;
pub mod rm_corr;
pub mod studentized_range;
pub mod survival;
pub mod ttest;
pub mod tukey;
pub mod variance;
