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

/// A record's figure and reading (HEADER's first and fourth fields).
fn figure_reading(r: &csv::StringRecord) -> (&str, &str) {
    (r.get(0).unwrap_or(""), r.get(3).unwrap_or(""))
}

/// Writes `rows` as CSV (fields with commas quoted).
pub fn write(path: &Path, rows: &[Row]) -> Result<()> {
    write_keeping(path, |_, _| false, rows)
}

/// Writes `rows` after those rows already in `path` whose figure and
/// reading `keep` keeps (none without a file).
pub fn write_keeping(path: &Path, keep: impl Fn(&str, &str) -> bool, rows: &[Row]) -> Result<()> {
    write_keeping_ranked(path, keep, rows, |_, _| 0)
}

/// As [`write_keeping`], the kept rows and `rows` then ordered by the
/// `rank` of their figure and reading (stably: each keeps its place among
/// its rank's).
pub fn write_keeping_ranked(
    path: &Path,
    keep: impl Fn(&str, &str) -> bool,
    rows: &[Row],
    rank: impl Fn(&str, &str) -> usize,
) -> Result<()> {
    let mut kept = vec![];
    if path.is_file() {
        let mut r = csv::Reader::from_path(path).map_err(|e| Error::io(path, e.into()))?;
        for (k, record) in r.records().enumerate() {
            let record = record.map_err(|e| Error::Row {
                path: path.into(),
                row: k + 2,
                message: e.to_string(),
            })?;
            let (figure, reading) = figure_reading(&record);
            if keep(figure, reading) {
                kept.push(record);
            }
        }
    }
    let mut all: Vec<csv::StringRecord> = kept;
    all.extend(rows.iter().map(|r| {
        std::iter::once(r.figure.to_string())
            .chain(r.cells())
            .collect::<csv::StringRecord>()
    }));
    all.sort_by_key(|r| {
        let (figure, reading) = figure_reading(r);
        rank(figure, reading)
    });
    let io = |e: csv::Error| Error::io(path, e.into());
    let mut w = csv::Writer::from_path(path).map_err(io)?;
    w.write_record(HEADER.split(',')).map_err(io)?;
    for record in &all {
        w.write_record(record).map_err(io)?;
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

    /// The report's rows survive a document written alone; its own old
    /// rows do not.
    #[test]
    fn writing_beside_kept_rows_replaces_only_the_others() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("results.csv");
        let row = |figure, quantity: &str, ours| Row::measured(figure, quantity, ("small", "diameter"), (ours, 0.5), 3);
        write(
            &path,
            &[row("fig3", "heads, with a comma", 2.0), row("beyond-x", "old", 1.0)],
        )
        .unwrap();
        write_keeping(&path, |f, _| !f.starts_with("beyond-"), &[row("beyond-x", "new", 4.0)]).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(
            lines,
            [
                HEADER,
                "fig3,\"heads, with a comma\",small,diameter,,2.000,0.5000,3",
                "beyond-x,new,small,diameter,,4.000,0.5000,3"
            ]
        );
    }
}
