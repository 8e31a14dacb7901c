//! The compared numbers of the report, one row each: written to
//! `results.csv` and drawn as the report's tables from the same rows, so the
//! two cannot disagree.

use crate::error::{Error, Result};
use std::fmt::Write as _;
use std::path::Path;

/// One compared number.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The paper's figure (or section) it belongs to, e.g. `fig5`.
    pub figure: &'static str,
    pub quantity: String,
    /// `small`, `medium`, `large`, or empty where a row pools sizes.
    pub size: String,
    /// `diameter`, `radius`, or empty.
    pub reading: String,
    /// The paper's number, where it gives one.
    pub paper: Option<f64>,
    pub ours: f64,
    /// Standard deviation over samples (or the standard error of a fitted
    /// number); NaN where there is none.
    pub spread: f64,
    pub samples: usize,
}

pub const HEADER: &str = "figure,quantity,size,reading,paper,ours,spread,samples";

/// Four significant digits, the same in the table and in the file.
pub fn number(x: f64) -> String {
    if !x.is_finite() {
        return String::new();
    }
    if x == 0.0 {
        return "0".into();
    }
    let digits = (3 - x.abs().log10().floor() as i32).max(0) as usize;
    if x.abs() >= 1e6 || x.abs() < 1e-3 {
        format!("{x:.3e}")
    } else {
        format!("{x:.digits$}")
    }
}

impl Row {
    /// A number measured here (the paper gives none): `v` its mean and
    /// spread over `samples`.
    pub fn measured(
        figure: &'static str,
        quantity: impl Into<String>,
        (size, reading): (&str, &str),
        v: (f64, f64),
        samples: usize,
    ) -> Row {
        Row {
            figure,
            quantity: quantity.into(),
            size: size.into(),
            reading: reading.into(),
            paper: None,
            ours: v.0,
            spread: v.1,
            samples,
        }
    }

    fn cells(&self) -> [String; 7] {
        [
            self.quantity.clone(),
            self.size.clone(),
            self.reading.clone(),
            self.paper.map(number).unwrap_or_default(),
            number(self.ours),
            number(self.spread),
            self.samples.to_string(),
        ]
    }

    /// The row as the report's tables show it.
    pub fn markdown(&self) -> String {
        format!("| {} |", self.cells().join(" | "))
    }
}

/// A markdown table of `rows`.
pub fn table(rows: &[Row]) -> String {
    let mut s = String::from(
        "| quantity | size | reading | paper | ours | spread | samples |\n|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        writeln!(s, "{}", r.markdown()).unwrap();
    }
    s
}

/// Writes `rows` as CSV (fields with commas quoted).
pub fn write(path: &Path, rows: &[Row]) -> Result<()> {
    let io = |e: csv::Error| Error::io(path, e.into());
    let mut w = csv::Writer::from_path(path).map_err(io)?;
    w.write_record(HEADER.split(',')).map_err(io)?;
    for r in rows {
        let c = r.cells();
        w.write_record(std::iter::once(r.figure.to_string()).chain(c))
            .map_err(io)?;
    }
    w.flush().map_err(|e| Error::io(path, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_keep_four_significant_digits() {
        assert_eq!(number(17.6), "17.60");
        assert_eq!(number(0.06213), "0.06213");
        assert_eq!(number(1234.4), "1234");
        assert_eq!(number(-2.5), "-2.500");
        assert_eq!(number(f64::NAN), "");
        assert_eq!(number(2.0e-5), "2.000e-5");
    }
}
