//! The L1 error of a state split by where it lives ([`crate::riemann::wave_regions`]): each
//! region's part is the sum of its particles' terms of the window's L1,
//! `|q_i - q_exact(x_i)| V_i / sum_window V`, so the parts sum to the whole L1 (to round-off).

use super::measure::{QUANTITIES, exact_field, particle_quantity, quantity};
use crate::eos::IdealGas;
use crate::particles::Particles;
use crate::riemann::exact::RiemannSolution;
use crate::riemann::wave_regions::{REGIONS, WaveRegions};
use serde::Serialize;
use std::collections::BTreeMap;

/// One region's part of a field's L1.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RegionL1 {
    /// The region's name ([`WaveRegions::name`]).
    pub region: &'static str,
    /// Its extent in the window, `[lo, hi)` (`lo == hi`: empty).
    pub lo: f64,
    /// See `lo`.
    pub hi: f64,
    /// Its part of the window's L1 (the parts sum to the L1).
    pub l1: f64,
    /// The window's particles in it.
    pub particles: usize,
}

/// Per quantity ([`QUANTITIES`]), the L1 of `state` in `window` split over `regions`, in
/// order along `x`.
pub fn l1_by_region(
    state: &Particles,
    (sol, gas): (&RiemannSolution, &IdealGas),
    (x0, t): (f64, f64),
    window: (f64, f64),
    regions: &WaveRegions,
) -> BTreeMap<String, Vec<RegionL1>> {
    let inside: Vec<usize> = (0..state.len())
        .filter(|&i| state.x[i] >= window.0 && state.x[i] <= window.1)
        .collect();
    let exact = exact_field(sol, x0, t, &state.x);
    let total: f64 = inside.iter().map(|&i| state.volume(i).abs()).sum();
    let region_of: Vec<usize> = inside
        .iter()
        .map(|&i| regions.of(state.x[i]) as usize)
        .collect();
    QUANTITIES
        .iter()
        .map(|&q| {
            let mut parts: Vec<RegionL1> = REGIONS
                .iter()
                .map(|&r| {
                    let (lo, hi) = regions.extent(r, window);
                    let region = regions.name(r);
                    let (l1, particles) = (0.0, 0);
                    RegionL1 {
                        region,
                        lo,
                        hi,
                        l1,
                        particles,
                    }
                })
                .collect();
            for (&i, &k) in inside.iter().zip(&region_of) {
                let err = particle_quantity(state, i, q) - quantity(&exact[i], gas, q);
                parts[k].l1 += err.abs() * state.volume(i).abs() / total;
                parts[k].particles += 1;
            }
            (q.to_string(), parts)
        })
        .collect()
}
