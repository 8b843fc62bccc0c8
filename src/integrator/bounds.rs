//! Physically impossible states: the bounds a scene's exact solution sets on every particle,
//! checked after every step beside the health check ([`super::check_health`]).
//!
//! A method never knows about problems: the scene (its case) builds a [`PhysicalBounds`] from
//! its exact solution and hands it to the integrator as data. One set of factors, the same for
//! every method, every `N` and every scene (docs/conventions.md, "Physically impossible
//! states"):
//!
//! - a particle speed `|v_i|` above [`BOUND_FACTOR`] times the largest speed the exact
//!   solution allows anywhere (with the free ends' escape speed into vacuum);
//! - a specific internal energy `e_i` or a pressure `p_i` above [`BOUND_FACTOR`] times the
//!   exact maximum;
//! - a total energy `sum m (e + v^2/2)` that has drifted from its initial value by more than
//!   [`MAX_ENERGY_DRIFT`] of it.
//!
//! Each stops the run with its own [`FailureCause`], the first offending particle, and the
//! offending value, as the other breakdowns do.

use crate::failure::{FailureCause, SimulationFailure};
use crate::particles::Particles;

/// The multiple of the exact solution's largest speed, internal energy and pressure above
/// which a particle's value is physically impossible: a state twice as fast, hot or
/// compressed as anything the exact solution holds anywhere is no longer an error of the
/// solution's accuracy (over- and undershoots of a discrete solution are a fraction of the
/// jumps they sit on) but a different, impossible state.
pub const BOUND_FACTOR: f64 = 2.0;

/// The largest relative drift `|E(t) - E(0)| / |E(0)|` of the total energy accepted: a run
/// that has created or destroyed half of the scene's total energy no longer describes the
/// scene (the exact solutions conserve it); any smaller drift is reported as a measured
/// conservation error (`summary.json`'s `energy`), not a breakdown.
pub const MAX_ENERGY_DRIFT: f64 = 0.5;

/// The bounds of one scene, handed to the integrator as data.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PhysicalBounds {
    /// Largest `|v|` accepted (m/s).
    pub max_speed: f64,
    /// Largest specific internal energy accepted (J/kg).
    pub max_e: f64,
    /// Largest pressure accepted (Pa).
    pub max_p: f64,
    /// Largest relative drift of the total energy accepted.
    pub max_energy_drift: f64,
}

impl PhysicalBounds {
    /// The bounds of a scene whose exact solution's largest speed, internal energy and
    /// pressure are given: each times [`BOUND_FACTOR`], and [`MAX_ENERGY_DRIFT`].
    pub fn from_exact(speed: f64, e: f64, p: f64) -> Self {
        Self {
            max_speed: BOUND_FACTOR * speed,
            max_e: BOUND_FACTOR * e,
            max_p: BOUND_FACTOR * p,
            max_energy_drift: MAX_ENERGY_DRIFT,
        }
    }

    /// The first particle of `s` beyond a bound (speed, then internal energy, then pressure),
    /// or a total energy drifted beyond [`Self::max_energy_drift`] from `initial_energy`.
    pub fn check(
        &self,
        s: &Particles,
        time: f64,
        initial_energy: f64,
    ) -> Result<(), SimulationFailure> {
        if !self.within(s)
            && let Some(f) = self.first_beyond(s, time)
        {
            return Err(f);
        }
        let energy = crate::integrator::Budget::of(s, time).total_energy();
        let drift = ((energy - initial_energy) / initial_energy).abs();
        if drift > self.max_energy_drift {
            // the particle of highest specific total energy, where the excess most likely sits
            let i = (0..s.len())
                .max_by(|&a, &b| specific(s, a).total_cmp(&specific(s, b)))
                .unwrap_or(0);
            return Err(SimulationFailure {
                cause: FailureCause::UnphysicalEnergyDrift,
                time,
                particle: i,
                x: s.x.get(i).copied().unwrap_or(f64::NAN),
                value: drift,
            });
        }
        Ok(())
    }

    /// Whether every particle is within the bounds (branch-free, in parallel pieces for large
    /// states: a conjunction, the same however they are cut).
    fn within(&self, s: &Particles) -> bool {
        crate::parallel::all(0..s.len(), &|range| within_piece(self, s, range))
    }

