//! Measurements of a TNT-slab run ([`TntSlab`]) against the exact detonation reference.
//!
//! - **L1, L∞** of `p, rho, v, e` ([`crate::measure::norms`]) over two regions: *behind the front*
//!   ([`TntSlab::behind_front`]: the plateau and the Taylor wave, at least two kernel supports
//!   behind each front and clear of the free ends), the default keys `p, rho, v, e`; and *the
//!   whole slab* clear of the ends ([`TntSlab::clear_of_ends`]), keys `p.all, ...`, which
//!   includes the smeared front and the unreacted explosive ahead of it.
//! - **Peaks** `max p`, `max |v|`, `max rho`, `max e` over every particle (figures 15-18).
//! - **Front position**: where `p` falls through `p_cj / 2` searching inward from each end
//!   (linear interpolation between particles), minus `x_d +- D t`, signed so that a front
//!   ahead of `D t` is positive; the mean of the two fronts (only fronts at least one support
//!   from their end count).
//! - **Plateau**: volume-weighted means of `p` and `rho` over `|x - x_d| <= 0.8 c_plateau t`
//!   against the exact plateau (signed relative errors).
//! - **Fluctuation** of `q` (`p` or `rho`) behind the front: on each side, from the detonation
//!   point out to the particle of highest pressure, the exact profile rises monotonically, so
//!   any variation beyond the net rise is spurious:
//!   `(TV(q) - |q_last - q_first|) / (q_cj - q_plateau)` (0 for a monotone profile), averaged
//!   over the two sides; the **oscillation** of issue 14 is that of `p` summed over the sides.

use crate::eos::Jwl;
use crate::integrator::Budget;
use crate::measure::norms::{ErrorNorms, error_norms};
use crate::methods::{self, Method, RateInputs, Rates, Workspace};
use crate::neighbors::{NeighborSearch, Neighbours, SearchMethod};
use crate::particles::Particles;
use crate::problems::tnt_slab::TntSlab;
use crate::problems::tnt_slab::reference::{
    DetonationReference, DetonationSample, hugoniot_pressure,
};
use serde::Serialize;
use std::collections::BTreeMap;

/// The plateau is measured over `|x - x_d| <= PLATEAU_FRACTION c_plateau t`, inside the
/// quiescent region `|x - x_d| < c_plateau t`.
pub const PLATEAU_FRACTION: f64 = 0.8;

/// The flat top runs from the peak inward while `p` stays above this fraction of the peak.
pub const FLAT_TOP_LEVEL: f64 = 0.97;

/// The ends' band of the energy sources: particles within `END_BAND_H0 h0` of an end.
pub const END_BAND_H0: f64 = 4.0;

/// Largest value of each field over the particles.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Peaks {
    /// `max p` (Pa).
    pub p: f64,
    /// `max |v|` (m/s).
    pub v: f64,
    /// `max rho` (kg/m^3).
    pub rho: f64,
    /// `max e` (J/kg).
    pub e: f64,
}

/// The centre plateau against the exact one.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Plateau {
    /// Particles in `|x - x_d| <= 0.8 c_plateau t`.
    pub particles: usize,
    /// Volume-weighted mean pressure (Pa).
    pub p: f64,
    /// Volume-weighted mean density (kg/m^3).
    pub rho: f64,
    /// `(p - p_exact) / p_exact`.
    pub p_relative_error: f64,
    /// `(rho - rho_exact) / rho_exact`.
    pub rho_relative_error: f64,
}

/// Spurious variation behind the fronts (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Fluctuation {
    /// Of the pressure.
    pub p: f64,
    /// Of the density.
    pub rho: f64,
    /// The oscillation of p (issue 14): the excess variation of each side **summed** over the
    /// sides, over `p_cj - p_plateau` (twice [`Fluctuation::p`] when both sides are measured).
    pub oscillation: f64,
}

