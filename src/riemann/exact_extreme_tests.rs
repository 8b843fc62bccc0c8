//! The exact Riemann solver over the whole range of `f64`: densities and pressures log-uniform
//! in [1e-300, 1e300], `gamma - 1` log-uniform in [1e-9, 999] (so gamma in (1, 1e3]), each
//! side's velocity a Mach number in [-20, 20] times its sound speed. Every case either is
//! refused with an error, or its answer
//!
//! * satisfies the Rankine-Hugoniot relations across each shock and is isentropic (entropy and
//!   Riemann invariant) through each fan, with one `p*` and `u*` on both sides of the contact;
//! * samples to the initial states outside the waves, and to finite values everywhere;
//! * scales: with every density times `a` and every pressure times `b` (velocities times
//!   `sqrt(b / a)`), `u*` is `sqrt(b / a)` times the unscaled `u*`, to `TOLERANCE` times the
//!   velocities that make up `u*`.

use super::tests::{isentropic_residual, rankine_hugoniot_residual, relative};
use super::*;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestRng, TestRunner};
use std::cell::RefCell;

/// Cases run (a seeded, deterministic sample).
const CASES: u32 = 20_000;

/// Largest allowed residual: jump conditions, isentropic relations and the scaling of `u*`,
/// each relative to the magnitudes involved (see the residual functions).
const TOLERANCE: f64 = 1e-10;

/// Exponent range of densities and pressures.
const DECADES: f64 = 300.0;

fn state() -> impl Strategy<Value = GasState> {
    let decade = || -DECADES..DECADES;
    (decade(), decade(), -9.0..999f64.log10(), -20.0..20.0f64).prop_map(
        |(log_rho, log_p, log_gamma_minus_one, mach)| {
            let (rho, p) = (10f64.powf(log_rho), 10f64.powf(log_p));
            let gamma = 1.0 + 10f64.powf(log_gamma_minus_one);
            let c = GasState::new(rho, 0.0, p, gamma).sound_speed();
            GasState::new(rho, mach * c, p, gamma)
        },
    )
}

/// Exponents `(log10 a, log10 b)` that keep both sides' densities and pressures in range:
/// `theta` in [0, 1] places each in its feasible interval.
fn scale_exponents(left: GasState, right: GasState, theta: (f64, f64)) -> (f64, f64) {
    let place = |x: f64, y: f64, t: f64| {
        let (lo, hi) = (-DECADES - x.min(y), DECADES - x.max(y));
        lo + t * (hi - lo)
    };
    let log = |v: f64| v.log10();
    (
        place(log(left.rho), log(right.rho), theta.0),
        place(log(left.p), log(right.p), theta.1),
    )
}

/// The state with densities times `a = 10^log_a`, pressures times `b`, velocities times
/// `sqrt(b / a)`. Each factor (up to 1e600) is applied as two equal halves, each in range, and
/// so is every intermediate product (it lies between the value and the scaled value).
fn scaled(state: GasState, log_a: f64, log_b: f64) -> GasState {
    let twice = |value: f64, log_factor: f64| {
        let half = 10f64.powf(0.5 * log_factor);
        value * half * half
    };
    GasState::new(
        twice(state.rho, log_a),
        twice(state.u, 0.5 * (log_b - log_a)),
        twice(state.p, log_b),
        state.gamma,
    )
}

fn primitive(state: GasState) -> Primitive {
    Primitive {
        rho: state.rho,
        u: state.u,
        p: state.p,
    }
}

/// What the run saw: cases answered and refused (by reason), and the largest residuals.
#[derive(Default, Debug)]
struct Tally {
    answered: u32,
    vacuum: u32,
    refused: std::collections::BTreeMap<String, u32>,
    rankine_hugoniot: f64,
    isentropic: f64,
    scaling: f64,
    scaled_pairs: u32,
    most_iterations: usize,
}

/// The error's kind and quantity, e.g. `Unrepresentable(left star density)`.
fn reason(error: &RiemannError) -> String {
    match error {
        RiemannError::Unrepresentable { quantity, .. } => format!("Unrepresentable({quantity})"),
        RiemannError::InvalidState { quantity, .. } => format!("InvalidState({quantity})"),
        other => format!("{other:?}"),
    }
}

