//! Text written into CSV files by hand (not through polars): one cell, quoted
//! as RFC 4180 asks.

/// A CSV cell for text written by hand, quoted when it holds a comma, quote
/// or line break (RFC 4180).
pub fn csv_cell(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}
