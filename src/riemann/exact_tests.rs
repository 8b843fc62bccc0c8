//! Tests of the exact Riemann solver (`exact.rs`): Toro's tables, jump conditions, wave
//! patterns, vacuum and property tests.

use super::*;
use approx::assert_relative_eq;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestRng, TestRunner};
use std::cell::Cell;

const AIR: f64 = 1.4;

fn gas(rho: f64, u: f64, p: f64) -> GasState {
    GasState::new(rho, u, p, AIR)
}

fn solved(left: GasState, right: GasState) -> RiemannSolution {
    match solve(left, right) {
        Ok(solution) => solution,
        Err(error) => panic!("solve({left:?}, {right:?}) failed: {error}"),
    }
}

/// Assert `value` rounds to `printed` (to half a unit of its last printed digit).
fn assert_printed(what: &str, value: f64, printed: &str) {
    let decimals = printed.split_once('.').map_or(0, |(_, d)| d.len());
    let expected: f64 = printed.parse().expect("test literal");
    let half_unit = 0.5 * 10f64.powi(-(decimals as i32));
    assert!(
        (value - expected).abs() <= half_unit,
        "{what} = {value}, Toro prints {printed} (tolerance {half_unit:e})"
    );
}

/// Toro Table 4.1 initial data and Table 4.3 star values (gamma = 1.4), except test 5's
/// `p*` and `u*`. Toro's test-5 data are the star states of tests 3 and 4 rounded to six
/// digits, but his Table 4.3 row (1691.64, 8.68975) was evidently computed from the unrounded
/// states: from the rounded data of Table 4.1 the root is 1691.64696, 8.689774. So this row
/// holds the correctly rounded values for the rounded data, and `toro_test_5_printed_values`
/// checks Toro's printed row from the unrounded states.
#[allow(clippy::type_complexity)]
const TORO_TESTS: [((f64, f64, f64), (f64, f64, f64), [&str; 4]); 5] = [
    (
        (1.0, 0.0, 1.0),
        (0.125, 0.0, 0.1),
        ["0.30313", "0.92745", "0.42632", "0.26557"],
    ),
    (
        (1.0, -2.0, 0.4),
        (1.0, 2.0, 0.4),
        ["0.00189", "0.00000", "0.02185", "0.02185"],
    ),
    (
        (1.0, 0.0, 1000.0),
        (1.0, 0.0, 0.01),
        ["460.894", "19.5975", "0.57506", "5.99924"],
    ),
    (
        (1.0, 0.0, 0.01),
        (1.0, 0.0, 100.0),
        ["46.0950", "-6.19633", "5.99242", "0.57511"],
    ),
    (
        (5.99924, 19.5975, 460.894),
        (5.99242, -6.19633, 46.0950),
        ["1691.65", "8.68977", "14.2823", "31.0426"],
    ),
];

fn toro_test(n: usize) -> RiemannSolution {
    let ((rl, ul, pl), (rr, ur, pr), _) = TORO_TESTS[n - 1];
    solved(gas(rl, ul, pl), gas(rr, ur, pr))
}

#[test]
fn toro_tests_1_to_5_star_values_match_table_4_3() {
    for (i, (_, _, printed)) in TORO_TESTS.iter().enumerate() {
        let s = toro_test(i + 1);
        let name = |q: &str| format!("test {}: {q}", i + 1);
        assert_printed(&name("p*"), s.p_star(), printed[0]);
        assert_printed(&name("u*"), s.u_star(), printed[1]);
        assert_printed(&name("rho*L"), s.rho_star_left(), printed[2]);
        assert_printed(&name("rho*R"), s.rho_star_right(), printed[3]);
        assert!(!s.has_vacuum());
    }
}

#[test]
fn toro_test_5_printed_values() {
    let (t3, t4) = (toro_test(3), toro_test(4));
    let left = gas(t3.rho_star_right(), t3.u_star(), t3.p_star());
    let right = gas(t4.rho_star_left(), t4.u_star(), t4.p_star());
    let s = solved(left, right);
    assert_printed("test 5 (unrounded data): p*", s.p_star(), "1691.64");
    assert_printed("test 5 (unrounded data): u*", s.u_star(), "8.68975");
    assert_printed(
        "test 5 (unrounded data): rho*L",
        s.rho_star_left(),
        "14.2823",
    );
    assert_printed(
        "test 5 (unrounded data): rho*R",
        s.rho_star_right(),
        "31.0426",
    );
}

