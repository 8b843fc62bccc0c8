//! `gspm exact detonation`, driven as a user would, against an evaluation of the TNT slab's
//! detonation written here from the JWL parameters of the paper (section 5.3, eq. 27) alone:
//! the C-J point as the least Rayleigh-line speed on the products' Hugoniot (a golden-section
//! search), and the Taylor wave and the plateau by an RK4 march down the isentrope through it
//! (`de/drho = p/rho^2`) carrying the `C-` Riemann invariant (`du = -c drho/rho`). The harness
//! instead finds the C-J point by a scan and bisection, and uses the isentrope's closed form
//! with Gauss-Legendre quadrature, so the two share nothing but eq. (27).

use crate::cli::{Scratch, assert_refused, entries, gspm_in, num};
use serde_json::Value;

/// The paper's LLNL TNT set: A, B (Pa), R1, R2, omega, rho0 (kg/m^3); e0 (J/kg); D (m/s).
const A: f64 = 3.712e11;
const B: f64 = 3.231e9;
const R1: f64 = 4.15;
const R2: f64 = 0.95;
const OMEGA: f64 = 0.30;
const RHO0: f64 = 1630.0;
const E0: f64 = 4.29e6;
const D: f64 = 6930.0;

/// Eq. (27): `p = A (1 - w/(R1 V)) e^(-R1 V) + B (1 - w/(R2 V)) e^(-R2 V) + w rho e`.
fn pressure(rho: f64, e: f64) -> f64 {
    let v = RHO0 / rho;
    A * (1.0 - OMEGA / (R1 * v)) * (-R1 * v).exp()
        + B * (1.0 - OMEGA / (R2 * v)) * (-R2 * v).exp()
        + OMEGA * rho * e
}

/// `c^2 = (dp/drho)_e + p/rho^2 (dp/de)_rho` of eq. (27), the first term differentiated by
/// hand: `d/dV [A (1 - w/(R1 V)) e^(-R1 V)] = A e^(-R1 V) (w/(R1 V^2) + w/V - R1)`, and
/// `dV/drho = -V/rho`.
fn sound_speed(rho: f64, e: f64) -> f64 {
    let v = RHO0 / rho;
    let term = |k: f64, r: f64| k * (-r * v).exp() * (OMEGA / (r * v * v) + OMEGA / v - r);
    let dp_drho = -(v / rho) * (term(A, R1) + term(B, R2)) + OMEGA * e;
    (dp_drho + pressure(rho, e) / (rho * rho) * OMEGA * rho).sqrt()
}

/// The Hugoniot centred on `(p0 = 0, 1/rho0, e0)` with eq. (27), solved for `p` at `rho`:
/// `e = e0 + p/2 (1/rho0 - 1/rho)` substituted into eq. (27), which is linear in `p`.
fn hugoniot(rho: f64) -> (f64, f64) {
    let dv = 1.0 / RHO0 - 1.0 / rho;
    let cold = pressure(rho, 0.0);
    let p = (cold + OMEGA * rho * E0) / (1.0 - OMEGA * rho * dv / 2.0);
    (p, E0 + p / 2.0 * dv)
}

/// The C-J state `(D, rho, u, p, e)`: the Rayleigh speed `D^2 = p / (rho0^2 (1/rho0 - 1/rho))`
/// is least there (golden-section search in `rho`), and `u = D (1 - rho0/rho)`.
fn chapman_jouguet() -> (f64, f64, f64, f64, f64) {
    let speed = |rho: f64| {
        let (p, _) = hugoniot(rho);
        (p / (RHO0 * RHO0 * (1.0 / RHO0 - 1.0 / rho))).sqrt()
    };
    let (mut lo, mut hi) = (1.1 * RHO0, 2.0 * RHO0);
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..200 {
        let (c1, c2) = (hi - g * (hi - lo), lo + g * (hi - lo));
        if speed(c1) < speed(c2) {
            hi = c2;
        } else {
            lo = c1;
        }
    }
    let rho = 0.5 * (lo + hi);
    let (p, e) = hugoniot(rho);
    let d = speed(rho);
    (d, rho, d * (1.0 - RHO0 / rho), p, e)
}

/// March `(e, u)` down the isentrope from the C-J point to `rho_end` (RK4 in `rho`):
/// `de/drho = p/rho^2`, `du/drho = c/rho` (the `C-` invariant `u - integral c/rho drho`).
fn isentrope_down_to(rho_end: f64) -> (f64, f64) {
    let (_, rho_cj, u_cj, _, e_cj) = chapman_jouguet();
    let f = |rho: f64, e: f64| (pressure(rho, e) / (rho * rho), sound_speed(rho, e) / rho);
    let n = 20_000;
    let h = (rho_end - rho_cj) / n as f64;
    let (mut e, mut u) = (e_cj, u_cj);
    for i in 0..n {
        let rho = rho_cj + i as f64 * h;
        let k1 = f(rho, e);
        let k2 = f(rho + h / 2.0, e + h / 2.0 * k1.0);
        let k3 = f(rho + h / 2.0, e + h / 2.0 * k2.0);
        let k4 = f(rho + h, e + h * k3.0);
        e += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
        u += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
    }
    (e, u)
}

fn detonation_json(args: &[&str]) -> Value {
    let s = Scratch::new("detonation");
    let all: Vec<&str> = ["exact", "detonation"]
        .into_iter()
        .chain(args.iter().copied())
        .collect();
    let o = gspm_in(s.path(), &all);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{all:?}: {err}");
    assert!(entries(s.path()).is_empty(), "exact detonation wrote files");
    serde_json::from_str(&String::from_utf8_lossy(&o.stdout)).expect("stdout is JSON")
}

