//! Settings of the code as the studies' set-up prose writes them, formatted from the values
//! the runs use, so a changed setting changes the sentence.

use crate::methods::ArtificialViscosity;

/// Monaghan's viscosity coefficients as the runs use them (the default
/// [`ArtificialViscosity`]): `alpha = beta = 1`, or both when they differ.
pub fn viscosity_coefficients() -> String {
    let v = ArtificialViscosity::default();
    if v.alpha == v.beta {
        format!("alpha = beta = {}", v.alpha)
    } else {
        format!("alpha = {}, beta = {}", v.alpha, v.beta)
    }
}

/// `v` as a fraction `n/d` with the smallest denominator up to 12 that gives it exactly
/// (`-1/2`, `1/6`), else as a decimal.
pub fn fraction(v: f64) -> String {
    (1..=12u32)
        .find_map(|d| {
            let n = v * f64::from(d);
            ((n - n.round()).abs() <= 1e-9 * n.abs().max(1.0)).then(|| match d {
                1 => format!("{}", n.round()),
                _ => format!("{}/{d}", n.round()),
            })
        })
        .unwrap_or_else(|| format!("{v}"))
}

/// `v` to one significant digit, as an estimate ("about 10", "about 0.5").
pub fn about(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let scale = 10f64.powi(v.abs().log10().floor() as i32);
    let rounded = (v / scale).round() * scale;
    // the digit again, now that rounding may have carried into the next decade
    let scale = 10f64.powi(rounded.abs().log10().floor() as i32);
    let digits = (-scale.log10()).max(0.0) as usize;
    format!("{rounded:.digits$}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_viscosity_coefficients_are_the_defaults() {
        // the book's values, typed here independently of the default
        assert_eq!(viscosity_coefficients(), "alpha = beta = 1");
    }

    #[test]
    fn estimates_keep_one_significant_digit() {
        assert_eq!(about(9.6), "10");
        assert_eq!(about(1234.0), "1000");
        assert_eq!(about(0.46), "0.5");
        assert_eq!(about(0.0731), "0.07");
        assert_eq!(about(-2.4), "-2");
    }

    #[test]
    fn fractions_are_written_in_lowest_terms() {
        assert_eq!(fraction(-0.5), "-1/2");
        assert_eq!(fraction(0.5 - 1.0 / 3.0), "1/6");
        assert_eq!(fraction(2.0), "2");
        assert_eq!(fraction(0.3), "3/10");
        assert_eq!(
            fraction(std::f64::consts::PI),
            format!("{}", std::f64::consts::PI)
        );
    }
}