#[test]
fn toro_tests_have_the_expected_wave_patterns() {
    let shocks = |s: RiemannSolution| (s.left_wave().is_shock(), s.right_wave().is_shock());
    assert_eq!(shocks(toro_test(1)), (false, true));
    assert_eq!(shocks(toro_test(2)), (false, false));
    assert_eq!(shocks(toro_test(3)), (false, true));
    assert_eq!(shocks(toro_test(4)), (true, false));
    assert_eq!(shocks(toro_test(5)), (true, true));
}

#[test]
fn sod_wave_speeds_and_sampling() {
    let s = toro_test(1);
    let c_l = 1.4f64.sqrt();
    let (smin, smax) = s.extreme_speeds();
    assert_relative_eq!(smin, -c_l, max_relative = 1e-15);
    assert_printed("Sod shock speed", smax, "1.75216");
    assert_eq!(
        s.sample(smin - 1e-9),
        Primitive {
            rho: 1.0,
            u: 0.0,
            p: 1.0
        }
    );
    assert_eq!(
        s.sample(smax + 1e-9),
        Primitive {
            rho: 0.125,
            u: 0.0,
            p: 0.1
        }
    );
    let contact = s.u_star();
    assert_eq!(s.sample(contact - 1e-9).rho, s.rho_star_left());
    assert_eq!(s.sample(contact + 1e-9).rho, s.rho_star_right());
    // Inside the left fan each ray is a characteristic: xi = u - c (Toro eq. 4.56).
    let Wave::Rarefaction { head, tail } = s.left_wave() else {
        panic!("Sod has a left fan")
    };
    for xi in [
        0.9 * head + 0.1 * tail,
        0.5 * (head + tail),
        0.1 * head + 0.9 * tail,
    ] {
        let w = s.sample(xi);
        assert_relative_eq!(w.u - (AIR * w.p / w.rho).sqrt(), xi, max_relative = 1e-13);
    }
    assert_eq!(s.sample_at(0.4, 0.5, 0.0), s.sample_at(-1.0, 0.0, 0.0));
    assert_eq!(s.sample_at(0.7, 0.5, 0.0).rho, 0.125);
    assert_eq!(s.sample_at(0.5, 0.5, 0.0), s.sample(0.0));
    assert_eq!(s.sample_at(0.6, 0.5, 0.2), s.sample(0.5));
    assert!(s.sample_at(0.6, 0.5, -1.0).rho.is_nan());
    assert!(s.sample(f64::NAN).p.is_nan());
}

#[test]
fn equal_gamma_two_rarefactions_converge_at_once_from_the_exact_trrs_guess() {
    assert_eq!(toro_test(2).iterations(), 1);
}

#[test]
fn unequal_gamma_two_rarefaction_guess_is_a_lower_bound() {
    let left = Side::validated(GasState::new(1.0, -1.0, 0.4, 1.1), "left", false);
    let right = Side::validated(GasState::new(0.5, 1.5, 0.3, 3.0), "right", true);
    let (Ok(l), Ok(r)) = (left, right) else {
        panic!("valid states")
    };
    let du = 2.5;
    let guess = two_rarefaction_guess(&l, &r, du);
    let s = solved(
        GasState::new(1.0, -1.0, 0.4, 1.1),
        GasState::new(0.5, 1.5, 0.3, 3.0),
    );
    assert!(
        guess < s.p_star() && s.p_star() < 0.3,
        "{guess} vs {}",
        s.p_star()
    );
}

// ---- vacuum ----------------------------------------------------------------------------

/// Samples across `[smin - 1, smax + 1]` are finite, and rho, p -> 0 continuously at `front`
/// from the gas side `towards` (-1: gas left of the front, +1: gas right of it).
fn check_vacuum_front(s: &RiemannSolution, front: f64, gas_side: f64) {
    let (smin, smax) = s.extreme_speeds();
    for k in 0..=1000 {
        let xi = smin - 1.0 + (smax - smin + 2.0) * f64::from(k) / 1000.0;
        let w = s.sample(xi);
        assert!(
            w.rho.is_finite() && w.u.is_finite() && w.p.is_finite(),
            "{xi}: {w:?}"
        );
        assert!(w.rho >= 0.0 && w.p >= 0.0);
    }
    let span = smax - smin;
    let mut last = f64::INFINITY;
    for k in 1..=12 {
        let w = s.sample(front + gas_side * span * 10f64.powi(-k));
        assert!(
            w.rho < last || w.rho == 0.0,
            "density not decreasing towards the front"
        );
        last = w.rho;
    }
    assert!(last < 1e-10, "density {last} next to the vacuum front");
    let at_front = s.sample(front);
    let beyond = s.sample(front - gas_side * 1e-9 * span);
    assert_eq!(
        (at_front.rho, at_front.p, beyond.rho, beyond.p),
        (0.0, 0.0, 0.0, 0.0)
    );
    assert_relative_eq!(at_front.u, front, max_relative = 1e-14);
    let near = s.sample(front + gas_side * 1e-9 * span);
    assert_relative_eq!(near.u, front, epsilon = 1e-8 * span);
}