/// Jump-condition and isentropic residuals of both waves, from the reported star state.
fn residuals(s: &RiemannSolution) -> (f64, f64) {
    let (mut rh, mut isentropic) = (0.0_f64, 0.0_f64);
    let sides = [
        (s.left_state(), s.left_wave(), s.rho_star_left(), 1.0),
        (s.right_state(), s.right_wave(), s.rho_star_right(), -1.0),
    ];
    for (state, wave, rho_star, sign) in sides {
        let (ahead, gamma) = (primitive(state), state.gamma);
        let star = Primitive {
            rho: rho_star,
            u: s.u_star(),
            p: s.p_star(),
        };
        match wave {
            Wave::Shock { speed } => {
                rh = rh.max(rankine_hugoniot_residual(ahead, star, gamma, speed));
            }
            Wave::Rarefaction { head, tail } => {
                let inside = [0.1, 0.5, 0.9].map(|theta| s.sample(head + theta * (tail - head)));
                // A fan value that underflows (below 1e-308) has no relative accuracy left.
                let normal = |w: &Primitive| w.rho.is_normal() && w.p.is_normal();
                for point in inside.into_iter().filter(normal).chain([star]) {
                    isentropic = isentropic.max(isentropic_residual(ahead, point, gamma, sign));
                }
            }
        }
    }
    (rh, isentropic)
}

/// Outside the extreme speeds the initial states, and finite values everywhere across the
/// wave pattern.
fn check_samples(s: &RiemannSolution) -> Result<(), TestCaseError> {
    let (smin, smax) = s.extreme_speeds();
    let span = smax - smin;
    let beyond = span.max(smin.abs()).max(smax.abs()) * 1e-6 + f64::MIN_POSITIVE;
    prop_assert_eq!(s.sample(smin - beyond), primitive(s.left_state()));
    prop_assert_eq!(s.sample(smax + beyond), primitive(s.right_state()));
    for k in -2..=22 {
        let w = s.sample(smin + span * f64::from(k) / 20.0);
        prop_assert!(
            w.rho.is_finite() && w.u.is_finite() && w.p.is_finite(),
            "{:?}",
            w
        );
        prop_assert!(w.rho >= 0.0 && w.p >= 0.0, "{:?}", w);
    }
    Ok(())
}

/// A generated or initial vacuum: the positivity condition (Toro 4.82) indeed fails, and each
/// vacuum front is `u_K -/+ 2 c_K / (gamma_K - 1)`.
fn check_vacuum(s: &RiemannSolution) -> Result<(), TestCaseError> {
    let (l, r) = (s.left_state(), s.right_state());
    let escape = |g: GasState| 2.0 * g.sound_speed() / (g.gamma - 1.0);
    prop_assert!(r.u - l.u >= escape(l) + escape(r));
    prop_assert!(relative(s.left_wave().tail(), l.u + escape(l)) < 1e-15);
    prop_assert!(relative(s.right_wave().tail(), r.u - escape(r)) < 1e-15);
    Ok(())
}

/// `u*` in units of the velocities that make it up, `|u_L| + |u_R| + |u* - u_L| + |u* - u_R|`:
/// a number that scaling the states leaves unchanged. (The factor `sqrt(b / a)` itself may be
/// outside the range of `f64`, 1e-404 say, while both solutions are in range.)
fn relative_star_velocity(s: &RiemannSolution) -> f64 {
    let (l, r, u) = (s.left_state().u, s.right_state().u, s.u_star());
    let size = l.abs() + r.abs() + (u - l).abs() + (u - r).abs();
    u / size.max(f64::MIN_POSITIVE)
}

/// One case: solve, judge the answer or record the refusal, and compare with the scaled twin.
fn one_case(
    tally: &RefCell<Tally>,
    (left, right): (GasState, GasState),
    theta: (f64, f64),
) -> Result<(), TestCaseError> {
    let mut t = tally.borrow_mut();
    let s = match solve(left, right) {
        Ok(s) => s,
        Err(error) => {
            prop_assert!(
                !matches!(error, RiemannError::NoConvergence { .. }),
                "{:?} {:?}: {}",
                left,
                right,
                error
            );
            *t.refused.entry(reason(&error)).or_default() += 1;
            return Ok(());
        }
    };
    t.answered += 1;
    t.most_iterations = t.most_iterations.max(s.iterations());
    check_samples(&s)?;
    if s.has_vacuum() {
        t.vacuum += 1;
        check_vacuum(&s)?;
    } else {
        let (rh, isentropic) = residuals(&s);
        t.rankine_hugoniot = t.rankine_hugoniot.max(rh);
        t.isentropic = t.isentropic.max(isentropic);
        prop_assert!(rh <= TOLERANCE, "Rankine-Hugoniot {:e}: {:?}", rh, s);
        prop_assert!(
            isentropic <= TOLERANCE,
            "isentropic {:e}: {:?}",
            isentropic,
            s
        );
    }
    let (log_a, log_b) = scale_exponents(left, right, theta);
    if let Ok(twin) = solve(scaled(left, log_a, log_b), scaled(right, log_a, log_b)) {
        let residual = (relative_star_velocity(&twin) - relative_star_velocity(&s)).abs();
        t.scaled_pairs += 1;
        t.scaling = t.scaling.max(residual);
        prop_assert!(
            residual <= TOLERANCE,
            "u* scaling {:e}: {:?} {:?}",
            residual,
            s,
            twin
        );
    }
    Ok(())
}

