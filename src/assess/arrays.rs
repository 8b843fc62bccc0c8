//! A state given as named arrays in memory instead of a file (the Python package's
//! `gspm.assess`): the arrays become the [`Table`] an `.npz` archive of the same arrays gives
//! ([`super::numpy`]: each value the cell Rust writes for it, which parses back to the same
//! number), so everything after reading (`--columns`-free field lookup by name, the checks, the
//! measurements) is the file path's code, and a state measures bit for bit as the same values
//! written to a file do.

use super::error::AssessError;
use super::input_file::InputFile;
use super::numpy::{cell, columns_table};

/// Named 1-D arrays of one length: a state's fields (`x`, `rho`, `v`, `p`, `e`, `m`, `h`; `f`,
/// `fx` for the function scene), named `name` in messages and in the `source` block.
#[derive(Debug, Clone, PartialEq)]
pub struct StateArrays {
    /// What messages and `summary.json`'s `source` call the state.
    pub name: String,
    /// `(field name, values)`, in any order.
    pub columns: Vec<(String, Vec<f64>)>,
}

/// The `format` the `source` block gives a state in memory.
pub const ARRAYS_FORMAT: &str = "arrays";

impl StateArrays {
    /// The arrays as an input: their table, and as the bytes its checksum is of, each column's
    /// name, a NUL, then its values as little-endian `f64`, in the columns' order.
    pub fn input(&self) -> Result<InputFile, AssessError> {
        let cells = self
            .columns
            .iter()
            .map(|(name, values)| (name.clone(), values.iter().map(|&v| cell(v)).collect()))
            .collect();
        let table = columns_table(&self.name, cells)?;
        let mut bytes = Vec::new();
        for (name, values) in &self.columns {
            bytes.extend_from_slice(name.as_bytes());
            bytes.push(0);
            values
                .iter()
                .for_each(|v| bytes.extend_from_slice(&v.to_le_bytes()));
        }
        let counted = bytes.len() as u64;
        Ok(InputFile {
            table,
            bytes,
            counted,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn arrays(columns: &[(&str, &[f64])]) -> StateArrays {
        StateArrays {
            name: "arrays".into(),
            columns: columns
                .iter()
                .map(|(n, v)| (n.to_string(), v.to_vec()))
                .collect(),
        }
    }

    #[test]
    fn every_value_reads_back_to_its_bits() {
        let values = [0.1, -1.0 / 3.0, 1e-300, f64::MIN_POSITIVE, 123456.789e10];
        let input = arrays(&[("x", &values)]).input().unwrap();
        for (row, v) in input.table.rows.iter().zip(values) {
            assert_eq!(row.cells[0].parse::<f64>().unwrap().to_bits(), v.to_bits());
        }
        assert_eq!(input.table.header, Some(vec!["x".to_string()]));
    }

    #[test]
    fn unequal_lengths_are_refused_naming_the_array() {
        let Err(e) = arrays(&[("x", &[1.0, 2.0]), ("rho", &[1.0])]).input() else {
            panic!("arrays of unequal length were read");
        };
        let e = e.to_string();
        assert!(e.contains("'rho'") && e.contains("unequal length"), "{e}");
    }

    #[test]
    fn the_checksum_covers_names_and_values() {
        let a = arrays(&[("x", &[1.0])]).input().unwrap().bytes;
        let b = arrays(&[("y", &[1.0])]).input().unwrap().bytes;
        let c = arrays(&[("x", &[2.0])]).input().unwrap().bytes;
        assert!(a != b && a != c);
    }
}