    fn first_beyond(&self, s: &Particles, time: f64) -> Option<SimulationFailure> {
        (0..s.len()).find_map(|i| {
            let (cause, value) = if s.v[i].abs() > self.max_speed {
                (FailureCause::UnphysicalSpeed, s.v[i])
            } else if s.e[i] > self.max_e {
                (FailureCause::UnphysicalInternalEnergy, s.e[i])
            } else if s.p[i] > self.max_p {
                (FailureCause::UnphysicalPressure, s.p[i])
            } else {
                return None;
            };
            Some(SimulationFailure {
                cause,
                time,
                particle: i,
                x: s.x[i],
                value,
            })
        })
    }
}

fn specific(s: &Particles, i: usize) -> f64 {
    s.e[i] + 0.5 * s.v[i] * s.v[i]
}

crate::parallel::simd_fn! {
/// [`PhysicalBounds::within`] on the particles `range` (compiled for AVX2 too: a conjunction,
/// the same answer on either path).
fn within_piece(bounds: &PhysicalBounds, s: &Particles, range: std::ops::Range<usize>) -> bool {
    let (v, e, p) = (&s.v[range.clone()], &s.e[range.clone()], &s.p[range]);
    let n = v.len();
    let (e, p) = (&e[..n], &p[..n]);
    let mut ok = true;
    for i in 0..n {
        ok &= (v[i].abs() <= bounds.max_speed) & (e[i] <= bounds.max_e) & (p[i] <= bounds.max_p);
    }
    ok
}
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Four particles at rest, `e = 1`, `p = 1`, `m = 1`: total energy 4.
    fn state() -> Particles {
        let mut s = Particles::zeros(4);
        for i in 0..4 {
            (s.x[i], s.m[i], s.rho[i], s.e[i], s.p[i], s.h[i]) =
                (i as f64, 1.0, 1.0, 1.0, 1.0, 1.0);
        }
        s
    }

    #[test]
    fn each_bound_is_its_own_cause_at_the_first_offender() {
        // exact maxima: speed 3, e 2, p 5 -> bounds 6, 4, 10 (BOUND_FACTOR 2, by hand)
        let b = PhysicalBounds::from_exact(3.0, 2.0, 5.0);
        assert_eq!((b.max_speed, b.max_e, b.max_p), (6.0, 4.0, 10.0));
        let s = state();
        assert!(b.check(&s, 0.1, 4.0).is_ok());
        let mut fast = state();
        fast.v[2] = -6.5;
        fast.e[1] = 1.0 - 6.5 * 6.5 / 2.0 + 1.0; // keep the energy drift small
        let f = b.check(&fast, 0.1, fast.total_energy()).unwrap_err();
        assert_eq!(
            (f.cause, f.particle, f.value),
            (FailureCause::UnphysicalSpeed, 2, -6.5)
        );
        let mut hot = state();
        hot.e[3] = 4.5;
        let f = b.check(&hot, 0.2, hot.total_energy()).unwrap_err();
        assert_eq!(
            (f.cause, f.particle, f.value),
            (FailureCause::UnphysicalInternalEnergy, 3, 4.5)
        );
        let mut pressed = state();
        pressed.p[0] = 10.5;
        let f = b.check(&pressed, 0.3, 4.0).unwrap_err();
        assert_eq!((f.cause, f.particle), (FailureCause::UnphysicalPressure, 0));
        // exactly on a bound is accepted
        let mut edge = state();
        (edge.v[1], edge.e[1], edge.p[1]) = (6.0, 4.0, 10.0);
        assert!(b.check(&edge, 0.4, edge.total_energy()).is_ok());
    }

    #[test]
    fn an_energy_drift_beyond_half_stops_the_run() {
        let b = PhysicalBounds::from_exact(3.0, 2.0, 5.0);
        // total 4 against an initial 8: drift 0.5, accepted; against 8.1: 0.506, refused
        assert!(b.check(&state(), 0.1, 8.0).is_ok());
        let f = b.check(&state(), 0.1, 8.1).unwrap_err();
        assert_eq!(f.cause, FailureCause::UnphysicalEnergyDrift);
        assert!((f.value - 4.1 / 8.1).abs() < 1e-15);
    }
}