#[test]
fn initial_vacuum_on_the_right() {
    let s = solved(gas(1.0, 0.5, 1.0), GasState::vacuum(AIR));
    let front = 0.5 + 2.0 * AIR.sqrt() / (AIR - 1.0);
    assert!(s.has_vacuum());
    assert_eq!(
        (s.p_star(), s.rho_star_left(), s.rho_star_right()),
        (0.0, 0.0, 0.0)
    );
    assert_relative_eq!(s.u_star(), front, max_relative = 1e-15);
    assert_eq!(
        s.left_wave(),
        Wave::Rarefaction {
            head: 0.5 - AIR.sqrt(),
            tail: front
        }
    );
    assert_eq!(
        s.right_wave(),
        Wave::Rarefaction {
            head: front,
            tail: front
        }
    );
    assert_eq!(s.extreme_speeds(), (0.5 - AIR.sqrt(), front));
    check_vacuum_front(&s, front, -1.0);
    assert_eq!(s.sample(1e300), Primitive::vacuum(front));
}

#[test]
fn initial_vacuum_on_the_left() {
    let s = solved(
        GasState::vacuum(1.67),
        GasState::new(2.0, -0.3, 0.7, 5.0 / 3.0),
    );
    let c = (5.0 / 3.0 * 0.7 / 2.0f64).sqrt();
    let front = -0.3 - 3.0 * c;
    assert!(s.has_vacuum());
    assert_relative_eq!(s.u_star(), front, max_relative = 1e-14);
    assert_eq!(s.extreme_speeds(), (s.u_star(), -0.3 + c));
    check_vacuum_front(&s, front, 1.0);
}

#[test]
fn vacuum_generated_by_two_strong_rarefactions() {
    let s = solved(gas(1.0, -4.0, 0.4), gas(1.0, 4.0, 0.4));
    let c = (AIR * 0.4f64).sqrt();
    let front = 4.0 - 2.0 * c / (AIR - 1.0);
    assert!(s.has_vacuum() && front > 0.0);
    assert_eq!((s.p_star(), s.u_star()), (0.0, 0.0));
    assert_relative_eq!(s.right_wave().tail(), front, max_relative = 1e-14);
    assert_relative_eq!(s.left_wave().tail(), -front, max_relative = 1e-14);
    check_vacuum_front(&s, -front, -1.0);
    check_vacuum_front(&s, front, 1.0);
    assert_eq!(s.sample(0.5 * front), Primitive::vacuum(0.5 * front));
}

#[test]
fn both_sides_vacuum_is_refused() {
    assert_eq!(
        solve(GasState::vacuum(AIR), GasState::vacuum(AIR)),
        Err(RiemannError::BothVacuum)
    );
}

// ---- invalid input ---------------------------------------------------------------------

fn rejected(left: GasState, right: GasState) -> (&'static str, &'static str, String) {
    match solve(left, right) {
        Err(error @ RiemannError::InvalidState { side, quantity, .. }) => {
            (side, quantity, error.to_string())
        }
        other => panic!("expected InvalidState, got {other:?}"),
    }
}

