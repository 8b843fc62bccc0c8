//! The arithmetic peak of one core, measured: the ceiling the rates' throughput is read
//! against.
//!
//! A model of the core (pipes, their width, a clock) is a guess on a VM, whose core and clock
//! it does not show: the model this replaced assumed 8 flops a cycle at the nominal clock,
//! and the rates measured above it (132 %) on a core with four FP pipes. So the peak is
//! measured instead, at the rates' own SIMD width (4-lane AVX where they take their AVX2
//! path, 2-lane SSE2 on the portable one) and without fused multiply-adds (the build never fuses,
//! so neither do the rates): [`CHAINS`] independent chains of vector adds and as many of
//! multiplies, enough in flight to hide their latency on two pipes of each kind, and the
//! same for divisions. The fastest of [`REPEATS`] timings is the peak.

use std::hint::black_box;
use std::time::Instant;

/// Independent chains of each kind: 7 of adds and 7 of multiplies with their two operands
/// fill the 16 vector registers, enough in flight for a 3-cycle latency on two pipes of each
/// kind (8 chains spill and measured half the rate on a Zen 4 core).
const CHAINS: usize = 7;
/// Rounds of the add-multiply kernel per timing (each `2 CHAINS` vector operations).
const FLOP_ROUNDS: u64 = 4_000_000;
/// Rounds of the division kernel per timing (each `CHAINS` vector divisions).
const DIVISION_ROUNDS: u64 = 1_000_000;
/// Timings of each kernel; the fastest is the peak.
const REPEATS: usize = 9;

/// One core's measured peak.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// Unfused double-precision adds and multiplies per second, as many of each.
    pub flops_per_second: f64,
    /// Double-precision divisions per second.
    pub divisions_per_second: f64,
    /// Doubles per vector of the kernels that measured it (the rates' SIMD width).
    pub lanes: usize,
}

impl Peak {
    /// Measure it on the calling thread (about a tenth of a second).
    pub fn measure() -> Self {
        let k = Kernels::of_this_path();
        let lanes = (CHAINS * k.lanes) as f64;
        let add_multiply = k.add_multiply;
        let divide = k.divide;
        Self {
            flops_per_second: 2.0 * lanes * FLOP_ROUNDS as f64
                / fastest(|| add_multiply(FLOP_ROUNDS)),
            divisions_per_second: lanes * DIVISION_ROUNDS as f64
                / fastest(|| divide(DIVISION_ROUNDS)),
            lanes: k.lanes,
        }
    }

    /// Pairs per second of a pair costing `flops` flops and `divisions` divisions, at the
    /// peak: the slower of the two kinds of work.
    pub fn pairs_per_second(&self, flops: f64, divisions: f64) -> f64 {
        let seconds = (flops / self.flops_per_second).max(divisions / self.divisions_per_second);
        1.0 / seconds
    }
}