#[test]
fn over_the_range_of_f64_every_answer_is_correct_or_an_error() {
    let tally = RefCell::new(Tally::default());
    let config = Config {
        cases: CASES,
        failure_persistence: None,
        ..Config::default()
    };
    let rng = TestRng::deterministic_rng(RngAlgorithm::ChaCha);
    let mut runner = TestRunner::new_with_rng(config, rng);
    let strategy = ((state(), state()), (0.0..=1.0f64, 0.0..=1.0f64));
    let result = runner.run(&strategy, |(states, theta)| one_case(&tally, states, theta));
    let t = tally.into_inner();
    eprintln!(
        "exact Riemann over 1e-300..1e300, gamma in (1, 1e3]: {} cases run, {} answered ({} \
         with vacuum), refused {:?}; largest Rankine-Hugoniot residual {:.3e}, largest \
         isentropic residual {:.3e}, largest u* scaling residual {:.3e} over {} scaled pairs, \
         most iterations {}",
        CASES,
        t.answered,
        t.vacuum,
        t.refused,
        t.rankine_hugoniot,
        t.isentropic,
        t.scaling,
        t.scaled_pairs,
        t.most_iterations,
    );
    if let Err(error) = result {
        panic!("{error}");
    }
    // Not vacuous: most cases are answered.
    assert!(t.answered >= CASES / 2, "{t:?}");
}

// ---- the cases of issue 12, item 4, against hand-derived values -------------------------

