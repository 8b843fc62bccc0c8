//! Every reported shock measurement pinned against a case computed by hand.
//!
//! The exact solutions used are ones whose every value is known without the solver: a
//! stationary contact (equal pressures, no velocity: `rho` jumps at `x0`, `u = 0`, `p` constant)
//! and a single Mach-2 shock (the left state is the post-shock state of the right one).

use super::*;
use crate::riemann::exact::{GasState, solve};

const GAMMA: f64 = 1.4;

/// The nominal smoothing length of the hand cases: envelopes `[x - 0.1, x + 0.1]`.
const H0: f64 = 0.05;

fn gas() -> IdealGas {
    match IdealGas::new(GAMMA) {
        Ok(gas) => gas,
        Err(e) => panic!("{e}"),
    }
}

fn exact(left: (f64, f64, f64), right: (f64, f64, f64)) -> RiemannSolution {
    let state = |(rho, u, p)| GasState::new(rho, u, p, GAMMA);
    match solve(state(left), state(right)) {
        Ok(s) => s,
        Err(e) => panic!("{e}"),
    }
}

/// Particles from `(x, rho, v, p, h)`, each of volume `m / rho = 0.1` and with the internal
/// energy of the exact solution at its position.
fn particles(rows: &[(f64, f64, f64, f64, f64)], sol: &RiemannSolution) -> Particles {
    let mut s = Particles::zeros(rows.len());
    for (i, &(x, rho, v, p, h)) in rows.iter().enumerate() {
        (s.x[i], s.rho[i], s.v[i], s.p[i], s.h[i]) = (x, rho, v, p, h);
        s.m[i] = 0.1 * rho;
        s.e[i] = exact_energy(&gas(), &sol.sample_at(x, 0.0, 1.0));
    }
    s
}

fn close(got: f64, want: f64, what: &str) {
    assert!(
        (got - want).abs() <= 1e-12 * want.abs().max(1.0),
        "{what}: got {got}, want {want}"
    );
}

/// Stationary contact, `rho` 0.5 left of `x0 = 0` and 1 right of it, `p = 1`, `u = 0`, at
/// `t = 1`. The particles have volume 0.1 each; the envelopes are `[x - 2 h0, x + 2 h0]` with
/// the nominal `h0 = 0.05`, so only the two beside the contact reach it (the particles' own
/// `h`, 0.01 or 0.05 here, enters no measurement):
///
/// | x     | rho  | exact | note                                                  |
/// |-------|------|-------|-------------------------------------------------------|
/// | -0.35 | 0.45 | 0.5   | 0.05 below its envelope [0.5, 0.5]: undershoot        |
/// | -0.25 | 0.52 | 0.5   | 0.02 above its envelope: overshoot                     |
/// | -0.15 | 0.5  | 0.5   |                                                       |
/// | -0.05 | 0.6  | 0.5   | in its envelope [0.5, 1]; between 10 % and 90 % levels |
/// |  0.05 | 0.9  | 1     | the same                                              |
/// |  0.15, 0.25, 0.35 | 1 | 1 |                                                   |
///
/// By hand: the exact range over the envelopes is 1 - 0.5 = 0.5, so overshoot 0.02 / 0.5 =
/// 0.04 and undershoot 0.05 / 0.5 = 0.1. The 10 %-90 % levels are 0.55 and 0.95: only the
/// particles at -0.05 and 0.05 lie strictly between, so the contact width is 0.1. L1 is
/// `(0.05 + 0.02 + 0.1 + 0.1) * 0.1 / 0.8 = 0.03375`, L∞ 0.1. TV of the particles is the sum of
/// 0.07, 0.02, 0.1, 0.3 and 0.1, 0.59, against 0.5 exact: excess 0.18. `v` and `p` are exact and
/// constant:
/// zero error, and no range to measure excursions against (NaN). `e` is exact: no excursion.
#[test]
fn contact_metrics_match_the_hand_computed_case() {
    let sol = exact((0.5, 0.0, 1.0), (1.0, 0.0, 1.0));
    let rows = [
        (-0.35, 0.45, 0.0, 1.0, 0.01),
        (-0.25, 0.52, 0.0, 1.0, 0.01),
        (-0.15, 0.5, 0.0, 1.0, 0.01),
        (-0.05, 0.6, 0.0, 1.0, 0.05),
        (0.05, 0.9, 0.0, 1.0, 0.05),
        (0.15, 1.0, 0.0, 1.0, 0.01),
        (0.25, 1.0, 0.0, 1.0, 0.01),
        (0.35, 1.0, 0.0, 1.0, 0.01),
    ];
    let m = measure(
        &particles(&rows, &sol),
        &sol,
        &gas(),
        0.0,
        1.0,
        ((-1.0, 1.0), H0),
    );
    assert_eq!(m.window_particles, 8);
    close(m.overshoot["rho"], 0.04, "rho overshoot");
    close(m.undershoot["rho"], 0.1, "rho undershoot");
    close(m.contact_width.expect("a contact"), 0.1, "contact width");
    close(m.errors["rho"].l1, 0.03375, "L1(rho)");
    close(m.errors["rho"].linf, 0.1, "Linf(rho)");
    close(m.tv_excess_rho, 0.18, "TV excess");
    for q in ["v", "p"] {
        assert_eq!((m.errors[q].l1, m.errors[q].linf), (0.0, 0.0), "{q}");
        assert!(m.overshoot[q].is_nan() && m.undershoot[q].is_nan(), "{q}");
    }
    assert_eq!((m.overshoot["e"], m.undershoot["e"]), (0.0, 0.0));
    assert_eq!(m.shock_position_error, None, "no right-going shock");
    // the particles' own h moves nothing: every h set to 1 (supports far past the contact)
    let mut wide = particles(&rows, &sol);
    wide.h.iter_mut().for_each(|h| *h = 1.0);
    let again = measure(&wide, &sol, &gas(), 0.0, 1.0, ((-1.0, 1.0), H0));
    assert_eq!(format!("{again:?}"), format!("{m:?}"));
}