#[test]
fn invalid_states_are_rejected_naming_the_value() {
    let ok = gas(1.0, 0.0, 1.0);
    let (side, quantity, message) = rejected(gas(-1.0, 0.0, 1.0), ok);
    assert_eq!((side, quantity), ("left", "rho"));
    assert!(message.contains("rho = -1"), "{message}");
    let (side, quantity, message) = rejected(ok, gas(1.0, 0.0, f64::NAN));
    assert_eq!((side, quantity), ("right", "p"));
    assert!(message.contains("p = NaN"), "{message}");
    let (_, quantity, message) = rejected(ok, GasState::new(1.0, 0.0, 1.0, 1.0));
    assert_eq!(quantity, "gamma");
    assert!(message.contains("gamma = 1 "), "{message}");
    assert_eq!(rejected(GasState::new(1.0, 0.0, 1.0, 0.5), ok).1, "gamma");
    assert_eq!(
        rejected(GasState::new(1.0, 0.0, 1.0, f64::INFINITY), ok).1,
        "gamma"
    );
    assert_eq!(rejected(gas(1.0, f64::NAN, 1.0), ok).1, "u");
    assert_eq!(rejected(gas(0.0, 0.0, 1.0), ok).1, "rho");
    assert_eq!(rejected(gas(1.0, 0.0, 0.0), ok).1, "p");
    assert_eq!(rejected(gas(1.0, 0.0, -2.0), ok).1, "p");
    assert_eq!(rejected(gas(f64::INFINITY, 0.0, 1.0), ok).1, "rho");
    // c = sqrt(1e17 * 1e600) overflows; c = 1e300 is finite, but 2c / (gamma - 1) is not.
    let (_, quantity, message) = rejected(GasState::new(1e-300, 0.0, 1e300, 1e17), ok);
    assert_eq!(quantity, "sound speed");
    assert!(message.contains("sound speed = inf"), "{message}");
    let (_, quantity, message) = rejected(ok, GasState::new(1e-300, 0.0, 1e300, 1.0 + 1e-12));
    assert!(quantity.starts_with("escape speed"), "{quantity}");
    assert!(message.contains("= inf"), "{message}");
    // c = sqrt(1.4 * 1e600) = 1.18e300 is finite although gamma p / rho is not: accepted.
    assert!(solve(gas(1e-300, 0.0, 1e300), ok).is_ok());
}

// ---- global conservation ---------------------------------------------------------------

/// `integral of U(x, 1) dx` over `[-X, X]` must equal `X (U_L + U_R) + F(U_L) - F(U_R)` for
/// `X` beyond the extreme speeds. Integrated piecewise between wave speeds with 5-point
/// Gauss-Legendre, exact for the polynomial fans of gamma in {1.4, 1.5, 5/3, 2, 3}.
/// Returns the largest relative error over mass, momentum and energy.
fn conservation_error(s: &RiemannSolution) -> f64 {
    const NODES: [(f64, f64); 5] = [
        (0.0, 0.568_888_888_888_888_9),
        (-0.538_469_310_105_683, 0.478_628_670_499_366_5),
        (0.538_469_310_105_683, 0.478_628_670_499_366_5),
        (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
        (0.906_179_845_938_664, 0.236_926_885_056_189_1),
    ];
    let (left, right) = (s.left_state(), s.right_state());
    let gamma_at = |xi: f64| {
        if xi <= s.u_star() {
            left.gamma
        } else {
            right.gamma
        }
    };
    let conserved = |w: Primitive, g: f64| {
        [
            w.rho,
            w.rho * w.u,
            w.p / (g - 1.0) + 0.5 * w.rho * w.u * w.u,
        ]
    };
    let flux = |st: GasState| {
        let e = st.p / (st.gamma - 1.0) + 0.5 * st.rho * st.u * st.u;
        [
            st.rho * st.u,
            st.rho * st.u * st.u + st.p,
            st.u * (e + st.p),
        ]
    };
    let prim = |st: GasState| Primitive {
        rho: st.rho,
        u: st.u,
        p: st.p,
    };
    let (smin, smax) = s.extreme_speeds();
    let x = 1.5 * smin.abs().max(smax.abs()) + 1.0;
    let mut breaks = vec![-x, x, s.u_star()];
    for wave in [s.left_wave(), s.right_wave()] {
        breaks.extend([wave.head(), wave.tail()]);
    }
    breaks.sort_by(f64::total_cmp);
    let mut integral = [0.0; 3];
    for pair in breaks.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        for (node, weight) in NODES {
            let xi = 0.5 * (a + b) + 0.5 * (b - a) * node;
            let u = conserved(s.sample(xi), gamma_at(xi));
            for k in 0..3 {
                integral[k] += 0.5 * (b - a) * weight * u[k];
            }
        }
    }
    let (ul, ur) = (
        conserved(prim(left), left.gamma),
        conserved(prim(right), right.gamma),
    );
    let (fl, fr) = (flux(left), flux(right));
    (0..3)
        .map(|k| {
            let expected = x * (ul[k] + ur[k]) + fl[k] - fr[k];
            let scale = x * (ul[k].abs() + ur[k].abs()) + fl[k].abs() + fr[k].abs();
            (integral[k] - expected).abs() / scale
        })
        .fold(0.0, f64::max)
}

