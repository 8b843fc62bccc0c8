//! Reading a particle state's columns: CSV with a header line (as `gspm run` writes
//! `final.csv`), or whitespace-separated columns without one, as Fortran codes write them
//! (`-1.1931159296993781E+000`, also `1.0D+00` and the exponent-only `1.0-100`).
//!
//! Blank lines and lines starting with `#` are skipped. CSV cells are split at commas (no
//! quoting: a particle state holds numbers). Every row must have as many cells as the header
//! (CSV) or the first row (whitespace). Cells are parsed only when a column is used, so a file
//! may carry columns the assessment ignores.

use super::error::{AssessError, Location};
use serde::Serialize;
use std::path::Path;

/// How a file's columns are laid out.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Format {
    /// Comma-separated with a header line of column names.
    Csv,
    /// Whitespace-separated columns, no header (Fortran list or formatted output).
    Whitespace,
    /// A NumPy `.npy` array.
    Npy,
    /// A NumPy `.npz` archive of named arrays.
    Npz,
    /// An HDF5 file of named 1-D datasets (read when gspm is built with the cargo feature
    /// hdf5).
    Hdf5,
}

impl Format {
    /// The format of `path` when none is given: `.csv` files are CSV, `.npy` and `.npz` NumPy,
    /// `.h5` and `.hdf5` HDF5, any other is whitespace.
    pub fn guess(path: &Path) -> Self {
        let extension = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase());
        match extension.as_deref() {
            Some("csv") => Format::Csv,
            Some("npy") => Format::Npy,
            Some("npz") => Format::Npz,
            Some("h5" | "hdf5") => Format::Hdf5,
            _ => Format::Whitespace,
        }
    }

    /// Whether files of this format are text ([`parse`]) rather than NumPy's binary arrays.
    pub fn is_text(self) -> bool {
        matches!(self, Format::Csv | Format::Whitespace)
    }
}

/// One data line: its 1-based line number and its cells.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Line number in the file.
    pub line: usize,
    /// The cells, as text.
    pub cells: Vec<String>,
}

/// A file's columns, as text.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// The file as it was given.
    pub file: String,
    /// The header's column names (CSV only).
    pub header: Option<Vec<String>>,
    /// The header's line (CSV), or the first row's (whitespace).
    pub header_at: usize,
    /// The data lines.
    pub rows: Vec<Row>,
}

/// A column of a table: by 1-based number, or by header name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ColumnSel {
    /// 1-based column number.
    Number(usize),
    /// Header name.
    Name(String),
}

/// Parse `text` (the contents of `file`) as `format`, a text format ([`Format::is_text`]; any
/// other is split as whitespace).
pub fn parse(file: &str, text: &str, format: Format) -> Result<Table, AssessError> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(k, l)| (k + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let split = |l: &str| -> Vec<String> {
        match format {
            Format::Csv => l.split(',').map(|c| c.trim().to_string()).collect(),
            _ => l.split_whitespace().map(str::to_string).collect(),
        }
    };
    let Some((first_line, first)) = lines.next() else {
        return Err(AssessError::at(
            Location::line(file, 1),
            "the file is empty (no particle rows)",
        ));
    };
    let (header, mut rows) = match format {
        Format::Csv => (Some(header(file, first_line, split(first))?), Vec::new()),
        _ => (
            None,
            vec![Row {
                line: first_line,
                cells: split(first),
            }],
        ),
    };
    rows.extend(lines.map(|(line, l)| Row {
        line,
        cells: split(l),
    }));
    let width = header
        .as_ref()
        .map_or(rows.first().map_or(0, |r| r.cells.len()), Vec::len);
    if rows.is_empty() {
        return Err(AssessError::at(
            Location::line(file, first_line + 1),
            "no particle rows after the header",
        ));
    }
    if let Some(r) = rows.iter().find(|r| r.cells.len() != width) {
        return Err(AssessError::at(
            Location::line(file, r.line),
            format!(
                "{} cells where the {} has {width}",
                r.cells.len(),
                if header.is_some() {
                    "header"
                } else {
                    "first row"
                }
            ),
        ));
    }
    Ok(Table {
        file: file.into(),
        header,
        header_at: first_line,
        rows,
    })
}

fn header(file: &str, line: usize, names: Vec<String>) -> Result<Vec<String>, AssessError> {
    for (k, name) in names.iter().enumerate() {
        if name.is_empty() || name.parse::<f64>().is_ok() {
            return Err(AssessError::at(
                Location::cell(file, line, (k + 1).to_string()),
                format!("'{name}' is not a column name: a CSV file starts with a header line"),
            ));
        }
        if names[..k].contains(name) {
            return Err(AssessError::at(
                Location::cell(file, line, (k + 1).to_string()),
                format!("the header names '{name}' twice"),
            ));
        }
    }
    Ok(names)
}

impl Table {
    /// Number of columns.
    pub fn width(&self) -> usize {
        self.header
            .as_ref()
            .map_or_else(|| self.rows[0].cells.len(), Vec::len)
    }

