//! How much input an assessment reads: each file through
//! [`crate::run::bounded_read::read_bounded_text`] with the limit [`next_limit`] gives.
//!
//! An assessment holds its input's text and every cell of it as a string while it picks the
//! columns (about [`MEMORY_PER_INPUT_BYTE`] bytes of memory per byte of input), so its input is
//! admitted against the memory the machine has available, as a run's estimate is
//! ([`crate::problems::resources`]): a file is read only up to what is left of
//! `(MemAvailable - FIXED) / MEMORY_PER_INPUT_BYTE` after the files before it, and never
//! beyond [`MAX_INPUT_BYTES`].

use crate::problems::resources::FIXED;

/// The largest input file an assessment reads (256 MiB): a state of 1e6 particles written as
/// `gspm run` writes it (seven full-precision numbers a row) is about 130 MB.
pub const MAX_INPUT_BYTES: u64 = 256 << 20;

/// Bytes of memory an assessment holds per byte of its input: the peak resident set of
/// `gspm assess` over the input's size, measured at 7.5 on a run's own `final.csv` (4e5
/// rows, 36 MB), 36.5 on 4e6 rows of empty cells and 43 on 4e6 rows of one-character cells
/// (the worst case: a string per cell, each cell two bytes of input); rounded up.
pub const MEMORY_PER_INPUT_BYTE: f64 = 48.0;

/// The limit of the next input file and what the message of a larger one says of it, after
/// `read` bytes of earlier files, with `available` bytes of memory (`None`: the system does
/// not say, and only [`MAX_INPUT_BYTES`] applies).
pub fn next_limit(available: Option<f64>, read: u64) -> (u64, String) {
    let by_memory = available.map(|a| {
        let admitted = ((a - FIXED) / MEMORY_PER_INPUT_BYTE).max(0.0) as u64;
        admitted.saturating_sub(read)
    });
    match by_memory {
        Some(limit) if limit < MAX_INPUT_BYTES => (
            limit,
            format!(
                "an assessment's input here (the {:.2} GB of memory available hold \
                 {MEMORY_PER_INPUT_BYTE} bytes per byte of input; {read} bytes read before \
                 this file)",
                available.unwrap_or(0.0) / 1e9
            ),
        ),
        _ => (
            MAX_INPUT_BYTES,
            format!("an assessment's input file ({} MiB)", MAX_INPUT_BYTES >> 20),
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_file_cap_applies_where_memory_is_plentiful() {
        let (limit, what) = next_limit(Some(1e12), 0);
        assert_eq!(limit, MAX_INPUT_BYTES);
        assert!(what.contains("256 MiB"), "{what}");
        assert_eq!(next_limit(None, 1 << 40).0, MAX_INPUT_BYTES);
    }

    #[test]
    fn scarce_memory_lowers_the_limit_by_what_was_read() {
        // 4.8 GB above the process's own: 100 MB of input at 48 bytes per byte
        let available = FIXED + 4.8e9;
        let (limit, what) = next_limit(Some(available), 0);
        assert_eq!(limit, 100_000_000);
        assert!(
            what.contains("4.81 GB") && what.contains("48 bytes"),
            "{what}"
        );
        assert_eq!(next_limit(Some(available), 10_000_000).0, 90_000_000);
        assert_eq!(next_limit(Some(available), 160_000_000).0, 0);
        assert_eq!(next_limit(Some(0.0), 0).0, 0);
    }
}