#[test]
fn toro_tests_and_vacuum_cases_conserve_mass_momentum_and_energy() {
    let mut cases: Vec<RiemannSolution> = (1..=5).map(toro_test).collect();
    cases.push(solved(gas(1.0, 0.5, 1.0), GasState::vacuum(AIR)));
    cases.push(solved(
        GasState::vacuum(AIR),
        GasState::new(2.0, -0.3, 0.7, 5.0 / 3.0),
    ));
    cases.push(solved(gas(1.0, -4.0, 0.4), gas(1.0, 4.0, 0.4)));
    cases.push(solved(
        gas(1.0, 0.0, 1.0),
        GasState::new(0.125, 0.0, 0.1, 5.0 / 3.0),
    ));
    cases.push(solved(
        GasState::new(1.0, -1.0, 0.4, 3.0),
        GasState::new(0.5, 1.5, 0.3, 1.5),
    ));
    for s in cases {
        let error = conservation_error(&s);
        assert!(error < 1e-12, "conservation error {error:e} for {s:?}");
    }
}

// ---- property tests --------------------------------------------------------------------

fn config(cases: u32) -> Config {
    Config {
        cases,
        failure_persistence: Some(Box::new(
            proptest::test_runner::FileFailurePersistence::WithSource("proptest-regressions"),
        )),
        max_global_rejects: 1_000_000,
        ..Config::default()
    }
}

fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.log10()..hi.log10()).prop_map(|e| 10f64.powf(e))
}

/// rho, p log-uniform in [1e-3, 1e3], u uniform in [-10, 10], gamma uniform in [1.1, 3].
fn gas_state() -> impl Strategy<Value = GasState> {
    (
        log_uniform(1e-3, 1e3),
        -10.0..10.0f64,
        log_uniform(1e-3, 1e3),
        1.1..3.0f64,
    )
        .prop_map(|(rho, u, p, gamma)| GasState { rho, u, p, gamma })
}

pub(super) fn relative(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / a.abs().max(b.abs())
    }
}

/// `ln(a / b)`: of the quotient where it is a normal number, else the difference of logarithms.
pub(super) fn ln_ratio(a: f64, b: f64) -> f64 {
    let q = a / b;
    if q.is_normal() {
        q.ln()
    } else {
        a.ln() - b.ln()
    }
}

/// `2c / (gamma - 1)` of a sampled state, with `c = sqrt(gamma) sqrt(p) / sqrt(rho)` (finite
/// for any normal `p` and `rho`).
fn escape_speed(w: Primitive, gamma: f64) -> f64 {
    2.0 * gamma.sqrt() * (w.p.sqrt() / w.rho.sqrt()) / (gamma - 1.0)
}

/// Largest mismatch of the mass, momentum and energy fluxes through a shock at `speed` between
/// `ahead` and `behind` (Rankine-Hugoniot in the shock frame), relative to the magnitudes the
/// reported values carry (a velocity `u - speed` known only to the rounding of `|u| + |speed|`).
///
/// Computed in units of the `behind` state (`rho_b`, `p_b`, `sqrt(p_b / rho_b)`), where every
/// ratio is bounded across a shock, so no scale of the states overflows.
pub(super) fn rankine_hugoniot_residual(
    ahead: Primitive,
    behind: Primitive,
    gamma: f64,
    speed: f64,
) -> f64 {
    let unit = behind.p.sqrt() / behind.rho.sqrt();
    // [flux, magnitude] of mass, momentum, energy.
    let fluxes = |w: Primitive| {
        let (rho, p) = (w.rho / behind.rho, w.p / behind.p);
        let (v, size) = ((w.u - speed) / unit, (w.u.abs() + speed.abs()) / unit);
        let h = gamma / (gamma - 1.0) * p / rho;
        let m = rho * v;
        [
            [m, rho * size],
            [m * v + p, rho * v.abs() * size + p],
            [m * (h + 0.5 * v * v), rho * size * (h + 1.5 * v * v)],
        ]
    };
    let (a, b) = (fluxes(ahead), fluxes(behind));
    (0..3)
        .map(|k| (a[k][0] - b[k][0]).abs() / (a[k][1] + b[k][1]))
        .fold(0.0, f64::max)
}

/// Largest change of the entropy (`|ln(s_b / s_a)|` for `s = p / rho^gamma`, a relative change)
/// and of the Riemann invariant `u + sign 2c / (gamma - 1)` (relative to `|u| + 2c/(gamma-1)`)
/// between `ahead` and `behind`, formed without `rho^gamma` or `c^2`.
pub(super) fn isentropic_residual(
    ahead: Primitive,
    behind: Primitive,
    gamma: f64,
    sign: f64,
) -> f64 {
    let entropy = (ln_ratio(behind.p, ahead.p) - gamma * ln_ratio(behind.rho, ahead.rho)).abs();
    let invariant = |w: Primitive| w.u + sign * escape_speed(w, gamma);
    let scale = |w: Primitive| w.u.abs() + escape_speed(w, gamma);
    let change = (invariant(ahead) - invariant(behind)).abs();
    entropy.max(change / scale(ahead).max(scale(behind)))
}

