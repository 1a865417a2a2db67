//! The long-format builder of simulated rows, [`crate::data::RowReader`]:
//! one builder with the table path's checks and messages lives in
//! [`crate::data::long`]; the sweep's cohorts use it from here.

pub use crate::data::{RowReader, RowSpec};