/// The flat top behind the right-hand front: from the particle of highest pressure inward, as
/// long as `p` stays above 97 % of that peak.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FlatTop {
    /// Its width (m).
    pub width: f64,
    /// `u + c - D` at its middle particle (m/s): negative when the flow behind the front is
    /// supersonic relative to it (a weak detonation), zero at the C-J point.
    pub sonic_excess: f64,
    /// Pressure at its middle particle (Pa).
    pub p: f64,
    /// Density of its middle particle over the density of its spacing,
    /// `rho_i (x_{i+1} - x_{i-1}) / (2 m_i)`: 1 when the density field follows the particles.
    pub density_over_spacing: f64,
}

/// The state of the particle of highest pressure right of `x_d` against the two curves a
/// steady front's state lies on: the Rayleigh line of the front speed `D`,
/// `p_R(rho) = rho0 D^2 (1 - rho0/rho)`, and the products' Hugoniot `p_H(rho)` (eq. 27 with
/// `e = e0 + p/2 (V0 - V)`). A weak detonation sits on both at `rho < rho_cj`; the C-J state on
/// both at `rho_cj`; a spike of partly burnt material on the Rayleigh line above the C-J point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PeakState {
    /// Its pressure (Pa).
    pub p: f64,
    /// Its density (kg/m^3).
    pub rho: f64,
    /// The Rayleigh line's pressure at its density (Pa).
    pub rayleigh_p: f64,
    /// The products' Hugoniot pressure at its density (Pa).
    pub hugoniot_p: f64,
}

/// Everything measured on one state.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DetonationMetrics {
    /// Time of the state.
    pub time: f64,
    /// Norms (keys `p, rho, v, e` behind the front, `p.all, ...` over the whole slab).
    pub errors: BTreeMap<String, ErrorNorms>,
    /// Particles behind the front.
    pub behind_particles: usize,
    /// Peaks.
    pub peaks: Peaks,
    /// Mean signed front position error (m), `None` when no front is measurable.
    pub front_position_error: Option<f64>,
    /// Numerical positions of the left and right fronts (m).
    pub fronts: (Option<f64>, Option<f64>),
    /// Centre plateau, `None` when it holds fewer than 3 particles.
    pub plateau: Option<Plateau>,
    /// Fluctuation behind the fronts, `None` when no side has 3 particles.
    pub fluctuation: Option<Fluctuation>,
    /// Flat top behind the right-hand front.
    pub flat_top: Option<FlatTop>,
    /// The right-hand peak's state against the Rayleigh line and the Hugoniot.
    pub peak_state: Option<PeakState>,
}

/// The quantities compared, in report order.
pub const QUANTITIES: [&str; 4] = ["p", "rho", "v", "e"];

/// The key in [`DetonationMetrics::errors`] of the errors of `q` over the whole slab clear of
/// the ends (the plain `q` is behind the front).
pub fn clear_of_ends_key(q: &str) -> String {
    format!("{q}.all")
}

fn field(s: &Particles, i: usize, q: &str) -> f64 {
    match q {
        "p" => s.p[i],
        "rho" => s.rho[i],
        "v" => s.v[i],
        _ => s.e[i],
    }
}

fn exact_field(s: &DetonationSample, q: &str) -> f64 {
    match q {
        "p" => s.p,
        "rho" => s.rho,
        "v" => s.u,
        _ => s.e,
    }
}

