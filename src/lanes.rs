//! Branch-free helpers for the lane loops of the hot path.
//!
//! A loop over pairs runs in SIMD lanes only if its body has no data-dependent branch, and on
//! this project's reference machine (AMD Zen 1) it runs fast only if the compiler also emits
//! no masked loads or stores (`vmaskmovpd`, microcoded there): an `if` inside a lane loop,
//! even one that selects between two values, may be turned into a branch and then into masked
//! memory operations. These helpers select with bitwise operations on the values' bits, which
//! the compiler keeps as a blend. They give exactly the values of the `if` they replace.

/// A pair's term where the pair is in the support (`near`), else `+0.0`.
///
/// Every sum adds its terms as `sum += in_support(near, term)`. Off the support this leaves
/// the sum unchanged bit for bit: a sum that starts at `+0.0` or above is never `-0.0` (in
/// round-to-nearest `x + y` is `-0.0` only when both are), and `x + 0.0 = x` for every other
/// `x`, NaN included. Selecting the term rather than the sum keeps the vector loop to plain
/// loads, a blend and a store: the form `sum = if near { sum + term } else { sum }` compiles to
/// masked loads and stores (`vmaskmovpd`), which are microcoded and several times slower on
/// AMD's Zen cores.
///
/// The selection is a bitwise AND with an all-ones or all-zeros mask rather than an `if`,
/// which the compiler may turn back into a branch and then into masked loads.
#[inline(always)]
pub fn in_support(near: bool, term: f64) -> f64 {
    f64::from_bits(term.to_bits() & (near as u64).wrapping_neg())
}

/// `a` if `cond`, else `b`, bit for bit (NaN payloads and signed zeros included), as a
/// bitwise blend.
#[inline(always)]
pub fn select(cond: bool, a: f64, b: f64) -> f64 {
    let mask = (cond as u64).wrapping_neg();
    f64::from_bits((a.to_bits() & mask) | (b.to_bits() & !mask))
}

#[cfg(test)]
mod tests {
    use super::{in_support, select};

    #[test]
    fn in_support_selects_the_term_or_positive_zero() {
        for term in [
            1.5,
            -2.0,
            0.0,
            -0.0,
            f64::NAN,
            f64::INFINITY,
            f64::MIN_POSITIVE,
        ] {
            assert_eq!(
                in_support(true, term).to_bits(),
                term.to_bits(),
                "{term} kept"
            );
            assert_eq!(
                in_support(false, term).to_bits(),
                0.0f64.to_bits(),
                "{term} dropped"
            );
        }
    }

    #[test]
    fn adding_a_dropped_term_leaves_a_sum_bit_for_bit() {
        // every value a sum from +0 can hold (never -0), NaN included
        for sum in [0.0, 3.25, -7.0, 1e-300, f64::NAN, f64::NEG_INFINITY] {
            let kept = sum + in_support(false, f64::NAN);
            assert_eq!(kept.to_bits(), sum.to_bits(), "{sum}");
            assert_eq!(
                (sum - in_support(false, 1.0)).to_bits(),
                sum.to_bits(),
                "{sum}"
            );
        }
    }

    #[test]
    fn select_is_the_if_it_replaces() {
        let values = [1.5, -2.0, 0.0, -0.0, f64::NAN, f64::NEG_INFINITY];
        for a in values {
            for b in values {
                assert_eq!(select(true, a, b).to_bits(), a.to_bits(), "{a} {b}");
                assert_eq!(select(false, a, b).to_bits(), b.to_bits(), "{a} {b}");
            }
        }
    }
}
