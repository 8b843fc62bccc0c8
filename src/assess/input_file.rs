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
        Format::Npz | Format::Hdf5 => {
            let bytes = read_bounded(path, limit, what)?;
            let (table, unpacked) = match format {
                Format::Npz => numpy::npz_table(name, &bytes, limit, what)?,
                _ => hdf5_table(name, &bytes, limit, what)?,
            };
            let counted = unpacked.max(bytes.len() as u64);
            Ok(InputFile {
                table,
                bytes,
                counted,
            })
        }
    }
}

#[cfg(feature = "hdf5")]
use super::hdf5::hdf5_table;

/// Without the `hdf5` feature an HDF5 file is refused, saying how to read it.
#[cfg(not(feature = "hdf5"))]
fn hdf5_table(name: &str, _: &[u8], _: u64, _: &str) -> Result<(Table, u64), AssessError> {
    Err(AssessError::at(
        super::error::Location::file(name),
        "HDF5 input needs gspm built with the cargo feature hdf5 (cargo build --release \
         --features hdf5; pure Rust, no HDF5 C library), or export the arrays with \
         numpy.savez and assess the .npz",
    ))
}
