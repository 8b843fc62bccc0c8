//! A branch-free `exp` for the JWL equation of state, so the burn's per-particle loop runs in
//! SIMD lanes.
//!
//! The JWL pressure (eq. 27) takes two exponentials per particle, and the TNT slab evaluates
//! it for every particle twice a step. The C library's `exp` is a call per value; this one is
//! plain arithmetic that the compiler vectorises, and it gives the same bits on the portable and
//! the AVX2 path (no fused multiply-add, the same operations in the same order).
//!
//! Method (Cody & Waite's reduction, then a polynomial):
//!
//! ```text
//! k = roundeven(x / ln 2),   r = (x - k ln2_hi) - k ln2_lo,   |r| <= ln 2 / 2,
//! exp(x) = 2^k exp(r),       exp(r) = sum_{n=0}^{13} r^n / n!  (Horner),
//! ```
//!
//! with `ln 2 = ln2_hi + ln2_lo` split so that `k ln2_hi` is exact for `|k| < 2^11`. The
//! truncated Taylor series errs by at most `(ln 2 / 2)^14 / 14! < 4e-18` relative; rounding
//! adds a few units in the last place (the tests bound the whole error against the C
//! library's `exp`). `2^k` is built from its exponent bits. Below `x = -708` (where `2^k`
//! would leave the normal range) the result is 0, above `709.78` it is infinite, and NaN stays
//! NaN: the JWL's arguments, `-R V`, lie far inside that range.

use crate::lanes::select;

/// `ln 2` to 32 bits (fdlibm's `ln2_hi`, 6.93147180369123816490e-01), so that `k LN2_HI` is exact for the `|k| <= 1024` used here.
const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);
/// `ln 2 - LN2_HI` (fdlibm's `ln2_lo`, 1.90821492927058770002e-10).
const LN2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76);
/// Below this the result is flushed to 0 (`2^k` stays normal above it).
const FLUSH_BELOW: f64 = -708.0;
/// Above this `exp` overflows.
const OVERFLOW_ABOVE: f64 = 709.782_712_893_384;
/// `1.5 * 2^52`: adding it to an integer-valued `|k| < 2^51` puts `k` in the low mantissa bits.
const SHIFTER: f64 = 6_755_399_441_055_744.0;

/// `1 / n!` for `n = 2 ..= 13`, highest first (Horner).
const INVERSE_FACTORIALS: [f64; 12] = [
    1.0 / 6_227_020_800.0,
    1.0 / 479_001_600.0,
    1.0 / 39_916_800.0,
    1.0 / 3_628_800.0,
    1.0 / 362_880.0,
    1.0 / 40_320.0,
    1.0 / 5_040.0,
    1.0 / 720.0,
    1.0 / 120.0,
    1.0 / 24.0,
    1.0 / 6.0,
    1.0 / 2.0,
];

/// `e^x`, within a few units in the last place of the exact value (module docs).
#[inline(always)]
pub fn exp(x: f64) -> f64 {
    let inside = x.clamp(FLUSH_BELOW, OVERFLOW_ABOVE);
    let k = (inside * std::f64::consts::LOG2_E).round_ties_even();
    let r = (inside - k * LN2_HI) - k * LN2_LO;
    let mut poly = INVERSE_FACTORIALS[0];
    for c in &INVERSE_FACTORIALS[1..] {
        poly = poly * r + c;
    }
    let exp_r = (poly * r + 1.0) * r + 1.0;
    // 2^(k-1) from its biased exponent, (k - 1 + 1023) << 52, with k read from the shifted
    // mantissa; then times 2 (exact), so that k = 1024 near the top does not overflow early
    let k_bits = (k + SHIFTER).to_bits().wrapping_sub(SHIFTER.to_bits());
    let half_two_k = f64::from_bits(k_bits.wrapping_add(1022) << 52);
    let value = exp_r * half_two_k * 2.0;
    let value = select(x < FLUSH_BELOW, 0.0, value);
    let value = select(x > OVERFLOW_ABOVE, f64::INFINITY, value);
    select(x.is_nan(), x, value)
}

#[cfg(test)]
mod tests {
    use super::exp;

    /// Relative error against the C library's `exp` (an independent implementation).
    fn relative_error(x: f64) -> f64 {
        let (ours, libm) = (exp(x), x.exp());
        ((ours - libm) / libm).abs()
    }

    #[test]
    fn agrees_with_the_c_library_to_a_few_ulp_over_the_jwl_range_and_beyond() {
        // the JWL's -R V for V from 0.1 to 100 and R from 0.95 to 4.15, then the whole range
        let mut worst: f64 = 0.0;
        for k in 0..=200_000 {
            let x = -420.0 + 420.0 * k as f64 / 200_000.0;
            worst = worst.max(relative_error(x));
        }
        for k in 0..=20_000 {
            let x = -700.0 + 1400.0 * k as f64 / 20_000.0;
            worst = worst.max(relative_error(x));
        }
        // a few units of f64::EPSILON = 2.2e-16
        assert!(worst < 4.0 * f64::EPSILON, "worst relative error {worst:e}");
    }

    #[test]
    fn the_split_of_ln2_is_fdlibms() {
        assert_eq!(super::LN2_HI, 6.931_471_803_691_238e-1);
        assert_eq!(super::LN2_LO, 1.908_214_929_270_587_7e-10);
        let sum = super::LN2_HI + super::LN2_LO;
        assert_eq!(sum, std::f64::consts::LN_2);
        // k LN2_HI exact for |k| <= 1024: the low 21 bits of its mantissa are zero
        assert_eq!(super::LN2_HI.to_bits() & ((1 << 21) - 1), 0);
    }

    #[test]
    fn exact_where_the_answer_is_exact() {
        assert_eq!(exp(0.0), 1.0);
        assert_eq!(exp(-0.0), 1.0);
        assert_eq!(exp(f64::NEG_INFINITY), 0.0);
        assert_eq!(exp(-1000.0), 0.0);
        assert_eq!(exp(f64::INFINITY), f64::INFINITY);
        assert_eq!(exp(710.0), f64::INFINITY);
        assert!(exp(f64::NAN).is_nan());
        // the top of the range stays finite (2^k is formed as 2^(k-1) * 2)
        assert!(exp(709.7).is_finite() && relative_error(709.7) < 4.0 * f64::EPSILON);
        // integer powers of two: k ln 2 reduces to r = 0 up to ln2_lo's rounding
        assert!((exp(10.0 * std::f64::consts::LN_2) - 1024.0).abs() <= 1024.0 * f64::EPSILON);
    }

    #[test]
    fn monotone_across_the_reduction_boundaries() {
        // at x = (k + 1/2) ln 2 the reduction switches k: no step backwards there
        for k in -60..60 {
            let x0 = (k as f64 + 0.5) * std::f64::consts::LN_2;
            let (mut x, mut last) = (x0 - 1e-12, 0.0);
            for _ in 0..100 {
                let y = exp(x);
                assert!(y >= last, "exp not monotone at {x}");
                last = y;
                x += 2e-14;
            }
        }
    }
}
