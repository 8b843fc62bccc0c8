//! The accuracy levels as metric keys. The cost at a level and the ranking of the variants by
//! it are [`crate::evaluation::ranking`]'s.

/// A level as a metric key: `1e-2`, `5e-3`, `2.5e-3`.
pub fn level_key(level: f64) -> String {
    let exp = level.log10().floor() as i32;
    let mant = level / 10f64.powi(exp);
    let mant = (mant * 1000.0).round() / 1000.0;
    if (mant - mant.round()).abs() < 1e-9 {
        format!("{}e{exp}", mant.round() as i64)
    } else {
        format!("{mant}e{exp}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn level_keys_are_short() {
        assert_eq!(level_key(1e-2), "1e-2");
        assert_eq!(level_key(5e-3), "5e-3");
        assert_eq!(level_key(2.5e-3), "2.5e-3");
        assert_eq!(level_key(0.03), "3e-2");
    }
}
