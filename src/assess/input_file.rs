//! One input file of an assessment read into its [`Table`], whatever its format: the text
//! formats through [`read_bounded_text`] and [`read::parse`], NumPy's through
//! [`read_bounded`] and [`numpy`]; every read capped by the limit
//! [`super::input_limit::next_limit`] gives.

use super::error::AssessError;
use super::numpy;
use super::read::{self, Format, Table};
use crate::run::bounded_read::{read_bounded, read_bounded_text};
use std::path::Path;

/// A file read: its table, its bytes as stored (for the checksum), and the bytes it counts
/// against the assessment's input limit (an `.npz` archive's unpacked arrays).
pub struct InputFile {
    /// The columns.
    pub table: Table,
    /// The file's bytes.
    pub bytes: Vec<u8>,
    /// Bytes counted against the limit.
    pub counted: u64,
}

/// Read `path` (named `name` in messages) as `format`, within `limit` bytes (`what` says
/// whose limit).
pub fn read_input(
    path: &Path,
    name: &str,
    format: Format,
    limit: u64,
    what: &str,
) -> Result<InputFile, AssessError> {
    match format {
        Format::Csv | Format::Whitespace => {
            let text = read_bounded_text(path, limit, what)?;
            let table = read::parse(name, &text, format)?;
            let bytes = text.into_bytes();
            let counted = bytes.len() as u64;
            Ok(InputFile {
                table,
                bytes,
                counted,
            })
        }
        Format::Npy => {
            let bytes = read_bounded(path, limit, what)?;
            let table = numpy::npy_table(name, &bytes)?;
            let counted = bytes.len() as u64;
            Ok(InputFile {
                table,
                bytes,
                counted,
            })
        }
        Format::Npz => {
            let bytes = read_bounded(path, limit, what)?;
            let (table, unpacked) = numpy::npz_table(name, &bytes, limit, what)?;
            let counted = unpacked.max(bytes.len() as u64);
            Ok(InputFile {
                table,
                bytes,
                counted,
            })
        }
    }
}
