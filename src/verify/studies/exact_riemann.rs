//! The exact Riemann solver's own verification: Toro's tests 1-5 against the values printed in
//! his Table 4.3 (reference data typed into the catalog, not produced by this code), the
//! Rankine-Hugoniot and isentropic relations over seeded random states, and mirror symmetry.

use super::{StudyError, StudyResult};
use crate::report::{Report, round6, sci};
use crate::riemann::exact::{GasState, RiemannSolution, Wave, solve};
use serde::Deserialize;

/// One of Toro's tests with the values he prints (as text, so the last digit is known).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PrintedCase {
    /// Name, e.g. `toro-1`.
    pub name: String,
    /// Left state `[rho, u, p]`.
    pub left: [f64; 3],
    /// Right state `[rho, u, p]`.
    pub right: [f64; 3],
    /// Printed `[p*, u*, rho*L, rho*R]`.
    pub printed: [String; 4],
}

/// The study of kind `exact-riemann`.
pub struct ExactRiemann;

inventory::submit! { super::Kind::of::<ExactRiemann>() }

impl super::Study for ExactRiemann {
    const KIND: &'static str = "exact-riemann";
    type Params = Params;

    fn metrics(p: &Params, _name: &str) -> super::MetricNames {
        let mut m = super::MetricNames::new();
        m.add(WORST_PRINTED.to_string());
        for case in &p.cases {
            m.extend(case_keys(&case.name));
        }
        m.extend(RANDOM_KEYS.map(String::from));
        m
    }

    type Results = Results;

    fn evaluate(p: &Params, _name: &str, _runs: &super::StudyRuns) -> Result<Results, StudyError> {
        let printed: Vec<PrintedResult> = p
            .cases
            .iter()
            .map(|case| printed_case(case, p.gamma))
            .collect::<Result<_, _>>()?;
        Ok(Results {
            worst_printed: worst_printed(&printed),
            printed,
            random: random_checks(p)?,
        })
    }

    fn render(p: &Params, _name: &str, results: &Results) -> StudyResult {
        let mut r = Report::starting_with(intro());
        printed_section(&mut r, results);
        random_section(&mut r, p, &results.random);
        r.finish()
    }
}

/// What the study finds: each printed case against Toro's digits, and the checks over the
/// random states.
pub struct Results {
    /// Toro's tests, in the catalog's order.
    pub printed: Vec<PrintedResult>,
    /// The worst printed-digit error of the tests other than test 5 (judged by its relative
    /// error: its inputs are rounded), 0 without any.
    pub worst_printed: f64,
    /// The jump conditions, isentropic relations and mirror symmetry over random states.
    pub random: RandomChecks,
}

/// The worst printed-digit error of `cases` other than test 5, 0 without any.
fn worst_printed(cases: &[PrintedResult]) -> f64 {
    cases
        .iter()
        .filter(|c| c.name != "toro-5")
        .fold(0.0, |worst, c| worst.max(c.worst_digit_error))
}

/// One of Toro's tests solved and compared with his printed values.
pub struct PrintedResult {
    /// Its name, e.g. `toro-1`.
    pub name: String,
    /// The computed `[p*, u*, rho*L, rho*R]`.
    pub computed: [f64; 4],
    /// The printed values, as printed.
    pub printed: [String; 4],
    /// The worst error in half units of the last printed digit.
    pub worst_digit_error: f64,
    /// The worst relative error (against `max(|printed|, 1e-3)`).
    pub worst_relative_error: f64,
}

/// The largest residuals over the random states that do not generate vacuum.
pub struct RandomChecks {
    /// Rankine-Hugoniot: mass, momentum and energy flux in the shock frame.
    pub rankine_hugoniot: f64,
    /// Isentropic: `p / rho^gamma` and the Riemann invariant across each fan.
    pub isentropic: f64,
    /// Mirror symmetry: sides swapped, `u` negated.
    pub mirror: f64,
    /// The states that generate vacuum (skipped).
    pub vacuum: usize,
}

/// Parameters of the study.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    /// Ratio of specific heats of the printed cases.
    pub gamma: f64,
    /// The printed cases.
    pub cases: Vec<PrintedCase>,
    /// Number of random states for the jump-condition checks.
    pub random_cases: usize,
    /// Seed of the random states.
    pub seed: u64,
}

impl Default for Params {
    fn default() -> Self {
        Self {
            gamma: 1.4,
            cases: Vec::new(),
            random_cases: 2000,
            seed: 1,
        }
    }
}

/// A printed-digit error (in half units of the last printed digit) of at most this rounds to
/// the printed value: the solver reproduces every printed digit.
const REPRODUCES_PRINTED: f64 = 1.0;

/// The significant digits of the inputs of Toro's Table 4.1 (test 5's are rounded to them).
const TORO_INPUT_DIGITS: usize = 6;