/// (Rankine-Hugoniot residual, isentropic residual) of both waves; also checks that `p` and
/// `u` are continuous across the contact and that the star regions sample as reported.
fn wave_residuals(s: &RiemannSolution) -> Result<(f64, f64), TestCaseError> {
    let (left, right) = (s.left_state(), s.right_state());
    let star_left = s.sample(0.5 * (s.left_wave().tail() + s.u_star()));
    let star_right = s.sample(0.5 * (s.right_wave().tail() + s.u_star()));
    prop_assert_eq!((star_left.p, star_left.u), (star_right.p, star_right.u));
    prop_assert_eq!(
        (star_left.rho, star_right.rho),
        (s.rho_star_left(), s.rho_star_right())
    );
    let mut rh = 0.0_f64;
    let mut isentropic = 0.0_f64;
    for (state, wave, star, sign) in [
        (left, s.left_wave(), star_left, 1.0),
        (right, s.right_wave(), star_right, -1.0),
    ] {
        let ahead = Primitive {
            rho: state.rho,
            u: state.u,
            p: state.p,
        };
        match wave {
            Wave::Shock { speed } => {
                rh = rh.max(rankine_hugoniot_residual(ahead, star, state.gamma, speed));
            }
            Wave::Rarefaction { head, tail } => {
                for point in [0.1, 0.5, 0.9].map(|theta| s.sample(head + theta * (tail - head))) {
                    isentropic =
                        isentropic.max(isentropic_residual(ahead, point, state.gamma, sign));
                }
                isentropic = isentropic.max(isentropic_residual(ahead, star, state.gamma, sign));
            }
        }
    }
    Ok((rh, isentropic))
}

#[test]
fn shocks_satisfy_rankine_hugoniot_and_fans_are_isentropic_on_random_states() {
    const CASES: u32 = 20_000;
    let worst_rh = Cell::new(0.0_f64);
    let worst_isentropic = Cell::new(0.0_f64);
    let (accepted, most_iterations) = (Cell::new(0), Cell::new(0));
    let rng = TestRng::deterministic_rng(RngAlgorithm::ChaCha);
    let mut runner = TestRunner::new_with_rng(config(CASES), rng);
    let result = runner.run(&(gas_state(), gas_state()), |(left, right)| {
        let s = solve(left, right).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assume!(!s.has_vacuum(), "vacuum cases are tested separately");
        let (rh, isentropic) = wave_residuals(&s)?;
        worst_rh.set(worst_rh.get().max(rh));
        worst_isentropic.set(worst_isentropic.get().max(isentropic));
        accepted.set(accepted.get() + 1);
        most_iterations.set(most_iterations.get().max(s.iterations()));
        prop_assert!(rh <= 1e-10, "Rankine-Hugoniot residual {:e}", rh);
        prop_assert!(isentropic <= 1e-10, "isentropic residual {:e}", isentropic);
        prop_assert!(s.iterations() <= 25, "{} iterations", s.iterations());
        Ok(())
    });
    eprintln!(
        "over {} non-vacuum random cases: largest Rankine-Hugoniot relative residual {:.3e}, \
         largest isentropic (entropy, Riemann invariant) relative residual {:.3e}, \
         most Newton iterations {}",
        accepted.get(),
        worst_rh.get(),
        worst_isentropic.get(),
        most_iterations.get(),
    );
    if let Err(error) = result {
        panic!("{error}");
    }
}

fn mirror(state: GasState) -> GasState {
    GasState {
        u: -state.u,
        ..state
    }
}

/// Gas states made to generate a vacuum: `u_R - u_L = (1 + k) (a_L + a_R)`.
fn vacuum_generating() -> impl Strategy<Value = (GasState, GasState)> {
    (gas_state(), gas_state(), 0.0..2.0f64, -5.0..5.0f64).prop_map(|(l, r, k, shift)| {
        let escape = |s: GasState| 2.0 * s.sound_speed() / (s.gamma - 1.0);
        let du = (1.0 + k) * (escape(l) + escape(r));
        (
            GasState {
                u: shift - 0.5 * du,
                ..l
            },
            GasState {
                u: shift + 0.5 * du,
                ..r
            },
        )
    })
}

fn solve_case(left: GasState, right: GasState) -> Result<RiemannSolution, TestCaseError> {
    solve(left, right).map_err(|e| TestCaseError::fail(format!("{left:?} {right:?}: {e}")))
}