/// Measure `state` at time `t`.
pub fn measure(
    scene: &TntSlab,
    reference: &DetonationReference,
    state: &Particles,
    t: f64,
) -> DetonationMetrics {
    let n = state.len();
    let xd = scene.detonation_point;
    let exact: Vec<DetonationSample> = state
        .x
        .iter()
        .map(|&x| reference.sample(x - xd, t))
        .collect();
    let volume: Vec<f64> = (0..n).map(|i| state.volume(i).abs()).collect();
    let behind = |i: usize| scene.behind_front(state.x[i], t);
    let clear = |i: usize| scene.clear_of_ends(state.x[i], t);
    let mut errors = BTreeMap::new();
    for q in QUANTITIES {
        let num: Vec<f64> = (0..n).map(|i| field(state, i, q)).collect();
        let ex: Vec<f64> = exact.iter().map(|s| exact_field(s, q)).collect();
        if let Ok(e) = error_norms(&num, &ex, &volume, behind) {
            errors.insert(q.to_string(), e);
        }
        if let Ok(e) = error_norms(&num, &ex, &volume, clear) {
            errors.insert(clear_of_ends_key(q), e);
        }
    }
    let nan_max = |a: f64, b: f64| {
        if a.is_nan() || b.is_nan() {
            f64::NAN
        } else {
            a.max(b)
        }
    };
    let peaks = Peaks {
        p: state.p.iter().copied().fold(f64::NEG_INFINITY, nan_max),
        v: state.v.iter().map(|v| v.abs()).fold(0.0, nan_max),
        rho: state.rho.iter().copied().fold(f64::NEG_INFINITY, nan_max),
        e: state.e.iter().copied().fold(f64::NEG_INFINITY, nan_max),
    };
    let cj = reference.cj();
    let fronts = front_positions(scene, state, t, 0.5 * cj.p);
    let d_t = scene.detonation_speed * t;
    let mut front_errors = Vec::new();
    if let Some(r) = fronts.1 {
        front_errors.push(r - (xd + d_t));
    }
    if let Some(l) = fronts.0 {
        front_errors.push((xd - d_t) - l);
    }
    let front_position_error = (!front_errors.is_empty())
        .then(|| front_errors.iter().sum::<f64>() / front_errors.len() as f64);
    let (rho_p, p_p, c_p, _) = reference.plateau();
    let core: Vec<usize> = (0..n)
        .filter(|&i| (state.x[i] - xd).abs() <= PLATEAU_FRACTION * c_p * t && clear(i))
        .collect();
    let plateau = (core.len() >= 3).then(|| {
        let vol: f64 = core.iter().map(|&i| volume[i]).sum();
        let p = core.iter().map(|&i| state.p[i] * volume[i]).sum::<f64>() / vol;
        let rho = core.iter().map(|&i| state.rho[i] * volume[i]).sum::<f64>() / vol;
        Plateau {
            particles: core.len(),
            p,
            rho,
            p_relative_error: (p - p_p) / p_p,
            rho_relative_error: (rho - rho_p) / rho_p,
        }
    });
    let fluctuation = fluctuation(state, xd, (cj.p - p_p, cj.rho - rho_p));
    let flat_top = flat_top(state, xd, scene.detonation_speed);
    let peak_state = peak_state(scene, state);
    DetonationMetrics {
        time: t,
        errors,
        behind_particles: (0..n).filter(|&i| behind(i)).count(),
        peaks,
        front_position_error,
        fronts,
        plateau,
        fluctuation,
        flat_top,
        peak_state,
    }
}

fn peak_state(scene: &TntSlab, state: &Particles) -> Option<PeakState> {
    let xd = scene.detonation_point;
    let i = (0..state.len())
        .filter(|&i| state.x[i] >= xd)
        .max_by(|&a, &b| state.p[a].total_cmp(&state.p[b]))?;
    let (rho0, d, rho) = (scene.jwl.rho0, scene.detonation_speed, state.rho[i]);
    Some(PeakState {
        p: state.p[i],
        rho,
        rayleigh_p: rho0 * d * d * (1.0 - rho0 / rho),
        hugoniot_p: hugoniot_pressure(&scene.jwl, scene.e0, rho),
    })
}

