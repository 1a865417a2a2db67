//! Reading tidy tables: a study's long-format CSV in, typed columns out.
//!
//! Every cell is read as text first and converted here, so an error can name
//! the exact row, line and column of the offending cell. Simulators' row
//! structs are read field by field through [`flat_rows`].

pub(crate) mod csv_text;
pub mod delimiter;
pub(crate) mod digest;
pub mod error;
pub mod factorial;
pub(crate) mod flat_rows;
pub(crate) mod frame_codec;
mod hints;
pub(crate) mod input_file;
pub mod long;
pub mod missing;
mod scan;
pub mod shown;
pub(crate) mod suggest;
pub mod table;
pub mod wide;
pub(crate) mod workbook;

pub use long::{Design, LongData, RowReader, RowSpec};
pub use missing::Missing;
pub use table::{CsvFormat, Table};