/// The window selects: only the two particles in `[-0.3, -0.1]` count (the ones at -0.25 and
/// -0.15), so L1(rho) is `0.02 * 0.1 / 0.2 = 0.01` and there is no particle at the contact.
#[test]
fn only_particles_inside_the_window_are_measured() {
    let sol = exact((0.5, 0.0, 1.0), (1.0, 0.0, 1.0));
    let rows = [
        (-0.35, 0.45, 0.0, 1.0, 0.01),
        (-0.25, 0.52, 0.0, 1.0, 0.01),
        (-0.15, 0.5, 0.0, 1.0, 0.01),
        (0.05, 0.9, 0.0, 1.0, 0.05),
    ];
    let m = measure(
        &particles(&rows, &sol),
        &sol,
        &gas(),
        0.0,
        1.0,
        ((-0.3, -0.1), H0),
    );
    assert_eq!(m.window_particles, 2);
    close(m.errors["rho"].l1, 0.01, "L1(rho)");
    assert_eq!(m.contact_width, Some(0.0));
}

/// The levels themselves are outside the smeared set (strictly between 10 % and 90 %), also
/// for a density that falls across the contact: `rho` 1 left, 0.5 right, levels 0.95 and 0.55;
/// the particles at those exact levels (-0.1 and 0.1) are left out, those at -0.02 (0.8) and
/// 0.03 (0.7) are in: width 0.05.
#[test]
fn particles_exactly_at_the_10_and_90_percent_levels_are_not_smeared() {
    let sol = exact((1.0, 0.0, 1.0), (0.5, 0.0, 1.0));
    let jump = 0.5 - 1.0;
    let rows = [
        (-0.1, 1.0 + 0.1 * jump, 0.0, 1.0, 0.05),
        (-0.02, 0.8, 0.0, 1.0, 0.05),
        (0.03, 0.7, 0.0, 1.0, 0.05),
        (0.1, 1.0 + 0.9 * jump, 0.0, 1.0, 0.05),
    ];
    let m = measure(
        &particles(&rows, &sol),
        &sol,
        &gas(),
        0.0,
        1.0,
        ((-1.0, 1.0), H0),
    );
    close(m.contact_width.expect("a contact"), 0.05, "contact width");
}

/// A single Mach-2 shock into `(1, 0, 1)` (gamma 1.4): `p_L = (2 gamma M^2 - (gamma - 1)) /
/// (gamma + 1) = 4.5`, `rho_L = (gamma + 1) M^2 / ((gamma - 1) M^2 + 2) = 8/3`, speed
/// `S = M c_R = 2 sqrt(1.4)`, `u_L = S (1 - 3/8)`. The level is `(4.5 + 1) / 2 = 2.75`. From the
/// right, the first fall through it is between `S - 0.05` (p = 4) and `S + 0.1` (p = 1): at
/// `S - 0.05 + 0.15 (4 - 2.75) / 3 = S + 0.0125`, an error of 0.0125. (The fall further left, at
/// `S - 0.7 .. S - 0.6`, is not the one searched for.)
#[test]
fn shock_position_error_matches_the_hand_computed_case() {
    let s = 2.0 * GAMMA.sqrt();
    let sol = exact((8.0 / 3.0, s * 5.0 / 8.0, 4.5), (1.0, 0.0, 1.0));
    let rows = [
        (s - 0.7, 8.0 / 3.0, 0.0, 4.5, 0.01),
        (s - 0.6, 8.0 / 3.0, 0.0, 2.0, 0.01),
        (s - 0.3, 8.0 / 3.0, 0.0, 4.5, 0.01),
        (s - 0.05, 8.0 / 3.0, 0.0, 4.0, 0.01),
        (s + 0.1, 1.0, 0.0, 1.0, 0.01),
        (s + 0.3, 1.0, 0.0, 1.0, 0.01),
    ];
    let m = measure(
        &particles(&rows, &sol),
        &sol,
        &gas(),
        0.0,
        1.0,
        ((0.0, 5.0), H0),
    );
    close(
        m.shock_position_error.expect("a shock"),
        0.0125,
        "shock position error",
    );
}