fn side_of(state: GasState) -> Result<Side, TestCaseError> {
    Side::validated(state, "left", false).map_err(|e| TestCaseError::fail(e.to_string()))
}

/// Replace the left (`Some(0)`) or right (`Some(1)`) state by vacuum of the same gamma.
fn with_vacuum(left: GasState, right: GasState, side: Option<usize>) -> (GasState, GasState) {
    match side {
        Some(0) => (GasState::vacuum(left.gamma), right),
        Some(_) => (left, GasState::vacuum(right.gamma)),
        None => (left, right),
    }
}

fn vacuum_side() -> impl Strategy<Value = Option<usize>> {
    prop::sample::select(vec![None, Some(0), Some(1)])
}

/// rho, p log-uniform in [1e-30, 1e30], u in [-1e3, 1e3], gamma - 1 in [1e-3, 10].
fn wide_gas_state() -> impl Strategy<Value = GasState> {
    let wide = || log_uniform(1e-30, 1e30);
    (wide(), -1e3..1e3f64, wide(), log_uniform(1e-3, 10.0))
        .prop_map(|(rho, u, p, g)| GasState::new(rho, u, p, 1.0 + g))
}

/// Gammas whose fans are polynomial in xi of degree <= 9 (see `conservation_error`).
fn polynomial_gamma() -> impl Strategy<Value = f64> {
    prop::sample::select(vec![1.4, 1.5, 5.0 / 3.0, 2.0, 3.0])
}