fn flat_top(state: &Particles, xd: f64, d: f64) -> Option<FlatTop> {
    let right: Vec<usize> = (0..state.len()).filter(|&i| state.x[i] >= xd).collect();
    let (k_peak, &i_peak) = right
        .iter()
        .enumerate()
        .max_by(|a, b| state.p[*a.1].total_cmp(&state.p[*b.1]))?;
    let level = FLAT_TOP_LEVEL * state.p[i_peak];
    let mut k_end = k_peak;
    while k_end > 0 && state.p[right[k_end - 1]] >= level {
        k_end -= 1;
    }
    let mid = right[(k_end + k_peak) / 2];
    let spacing = if mid > 0 && mid + 1 < state.len() {
        0.5 * (state.x[mid + 1] - state.x[mid - 1])
    } else {
        f64::NAN
    };
    Some(FlatTop {
        width: state.x[i_peak] - state.x[right[k_end]],
        sonic_excess: state.v[mid] + state.c[mid] - d,
        p: state.p[mid],
        density_over_spacing: state.rho[mid] * spacing / state.m[mid],
    })
}

/// The same flat-top width for the exact profile at `t`: from the front inward to where the
/// Taylor wave falls below 97 % of the C-J pressure.
pub fn exact_flat_top_width(reference: &DetonationReference, t: f64) -> f64 {
    let level = FLAT_TOP_LEVEL * reference.cj().p;
    let front = reference.front_position(t);
    let (mut lo, mut hi) = (reference.fan_tail_speed() * t, front);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if reference.sample(mid, t).p >= level {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    front - 0.5 * (lo + hi)
}

/// Where `p` falls through `threshold`, searching inward from each end; a front closer than
/// one support `2 h0` (the nominal `h0`) to its end (or past it) is not measured.
fn front_positions(
    scene: &TntSlab,
    state: &Particles,
    t: f64,
    threshold: f64,
) -> (Option<f64>, Option<f64>) {
    let n = state.len();
    let xd = scene.detonation_point;
    let d_t = scene.detonation_speed * t;
    let (a, b) = scene.domain;
    let margin = 2.0 * scene.nominal_h0();
    let crossing = |i: usize, j: usize| {
        let (pi, pj) = (state.p[i], state.p[j]);
        state.x[i] + (threshold - pi) / (pj - pi) * (state.x[j] - state.x[i])
    };
    let right = (xd + d_t <= b - margin)
        .then(|| {
            (1..n)
                .rev()
                .take_while(|&i| state.x[i - 1] >= xd)
                .find(|&i| state.p[i - 1] >= threshold && state.p[i] < threshold)
                .map(|i| crossing(i - 1, i))
        })
        .flatten();
    let left = (xd - d_t >= a + margin)
        .then(|| {
            (0..n - 1)
                .take_while(|&i| state.x[i + 1] <= xd)
                .find(|&i| state.p[i + 1] >= threshold && state.p[i] < threshold)
                .map(|i| crossing(i + 1, i))
        })
        .flatten();
    (left, right)
}

/// `TV(q) - |q_last - q_first|`: the variation that a monotone profile would not have.
pub fn excess_variation(q: &[f64]) -> f64 {
    if q.len() < 2 {
        return 0.0;
    }
    let tv: f64 = q.windows(2).map(|w| (w[1] - w[0]).abs()).sum();
    tv - (q[q.len() - 1] - q[0]).abs()
}

fn fluctuation(state: &Particles, xd: f64, scale: (f64, f64)) -> Option<Fluctuation> {
    let n = state.len();
    let right: Vec<usize> = (0..n).filter(|&i| state.x[i] >= xd).collect();
    let left: Vec<usize> = (0..n).rev().filter(|&i| state.x[i] <= xd).collect();
    let mut sides = Vec::new();
    for side in [right, left] {
        let Some(k_max) = side
            .iter()
            .enumerate()
            .max_by(|a, b| state.p[*a.1].total_cmp(&state.p[*b.1]))
            .map(|(k, _)| k)
        else {
            continue;
        };
        if k_max + 1 < 3 {
            continue;
        }
        let window = &side[..=k_max];
        let p: Vec<f64> = window.iter().map(|&i| state.p[i]).collect();
        let rho: Vec<f64> = window.iter().map(|&i| state.rho[i]).collect();
        sides.push((
            excess_variation(&p) / scale.0,
            excess_variation(&rho) / scale.1,
        ));
    }
    (!sides.is_empty()).then(|| {
        let k = sides.len() as f64;
        let oscillation = sides.iter().map(|s| s.0).sum::<f64>();
        Fluctuation {
            p: oscillation / k,
            rho: sides.iter().map(|s| s.1).sum::<f64>() / k,
            oscillation,
        }
    })
}

/// The weak-detonation state of a programmed burn faster than `D_cj`: the intersection of
/// the Rayleigh line `p = rho0 D^2 (1 - V)` with the products' Hugoniot on the side of the
/// C-J point nearer `V = 1`, `(p, rho, u)`. A front forced at `D > D_cj` into explosive at
/// rest leaves this state behind it (the strong branch would be overtaken by the rarefaction
/// that brings the products to rest at the centre). `None` for `D <= D_cj`.
pub fn weak_detonation(jwl: &Jwl, e0: f64, d: f64, v_cj: f64) -> Option<(f64, f64, f64)> {
    let g = |v: f64| hugoniot_pressure(jwl, e0, jwl.rho0 / v) - jwl.rho0 * d * d * (1.0 - v);
    let (mut lo, mut hi) = (v_cj, 1.0 - 1e-12);
    if !(g(lo) < 0.0 && g(hi) > 0.0) {
        return None;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if g(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let v = 0.5 * (lo + hi);
    Some((
        hugoniot_pressure(jwl, e0, jwl.rho0 / v),
        jwl.rho0 / v,
        d * (1.0 - v),
    ))
}

/// Cells of the midpoint rule of [`EnergyBudget::exact_final_kinetic_per_mass`].
pub const EXACT_KINETIC_CELLS: usize = 20_000;

/// Exact kinetic energy of the slab (J per unit area) at `t`, by the midpoint rule on `cells`
/// cells over the slab.
pub fn exact_kinetic_energy(
    scene: &TntSlab,
    reference: &DetonationReference,
    t: f64,
    cells: usize,
) -> f64 {
    let (a, b) = scene.domain;
    let dx = (b - a) / cells as f64;
    (0..cells)
        .map(|k| {
            let x = a + (k as f64 + 0.5) * dx;
            let s = reference.sample(x - scene.detonation_point, t);
            0.5 * s.rho * s.u * s.u * dx
        })
        .sum()
}

/// The energy budget of a run, per unit mass and per initial volume.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EnergyBudget {
    /// Times of the whole time levels (s).
    pub time: Vec<f64>,
    /// Internal energy per unit mass (J/kg).
    pub internal_per_mass: Vec<f64>,
    /// Kinetic energy per unit mass (J/kg).
    pub kinetic_per_mass: Vec<f64>,
    /// Total energy per unit mass (J/kg).
    pub total_per_mass: Vec<f64>,
    /// Total mass per unit area (kg/m^2).
    pub mass: f64,
    /// Initial volume per unit area (m).
    pub initial_volume: f64,
    /// `max_t |E(t) - E(0)| / E(0)`.
    pub max_relative_drift: f64,
    /// `(E(t_last) - E(0)) / E(0)`, signed.
    pub final_relative_change: f64,
}

impl EnergyBudget {
    /// From the budgets of a run of `scene`.
    pub fn new(scene: &TntSlab, budgets: &[Budget]) -> Self {
        let mass = budgets.first().map(|b| b.mass).unwrap_or(f64::NAN);
        let per = |f: &dyn Fn(&Budget) -> f64| budgets.iter().map(|b| f(b) / mass).collect();
        let total: Vec<f64> = per(&|b| b.total_energy());
        let e0 = total.first().copied().unwrap_or(f64::NAN);
        Self {
            time: budgets.iter().map(|b| b.time).collect(),
            internal_per_mass: per(&|b| b.internal),
            kinetic_per_mass: per(&|b| b.kinetic),
            max_relative_drift: total
                .iter()
                .map(|e| ((e - e0) / e0).abs())
                .fold(0.0, f64::max),
            final_relative_change: total.last().map(|e| (e - e0) / e0).unwrap_or(f64::NAN),
            total_per_mass: total,
            mass,
            initial_volume: scene.domain.1 - scene.domain.0,
        }
    }

    /// Energy per initial volume (J/m^3) from a value per unit mass.
    pub fn per_initial_volume(&self, per_mass: f64) -> f64 {
        per_mass * self.mass / self.initial_volume
    }

    /// The exact kinetic energy per unit mass (J/kg) at the budget's last time level: the
    /// energy audit's reference for the run's final kinetic energy ([`exact_kinetic_energy`]
    /// on [`EXACT_KINETIC_CELLS`] cells over the run's mass). NaN for an empty budget.
    pub fn exact_final_kinetic_per_mass(
        &self,
        scene: &TntSlab,
        reference: &DetonationReference,
    ) -> f64 {
        match self.time.last() {
            Some(&t) => exact_kinetic_energy(scene, reference, t, EXACT_KINETIC_CELLS) / self.mass,
            None => f64::NAN,
        }
    }
}

/// Where the semi-discrete energy rate `dE/dt = sum_i m_i (v_i dv_i/dt + de_i/dt)` of a state
/// comes from (W per unit area, one sign convention: positive creates energy).
///
/// `kinetic` and `internal` split it into the work of the momentum equation
/// (`sum m_i v_i dv_i/dt`) and the internal-energy equation (`sum m_i de_i/dt`). `front` and
/// `behind` split it in space: the particle sums over the two regions separated at
/// `r_b = D t - 4 h0` from the detonation point, corrected by the physical energy flux `p v`
/// through the cut (the particle nearest it), so that an exact transfer between the regions
/// is not counted as a source; `ends` is the part within `4 h0` of a free end (included in
/// `front` or `behind`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EnergySources {
    /// Time of the state.
    pub time: f64,
    /// Total `dE/dt`.
    pub total: f64,
    /// `sum m_i v_i dv_i/dt`.
    pub kinetic: f64,
    /// `sum m_i de_i/dt`.
    pub internal: f64,
    /// Source in the front and ahead of it (`|x - x_d| > r_b`).
    pub front: f64,
    /// Source behind the front (`|x - x_d| <= r_b`).
    pub behind: f64,
    /// Particle sum over the particles within `4 h0` of either end (no flux correction).
    pub ends: f64,
}

/// Evaluate the rates of `state` (a synchronised snapshot at `t`) with `options` and split its
/// energy rate (see [`EnergySources`]).
pub fn energy_sources(
    scene: &TntSlab,
    options: &Method,
    state: &Particles,
    t: f64,
) -> Option<EnergySources> {
    let material = scene.material();
    let mut s = state.clone();
    let mut neighbours = Neighbours::default();
    NeighborSearch::new(SearchMethod::Sorted).band(&s.x, &s.h, &mut neighbours);
    let mut work = Workspace::default();
    let mut rates = Rates::default();
    methods::evaluate(
        options,
        &mut s,
        RateInputs {
            neighbours: &neighbours,
            material: &material,
            t,
            dt: scene.dt,
        },
        &mut work,
        &mut rates,
    )
    .ok()?;
    let xd = scene.detonation_point;
    let cut = scene.detonation_speed * t - scene.front_band();
    let (a, b) = scene.domain;
    let band = END_BAND_H0 * scene.nominal_h0();
    let near_end = |x: f64| x - a < band || b - x < band;
    let mut out = EnergySources {
        time: t,
        total: 0.0,
        kinetic: 0.0,
        internal: 0.0,
        front: 0.0,
        behind: 0.0,
        ends: 0.0,
    };
    for i in 0..s.len() {
        let k = s.m[i] * s.v[i] * rates.dv[i];
        let u = s.m[i] * rates.de[i];
        out.kinetic += k;
        out.internal += u;
        out.total += k + u;
        if (s.x[i] - xd).abs() <= cut {
            out.behind += k + u;
        } else {
            out.front += k + u;
        }
        if near_end(s.x[i]) {
            out.ends += k + u;
        }
    }
    if cut > 0.0 {
        // flux p v leaving the inner region through its two cuts (outward on each side)
        for side in [1.0, -1.0] {
            let target = xd + side * cut;
            if let Some(i) = (0..s.len())
                .min_by(|&i, &j| (s.x[i] - target).abs().total_cmp(&(s.x[j] - target).abs()))
            {
                let flux = side * s.p[i] * s.v[i];
                out.behind += flux;
                out.front -= flux;
            }
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn excess_variation_is_zero_for_monotone_profiles() {
        assert_eq!(excess_variation(&[1.0, 2.0, 2.0, 5.0]), 0.0);
        assert_eq!(excess_variation(&[5.0, 3.0, 1.0]), 0.0);
        assert_eq!(excess_variation(&[1.0, 3.0, 2.0, 4.0]), 2.0);
        assert_eq!(excess_variation(&[1.0]), 0.0);
    }

    #[test]
    fn weak_detonation_lies_between_cj_and_the_unreacted_state() {
        let jwl = Jwl::tnt_llnl();
        let reference = TntSlab::default().reference().unwrap();
        let cj = reference.cj();
        let v_cj = jwl.rho0 / cj.rho;
        let (p, rho, u) = weak_detonation(&jwl, Jwl::TNT_E0, 6930.0, v_cj).unwrap();
        assert!(p < cj.p && p > 0.9 * cj.p, "p = {p}");
        assert!(rho < cj.rho);
        // on the Rayleigh line and the mass balance
        let v = jwl.rho0 / rho;
        assert!((p - jwl.rho0 * 6930.0f64.powi(2) * (1.0 - v)).abs() < 1e-6 * p);
        assert!((u - 6930.0 * (1.0 - v)).abs() < 1e-9 * u);
        assert!(weak_detonation(&jwl, Jwl::TNT_E0, 0.999 * cj.d, v_cj).is_none());
    }

    #[test]
    fn exact_state_measures_as_exact() {
        // The exact profile sampled at the particles: zero errors behind the front, peaks at
        // the C-J state, front where the reference puts it, no fluctuation.
        let scene = TntSlab::default();
        let reference = scene.reference().unwrap();
        let t = 8e-6;
        let mut s = scene.particles();
        for i in 0..s.len() {
            let e = reference.sample(s.x[i], t);
            s.rho[i] = e.rho;
            s.v[i] = e.u;
            s.p[i] = e.p;
            s.e[i] = e.e;
        }
        let m = measure(&scene, &reference, &s, t);
        assert_eq!(m.errors["p"].linf, 0.0);
        assert_eq!(m.errors["v"].l1, 0.0);
        let cj = reference.cj();
        assert!(m.peaks.p <= cj.p && m.peaks.p > 0.99 * cj.p);
        assert!(m.front_position_error.unwrap().abs() < scene.dx());
        let plateau = m.plateau.unwrap();
        assert!(plateau.p_relative_error.abs() < 1e-12);
        let f = m.fluctuation.unwrap();
        assert!(f.p.abs() < 1e-12 && f.rho.abs() < 1e-12, "{f:?}");
        assert!(m.behind_particles > 400);
        // the exact peak is the C-J state, on the Rayleigh line (of D_cj; D is 1.2 m/s above
        // it) and on the Hugoniot; the highest-pressure particle lies up to dx behind the
        // front, in the Taylor wave (0.2 % below rho_cj at N = 1000)
        let ps = m.peak_state.unwrap();
        assert!((ps.rho - cj.rho).abs() < 3e-3 * cj.rho, "{ps:?}");
        assert!((ps.rayleigh_p - ps.p).abs() < 2e-3 * cj.p, "{ps:?}");
        assert!((ps.hugoniot_p - ps.p).abs() < 2e-3 * cj.p, "{ps:?}");
    }
}

#[cfg(test)]
#[path = "measure_hand_tests.rs"]
mod hand_tests;