/// Test 5's `(p*, u*)` from its rounded inputs, computed independently of this code (see
/// `verification/exact-riemann.toml` and `src/riemann/exact_tests.rs`).
const TORO_5_FROM_ROUNDED_INPUTS: (f64, f64) = (1691.647, 8.68977);

/// The random states: `rho` and `p` log-uniform in this range.
const RANDOM_RHO_P: (f64, f64) = (1e-3, 1e3);
/// The random states: `u` uniform in this range.
const RANDOM_U: (f64, f64) = (-10.0, 10.0);
/// The random states: `gamma` uniform in this range.
const RANDOM_GAMMA: (f64, f64) = (1.1, 3.0);

/// The metric of the worst printed-digit error of tests 1-4.
const WORST_PRINTED: &str = "toro.tests_1_4.worst_printed_digit_error";

/// The metrics of the random states: jump conditions, isentropic relations, mirror symmetry.
const RANDOM_KEYS: [&str; 3] = [
    "random.rankine_hugoniot_max",
    "random.isentropic_max",
    "random.mirror_max",
];

/// The metrics of one printed case: its printed-digit error and its relative error.
fn case_keys(case: &str) -> [String; 2] {
    [
        format!("{case}.printed_digit_error"),
        format!("{case}.relative_error"),
    ]
}

/// Half a unit of the last printed digit of `text`.
fn half_unit(text: &str) -> f64 {
    let decimals = text.split('.').nth(1).map(|d| d.len()).unwrap_or(0);
    0.5 * 10f64.powi(-(decimals as i32))
}

/// A small deterministic generator (SplitMix64) for reproducible random states.
struct SplitMix(u64);

impl SplitMix {
    fn next_unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }

    fn log_uniform(&mut self, lo: f64, hi: f64) -> f64 {
        (lo.ln() + (hi.ln() - lo.ln()) * self.next_unit()).exp()
    }
}

/// Largest relative residual of mass, momentum and energy flux across a shock of speed `s`
/// between `a` (ahead) and `b` (behind), in the shock frame.
fn rankine_hugoniot_residual(
    a: (f64, f64, f64),
    b: (f64, f64, f64),
    gamma: (f64, f64),
    s: f64,
) -> f64 {
    let flux = |(rho, u, p): (f64, f64, f64), g: f64| {
        let w = u - s;
        let e = p / ((g - 1.0) * rho);
        (rho * w, rho * w * w + p, w * (rho * (e + 0.5 * w * w) + p))
    };
    let (fa, fb) = (flux(a, gamma.0), flux(b, gamma.1));
    let rel = |x: f64, y: f64, scale: f64| (x - y).abs() / scale.max(f64::MIN_POSITIVE);
    let scale_m = fa.0.abs().max(a.0 * (a.1.abs() + s.abs()));
    let scale_p = fa.1.abs().max(a.2);
    let scale_e = fa.2.abs().max(b.2 * (b.1.abs() + s.abs()));
    rel(fa.0, fb.0, scale_m)
        .max(rel(fa.1, fb.1, scale_p))
        .max(rel(fa.2, fb.2, scale_e))
}

/// Residuals of one solution: (largest jump-condition residual, largest isentropic residual).
fn residuals(sol: &RiemannSolution, l: GasState, r: GasState) -> (f64, f64) {
    let mut rh: f64 = 0.0;
    let mut isen: f64 = 0.0;
    let c = |rho: f64, p: f64, g: f64| (g * p / rho).sqrt();
    for (side, wave, rho_star, sign) in [
        (l, sol.left_wave(), sol.rho_star_left(), -1.0),
        (r, sol.right_wave(), sol.rho_star_right(), 1.0),
    ] {
        let g = side.gamma;
        match wave {
            Wave::Shock { speed } => {
                let ahead = (side.rho, side.u, side.p);
                let behind = (rho_star, sol.u_star(), sol.p_star());
                rh = rh.max(rankine_hugoniot_residual(ahead, behind, (g, g), speed));
            }
            Wave::Rarefaction { .. } => {
                let entropy = |rho: f64, p: f64| p / rho.powf(g);
                let s0 = entropy(side.rho, side.p);
                isen = isen.max((entropy(rho_star, sol.p_star()) - s0).abs() / s0);
                // Riemann invariant carried through the fan: u - sign 2c/(gamma-1)
                let j = |u: f64, rho: f64, p: f64| u - sign * 2.0 * c(rho, p, g) / (g - 1.0);
                let j0 = j(side.u, side.rho, side.p);
                let scale = side.u.abs() + c(side.rho, side.p, g);
                isen = isen.max((j(sol.u_star(), rho_star, sol.p_star()) - j0).abs() / scale);
            }
        }
    }
    (rh, isen)
}

