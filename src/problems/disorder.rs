//! Seeded random disorder of a 1D particle layout, for the stability study.
//!
//! Each particle `i` moves by `delta s_i u_i`, where `s_i` is the smaller of its two initial
//! gaps (the one gap at an end), `u_i` is uniform in `[-1/2, 1/2)` from a SplitMix64 stream
//! seeded by `seed`, and `delta` in `[0, 1)` is the disorder fraction. Two neighbours move
//! together by less than `delta` times the gap between them, so the left-to-right order is kept
//! for every `delta < 1`.
//!
//! **Masses are kept**, so the densities follow the layout: the initial density becomes
//! `rho_i V_i / V_i'` with `V_i = (x_{i+1} - x_{i-1}) / 2` the particle's share of the line before
//! and `V_i'` after the jitter (the one-sided gap at an end), for every density form alike (a
//! summation density recomputes the same thing with the kernel's smoothing). Velocity and
//! specific internal energy are kept, so the pressure `(gamma - 1) rho e` carries the same
//! relative noise as the density. `delta = 0` returns the layout unchanged. The random numbers
//! depend only on the seed and the particle index: the result is the same on every machine and
//! for every thread count.

use crate::particles::Particles;

/// The range `[lo, hi)` of each particle's random offset `u_i`, in units of its smaller gap.
pub const OFFSET_RANGE: (f64, f64) = (-0.5, 0.5);

/// Disorder fractions lie in `[0, MAX_FRACTION)`: below it two neighbours, each moving by less
/// than half the gap between them, keep their order.
pub const MAX_FRACTION: f64 = 1.0;

/// SplitMix64 (Steele, Lea & Flood 2014): a tiny, well-mixed, portable generator.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator seeded with `seed`.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)` (53 random bits).
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// Why a layout cannot be disordered.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DisorderError {
    /// The fraction is not in `[0, 1)`.
    #[error("disorder fraction {0} is not in [0, 1) (1 would let neighbours meet)")]
    Fraction(f64),
    /// The positions are not strictly increasing (or fewer than two particles).
    #[error("the layout must have at least two particles in strictly increasing order")]
    Layout,
}

/// Each particle's share of the line: half the distance between its neighbours, or the one gap
/// at an end.
pub fn line_shares(x: &[f64]) -> Vec<f64> {
    let n = x.len();
    (0..n)
        .map(|i| match (i, i + 1 == n) {
            (0, _) => x[1] - x[0],
            (_, true) => x[n - 1] - x[n - 2],
            _ => 0.5 * (x[i + 1] - x[i - 1]),
        })
        .collect()
}

/// `initial` with positions jittered by `fraction` of the local spacing (see the module
/// documentation); masses, velocities and specific energies kept, densities rescaled by the
/// change of each particle's share of the line.
pub fn jitter(initial: &Particles, fraction: f64, seed: u64) -> Result<Particles, DisorderError> {
    if !(0.0..MAX_FRACTION).contains(&fraction) {
        return Err(DisorderError::Fraction(fraction));
    }
    let n = initial.len();
    if n < 2
        || initial
            .x
            .windows(2)
            .any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
    {
        return Err(DisorderError::Layout);
    }
    let mut out = initial.clone();
    if fraction == 0.0 {
        return Ok(out);
    }
    let x = &initial.x;
    let mut rng = SplitMix64::new(seed);
    for i in 0..n {
        let left = if i > 0 {
            x[i] - x[i - 1]
        } else {
            f64::INFINITY
        };
        let right = if i + 1 < n {
            x[i + 1] - x[i]
        } else {
            f64::INFINITY
        };
        let u = OFFSET_RANGE.0 + (OFFSET_RANGE.1 - OFFSET_RANGE.0) * rng.next_f64();
        out.x[i] = x[i] + fraction * left.min(right) * u;
    }
    let before = line_shares(x);
    let after = line_shares(&out.x);
    for i in 0..n {
        out.rho[i] = initial.rho[i] * before[i] / after[i];
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problems::riemann_tube::RiemannScene;

    #[test]
    fn zero_disorder_is_the_identity() {
        let s = RiemannScene::paper(1).particles();
        assert_eq!(jitter(&s, 0.0, 7).unwrap(), s);
    }

    #[test]
    fn disorder_keeps_order_masses_and_is_seeded() {
        let s = RiemannScene::paper(1).particles();
        for seed in [1, 2, 3] {
            let a = jitter(&s, 0.99, seed).unwrap();
            assert!(
                a.x.windows(2).all(|w| w[1] > w[0]),
                "order lost (seed {seed})"
            );
            assert_eq!(a.m, s.m, "masses must be kept");
            assert_eq!(a.e, s.e, "specific energies must be kept");
            assert_eq!(a, jitter(&s, 0.99, seed).unwrap(), "same seed, same layout");
            // the moves are bounded by half the fraction of the smaller gap
            let gaps_ok = (0..s.len()).all(|i| {
                let lim = if i == 0 {
                    s.x[1] - s.x[0]
                } else if i + 1 == s.len() {
                    s.x[i] - s.x[i - 1]
                } else {
                    (s.x[i] - s.x[i - 1]).min(s.x[i + 1] - s.x[i])
                };
                (a.x[i] - s.x[i]).abs() <= 0.5 * 0.99 * lim + 1e-15
            });
            assert!(gaps_ok);
        }
        assert_ne!(jitter(&s, 0.5, 1).unwrap(), jitter(&s, 0.5, 2).unwrap());
    }

    #[test]
    fn densities_follow_the_layout() {
        let s = RiemannScene::toro(1, 50).unwrap().particles();
        let a = jitter(&s, 0.5, 11).unwrap();
        let (v0, v1) = (line_shares(&s.x), line_shares(&a.x));
        for i in 0..s.len() {
            // mass per share of the line is what it was, scaled by the share's change
            assert!((a.rho[i] * v1[i] - s.rho[i] * v0[i]).abs() < 1e-12);
        }
    }

    #[test]
    fn bad_input_is_refused() {
        let s = RiemannScene::paper(1).particles();
        assert_eq!(jitter(&s, 1.0, 1), Err(DisorderError::Fraction(1.0)));
        assert!(jitter(&s, -0.1, 1).is_err());
        assert!(jitter(&s, f64::NAN, 1).is_err());
        let mut bad = s.clone();
        bad.x.swap(3, 4);
        assert_eq!(jitter(&bad, 0.1, 1), Err(DisorderError::Layout));
    }

    #[test]
    fn uniform_numbers_are_in_range_and_spread() {
        let mut r = SplitMix64::new(42);
        let u: Vec<f64> = (0..10_000).map(|_| r.next_f64()).collect();
        assert!(u.iter().all(|&v| (0.0..1.0).contains(&v)));
        let mean = u.iter().sum::<f64>() / u.len() as f64;
        assert!((mean - 0.5).abs() < 0.02, "mean {mean}");
    }
}