/// The fastest of [`REPEATS`] timings of `kernel`, seconds.
fn fastest(kernel: impl Fn() -> f64) -> f64 {
    (0..REPEATS)
        .map(|_| {
            let start = Instant::now();
            black_box(kernel());
            start.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

/// The kernels of the SIMD path the rates take: `rounds` rounds of an add on each of
/// [`CHAINS`] vectors and a multiply on as many others, or of `x = a / x` on each; each
/// returns the sum of every lane (what keeps the chains alive).
struct Kernels {
    add_multiply: fn(u64) -> f64,
    divide: fn(u64) -> f64,
    /// Doubles per vector.
    lanes: usize,
}

impl Kernels {
    fn of_this_path() -> Self {
        #[cfg(target_arch = "x86_64")]
        {
            if crate::parallel::wide_simd() {
                // SAFETY: the processor has AVX2, so AVX (checked by `wide_simd`).
                return Self {
                    add_multiply: |r| unsafe { x86::add_multiply_avx(r) },
                    divide: |r| unsafe { x86::divide_avx(r) },
                    lanes: 4,
                };
            }
            // SAFETY: SSE2 is part of every x86_64 processor.
            Self {
                add_multiply: |r| unsafe { x86::add_multiply_sse2(r) },
                divide: |r| unsafe { x86::divide_sse2(r) },
                lanes: 2,
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        Self {
            add_multiply: scalar::add_multiply,
            divide: scalar::divide,
            lanes: 1,
        }
    }
}

/// The chains' operands: they stay near 1 (no overflow, no subnormals), and the compiler
/// sees none of them (so no two chains fold into one, nothing is computed ahead).
fn operands() -> (f64, f64, [f64; CHAINS]) {
    let starts = std::array::from_fn(|k| 1.0 + k as f64 * 1e-3);
    black_box((1e-9, 1.0 - 1e-9, starts))
}

#[cfg(target_arch = "x86_64")]
mod x86 {
    use super::{CHAINS, operands};
    use std::arch::x86_64::*;

    /// The two kernels for one vector type (the compiler keeps each chain in a register).
    macro_rules! kernels {
        ($feature:literal, $lanes:literal, $v:ty, $set1:ident, $add:ident, $mul:ident, $div:ident,
         $add_multiply:ident, $divide:ident) => {
            /// # Safety
            /// The processor must have the target feature.
            #[target_feature(enable = $feature)]
            pub(super) unsafe fn $add_multiply(rounds: u64) -> f64 {
                let (add, mul, starts) = operands();
                let (a, m) = ($set1(add), $set1(mul));
                let mut sums: [$v; CHAINS] = std::array::from_fn(|k| $set1(starts[k]));
                let mut products = sums;
                for _ in 0..rounds {
                    for k in 0..CHAINS {
                        sums[k] = $add(sums[k], a);
                        products[k] = $mul(products[k], m);
                    }
                }
                lanes_total::<$lanes, $v>(&sums) + lanes_total::<$lanes, $v>(&products)
            }

            /// # Safety
            /// The processor must have the target feature.
            #[target_feature(enable = $feature)]
            pub(super) unsafe fn $divide(rounds: u64) -> f64 {
                let (add, _, starts) = operands();
                let a = $set1(1.0 + add);
                let mut x: [$v; CHAINS] = std::array::from_fn(|k| $set1(starts[k]));
                for _ in 0..rounds {
                    for v in x.iter_mut() {
                        *v = $div(a, *v);
                    }
                }
                lanes_total::<$lanes, $v>(&x)
            }
        };
    }

    /// The sum of every lane of `vectors`.
    fn lanes_total<const L: usize, V: Copy>(vectors: &[V; CHAINS]) -> f64 {
        assert_eq!(std::mem::size_of::<V>(), L * 8);
        vectors
            .iter()
            // SAFETY: a vector of `L` doubles has the layout of `[f64; L]` (checked above).
            .map(|v| {
                unsafe { std::mem::transmute_copy::<V, [f64; L]>(v) }
                    .iter()
                    .sum::<f64>()
            })
            .sum()
    }

    kernels!(
        "avx",
        4,
        __m256d,
        _mm256_set1_pd,
        _mm256_add_pd,
        _mm256_mul_pd,
        _mm256_div_pd,
        add_multiply_avx,
        divide_avx
    );
    kernels!(
        "sse2",
        2,
        __m128d,
        _mm_set1_pd,
        _mm_add_pd,
        _mm_mul_pd,
        _mm_div_pd,
        add_multiply_sse2,
        divide_sse2
    );
}

#[cfg(not(target_arch = "x86_64"))]
mod scalar {
    use super::{CHAINS, operands};

    pub(super) fn add_multiply(rounds: u64) -> f64 {
        let (add, mul, mut sums) = operands();
        let mut products = sums;
        for _ in 0..rounds {
            for k in 0..CHAINS {
                sums[k] += add;
                products[k] *= mul;
            }
        }
        sums.iter().sum::<f64>() + products.iter().sum::<f64>()
    }

    pub(super) fn divide(rounds: u64) -> f64 {
        let (add, _, mut x) = operands();
        let a = 1.0 + add;
        for _ in 0..rounds {
            for v in x.iter_mut() {
                *v = a / *v;
            }
        }
        x.iter().sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_kernels_compute_what_they_count() {
        // after n rounds a sum chain holds x0 + n 1e-9 and a product chain x0 (1 - 1e-9)^n,
        // in every lane
        let k = Kernels::of_this_path();
        let lanes = k.lanes as f64;
        let x0: Vec<f64> = (0..CHAINS).map(|i| 1.0 + i as f64 * 1e-3).collect();
        let n = 1000;
        let expected: f64 = x0
            .iter()
            .map(|x| lanes * (x + n as f64 * 1e-9 + x * (1.0 - 1e-9f64).powi(n as i32)))
            .sum();
        assert!(((k.add_multiply)(n) - expected).abs() < 1e-9);
        // an even number of x = a / x returns x (to round-off), an odd one a / x
        let even: f64 = x0.iter().map(|x| lanes * x).sum();
        assert!(((k.divide)(10) - even).abs() < 1e-9);
        let odd: f64 = x0.iter().map(|x| lanes * (1.0 + 1e-9) / x).sum();
        assert!(((k.divide)(11) - odd).abs() < 1e-9);
    }

    #[test]
    fn the_slower_kind_of_work_sets_the_pair_rate() {
        let peak = Peak {
            flops_per_second: 32e9,
            divisions_per_second: 2e9,
            lanes: 4,
        };
        // 85 flops: 2.66 ns; 1 division: 0.5 ns
        assert!((peak.pairs_per_second(85.0, 1.0) - 32e9 / 85.0).abs() < 1.0);
        // 220 flops: 6.9 ns; 16 divisions: 8 ns
        assert!((peak.pairs_per_second(220.0, 16.0) - 2e9 / 16.0).abs() < 1.0);
    }

    #[test]
    fn a_measured_peak_is_positive_and_finite() {
        let peak = Peak::measure();
        for rate in [peak.flops_per_second, peak.divisions_per_second] {
            assert!(rate.is_finite() && rate > 0.0, "{peak:?}");
        }
    }
}