/// The report's introduction and the printed section's heading.
fn intro() -> String {
    format!(
        "The exact Riemann solver (`src/riemann/exact.rs`, Toro chapter 4: Newton iteration on the pressure \
         function, exact sampling, vacuum cases) checked three ways. Reproduce any row with \
         `gspm exact riemann --left RHO,U,P --right RHO,U,P`.\n\n## Toro's tests 1-5 (his Table 4.3)\n\n\
         Error unit: half a unit of the last digit Toro prints; a value of at most {REPRODUCES_PRINTED} means the solver \
         reproduces every printed digit. Test 5's printed row follows from the unrounded star states of tests 3 \
         and 4; its inputs in Table 4.1 are rounded to {TORO_INPUT_DIGITS} digits, which moves the root in the {TORO_INPUT_DIGITS}th digit (an \
         independent computation from the rounded inputs gives p* = {}, u* = {}), so test 5 is \
         judged by its relative error instead.\n\n",
        TORO_5_FROM_ROUNDED_INPUTS.0, TORO_5_FROM_ROUNDED_INPUTS.1,
    )
}

/// Toro's tests against his printed values: the table, each case's metrics and golden value,
/// and the worst printed-digit error of tests 1-4.
fn printed_section(r: &mut Report, results: &Results) {
    let rows: Vec<Vec<String>> = results.printed.iter().map(|c| printed_row(r, c)).collect();
    r.metric(WORST_PRINTED, results.worst_printed);
    r.table(
        &[
            "test",
            "p* (printed)",
            "u* (printed)",
            "rho*L (printed)",
            "rho*R (printed)",
            "worst error / half last digit",
            "worst relative error",
        ],
        &rows,
    );
}

/// One printed case's metrics, golden value and row.
fn printed_row(r: &mut Report, case: &PrintedResult) -> Vec<String> {
    let mut row = vec![case.name.clone()];
    for (value, printed) in case.computed.iter().zip(&case.printed) {
        row.push(format!("{value:.6} ({printed})"));
    }
    row.push(format!("{:.3}", case.worst_digit_error));
    row.push(sci(case.worst_relative_error));
    let [digit_key, relative_key] = case_keys(&case.name);
    r.metric(digit_key, case.worst_digit_error);
    r.metric(relative_key, case.worst_relative_error);
    r.golden(
        case.name.clone(),
        serde_json::json!(case.computed.iter().map(|v| round6(*v)).collect::<Vec<_>>()),
    );
    row
}

/// One printed case solved and compared with its printed values.
fn printed_case(case: &PrintedCase, gamma: f64) -> Result<PrintedResult, StudyError> {
    let gas = |s: [f64; 3]| GasState {
        rho: s[0],
        u: s[1],
        p: s[2],
        gamma,
    };
    let sol = solve(gas(case.left), gas(case.right)).map_err(|source| StudyError::Riemann {
        case: case.name.clone(),
        source,
    })?;
    let computed = [
        sol.p_star(),
        sol.u_star(),
        sol.rho_star_left(),
        sol.rho_star_right(),
    ];
    let mut worst_digit_error: f64 = 0.0;
    let mut worst_relative_error: f64 = 0.0;
    for (value, printed) in computed.iter().zip(&case.printed) {
        let target: f64 = printed.parse().map_err(|_| {
            StudyError::parameter(format!(
                "{}: printed value '{printed}' is not a number",
                case.name
            ))
        })?;
        worst_digit_error = worst_digit_error.max((value - target).abs() / half_unit(printed));
        worst_relative_error =
            worst_relative_error.max((value - target).abs() / target.abs().max(1e-3));
    }
    Ok(PrintedResult {
        name: case.name.clone(),
        computed,
        printed: case.printed.clone(),
        worst_digit_error,
        worst_relative_error,
    })
}

/// The jump conditions, isentropic relations and mirror symmetry over random states.
fn random_checks(p: &Params) -> Result<RandomChecks, StudyError> {
    let mut rng = SplitMix(p.seed);
    let (mut rh_max, mut isen_max, mut mirror_max) = (0.0f64, 0.0f64, 0.0f64);
    let mut vacuum = 0usize;
    for _ in 0..p.random_cases {
        let mut state = || GasState {
            rho: rng.log_uniform(RANDOM_RHO_P.0, RANDOM_RHO_P.1),
            u: RANDOM_U.0 + (RANDOM_U.1 - RANDOM_U.0) * rng.next_unit(),
            p: rng.log_uniform(RANDOM_RHO_P.0, RANDOM_RHO_P.1),
            gamma: RANDOM_GAMMA.0 + (RANDOM_GAMMA.1 - RANDOM_GAMMA.0) * rng.next_unit(),
        };
        let (l, r) = (state(), state());
        let random = |source| StudyError::Riemann {
            case: format!("random state {l:?} | {r:?}"),
            source,
        };
        let sol = solve(l, r).map_err(random)?;
        if sol.has_vacuum() {
            vacuum += 1;
            continue;
        }
        let (a, b) = residuals(&sol, l, r);
        rh_max = rh_max.max(a);
        isen_max = isen_max.max(b);
        let mirror = solve(GasState { u: -r.u, ..r }, GasState { u: -l.u, ..l }).map_err(random)?;
        let diff = ((mirror.p_star() - sol.p_star()) / sol.p_star())
            .abs()
            .max((mirror.u_star() + sol.u_star()).abs() / (1.0 + sol.u_star().abs()));
        mirror_max = mirror_max.max(diff);
    }
    Ok(RandomChecks {
        rankine_hugoniot: rh_max,
        isentropic: isen_max,
        mirror: mirror_max,
        vacuum,
    })
}

