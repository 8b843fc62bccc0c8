//! Tests of the HLLC star state (`hllc.rs`) against the exact solver (`exact.rs`).

use super::*;
use crate::riemann::exact;
use proptest::prelude::*;

const AIR: f64 = 1.4;

fn gas(rho: f64, u: f64, p: f64) -> GasState {
    GasState::new(rho, u, p, AIR)
}

/// `(rho, u, p)` of one side.
type Primitive = (f64, f64, f64);

/// Toro's Table 4.1 tests 1-5.
const TORO: [(Primitive, Primitive); 5] = [
    ((1.0, 0.0, 1.0), (0.125, 0.0, 0.1)),
    ((1.0, -2.0, 0.4), (1.0, 2.0, 0.4)),
    ((1.0, 0.0, 1000.0), (1.0, 0.0, 0.01)),
    ((1.0, 0.0, 0.01), (1.0, 0.0, 100.0)),
    ((5.99924, 19.5975, 460.894), (5.99242, -6.19633, 46.0950)),
];

fn toro(k: usize) -> (GasState, GasState) {
    let (l, r) = TORO[k];
    (gas(l.0, l.1, l.2), gas(r.0, r.1, r.2))
}

/// HLLC with Toro's pressure-based wave speeds is an approximation of the star state. The
/// stated bound: on Toro's tests 1, 3, 4 and 5 its `p*` lies within 30 % of the exact one
/// and below it (the PVRS speeds are too slow for these strong waves, so the star region
/// is under-compressed; measured -8 %, -14 %, -14 %, -27 %), and on test 2 (two strong
/// rarefactions, exact `p*` = 0.0019 with `p` = 0.4 outside) it is within 1 % of the outer
/// pressure of it.
#[test]
fn star_pressure_is_within_the_stated_bound_on_toro_tests() {
    for k in [0, 2, 3, 4] {
        let (l, r) = toro(k);
        let approx = solve(l, r).unwrap().p_star;
        let exact = exact::solve(l, r).unwrap().p_star();
        let relative = approx / exact - 1.0;
        assert!(
            (-0.3..=0.0).contains(&relative),
            "test {}: HLLC p* {approx}, exact {exact} ({relative:+.3})",
            k + 1
        );
    }
    let (l, r) = toro(1);
    let approx = solve(l, r).unwrap().p_star;
    let exact = exact::solve(l, r).unwrap().p_star();
    assert!((approx - exact).abs() <= 0.01 * l.p, "{approx} vs {exact}");
}

#[test]
fn bad_states_are_refused_not_answered() {
    let ok = gas(1.0, 0.0, 1.0);
    for bad in [
        gas(0.0, 0.0, 1.0),
        gas(1.0, 0.0, 0.0),
        gas(f64::NAN, 0.0, 1.0),
        gas(1.0, f64::INFINITY, 1.0),
        GasState::new(1.0, 0.0, 1.0, 1.0),
    ] {
        assert!(solve(ok, bad).is_err(), "{bad:?}");
        assert!(solve(bad, ok).is_err(), "{bad:?}");
    }
}

proptest! {
    /// An isolated contact (equal velocities and pressures, any densities and gammas) is
    /// resolved exactly: `S* = u`, `p* = p` (to the rounding of the two-term sums).
    #[test]
    fn an_isolated_contact_is_exact(
        rho_l in 1e-3f64..1e3, rho_r in 1e-3f64..1e3, u in -10.0f64..10.0,
        p in 1e-3f64..1e3, gl in 1.1f64..3.0, gr in 1.1f64..3.0,
    ) {
        let s = solve(GasState::new(rho_l, u, p, gl), GasState::new(rho_r, u, p, gr)).unwrap();
        let (cl, cr) = ((gl * p / rho_l).sqrt(), (gr * p / rho_r).sqrt());
        let scale = u.abs() + cl + cr;
        prop_assert!((s.u_star - u).abs() <= 8.0 * f64::EPSILON * scale, "{} vs {u}", s.u_star);
        // p* = p + rho_L (S_L - u)(S* - u): the rounding of S* times the mass flux rho c
        let flux = (rho_l * cl + rho_r * cr) * scale;
        prop_assert!((s.p_star - p).abs() <= 8.0 * f64::EPSILON * (p + flux), "{} vs {p}", s.p_star);
        // at rest the numerator is exactly p - p = 0
        let rest = solve(GasState::new(rho_l, 0.0, p, gl), GasState::new(rho_r, 0.0, p, gr)).unwrap();
        prop_assert_eq!((rest.u_star, rest.p_star), (0.0, p));
    }

    /// Weak waves: both solvers reduce to the acoustic one, so for jumps of relative size
    /// `eps` they agree to `O(eps^2)`: with `eps <= 1e-4`, within `1e-6` of the star pressure
    /// and of the sound speed in velocity.
    #[test]
    fn weak_waves_agree_with_the_exact_solver(
        rho in 0.1f64..10.0, p in 0.1f64..10.0, a in -1.0f64..1.0, b in -1.0f64..1.0,
        c in -1.0f64..1.0, eps in 1e-6f64..1e-4,
    ) {
        let sound = (AIR * p / rho).sqrt();
        let l = gas(rho * (1.0 + eps * a), eps * b * sound, p);
        let r = gas(rho, 0.0, p * (1.0 + eps * c));
        let approx = solve(l, r).unwrap();
        let exact = exact::solve(l, r).unwrap();
        prop_assert!((approx.p_star - exact.p_star()).abs() <= 1e-6 * p);
        prop_assert!((approx.u_star - exact.u_star()).abs() <= 1e-6 * sound);
    }

    /// Mirror symmetry: the problem seen from the other side (`x -> -x`) has the same `p*`
    /// and the opposite `u*`.
    #[test]
    fn mirror_image_gives_the_mirrored_star_state(
        rho_l in 0.1f64..10.0, rho_r in 0.1f64..10.0, u_l in -2.0f64..2.0, u_r in -2.0f64..2.0,
        p_l in 0.1f64..10.0, p_r in 0.1f64..10.0,
    ) {
        let s = solve(gas(rho_l, u_l, p_l), gas(rho_r, u_r, p_r)).unwrap();
        let m = solve(gas(rho_r, -u_r, p_r), gas(rho_l, -u_l, p_l)).unwrap();
        prop_assert!((s.p_star - m.p_star).abs() <= 1e-12 * (p_l + p_r));
        prop_assert!((s.u_star + m.u_star).abs() <= 1e-12 * (1.0 + u_l.abs() + u_r.abs()));
    }
}