fn assert_rel(got: f64, want: f64, rel: f64, what: &str) {
    assert!(
        (got - want).abs() <= rel * want.abs(),
        "{what}: got {got}, want {want} (relative {rel})"
    );
}

#[test]
fn exact_detonation_cj_state_matches_an_independent_evaluation() {
    let v = detonation_json(&["--t", "12e-6", "--x", "0.08315"]);
    let (d, rho, u, p, e) = chapman_jouguet();
    let cj = &v["chapman_jouguet"];
    assert_rel(num(cj, "d"), d, 1e-9, "D_cj");
    assert_rel(num(cj, "rho"), rho, 1e-6, "rho_cj");
    assert_rel(num(cj, "u"), u, 1e-6, "u_cj");
    assert_rel(num(cj, "p"), p, 1e-6, "p_cj");
    assert_rel(num(cj, "e"), e, 1e-6, "e_cj");
    // The front runs at the programmed D = 6930 m/s, 1.2 m/s above D_cj: x = 0.08315 m at
    // 12 us lies between the Taylor wave's head (D_cj t = 0.083146 m) and the front
    // (D t = 0.08316 m), in the C-J state.
    assert_rel(num(&v, "front_speed"), D, 0.0, "D");
    let sample = &v["samples"][0];
    assert_eq!(sample["region"], "chapman-jouguet", "{sample}");
    assert_rel(num(sample, "p"), p, 1e-6, "p at 0.08315");
    assert_rel(num(sample, "rho"), rho, 1e-6, "rho at 0.08315");
}

#[test]
fn exact_detonation_taylor_wave_and_plateau_match_an_independent_evaluation() {
    let t = 12e-6;
    let v = detonation_json(&["--t", "12e-6", "--x", "0.05,-0.07,0.0,-0.09"]);
    let samples = v["samples"].as_array().expect("samples");
    // In the wave: on the isentrope through C-J, on the C- invariant, and on the C+
    // characteristic through the detonation point, x/t = u + c. The left half is the mirror.
    for (s, x) in samples[..2].iter().zip([0.05, -0.07f64]) {
        assert_eq!(s["region"], "taylor-wave", "{s}");
        let rho = num(s, "rho");
        let (e, u) = isentrope_down_to(rho);
        assert_rel(num(s, "e"), e, 1e-7, "e in the wave");
        assert_rel(num(s, "u"), x.signum() * u, 1e-6, "u in the wave");
        assert_rel(num(s, "p"), pressure(rho, e), 1e-7, "p in the wave");
        assert_rel(u + sound_speed(rho, e), x.abs() / t, 1e-6, "u + c = x/t");
    }
    // The plateau at rest: the invariant brings u to 0 at its density.
    let plateau = &v["plateau"];
    let rho_p = num(plateau, "rho");
    let (e_p, u_p) = isentrope_down_to(rho_p);
    assert!(
        u_p.abs() < 1e-6 * chapman_jouguet().2,
        "u at the plateau = {u_p}"
    );
    assert_rel(num(plateau, "e"), e_p, 1e-7, "e_plateau");
    assert_rel(
        num(plateau, "c"),
        sound_speed(rho_p, e_p),
        1e-7,
        "c_plateau",
    );
    assert_eq!(samples[2]["region"], "plateau");
    assert_rel(
        num(&samples[2], "p"),
        pressure(rho_p, e_p),
        1e-7,
        "p at x = 0",
    );
    assert_eq!(samples[2]["u"], 0.0);
    // Ahead of the left front (-D t = -0.08316 m): the unreacted explosive.
    assert_eq!(samples[3]["region"], "unreacted");
    assert_eq!(num(&samples[3], "rho"), RHO0);
    assert_eq!(num(&samples[3], "p"), 0.0);
    assert_eq!(num(&samples[3], "e"), E0);
}

#[test]
fn exact_detonation_help_says_json() {
    let s = Scratch::new("detonation-help");
    let o = gspm_in(s.path(), &["exact", "detonation", "--help"]);
    assert_eq!(o.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&o.stdout).contains("JSON"));
}

/// Bad input to `gspm exact detonation`: exit 2, a message naming the value, nothing written.
macro_rules! bad_detonation {
    ($name:ident, [$($arg:expr),* $(,)?], [$($needle:expr),* $(,)?]) => {
        #[test]
        fn $name() {
            assert_refused(stringify!($name), &["exact", "detonation", $($arg),*], &[$($needle),*]);
        }
    };
}

bad_detonation!(
    exact_detonation_t_zero,
    ["--t", "0", "--x", "0.01"],
    ["--t = 0", "> 0"]
);
bad_detonation!(
    exact_detonation_t_negative,
    ["--t", "-1e-6", "--x", "0.01"],
    ["--t = -0.000001"]
);
bad_detonation!(
    exact_detonation_t_past_the_ends,
    ["--t", "14.5e-6", "--x", "0.01"],
    ["--t = 0.0000145", "free ends", "no longer holds"]
);
bad_detonation!(
    exact_detonation_x_outside,
    ["--t", "1e-6", "--x", "0.01,0.2"],
    ["--x = 0.2", "outside the slab"]
);
bad_detonation!(
    exact_detonation_x_outside_left,
    ["--t", "1e-6", "--x", "-0.1000001"],
    ["--x = -0.1000001"]
);
bad_detonation!(
    exact_detonation_t_nan,
    ["--t", "nan", "--x", "0.01"],
    ["--t", "'nan'"]
);
bad_detonation!(
    exact_detonation_x_inf,
    ["--t", "1e-6", "--x", "inf"],
    ["--x", "'inf'"]
);
bad_detonation!(exact_detonation_no_x, ["--t", "1e-6"], ["--x"]);
bad_detonation!(exact_detonation_no_t, ["--x", "0.01"], ["--t"]);