/// Root of an increasing `f` on `[lo, hi]` by plain bisection (independent of the solver).
fn bisect(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

fn air(rho: f64, p: f64) -> GasState {
    GasState::new(rho, 0.0, p, 1.4)
}

/// Left `(R, 0, R)` against right `(r, 0, r)` at rest, gamma 1.4, with `r / R` tiny: both
/// sound speeds are `sqrt(1.4)`, the left fan runs to within `(p* / p_L)^(1/7)` of vacuum, so
/// `u* = 2 c_L / (gamma - 1) = 2 sqrt(1.4) / 0.4` to rounding; the right shock driven at that
/// speed into `(r, 0, r)` has, with `pi = p* / r`, `u*^2 = 35 = (pi - 1)^2 / (1.2 (pi + 1/6))`
/// (Toro eq. 4.6 with `A = 2 / (2.4 r)`, `B = r / 6`), i.e. `pi^2 - 44 pi - 6 = 0`,
/// `pi = 22 + sqrt(490)`; behind it `rho*R = r (pi + 1/6) / (pi / 6 + 1)` (eq. 4.50) and
/// `ln rho*L = ln R + ln(p* / R) / 1.4` (eq. 4.53).
#[test]
fn a_dense_gas_expanding_into_a_near_vacuum_solves_at_any_scale() {
    let pi = 22.0 + 490f64.sqrt();
    for (big, small) in [(1e300, 1e-300), (1.0, 1e-200), (1e200, 1.0)] {
        let s = match solve(air(big, big), air(small, small)) {
            Ok(s) => s,
            Err(e) => panic!("({big:e}) against ({small:e}): {e}"),
        };
        let what = |q: &str| format!("{q} for ({big:e}) against ({small:e})");
        assert!(
            relative(s.u_star(), 2.0 * 1.4f64.sqrt() / 0.4) < 4e-16,
            "{}",
            what("u*")
        );
        assert!(relative(s.p_star(), pi * small) < 1e-15, "{}", what("p*"));
        let rho_right = small * (pi + 1.0 / 6.0) / (pi / 6.0 + 1.0);
        assert!(
            relative(s.rho_star_right(), rho_right) < 1e-15,
            "{}",
            what("rho*R")
        );
        let ln_rho_left = big.ln() + (s.p_star().ln() - big.ln()) / 1.4;
        assert!(
            relative(s.rho_star_left().ln(), ln_rho_left) < 1e-14,
            "{}",
            what("rho*L")
        );
        assert_eq!(s.sample(1e3), primitive(s.right_state()));
    }
}

/// Left `(1, 0, 1e300)` against right `(1, 0, 1e-300)`, gamma 1.4: `p_R / p*` is about 1e-600,
/// so the right shock is a strong one into cold gas, `u* = sqrt(2 p* / 2.4)` (eq. 4.6 with
/// `B`, `p_R` negligible), `rho*R = 6` (eq. 4.50's limit `(gamma + 1) / (gamma - 1)`), speed
/// `S = u* rho*R / (rho*R - rho_R) = 1.2 u*` (mass conservation); the left fan gives
/// `u* = 5 c_L (1 - (p* / p_L)^(1/7))` with `c_L = sqrt(1.4e300)`. With `pi = p* / p_L`:
/// `5 sqrt(1.4) (1 - pi^(1/7)) = sqrt(pi / 1.2)`, solved by bisection. Ahead of the shock the
/// samples are the right state, not vacuum.
#[test]
fn a_strong_shock_into_cold_gas_keeps_its_density_ratio_and_the_state_ahead() {
    let s = match solve(air(1.0, 1e300), air(1.0, 1e-300)) {
        Ok(s) => s,
        Err(e) => panic!("{e}"),
    };
    let pi = bisect(
        |pi| (pi / 1.2).sqrt() - 5.0 * 1.4f64.sqrt() * (1.0 - pi.powf(1.0 / 7.0)),
        0.0,
        1.0,
    );
    assert!(
        relative(s.p_star(), pi * 1e300) < 1e-14,
        "p* = {}",
        s.p_star()
    );
    let u = (pi / 1.2).sqrt() * 1e150;
    assert!(relative(s.u_star(), u) < 1e-14, "u* = {}", s.u_star());
    assert!(relative(s.rho_star_right(), 6.0) < 1e-15);
    assert!(relative(s.right_wave().head(), 1.2 * u) < 1e-14);
    for xi in [1.3 * u, 1e151, 1e200] {
        assert_eq!(s.sample(xi), primitive(s.right_state()), "xi = {xi:e}");
    }
}

/// Sod's states with gamma = 1e308. As gamma -> infinity, `z -> 1/2`, `beta -> 1`, and
/// `sqrt(gamma) f_K` tends to `2 sqrt(p_K / rho_K) (sqrt(p / p_K) - 1)` on a fan and
/// `(p - p_K) sqrt(2 / (rho_K (p + p_K)))` across a shock (eqs. 4.6-4.7; the neglected terms are
/// of relative size 1 / gamma = 1e-308). So `p*` solves `2 (sqrt(p) - 1) + (p - 0.1) sqrt(2 /
/// (0.125 (p + 0.1))) = 0`, `u* = 2 (1 - sqrt(p*)) / sqrt(gamma)`, and the star densities keep
/// the initial ones (`y^(1/gamma) -> 1`, `(y + beta) / (beta y + 1) -> 1`).
#[test]
fn gamma_near_the_largest_f64_has_the_incompressible_limit() {
    let gamma = 1e308;
    let s = match solve(
        GasState::new(1.0, 0.0, 1.0, gamma),
        GasState::new(0.125, 0.0, 0.1, gamma),
    ) {
        Ok(s) => s,
        Err(e) => panic!("{e}"),
    };
    let root = bisect(
        |p| 2.0 * (p.sqrt() - 1.0) + (p - 0.1) * (2.0 / (0.125 * (p + 0.1))).sqrt(),
        0.1,
        1.0,
    );
    assert!(
        relative(s.p_star(), root) < 1e-14,
        "p* = {}, limit {root}",
        s.p_star()
    );
    let u = 2.0 * (1.0 - root.sqrt()) / gamma.sqrt();
    assert!(
        relative(s.u_star(), u) < 1e-14,
        "u* = {:e}, limit {u:e}",
        s.u_star()
    );
    assert_eq!((s.rho_star_left(), s.rho_star_right()), (1.0, 0.125));
}
