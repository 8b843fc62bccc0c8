//! The extension point, proved from outside the crate: a method written here, through the
//! public API only ([`ParticleMethod`]), runs on the paper's shock tube through the same
//! integrator and measurements as the built-in methods.
//!
//! The toy is SPH with the continuity density and Monaghan's viscosity (alpha = beta = 1,
//! eta = 0.1 h, approaching pairs only), written as the textbook loop over pairs (Liu & Liu
//! 2003, ch. 4, with `p_i/rho_i^2 + p_j/rho_j^2`): every pair within the support adds its
//! antisymmetric terms to both particles. The built-in `sph+continuity` is the same physics
//! formed differently (per-particle SIMD gathers over a band of pairs), so the two agree to
//! round-off: an independent check of both.

use gspm::failure::SimulationFailure;
use gspm::kernel;
use gspm::methods::{Method, ParticleMethod, RateInputs, Rates, Workspace};
use gspm::neighbors::{SearchMethod, interacts};
use gspm::particles::Particles;
use gspm::problems::Problem;
use gspm::problems::riemann_tube::RiemannScene;
use gspm::problems::riemann_tube::measure::measure;

/// SPH pair by pair (an O(N^2) pair test: fine for 400 particles).
struct PairLoopSph;

impl ParticleMethod for PairLoopSph {
    fn name(&self) -> String {
        "pair-loop-sph".into()
    }

    fn integrates_density(&self) -> bool {
        true
    }

    fn evaluate(
        &self,
        s: &mut Particles,
        _inputs: RateInputs<'_>,
        _work: &mut Workspace,
        rates: &mut Rates,
    ) -> Result<(), SimulationFailure> {
        let n = s.len();
        for r in [&mut rates.drho, &mut rates.dv, &mut rates.de, &mut rates.dh] {
            r.iter_mut().for_each(|x| *x = 0.0);
        }
        for i in 0..n {
            for j in i + 1..n {
                if !interacts(s.x[i], s.x[j], s.h[i], s.h[j]) {
                    continue;
                }
                // dW_ij/dx_i at h_ij = (h_i + h_j) / 2; dW/dx_j = -dW/dx_i
                let dw = kernel::dw_dx(s.x[i] - s.x[j], 0.5 * (s.h[i] + s.h[j]));
                let dx = s.x[i] - s.x[j];
                let dv = s.v[i] - s.v[j];
                let pp = s.p[i] / (s.rho[i] * s.rho[i])
                    + s.p[j] / (s.rho[j] * s.rho[j])
                    + monaghan_pi(s, i, j, dx, dv);
                rates.drho[i] += s.m[j] * dv * dw;
                rates.drho[j] += s.m[i] * dv * dw;
                rates.dv[i] -= s.m[j] * pp * dw;
                rates.dv[j] += s.m[i] * pp * dw;
                rates.de[i] += 0.5 * s.m[j] * pp * dv * dw;
                rates.de[j] += 0.5 * s.m[i] * pp * dv * dw;
            }
        }
        Ok(())
    }
}

/// Monaghan's `Pi_ij` for an approaching pair (0 otherwise).
fn monaghan_pi(s: &Particles, i: usize, j: usize, dx: f64, dv: f64) -> f64 {
    if dv * dx >= 0.0 {
        return 0.0;
    }
    let h = 0.5 * (s.h[i] + s.h[j]);
    let mu = h * dv * dx / (dx * dx + 0.01 * h * h);
    let (c, rho) = (0.5 * (s.c[i] + s.c[j]), 0.5 * (s.rho[i] + s.rho[j]));
    (-c * mu + mu * mu) / rho
}

/// The synchronised final state of `method` on the paper's shock tube.
fn final_state(method: impl ParticleMethod) -> Particles {
    let scene = RiemannScene::paper(1);
    let material = scene.material();
    let mut sim = scene.simulation(&material, method, SearchMethod::Sorted);
    sim.run_until(scene.t_end).expect("the run completes");
    assert_eq!(sim.steps(), 40);
    sim.synchronized()
}

#[test]
fn a_method_written_outside_the_crate_runs_on_a_scene_and_matches_its_built_in_twin() {
    let toy = final_state(PairLoopSph);
    let twin: Method = "sph+continuity".parse().unwrap();
    let built_in = final_state(twin);
    for (field, a, b) in [
        ("x", &toy.x, &built_in.x),
        ("rho", &toy.rho, &built_in.rho),
        ("v", &toy.v, &built_in.v),
        ("e", &toy.e, &built_in.e),
    ] {
        let worst = a
            .iter()
            .zip(b)
            .map(|(p, q)| (p - q).abs() / q.abs().max(1.0))
            .fold(0.0, f64::max);
        assert!(
            worst < 1e-10,
            "{field}: toy and built-in differ by {worst:e}"
        );
    }
    // and the harness measures it like any other method: the shock tube's window errors
    let scene = RiemannScene::paper(1);
    let exact = scene.exact().unwrap();
    let window = scene.window(scene.t_end);
    let m = measure(
        &toy,
        &exact,
        &scene.gas(),
        scene.x0,
        scene.t_end,
        (window, scene.nominal_h()),
    );
    let l1 = m.errors["rho"].l1;
    assert!(l1.is_finite() && l1 > 0.0 && l1 < 0.1, "L1(rho) = {l1}");
    // the pairwise form conserves momentum to round-off
    let momentum: f64 = toy.m.iter().zip(&toy.v).map(|(m, v)| m * v).sum();
    let scale: f64 = toy.m.iter().zip(&toy.v).map(|(m, v)| m * v.abs()).sum();
    assert!(momentum.abs() < 1e-12 * scale, "momentum {momentum:e}");
}