    /// The 0-based index of `sel`, or why there is none (the column `field` is wanted for).
    pub fn column(&self, sel: &ColumnSel, field: &str) -> Result<usize, AssessError> {
        match sel {
            ColumnSel::Number(n) if (1..=self.width()).contains(n) => Ok(n - 1),
            ColumnSel::Number(n) => Err(AssessError::at(
                Location::cell(&self.file, self.rows[0].line, n.to_string()),
                format!(
                    "no column {n} for '{field}': the file has {} columns",
                    self.width()
                ),
            )),
            ColumnSel::Name(name) => match &self.header {
                Some(h) => h.iter().position(|c| c == name).ok_or_else(|| {
                    AssessError::at(
                        Location::cell(&self.file, self.header_line(), name.clone()),
                        format!(
                            "no column '{name}' for '{field}' (the header has {}); map one with --columns {field}=COL",
                            h.join(",")
                        ),
                    )
                }),
                None => Err(AssessError::at(
                    Location::cell(&self.file, self.rows[0].line, name.clone()),
                    format!(
                        "whitespace columns have no names: map '{field}' to a column number with --columns {field}=N"
                    ),
                )),
            },
        }
    }

    /// The line of the header (CSV), or of the first row (whitespace).
    pub fn header_line(&self) -> usize {
        self.header_at
    }

    /// How a column is named in messages: its number, and its header name if it has one.
    pub fn label(&self, col: usize) -> String {
        match &self.header {
            Some(h) => format!("{} ({})", col + 1, h[col]),
            None => (col + 1).to_string(),
        }
    }

    /// The numbers of column `col` (0-based), every one finite, or the first cell that is not.
    pub fn numbers(&self, col: usize) -> Result<Vec<f64>, AssessError> {
        self.rows
            .iter()
            .map(|r| {
                parse_number(&r.cells[col]).map_err(|why| {
                    AssessError::at(Location::cell(&self.file, r.line, self.label(col)), why)
                })
            })
            .collect()
    }
}

/// A finite number in Rust, C or Fortran notation (`1.5`, `-1.19E+000`, `1.0D+00`, `1.0-100`).
pub fn parse_number(text: &str) -> Result<f64, String> {
    let t = text.trim();
    let fortran = t.replace(['D', 'd'], "E");
    let v = fortran
        .parse::<f64>()
        .ok()
        .or_else(|| exponent_without_letter(&fortran))
        .filter(|_| {
            !t.is_empty()
                && t.chars()
                    .all(|c| c.is_ascii_digit() || "+-.eEdD".contains(c))
        })
        .ok_or_else(|| format!("'{t}' is not a number"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("'{t}' is not a finite number"))
    }
}

/// Fortran's `1.234-100`: a signed exponent written without its letter (three-digit
/// exponents in `E14.8` format).
fn exponent_without_letter(t: &str) -> Option<f64> {
    let at = t
        .char_indices()
        .skip(1)
        .find(|&(k, c)| (c == '+' || c == '-') && t[..k].ends_with(|d: char| d.is_ascii_digit()))?
        .0;
    format!("{}E{}", &t[..at], &t[at..]).parse().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fortran_and_rust_notations_parse_to_the_same_numbers() {
        assert_eq!(
            parse_number("-1.1931159296993781E+000"),
            Ok("-1.1931159296993781".parse::<f64>().unwrap())
        );
        assert_eq!(parse_number("1.5D+02"), Ok(150.0));
        assert_eq!(parse_number("2.5-100"), Ok(2.5e-100));
        assert_eq!(parse_number(" 0.25 "), Ok(0.25));
        assert_eq!(parse_number("-3e-2"), Ok(-0.03));
        for bad in [
            "NaN",
            "nan",
            "inf",
            "-infinity",
            "abc",
            "",
            "1.0.0",
            "1e999",
        ] {
            assert!(parse_number(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn csv_and_whitespace_tables_keep_their_line_numbers() {
        let t = parse("a.csv", "x,rho\n\n0.5,1\n# note\n0.7,2\n", Format::Csv).unwrap();
        assert_eq!(
            t.header.as_deref(),
            Some(&["x".to_string(), "rho".to_string()][..])
        );
        assert_eq!(t.rows.iter().map(|r| r.line).collect::<Vec<_>>(), [3, 5]);
        assert_eq!(t.numbers(1).unwrap(), [1.0, 2.0]);
        let w = parse(
            "b.dat",
            "  1  2.0E+000\n  2  3.0E+000\n",
            Format::Whitespace,
        )
        .unwrap();
        assert_eq!(w.numbers(1).unwrap(), [2.0, 3.0]);
        assert_eq!(w.column(&ColumnSel::Number(2), "x"), Ok(1));
    }

    #[test]
    fn bad_tables_name_the_line_and_column() {
        let e = parse("a.csv", "", Format::Csv).unwrap_err().to_string();
        assert!(e.contains("a.csv line 1") && e.contains("empty"), "{e}");
        let e = parse("a.csv", "x,rho\n", Format::Csv)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("a.csv line 2") && e.contains("no particle rows"),
            "{e}"
        );
        let e = parse("a.csv", "x,rho\n1,2\n3\n", Format::Csv)
            .unwrap_err()
            .to_string();
        assert!(e.contains("a.csv line 3"), "{e}");
        let t = parse("a.csv", "x,rho\n1,2\n3,x7\n", Format::Csv).unwrap();
        let e = t.numbers(1).unwrap_err().to_string();
        assert!(
            e.contains("a.csv line 3 column 2 (rho)") && e.contains("'x7'"),
            "{e}"
        );
        let e = t
            .column(&ColumnSel::Name("p".into()), "p")
            .unwrap_err()
            .to_string();
        assert!(e.contains("no column 'p'"), "{e}");
    }
}
