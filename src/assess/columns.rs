//! The fields an assessment reads and `--columns NAME=COL,...`, which says where each is.
//!
//! `COL` is a 1-based column number or a CSV header name; for a state split over several
//! files it is prefixed by the file, `FILE:COL`, where `FILE` is the file's name (its last
//! path component) or its 1-based position among the inputs. `index=COL` without a file names
//! the particle-index column of every file (the key that joins them). A field not mapped is
//! looked up by its own name in the CSV headers.

use super::error::AssessError;
use super::read::ColumnSel;
use serde::Serialize;

/// A quantity of a particle state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Field {
    /// Particle index (joins split files).
    Index,
    /// Position.
    X,
    /// Mass.
    M,
    /// Density.
    Rho,
    /// Velocity.
    V,
    /// Pressure.
    P,
    /// Specific internal energy.
    E,
    /// Smoothing length.
    H,
    /// Function value (function scene).
    F,
    /// Function derivative (function scene).
    Fx,
}

impl Field {
    /// Every field, in the order of `gspm run`'s CSV.
    pub const ALL: [Field; 10] = [
        Field::Index,
        Field::X,
        Field::M,
        Field::Rho,
        Field::V,
        Field::P,
        Field::E,
        Field::H,
        Field::F,
        Field::Fx,
    ];

    /// Its name in `--columns` and in headers.
    pub fn name(self) -> &'static str {
        match self {
            Field::Index => "index",
            Field::X => "x",
            Field::M => "m",
            Field::Rho => "rho",
            Field::V => "v",
            Field::P => "p",
            Field::E => "e",
            Field::H => "h",
            Field::F => "f",
            Field::Fx => "fx",
        }
    }

    fn parse(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|f| f.name() == name)
    }
}

/// Where one field is: in which file (`None`: the only file, or every file for `index`) and
/// which column.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ColumnRef {
    /// The file, by name or 1-based position, as written.
    pub file: Option<String>,
    /// The column.
    pub column: ColumnSel,
}

/// Parse `--columns`: `NAME=COL` pairs separated by commas. A field mapped twice is refused.
pub fn parse_mapping(text: &str) -> Result<Vec<(Field, ColumnRef)>, AssessError> {
    let bad = |why: String| AssessError::option("--columns", text, why);
    let mut out: Vec<(Field, ColumnRef)> = Vec::new();
    for part in text.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        let (name, col) = part
            .split_once('=')
            .ok_or_else(|| bad(format!("'{part}' is not NAME=COL")))?;
        let field = Field::parse(name.trim()).ok_or_else(|| {
            bad(format!(
                "'{name}' is not a field (fields: {})",
                Field::ALL.map(Field::name).join(", ")
            ))
        })?;
        if out.iter().any(|(f, _)| *f == field) {
            return Err(bad(format!(
                "duplicate column mapping: '{name}' is mapped twice"
            )));
        }
        out.push((field, column_ref(col.trim()).map_err(bad)?));
    }
    Ok(out)
}

fn column_ref(text: &str) -> Result<ColumnRef, String> {
    let (file, col) = match text.rsplit_once(':') {
        Some((file, col)) => (Some(file.to_string()), col),
        None => (None, text),
    };
    if col.is_empty() || file.as_deref() == Some("") {
        return Err(format!("'{text}' is not COL or FILE:COL"));
    }
    let column = match col.parse::<usize>() {
        Ok(0) => return Err(format!("'{text}': columns are numbered from 1")),
        Ok(n) => ColumnSel::Number(n),
        Err(_) => ColumnSel::Name(col.to_string()),
    };
    Ok(ColumnRef { file, column })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mappings_parse_with_and_without_files() {
        let m = parse_mapping("index=1, x=f_xv.dat:2,rho=rho_col,v=2:3").unwrap();
        assert_eq!(
            m[0],
            (
                Field::Index,
                ColumnRef {
                    file: None,
                    column: ColumnSel::Number(1)
                }
            )
        );
        assert_eq!(m[1].1.file.as_deref(), Some("f_xv.dat"));
        assert_eq!(m[2].1.column, ColumnSel::Name("rho_col".into()));
        assert_eq!(
            m[3].1,
            ColumnRef {
                file: Some("2".into()),
                column: ColumnSel::Number(3)
            }
        );
    }

    #[test]
    fn bad_mappings_are_refused_with_the_reason() {
        for (text, needle) in [
            ("x=1,x=2", "duplicate column mapping"),
            ("y=1", "'y' is not a field"),
            ("x", "not NAME=COL"),
            ("x=0", "numbered from 1"),
            ("x=a.dat:", "not COL or FILE:COL"),
        ] {
            let e = parse_mapping(text).unwrap_err().to_string();
            assert!(e.contains("--columns") && e.contains(needle), "{text}: {e}");
        }
    }
}