proptest! {
    #![proptest_config(config(2000))]

    #[test]
    fn mirror_symmetry(
        left in gas_state(),
        right in gas_state(),
        thetas in prop::collection::vec(-0.2..1.2f64, 16),
    ) {
        let s = solve_case(left, right)?;
        let m = solve_case(mirror(right), mirror(left))?;
        prop_assert_eq!(m.p_star(), s.p_star());
        prop_assert_eq!(m.u_star(), -s.u_star());
        prop_assert_eq!(m.rho_star_left(), s.rho_star_right());
        prop_assert_eq!(m.rho_star_right(), s.rho_star_left());
        prop_assert_eq!(m.left_wave(), s.right_wave().mirrored());
        let (smin, smax) = s.extreme_speeds();
        prop_assert_eq!(m.extreme_speeds(), (-smax, -smin));
        for theta in thetas {
            let xi = smin + theta * (smax - smin);
            prop_assume!(xi != s.u_star());
            prop_assert_eq!(m.sample(-xi), s.sample(xi).mirrored(), "xi = {}", xi);
        }
    }

    #[test]
    fn pressure_function_is_increasing_concave_in_p_and_convex_in_ln_p(
        state in gas_state(),
        log_p in -8.0..8.0f64,
        log_step in -3.0..1.0f64,
    ) {
        let side = side_of(state)?;
        let (p, h) = (state.p * 10f64.powf(log_p), 10f64.powf(log_step));
        let f = |p: f64| side.pressure_function(p).0;
        let (below, at, above) = (f(p / (1.0 + h)), f(p), f(p * (1.0 + h)));
        let tolerance = 1e-12 * (below.abs() + at.abs() + above.abs());
        // Convex in ln p: equal steps in ln p.
        prop_assert!(at <= 0.5 * (below + above) + tolerance, "not convex in ln p");
        // Concave in p: the chord from p/(1+h) to p(1+h), evaluated at p, lies below f(p).
        let weight = (p - p / (1.0 + h)) / (p * (1.0 + h) - p / (1.0 + h));
        prop_assert!(at >= below + weight * (above - below) - tolerance, "not concave in p");
        prop_assert!(below < at && at < above, "not increasing");
        prop_assert!(side.pressure_function(p).1 > 0.0);
    }

    #[test]
    fn pressure_function_derivatives_in_ln_p_match_finite_differences(
        state in gas_state(),
        log_p in -4.0..4.0f64,
    ) {
        let side = side_of(state)?;
        let p = state.p * 10f64.powf(log_p);
        prop_assume!((p / state.p - 1.0).abs() > 1e-3); // the branches meet at p_K
        // Central differences in ln p with step h: F(p e^h) - F(p e^-h) over 2h.
        let h = 1e-5_f64;
        let (_, df, d2f) = side.pressure_function(p);
        let (f_minus, df_minus, _) = side.pressure_function(p * (-h).exp());
        let (f_plus, df_plus, _) = side.pressure_function(p * h.exp());
        prop_assert!(relative((f_plus - f_minus) / (2.0 * h), df) < 1e-7, "p f' = {}", df);
        prop_assert!(relative((df_plus - df_minus) / (2.0 * h), d2f) < 1e-6, "(p f')' = {}", d2f);
    }

    #[test]
    fn pressure_function_equals_toros_printed_form(
        state in gas_state(),
        log_p in -6.0..6.0f64,
    ) {
        // Toro eqs. (4.6)-(4.7) as printed, for ordinary states where nothing overflows.
        let side = side_of(state)?;
        let GasState { rho, p: pk, gamma: g, .. } = state;
        let p = pk * 10f64.powf(log_p);
        let toro = if p > pk {
            let (a, b) = (2.0 / ((g + 1.0) * rho), (g - 1.0) / (g + 1.0) * pk);
            (p - pk) * (a / (p + b)).sqrt()
        } else {
            let c = (g * pk / rho).sqrt();
            2.0 * c / (g - 1.0) * ((p / pk).powf((g - 1.0) / (2.0 * g)) - 1.0)
        };
        let (f, ..) = side.pressure_function(p);
        // The printed rarefaction form cancels near p = p_K: compare with its own rounding.
        let tolerance = 1e-13 * toro.abs() + 4.0 * f64::EPSILON * 2.0 * side.escape;
        prop_assert!((f - toro).abs() <= tolerance, "f = {}, Toro's form {}", f, toro);
    }

    #[test]
    fn extreme_but_valid_states_solve_and_sample_finite(
        left in wide_gas_state(),
        right in wide_gas_state(),
        vacuum in vacuum_side(),
    ) {
        let (left, right) = with_vacuum(left, right, vacuum);
        let solution = solve(left, right);
        // Near vacuum with gamma close to 1, p* can be below 1e-308 (e.g. 2.1e-386, checked
        // with an independent 50-digit solver): that is refused, never answered.
        prop_assume!(!matches!(solution, Err(RiemannError::Unrepresentable { .. })));
        let s = solve_case(left, right)?;
        prop_assert!(s.iterations() <= 30, "{} iterations", s.iterations());
        let (smin, smax) = s.extreme_speeds();
        for k in -2..=22 {
            let w = s.sample(smin + (smax - smin) * f64::from(k) / 20.0);
            prop_assert!(w.rho.is_finite() && w.u.is_finite() && w.p.is_finite(), "{:?}", w);
            prop_assert!(w.rho >= 0.0 && w.p >= 0.0, "{:?}", w);
        }
    }

    #[test]
    fn generated_vacuum_samples_finite_and_vanishes_continuously(
        (left, right) in vacuum_generating(),
    ) {
        let s = solve_case(left, right)?;
        prop_assert!(s.has_vacuum());
        prop_assert_eq!((s.p_star(), s.rho_star_left(), s.rho_star_right()), (0.0, 0.0, 0.0));
        let (front_left, front_right) = (s.left_wave().tail(), s.right_wave().tail());
        prop_assert!(front_left <= front_right);
        let (smin, smax) = s.extreme_speeds();
        for k in 0..=200 {
            let w = s.sample(smin - 1.0 + (smax - smin + 2.0) * f64::from(k) / 200.0);
            prop_assert!(w.rho.is_finite() && w.u.is_finite() && w.p.is_finite(), "{:?}", w);
        }
        for (front, gas_side, state) in [(front_left, -1.0, left), (front_right, 1.0, right)] {
            // Fan width c + 2c / (gamma - 1); at 1e-6 of it from the front the bracket of
            // eq. (4.56) is 1e-6, so rho / rho_K <= 1e-6 and p / p_K <= 1e-6 for gamma <= 3.
            let c = state.sound_speed();
            let width = c + 2.0 * c / (state.gamma - 1.0);
            let near = s.sample(front + gas_side * 1e-6 * width);
            prop_assert!(near.rho <= 1e-5 * state.rho, "{:?}", near);
            prop_assert!(near.p <= 1e-5 * state.p, "{:?}", near);
            prop_assert!((near.u - front).abs() <= 1e-5 * width + 1e-12 * front.abs());
            prop_assert_eq!(s.sample(front).rho, 0.0);
        }
    }

    #[test]
    fn polynomial_fan_cases_conserve_mass_momentum_and_energy(
        left in gas_state(),
        right in gas_state(),
        gammas in (polynomial_gamma(), polynomial_gamma()),
        vacuum in vacuum_side(),
    ) {
        let left = GasState { gamma: gammas.0, ..left };
        let right = GasState { gamma: gammas.1, ..right };
        let (left, right) = with_vacuum(left, right, vacuum);
        let error = conservation_error(&solve_case(left, right)?);
        prop_assert!(error < 1e-11, "conservation error {:e}", error);
    }
}
