//! Numbers as messages and CSV files print them: the shortest text that reads back as the same
//! `f64`. Rust's `{}` never uses an exponent, so `1e300` would print as 301 digits; `{:e}`
//! always does. Both give the fewest significant digits that round-trip.

/// The shorter of the plain (`{}`) and the exponent (`{:e}`) form of `v`, the plain one on a
/// tie: `0.2`, `401`, `1e300`, `1e-300`.
pub fn shortest(v: f64) -> String {
    let plain = format!("{v}");
    let exp = format!("{v:e}");
    if exp.len() < plain.len() { exp } else { plain }
}

/// `v` for a CSV cell: the plain form, unless it is longer than [`CSV_PLAIN_MAX`] characters
/// (only magnitudes far outside a scene's, such as `1e300`), then the exponent form. Ordinary
/// values keep the plain form the files have always had.
pub fn csv(v: f64) -> String {
    let plain = format!("{v}");
    if plain.len() > CSV_PLAIN_MAX {
        format!("{v:e}")
    } else {
        plain
    }
}

/// The longest plain form a CSV cell keeps (a full 17-digit mantissa with sign, point and
/// up to seven leading zeros).
pub const CSV_PLAIN_MAX: usize = 26;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shortest_form_reads_back_as_the_same_number() {
        assert_eq!(shortest(1e300), "1e300");
        assert_eq!(shortest(1e-300), "1e-300");
        assert_eq!(shortest(0.2), "0.2");
        assert_eq!(shortest(401.0), "401");
        assert_eq!(shortest(0.005), "5e-3");
        for v in [
            1e300,
            1e-300,
            0.1 + 0.2,
            -3.5e-7,
            123456789.0,
            f64::MIN_POSITIVE,
        ] {
            assert_eq!(shortest(v).parse::<f64>().unwrap(), v);
            assert_eq!(csv(v).parse::<f64>().unwrap(), v);
        }
    }

    #[test]
    fn csv_cells_keep_the_plain_form_of_ordinary_values() {
        assert_eq!(csv(0.0001875), "0.0001875");
        assert_eq!(csv(-1.193115929699378), "-1.193115929699378");
        assert_eq!(csv(1e300), "1e300");
        assert!(csv(1e-300).len() < 10);
    }
}