/// The random states' section and metrics.
fn random_section(out: &mut Report, p: &Params, checks: &RandomChecks) {
    let [rh_key, isen_key, mirror_key] = RANDOM_KEYS;
    out.metric(rh_key, checks.rankine_hugoniot);
    out.metric(isen_key, checks.isentropic);
    out.metric(mirror_key, checks.mirror);
    out.push(&format!(
        "\n## Jump conditions over {} random states\n\nSeed {}, rho and p log-uniform in [{:e}, {:e}], u uniform in [{}, {}], \
         gamma uniform in [{}, {}] on each side independently; {} states generate vacuum and are skipped here \
         (the unit tests cover them).\n\n",
        p.random_cases,
        p.seed,
        RANDOM_RHO_P.0,
        RANDOM_RHO_P.1,
        RANDOM_U.0,
        RANDOM_U.1,
        RANDOM_GAMMA.0,
        RANDOM_GAMMA.1,
        checks.vacuum
    ));
    out.table(
        &["check", "largest relative residual"],
        &[
            vec![
                "Rankine-Hugoniot (mass, momentum, energy flux in the shock frame)".into(),
                sci(checks.rankine_hugoniot),
            ],
            vec![
                "isentropic (p/rho^gamma and the Riemann invariant across each fan)".into(),
                sci(checks.isentropic),
            ],
            vec![
                "mirror symmetry (swap sides, negate u)".into(),
                sci(checks.mirror),
            ],
        ],
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn half_unit_of_the_last_printed_digit() {
        assert_eq!(half_unit("0.30313"), 0.5e-5);
        assert_eq!(half_unit("460.894"), 0.5e-3);
        assert_eq!(half_unit("2"), 0.5);
    }

    /// Test 5 is judged by its relative error, so its printed digits never make the worst of
    /// tests 1-4; the render writes what evaluate found.
    #[test]
    fn the_worst_printed_digit_leaves_test_5_out() {
        use crate::verify::studies::Study;
        let case = |name: &str, p_star: &str| PrintedCase {
            name: name.into(),
            left: [1.0, 0.0, 1.0],
            right: [0.125, 0.0, 0.1],
            printed: [
                p_star.into(),
                "0.92745".into(),
                "0.42632".into(),
                "0.26557".into(),
            ],
        };
        let p = Params {
            cases: vec![case("toro-1", "0.30313"), case("toro-5", "0.4")],
            random_cases: 10,
            ..Params::default()
        };
        let runs = crate::pipeline::Runs::execute(&crate::pipeline::Plan::new());
        let results = ExactRiemann::evaluate(&p, "exact-riemann", &runs.for_study(&[])).unwrap();
        assert!(results.printed[1].worst_digit_error > REPRODUCES_PRINTED);
        assert!(results.worst_printed <= REPRODUCES_PRINTED);
        let out = ExactRiemann::render(&p, "exact-riemann", &results);
        assert_eq!(out.metrics[WORST_PRINTED], results.worst_printed);
        assert_eq!(out.metrics["random.mirror_max"], results.random.mirror);
    }

    #[test]
    fn a_wrong_shock_speed_breaks_the_jump_conditions() {
        let l = GasState {
            rho: 1.0,
            u: 0.0,
            p: 1.0,
            gamma: 1.4,
        };
        let r = GasState {
            rho: 0.125,
            u: 0.0,
            p: 0.1,
            gamma: 1.4,
        };
        let sol = solve(l, r).unwrap();
        let Wave::Shock { speed } = sol.right_wave() else {
            panic!("Sod has a right shock")
        };
        let ahead = (r.rho, r.u, r.p);
        let behind = (sol.rho_star_right(), sol.u_star(), sol.p_star());
        assert!(rankine_hugoniot_residual(ahead, behind, (1.4, 1.4), speed) < 1e-12);
        assert!(rankine_hugoniot_residual(ahead, behind, (1.4, 1.4), speed * 1.01) > 1e-3);
    }
}
