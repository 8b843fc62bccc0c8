//! The shock-tube study (paper section 5.2, figures 7-10): every scheme variant on the paper's
//! uneven layout against the exact solution, the sensitivity to `h`, and the refinement study
//! `N = 400 k` with observed L1 orders.

use super::{StudyError, StudyResult};
use crate::integrator::run::RunRecord;
use crate::methods::Method;
use crate::neighbors::SearchMethod;
use crate::particles::Particles;
use crate::problems::Problem;
use crate::problems::riemann_tube::cfl::{dt_at_cfl, fastest_signal};
use crate::problems::riemann_tube::measure::{
    CONTACT_LEVELS, QUANTITIES, ShockMetrics, TV_EXCESS_RHO,
};
use crate::problems::riemann_tube::{
    PAPER_PARTICLES, PAPER_SPACING, RiemannScene, paper_split_text,
};
use crate::report::plot::{Band, Chart, Panels, Series, SeriesStyle};
use crate::report::{OrderCells, Report, joined, round6, sci};
use crate::riemann::exact::RiemannSolution;
use crate::run::output::budget_summaries;
use rayon::prelude::*;
use serde::Deserialize;
use std::collections::BTreeMap;

/// The study of kind `shock-tube`.
pub struct ShockTube;

impl super::Study for ShockTube {
    const KIND: &'static str = "shock-tube";
    type Params = Params;

    fn validate(p: &Params) -> Result<(), StudyError> {
        if !p.refinement_variants.is_empty() {
            super::need_two("refinement", p.refinement.len())?;
        }
        if !p.long_refinement_variants.is_empty() {
            super::need_two("long_refinement", p.long_refinement.len())?;
        }
        p.step_divisors.validate()?;
        if let Some(v) = p
            .eta_variants
            .iter()
            .find(|v| v.active_adaptive_h().is_none())
        {
            return Err(StudyError::parameter(format!(
                "eta_variants: '{v}' has no adaptive smoothing length"
            )));
        }
        if p.eta_values.iter().any(|&e| !(e > 0.0 && e.is_finite())) {
            return Err(StudyError::parameter(
                "eta_values: every value must be a positive finite number",
            ));
        }
        if p.step_cfl
            .iter()
            .chain(&p.step_dt)
            .any(|&x| !(x > 0.0 && x.is_finite()))
        {
            return Err(StudyError::parameter(
                "step_cfl and step_dt: every value must be a positive finite number",
            ));
        }
        if p.step_adaptive.iter().any(|&c| !(c > 0.0 && c <= 1.0)) {
            return Err(StudyError::parameter(
                "step_adaptive: every Courant number must be positive and at most one",
            ));
        }
        match p
            .step_toro
            .iter()
            .find(|&&n| RiemannScene::toro(n, p.step_toro_per_unit).is_none())
        {
            Some(n) => Err(StudyError::parameter(format!(
                "step_toro: no Toro test {n} with {} particles per unit",
                p.step_toro_per_unit
            ))),
            None => Ok(()),
        }
    }

    fn run(p: &Params, name: &str, _runs: &super::StudyRuns) -> Result<StudyResult, StudyError> {
        run(p, name)
    }
}

/// Parameters of the study.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    /// Scheme variants (names as `gspm run` writes them, e.g. `gspm-muscl`).
    pub variants: Vec<Method>,
    /// Variants of the refinement study.
    pub refinement_variants: Vec<Method>,
    /// Refinement factors `k` (`N = 400 k`).
    pub refinement: Vec<usize>,
    /// Variants of the long refinement (to N = 25 600 and beyond; none by default).
    pub long_refinement_variants: Vec<Method>,
    /// Refinement factors of the long refinement.
    pub long_refinement: Vec<usize>,
    /// Smoothing lengths of the sensitivity table (at `N = 400`).
    pub h_values: Vec<f64>,
    /// Variants of the sensitivity table.
    pub h_variants: Vec<Method>,
    /// `eta` of `rho h = eta m` for the adaptive-h sensitivity table (at `N = 400`).
    pub eta_values: Vec<f64>,
    /// Adaptive-h variants of that table.
    pub eta_variants: Vec<Method>,
    /// Variants of the step sweep: the plain form first, the forms that claim to improve on it
    /// after it (a "fix" must survive every step the first survives).
    pub step_variants: Vec<Method>,
    /// Courant numbers `C` of the step sweep (`dt = C h / c_max`, landing on `t_end`).
    pub step_cfl: Vec<f64>,
    /// Fixed steps `dt` of the step sweep.
    pub step_dt: Vec<f64>,
    /// Courant numbers `C` of the adaptive step of the sweep (`dt = C min_i h_i / (c_i +
    /// |v_i|)` before every step, as `gspm run --cfl C`).
    pub step_adaptive: Vec<f64>,
    /// Toro tests run at their base setting by the step sweep's variants.
    pub step_toro: Vec<usize>,
    /// Particles per unit length of those Toro tests.
    pub step_toro_per_unit: usize,
    /// Variants that run at the scene's step divided by a factor (the same at every N):
    /// canonical name -> factor. SPH with adaptive h resolves the left state several times
    /// finer than the paper's fixed h and is unstable at the paper's step.
    pub step_divisors: super::step_divisors::StepDivisors,
}

impl Params {
    /// The factor that `variant`'s step is divided by (1 unless listed).
    fn step_divisor(&self, variant: &Method) -> f64 {
        self.step_divisors.of(variant)
    }
}

/// The paper forms of SPH and GSPM.
fn paper_sph_and_gspm() -> Vec<Method> {
    use crate::methods::Scheme;
    vec![Method::paper(Scheme::Sph), Method::paper(Scheme::Gspm)]
}

impl Default for Params {
    fn default() -> Self {
        Self {
            variants: paper_sph_and_gspm(),
            refinement_variants: paper_sph_and_gspm(),
            refinement: vec![1, 2, 4, 8, 16],
            long_refinement_variants: vec![],
            long_refinement: vec![],
            h_values: vec![0.0075, 0.01, 0.015, 0.02, 0.03],
            h_variants: paper_sph_and_gspm(),
            step_variants: vec![],
            step_cfl: vec![],
            step_dt: vec![],
            step_adaptive: vec![],
            step_toro: vec![],
            step_toro_per_unit: 100,
            step_divisors: Default::default(),
            eta_values: vec![],
            eta_variants: vec![],
        }
    }
}

/// One run and its measurements.
struct Case {
    variant: String,
    record: RunRecord,
    metrics: Option<ShockMetrics>,
}

/// `variant` on `scene`, at the scene's step divided by `divisor`.
fn run_case(variant: &Method, scene: &RiemannScene, divisor: f64) -> Result<Case, StudyError> {
    let scene = &RiemannScene {
        dt: scene.dt / divisor,
        ..scene.clone()
    };
    let record = scene.run(*variant, &[], SearchMethod::Sorted);
    let metrics = match (&record.final_state, scene.exact()) {
        (Some(state), Ok(sol)) => Some(scene.measure_final(state, &sol)),
        _ => None,
    };
    Ok(Case {
        variant: variant.to_string(),
        record,
        metrics,
    })
}

fn nan_if_none(v: Option<f64>) -> f64 {
    v.unwrap_or(f64::NAN)
}

/// Where the 4:1 spacing jump sits at the end: between the last left-layout particle and the
/// first right-layout one, widened by one support on each side.
fn uneven_band(state: &Particles, scene: &RiemannScene) -> Band {
    let left_count = scene.left_particles();
    let a = state.x[left_count - 1] - 2.0 * scene.h;
    let b = state.x[left_count] + 2.0 * scene.h;
    Band {
        x0: a,
        x1: b,
        label: format!("layout's {} spacing jump (±2h)", paper_split_text()),
    }
}

/// Run the study named `name` (the stem of its profile charts' files).
pub fn run(p: &Params, name: &str) -> Result<StudyResult, StudyError> {
    let scene = RiemannScene::paper(1);
    let sol = scene.exact().map_err(|source| StudyError::Riemann {
        case: scene.name.into(),
        source,
    })?;
    let mut r = Report::starting_with(intro(&scene, &sol));
    if let Some(listed) = p.step_divisors.describe() {
        r.push(&format!(
            "Steps: every variant runs at the scene's dt except {listed} (the same factor at \
             every N; `step_divisors` in the study's catalog file).\n\n"
        ));
    }
    // what a non-conservative form gains when its free end particles stay put like walls:
    // the net end force p_L - p_R over the run
    r.metric(
        "walls.momentum",
        (scene.left.p - scene.right.p) * scene.t_end,
    );
    // the N = 400 comparison
    let cases: Vec<Result<Case, StudyError>> = p
        .variants
        .par_iter()
        .map(|v| run_case(v, &scene, p.step_divisor(v)))
        .collect();
    let cases: Vec<Case> = cases.into_iter().collect::<Result<_, _>>()?;
    r.push(
        &super::coverage::Coverage::of(
            &cases.iter().map(|c| c.variant.clone()).collect::<Vec<_>>(),
            |_| None,
        )
        .markdown("the comparison", "the study's catalog file", "variants"),
    );
    comparison_section(&mut r, &cases, &scene);
    against_sph(&mut r, &cases);
    profile_charts(&mut r, name, &cases, &scene, &sol);
    if !p.h_variants.is_empty() {
        h_sensitivity_section(&mut r, p, &scene)?;
    }
    eta_sensitivity_section(&mut r, p, &scene)?;
    if !p.refinement_variants.is_empty() {
        refinement_section(&mut r, &Refinement::standard(p, name))?;
    }
    if !p.long_refinement_variants.is_empty() {
        refinement_section(&mut r, &Refinement::long(p, name))?;
    }
    let steps = step_section(&mut r, p, &scene, &sol);
    let findings = findings(&r.metrics, steps.as_ref());
    r.push(&findings);
    Ok(r.finish())
}

/// `(rho, p, e)` of a side of the tube, as the intro writes it.
fn side_text(scene: &RiemannScene, side: &crate::riemann::exact::GasState) -> String {
    let e = scene.gas().energy(side.rho, side.p);
    format!("({}, {}, {})", side.rho, side.p, round6(e))
}

fn intro(scene: &RiemannScene, sol: &RiemannSolution) -> String {
    let window = scene.window(scene.t_end);
    let (left, right) = (
        scene.left_particles(),
        scene.particle_count() - scene.left_particles(),
    );
    let steps = (scene.t_end / scene.dt).round();
    format!(
        "The paper's shock tube: {left} particles spaced {} on the left, {right} spaced {} on the right, \
         equal masses {}, left (rho, p, e) = {}, right {}, gamma = {}, \
         h = {} fixed (Liu & Liu's value; the paper's 'average distance between adjacent particles' is \
         ambiguous, see the sensitivity table), dt = {}, {steps} steps to t = {}, free ends. Exact solution: \
         p* = {:.5}, u* = {:.5}, rho*L = {:.5}, rho*R = {:.5}. Errors are measured in the window \
         [{:.4}, {:.4}] that the free-end rarefactions (speed c of each end state) plus one support 2h \
         have not reached by t = {}; every wave of the Riemann problem is inside it.\n\n\
         Variants: `sph` = Liu & Liu's SPH (summation density, Monaghan viscosity {viscosity}, physical c); \
         `sph+book-c` = the same with the book's viscosity sound speed sqrt((gamma-1)e); `cspm` = eqs 11-13 \
         without viscosity; `cspm+av` = with SPH's viscosity; `gspm` = eqs 15-23 as written; `gspm-muscl` = \
         the same with limited linear reconstruction of the interface states; `gspm-interface-energy` = eq. 23 \
         with p* inside the sum; `gspm-conservative+summation` = pairwise antisymmetric exchange through p*, v* \
         with summation density; `gspm-conservative-muscl+summation` = that with the limited reconstruction \
         (see `src/methods/`).\n\n\
         Reproduce a row: `gspm run shock-tube --scheme <variant options> --out DIR` (e.g. \
         `--scheme gspm --reconstruction linear`, `--scheme gspm --gspm-form conservative --density summation`).\n\n",
        round6(PAPER_SPACING.0),
        round6(PAPER_SPACING.1),
        round6(scene.left.rho * PAPER_SPACING.0),
        side_text(scene, &scene.left),
        side_text(scene, &scene.right),
        scene.gamma,
        scene.h,
        scene.dt,
        scene.t_end,
        sol.p_star(),
        sol.u_star(),
        sol.rho_star_left(),
        sol.rho_star_right(),
        window.0,
        window.1,
        scene.t_end,
        viscosity = super::prose::viscosity_coefficients(),
    )
}

/// The N = 400 table: errors, shape measures and drifts of every variant, and its breakdowns.
fn comparison_section(r: &mut Report, cases: &[Case], scene: &RiemannScene) {
    let mut rows = Vec::new();
    let mut failures = Vec::new();
    for c in cases {
        match &c.metrics {
            Some(m) => rows.push(comparison_row(r, c, m)),
            None => failures.push(breakdown(r, c)),
        }
    }
    r.push(&format!(
        "## N = {}: errors in the window\n\n",
        scene.particle_count()
    ));
    r.table(
        &[
            "variant",
            "L1 rho",
            "L1 v",
            "L1 p",
            "L1 e",
            "L∞ rho / v / p / e",
            "shock pos. err.",
            "contact width",
            "over/under rho",
            "over/under v",
            "TV excess rho",
            "drift mass / momentum / energy",
        ],
        &rows,
    );
    let initial = scene.particles();
    let momentum: f64 = (0..initial.len())
        .map(|i| initial.m[i] * initial.v[i])
        .sum();
    r.push(&format!(
        "\nShock position: where p crosses the mean of p* and the pre-shock pressure, minus the exact x0 + S t. \
         Contact width: extent of the particles whose density lies between {} % and {} % of the jump. \
         Over/undershoot: largest excursion beyond the exact solution's range over [x - 2h, x + 2h], relative to \
         the exact range in the window. TV excess: {TV_EXCESS_RHO} over the window's particles \
         (the number for 'non-physical fluctuations'; smearing lowers it, oscillations raise it). Drifts: \
         relative mass change, largest absolute momentum change (initially {momentum}), largest relative change of \
         total energy over the run.\n\n",
        round6(100.0 * CONTACT_LEVELS.0),
        round6(100.0 * CONTACT_LEVELS.1),
    ));
    if !failures.is_empty() {
        r.push("Breakdowns:\n\n");
        r.push(&failures.join("\n"));
        r.push("\n\n");
    }
}

/// A run that broke down: its metrics and golden value, and its line of the report.
fn breakdown(r: &mut Report, c: &Case) -> String {
    let v = &c.variant;
    let f = c
        .record
        .failure
        .expect("a run without a final state failed");
    r.metric(format!("{v}.failed"), 1.0);
    r.metric(format!("{v}.failure_time"), f.time);
    r.golden(
        v,
        serde_json::json!({"failed": f.cause.name(), "time": round6(f.time)}),
    );
    format!(
        "- `{v}` broke down: **{}** at t = {:.4} (step {}), particle {} at x = {:.4} (value {:.3e}).",
        f.cause.name(),
        f.time,
        c.record.steps,
        f.particle,
        f.x,
        f.value
    )
}

/// A run that reached the end: its metrics, golden value and table row.
fn comparison_row(r: &mut Report, c: &Case, m: &ShockMetrics) -> Vec<String> {
    let v = &c.variant;
    let (energy, conservation) = budget_summaries(&c.record.budgets, c.record.final_state.as_ref());
    r.metric(format!("{v}.failed"), 0.0);
    for q in QUANTITIES {
        r.metric(format!("{v}.l1.{q}"), m.errors[q].l1);
        r.metric(format!("{v}.linf.{q}"), m.errors[q].linf);
        r.metric(format!("{v}.overshoot.{q}"), m.overshoot[q]);
        r.metric(format!("{v}.undershoot.{q}"), m.undershoot[q]);
    }
    r.metric(format!("{v}.tv_excess_rho"), m.tv_excess_rho);
    r.metric(
        format!("{v}.shock_position_error_abs"),
        nan_if_none(m.shock_position_error).abs(),
    );
    r.metric(format!("{v}.contact_width"), nan_if_none(m.contact_width));
    let (ed, md_, pd) = match (energy, conservation) {
        (Some(e), Some(c)) => (
            e.max_relative_drift,
            c.mass_relative_drift,
            c.momentum_max_abs_drift,
        ),
        _ => (f64::NAN, f64::NAN, f64::NAN),
    };
    r.metric(format!("{v}.energy_drift"), ed);
    r.metric(format!("{v}.mass_drift"), md_);
    r.metric(format!("{v}.momentum_drift"), pd);
    r.golden(
        v,
        serde_json::json!({
            "l1": QUANTITIES.iter().map(|q| round6(m.errors[*q].l1)).collect::<Vec<_>>(),
            "linf": QUANTITIES.iter().map(|q| round6(m.errors[*q].linf)).collect::<Vec<_>>(),
            "shock_position_error": round6(nan_if_none(m.shock_position_error)),
            "tv_excess_rho": round6(m.tv_excess_rho),
            "energy_drift": round6(ed),
            "profile_rho": c.record.final_state.as_ref().map(|s| s.rho.iter().step_by(20).map(|r| round6(*r)).collect::<Vec<_>>()),
        }),
    );
    let e = |q: &str| &m.errors[q];
    vec![
        format!("`{v}`"),
        sci(e("rho").l1),
        sci(e("v").l1),
        sci(e("p").l1),
        sci(e("e").l1),
        format!(
            "{} / {} / {} / {}",
            sci(e("rho").linf),
            sci(e("v").linf),
            sci(e("p").linf),
            sci(e("e").linf)
        ),
        sci(nan_if_none(m.shock_position_error)),
        sci(nan_if_none(m.contact_width)),
        format!("{:.3} / {:.3}", m.overshoot["rho"], m.undershoot["rho"]),
        format!("{:.3} / {:.3}", m.overshoot["v"], m.undershoot["v"]),
        format!("{:.4}", m.tv_excess_rho),
        format!("{} / {} / {}", sci(md_), sci(pd), sci(ed)),
    ]
}

/// Each variant's L1(rho) over SPH's and its TV excess minus SPH's (`v_over_sph.l1.rho`,
/// `v_minus_sph.tv_excess_rho`): the paper's "closer than SPH" and "fewer fluctuations".
fn against_sph(r: &mut Report, cases: &[Case]) {
    let (Some(l1), Some(tv)) = (r.get("sph.l1.rho"), r.get("sph.tv_excess_rho")) else {
        return;
    };
    for c in cases.iter().filter(|c| c.variant != "sph") {
        let v = &c.variant;
        if let (Some(a), Some(b)) = (
            r.get(&format!("{v}.l1.rho")),
            r.get(&format!("{v}.tv_excess_rho")),
        ) {
            r.metric(format!("{v}_over_sph.l1.rho"), a / l1);
            r.metric(format!("{v}_minus_sph.tv_excess_rho"), b - tv);
        }
    }
}

// ---- the step sweep ----

/// One setting of the step sweep.
#[derive(Debug, Clone)]
struct StepSetting {
    /// How the report names it.
    label: String,
    scene: RiemannScene,
}

/// The settings: the paper's step, each Courant number, each fixed step, each adaptive step,
/// each Toro test.
fn step_settings(p: &Params, scene: &RiemannScene, sol: &RiemannSolution) -> Vec<StepSetting> {
    let c_max = fastest_signal(sol);
    let courant = |sc: &RiemannScene| sc.dt * c_max / sc.h;
    let mut out = vec![StepSetting {
        label: format!("paper's dt = {} (C = {:.2})", scene.dt, courant(scene)),
        scene: scene.clone(),
    }];
    for &c in &p.step_cfl {
        let mut sc = scene.clone();
        sc.dt = dt_at_cfl(sc.t_end, c_max, c, sc.h);
        out.push(StepSetting {
            label: format!("C = {c} (dt = {:.3e})", sc.dt),
            scene: sc,
        });
    }
    for &dt in &p.step_dt {
        let mut sc = scene.clone();
        sc.dt = dt;
        out.push(StepSetting {
            label: format!("dt = {dt} (C = {:.2})", courant(&sc)),
            scene: sc,
        });
    }
    for &c in &p.step_adaptive {
        out.push(StepSetting {
            label: format!("adaptive step, C = {c} of min h / (c + |v|)"),
            scene: RiemannScene {
                cfl: Some(c),
                ..scene.clone()
            },
        });
    }
    for &n in &p.step_toro {
        if let Some(sc) = RiemannScene::toro(n, p.step_toro_per_unit) {
            out.push(StepSetting {
                label: format!("{} at its base setting", sc.name),
                scene: sc,
            });
        }
    }
    out
}

/// Whether each variant survives each setting (`survived[v][s]`), run in parallel.
fn step_runs(p: &Params, settings: &[StepSetting]) -> Vec<Vec<bool>> {
    let jobs: Vec<(usize, usize)> = (0..p.step_variants.len())
        .flat_map(|v| (0..settings.len()).map(move |s| (v, s)))
        .collect();
    let ok: Vec<bool> = jobs
        .par_iter()
        .map(|&(v, s)| {
            let scene = &settings[s].scene;
            scene
                .run(p.step_variants[v], &[], SearchMethod::Sorted)
                .failure
                .is_none()
        })
        .collect();
    ok.chunks(settings.len().max(1))
        .map(<[bool]>::to_vec)
        .collect()
}

/// The step sweep: which variant survives which step, and whether each later variant survives
/// every step the first survives (`v.steps.survived`, `v.steps.broke_where_first_survived`).
fn step_section(
    r: &mut Report,
    p: &Params,
    scene: &RiemannScene,
    sol: &RiemannSolution,
) -> Option<StepSweep> {
    if p.step_variants.len() < 2 {
        return None;
    }
    let settings = step_settings(p, scene, sol);
    let survived = step_runs(p, &settings);
    let first = &survived[0];
    let names: Vec<String> = p.step_variants.iter().map(|v| v.to_string()).collect();
    for (v, row) in names.iter().zip(&survived) {
        let broke_where_first_ran: Vec<&str> = row
            .iter()
            .zip(first)
            .zip(&settings)
            .filter(|((ok, first_ok), _)| !**ok && **first_ok)
            .map(|(_, s)| s.label.as_str())
            .collect();
        r.metric(
            format!("{v}.steps.survived"),
            row.iter().filter(|&&ok| ok).count() as f64,
        );
        r.metric(
            format!("{v}.steps.broke_where_first_survived"),
            broke_where_first_ran.len() as f64,
        );
    }
    r.metric("steps.settings", settings.len() as f64);
    r.push(&format!(
        "\n## Step sweep\n\nA property of a method measured at the paper's step holds at that step; a \
         variant that claims to improve on `{}` is a fix only where it survives every step `{}` survives. \
         Each variant at N = {} with the paper's h, at each step below (ok = reached t_end, broke = a \
         classified breakdown), and on the Toro tests listed at their own base settings.\n\n",
        names[0],
        names[0],
        scene.particle_count()
    ));
    let mut header = vec!["setting".to_string()];
    header.extend(names.iter().map(|n| format!("`{n}`")));
    let rows: Vec<Vec<String>> = settings
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let mut row = vec![s.label.clone()];
            row.extend(
                survived
                    .iter()
                    .map(|v| if v[i] { "ok" } else { "broke" }.to_string()),
            );
            row
        })
        .collect();
    r.table_owned(&header, &rows);
    r.push("\n");
    r.golden(
        "steps",
        serde_json::json!(
            names
                .iter()
                .zip(&survived)
                .map(|(n, v)| (n.clone(), v.clone()))
                .collect::<BTreeMap<_, _>>()
        ),
    );
    Some(StepSweep {
        labels: settings.into_iter().map(|s| s.label).collect(),
        names,
        survived,
    })
}

/// What the step sweep found, for the reading.
struct StepSweep {
    /// The settings' labels.
    labels: Vec<String>,
    /// The variants' names, the plain form first.
    names: Vec<String>,
    /// `survived[v][s]`.
    survived: Vec<Vec<bool>>,
}

impl StepSweep {
    /// The settings at which `v` broke down, and those of them the first variant survived.
    fn broke(&self, v: &str) -> Option<(Vec<&str>, Vec<&str>)> {
        let i = self.names.iter().position(|n| n == v)?;
        let pick = |f: &dyn Fn(usize) -> bool| {
            (0..self.labels.len())
                .filter(|&s| f(s))
                .map(|s| self.labels[s].as_str())
                .collect::<Vec<_>>()
        };
        Some((
            pick(&|s| !self.survived[i][s]),
            pick(&|s| !self.survived[i][s] && self.survived[0][s]),
        ))
    }
}

/// Figures 7-10: every variant's profiles in the window against the exact solution.
fn profile_charts(
    r: &mut Report,
    study: &str,
    cases: &[Case],
    scene: &RiemannScene,
    sol: &RiemannSolution,
) {
    let gas = scene.gas();
    let window = scene.window(scene.t_end);
    let dense: Vec<f64> = (0..=1200)
        .map(|k| window.0 + (window.1 - window.0) * k as f64 / 1200.0)
        .collect();
    let exact: Vec<_> = dense
        .iter()
        .map(|&x| sol.sample_at(x, scene.x0, scene.t_end))
        .collect();
    let band = cases
        .iter()
        .find_map(|c| c.record.final_state.as_ref().map(|s| uneven_band(s, scene)));
    for (q, label, unit, fig) in [
        ("v", "velocity v", "m/s", 7),
        ("p", "pressure p", "Pa", 8),
        ("rho", "density rho", "kg/m^3", 9),
        ("e", "internal energy e", "J/kg", 10),
    ] {
        let exact_q = Series {
            label: "exact".into(),
            x: dense.clone(),
            y: exact
                .iter()
                .map(|s| match q {
                    "v" => s.u,
                    "p" => s.p,
                    "rho" => s.rho,
                    _ => gas.energy(s.rho, s.p),
                })
                .collect(),
            style: SeriesStyle::Line,
        };
        // Small multiples: one panel per variant against the exact solution, shared axes.
        let panels = cases
            .iter()
            .filter_map(|c| window_series(c, q, window))
            .map(|run| Chart {
                title: run.label.clone(),
                x_label: "x (m)".into(),
                y_label: format!("{q} ({unit})"),
                series: vec![
                    exact_q.clone(),
                    Series {
                        label: "particles (the panel's variant)".into(),
                        ..run
                    },
                ],
                bands: band.clone().into_iter().collect(),
                width: 440,
                height: 330,
                ..Chart::default()
            })
            .collect();
        let figure = Panels {
            title: format!(
                "Shock tube, t = {}, N = {}: {label} (paper figure {fig}), each variant against the exact solution",
                scene.t_end,
                scene.particle_count()
            ),
            panels,
            columns: 3,
        };
        // named by the study, so that two shock-tube studies of one catalog do not write one file
        r.panels(&figure, &format!("{study}-{q}.svg"));
    }
}

/// A run's profile of `q` over the particles in `window`.
fn window_series(c: &Case, q: &str, window: (f64, f64)) -> Option<Series> {
    let s = c.record.final_state.as_ref()?;
    let keep: Vec<usize> = (0..s.len())
        .filter(|&i| s.x[i] >= window.0 && s.x[i] <= window.1)
        .collect();
    let field = match q {
        "v" => &s.v,
        "p" => &s.p,
        "rho" => &s.rho,
        _ => &s.e,
    };
    Some(Series {
        label: c.variant.clone(),
        x: keep.iter().map(|&i| s.x[i]).collect(),
        y: keep.iter().map(|&i| field[i]).collect(),
        style: SeriesStyle::LineAndPoints,
    })
}

/// Run `variant` on each scene of `jobs`, in parallel.
fn run_all<K: Sync>(
    p: &Params,
    jobs: &[(Method, K)],
    scene: impl Fn(&K) -> RiemannScene + Sync,
) -> Vec<Result<Case, StudyError>> {
    jobs.par_iter()
        .map(|(v, k)| run_case(v, &scene(k), p.step_divisor(v)))
        .collect()
}

/// L1(rho) and the TV excess for each smoothing length and variant.
fn h_sensitivity_section(
    r: &mut Report,
    p: &Params,
    scene: &RiemannScene,
) -> Result<(), StudyError> {
    r.push(&format!(
        "## Sensitivity to h (N = {})\n\nL1(rho) in the window / TV excess of rho; the default is h = {}. The window shrinks as h grows (it keeps 2h clear of the end waves).\n\n",
        scene.particle_count(),
        scene.h
    ));
    let jobs: Vec<(Method, f64)> = p
        .h_variants
        .iter()
        .flat_map(|v| p.h_values.iter().map(move |&h| (*v, h)))
        .collect();
    let results = run_all(p, &jobs, |h| RiemannScene {
        h: *h,
        ..scene.clone()
    });
    let mut rows: Vec<Vec<String>> = p
        .h_values
        .iter()
        .map(|h| {
            vec![
                format!("{h}"),
                format!("{:.2}", h / 0.001875),
                format!("{:.2}", h / 0.0075),
            ]
        })
        .collect();
    for ((v, h), result) in jobs.iter().zip(results) {
        let c = result?;
        let k = p
            .h_values
            .iter()
            .position(|x| x == h)
            .expect("h from the list");
        rows[k].push(sensitivity_cell(r, format!("{v}.h{h}.l1.rho"), &c));
    }
    let mut header = vec!["h".to_string(), "h/dx left".into(), "h/dx right".into()];
    header.extend(p.h_variants.iter().map(|v| format!("`{v}`")));
    r.table_owned(&header, &rows);
    Ok(())
}

/// One refinement series: its variants, factors, and the names of its metrics and chart.
struct Refinement<'a> {
    /// The study's parameters (each variant's step).
    params: &'a Params,
    variants: &'a [Method],
    factors: &'a [usize],
    /// Prefix of the metric names (`""` or `"long."`).
    prefix: &'static str,
    /// The chart's file name (the study's name, then the series').
    chart: String,
}

impl<'a> Refinement<'a> {
    fn standard(p: &'a Params, study: &str) -> Self {
        Self {
            params: p,
            variants: &p.refinement_variants,
            factors: &p.refinement,
            prefix: "",
            chart: format!("{study}-refinement.svg"),
        }
    }

    fn long(p: &'a Params, study: &str) -> Self {
        Self {
            params: p,
            variants: &p.long_refinement_variants,
            factors: &p.long_refinement,
            prefix: "long.",
            chart: format!("{study}-long-refinement.svg"),
        }
    }
}

/// A sensitivity table's cell: L1(rho) / TV excess of rho (L1 recorded as `metric`), or the
/// failure's cause.
fn sensitivity_cell(r: &mut Report, metric: String, c: &Case) -> String {
    match &c.metrics {
        Some(m) => {
            r.metric(metric, m.errors["rho"].l1);
            format!("{} / {:.3}", sci(m.errors["rho"].l1), m.tv_excess_rho)
        }
        None => format!(
            "failed: {}",
            c.record.failure.map(|f| f.cause.name()).unwrap_or("?")
        ),
    }
}

/// L1(rho) and the TV excess for each `eta` of the adaptive-h variants (each at its step).
fn eta_sensitivity_section(
    r: &mut Report,
    p: &Params,
    scene: &RiemannScene,
) -> Result<(), StudyError> {
    if p.eta_variants.is_empty() || p.eta_values.is_empty() {
        return Ok(());
    }
    r.push("## Sensitivity to eta (the base resolution)\n\nAdaptive h, `rho h = eta m`: L1(rho) in the window / TV excess of rho, each variant at its step; the catalog's variants use the default eta of `src/methods/grad_h.rs`.\n\n");
    let jobs: Vec<(Method, f64)> = p
        .eta_variants
        .iter()
        .flat_map(|v| p.eta_values.iter().map(move |&eta| (*v, eta)))
        .collect();
    let results: Vec<Result<Case, StudyError>> = jobs
        .par_iter()
        .map(|(v, eta)| {
            let mut m = *v;
            m.adaptive_h.as_mut().expect("validated").eta = *eta;
            run_case(&m, scene, p.step_divisor(v))
        })
        .collect();
    let mut rows: Vec<Vec<String>> = p.eta_values.iter().map(|e| vec![format!("{e}")]).collect();
    for ((v, eta), result) in jobs.iter().zip(results) {
        let c = result?;
        let k = p
            .eta_values
            .iter()
            .position(|x| x == eta)
            .expect("eta from the list");
        rows[k].push(sensitivity_cell(r, format!("{v}.eta{eta}.l1.rho"), &c));
    }
    let mut header = vec!["eta".to_string()];
    header.extend(p.eta_variants.iter().map(|v| format!("`{v}`")));
    r.table_owned(&header, &rows);
    Ok(())
}

/// N = 400 k: observed orders, the L1(rho) chart and the cost of each run.
fn refinement_section(r: &mut Report, p: &Refinement) -> Result<(), StudyError> {
    r.push(&format!(
        "\n## Refinement N = {PAPER_PARTICLES} k, k = {:?}\n\nh and dt scale by 1/k (`gspm run shock-tube --particles N`). Order: least-squares slope of log L1 against log h with its 95 % confidence interval (Student t), then the pairwise orders. At fixed h/dx the kernel's lattice sums leave an error that does not shrink with N; docs/shock-tube-order-floor.md measures how it sets SPH's floor on this tube.\n\n",
        p.factors
    ));
    let jobs: Vec<(Method, usize)> = p
        .variants
        .iter()
        .flat_map(|v| p.factors.iter().map(move |&k| (*v, k)))
        .collect();
    let results = run_all(p.params, &jobs, |k| RiemannScene::paper(*k));
    let mut by_variant: BTreeMap<String, Vec<(usize, Case)>> = BTreeMap::new();
    for ((v, k), result) in jobs.iter().zip(results) {
        by_variant
            .entry(v.to_string())
            .or_default()
            .push((*k, result?));
    }
    let mut rows = Vec::new();
    let mut work_rows = Vec::new();
    let mut chart_series = Vec::new();
    for v in p.variants.iter().map(Method::to_string) {
        let v = &v;
        let runs = &by_variant[v];
        work_rows.extend(runs.iter().map(|(k, c)| work_row(v, *k, c)));
        let ok: Vec<&(usize, Case)> = runs.iter().filter(|(_, c)| c.metrics.is_some()).collect();
        let l1 = |q: &str| -> Vec<f64> {
            ok.iter()
                .map(|(_, c)| {
                    c.metrics
                        .as_ref()
                        .map(|m| m.errors[q].l1)
                        .unwrap_or(f64::NAN)
                })
                .collect()
        };
        let hs: Vec<f64> = ok.iter().map(|(k, _)| 0.015 / *k as f64).collect();
        chart_series.push(Series {
            label: v.clone(),
            x: ok.iter().map(|(k, _)| 400.0 * *k as f64).collect(),
            y: l1("rho"),
            style: SeriesStyle::LineAndPoints,
        });
        for q in QUANTITIES {
            let errs = l1(q);
            rows.push(r.order_row(
                format!("{}{v}.order.{q}", p.prefix),
                &hs,
                &errs,
                OrderCells::WithPairwise,
                vec![format!("`{v}`"), q.into(), format!("{}", ok.len())],
                vec![joined(&errs, |e| sci(*e))],
            ));
        }
    }
    r.table(
        &[
            "variant",
            "q",
            "runs",
            "order",
            "95 % CI",
            "pairwise",
            "L1 per resolution",
        ],
        &rows,
    );
    let chart = Chart {
        title: "Shock tube: L1(rho) in the window against N".into(),
        x_label: "N (particles)".into(),
        y_label: "L1(rho) (kg/m^3)".into(),
        log_x: true,
        log_y: true,
        series: chart_series,
        ..Chart::default()
    };
    r.chart_with(
        &chart,
        &p.chart,
        &format!("\n![Shock tube: L1(rho) against N]({})\n\n", p.chart),
    );
    r.push(
        "Cost of each run (wall seconds of the time loop on this machine, and pairs visited):\n\n",
    );
    r.table(
        &["variant", "N", "L1 rho", "wall s", "pair interactions"],
        &work_rows,
    );
    r.push("\n");
    Ok(())
}

fn work_row(v: &str, k: usize, c: &Case) -> Vec<String> {
    vec![
        format!("`{v}`"),
        format!("{}", 400 * k),
        c.metrics
            .as_ref()
            .map(|m| sci(m.errors["rho"].l1))
            .unwrap_or_else(|| "failed".into()),
        format!("{:.3}", c.record.wall_seconds),
        format!("{}", c.record.pair_interactions),
    ]
}

/// The measured answer to "why does the paper's GSPM miss?", from this run's own numbers;
/// every comparison is at the paper's step unless the step sweep is named.
fn findings(m: &BTreeMap<String, f64>, steps: Option<&StepSweep>) -> String {
    let get = |k: &str| m.get(k).copied().unwrap_or(f64::NAN);
    let ratio = |a: &str, b: &str| get(a) / get(b);
    let mut out = String::from(
        "## What the numbers say about the paper's GSPM\n\nAt the paper's step and N unless a bullet names \
         the step sweep.\n\n",
    );
    out.push_str(&format!(
        "- As written, GSPM's L1(rho) is {:.2} times SPH's ({} against {}), and its TV excess is {:.4} \
         against SPH's {:.4}: it has fewer oscillations because it is more diffusive, not more accurate.\n",
        ratio("gspm.l1.rho", "sph.l1.rho"),
        sci(get("gspm.l1.rho")),
        sci(get("sph.l1.rho")),
        get("gspm.tv_excess_rho"),
        get("sph.tv_excess_rho"),
    ));
    if m.contains_key("gspm-fixed-interface.l1.rho") {
        out.push_str(&format!(
            "- The interface motion of eq. (18) (`v* dt`) is not the cause: without it L1(rho) is {} \
             ({:+.1} % against the paper's form).\n",
            sci(get("gspm-fixed-interface.l1.rho")),
            100.0 * (ratio("gspm-fixed-interface.l1.rho", "gspm.l1.rho") - 1.0),
        ));
    }
    if m.contains_key("gspm-muscl.l1.rho") {
        out.push_str(&format!(
            "- The acoustic solver's dissipation: eqs (15)-(16) act with full strength Z |dv| on every \
             pair within 2h, i.e. as a first-order Godunov flux on a stencil of 2h rather than dx, in \
             rarefactions as well as at the shock. With the interface states reconstructed linearly and \
             limited (`gspm-muscl`) L1(rho) falls to {} ({:.2} of SPH's) at the paper's step. {}\n",
            sci(get("gspm-muscl.l1.rho")),
            ratio("gspm-muscl.l1.rho", "sph.l1.rho"),
            stability_caveat(steps, "gspm-muscl", "the dissipation is the cause"),
        ));
        out.push_str(&format!(
            "- But the paper's form is not conservative: its momentum changes by {} (SPH: {}) on a problem \
             whose total momentum is conserved. The change is what walls would give: the free end \
             particles barely move, the form's pair forces do not cancel, and the ends act as if \
             pressed by p_L and p_R, so the momentum tends to (p_L - p_R) t = {} at t_end. And eq. \
             (23) uses p_i outside the sum, so the work of the \
             Riemann solver's dissipation never becomes heat. Less diffusion exposes this: the \
             reconstructed shock is {} ahead of the exact one and its error converges at order {:.2} \
             only. Putting p* inside eq. (23) (`gspm-interface-energy`) gives L1(rho) = {}.\n",
            sci(get("gspm.momentum_drift")),
            sci(get("sph.momentum_drift")),
            sci(get("walls.momentum")),
            sci(get("gspm-muscl.shock_position_error_abs")),
            get("gspm-muscl.order.rho"),
            sci(get("gspm-interface-energy.l1.rho")),
        ));
    }
    if m.contains_key("gspm-conservative-muscl+summation.l1.rho") {
        out.push_str(&format!(
            "- Exchanging momentum and energy pairwise antisymmetrically through the same p*, v* (Parshikov & \
             Medin's form), taking the density by summation and reconstructing the states \
             (`gspm-conservative-muscl+summation`) gives, at the paper's step, L1(rho) = {} ({:.2} of SPH's), \
             shock position error {}, momentum drift {}, observed order {:.2}; its TV excess is {:.4} \
             (SPH {:.4}), so the reconstruction's limiter still lets some oscillation through. Without \
             the reconstruction (`gspm-conservative+summation`) it converges at order {:.2} from a \
             larger error ({}). {}\n\n",
            sci(get("gspm-conservative-muscl+summation.l1.rho")),
            ratio("gspm-conservative-muscl+summation.l1.rho", "sph.l1.rho"),
            sci(get("gspm-conservative-muscl+summation.shock_position_error_abs")),
            sci(get("gspm-conservative-muscl+summation.momentum_drift")),
            get("gspm-conservative-muscl+summation.order.rho"),
            get("gspm-conservative-muscl+summation.tv_excess_rho"),
            get("sph.tv_excess_rho"),
            get("gspm-conservative+summation.order.rho"),
            sci(get("gspm-conservative+summation.l1.rho")),
            stability_caveat(
                steps,
                "gspm-conservative-muscl+summation",
                "a fix of the paper's GSPM"
            ),
        ));
    }
    out
}

/// Whether `claim` about `v` holds over the step sweep: `v` must survive every step the plain
/// form survives; otherwise the claim is labelled with the single step it was measured at.
fn stability_caveat(steps: Option<&StepSweep>, v: &str, claim: &str) -> String {
    let Some((broke, where_first_ran)) = steps.and_then(|s| s.broke(v)) else {
        return format!(
            "(Measured at the paper's step only; no step sweep ran `{v}`, so this does not show {claim}.)"
        );
    };
    let first = &steps.expect("checked").names[0];
    if where_first_ran.is_empty() {
        format!(
            "Over the step sweep `{v}` survives every setting `{first}` survives{}.",
            if broke.is_empty() {
                String::new()
            } else {
                format!(
                    " (it breaks down at {}, as `{first}` does)",
                    broke.join(", ")
                )
            }
        )
    } else {
        format!(
            "This holds at the paper's step only, so it does not show {claim}: over the step sweep `{v}` \
             breaks down at {}, each of which `{first}` survives.",
            where_first_ran.join(", ")
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_set_up_prose_follows_the_scene() {
        let paper = RiemannScene::paper(1);
        let text = intro(&paper, &paper.exact().unwrap());
        // the book's set-up, typed here from Liu & Liu, not from the scene
        assert!(text.contains("320 particles spaced 0.001875 on the left, 80 spaced 0.0075"));
        assert!(text.contains("left (rho, p, e) = (1, 1, 2.5), right (0.25, 0.1795, 1.795)"));
        assert!(text.contains("h = 0.015 fixed"), "{text}");
        assert!(text.contains("dt = 0.005, 40 steps to t = 0.2, free ends"));
        // a different h, step and end time change the sentence: 0.1 / 0.0025 = 40 steps again
        let changed = RiemannScene {
            h: 0.03,
            dt: 0.0025,
            t_end: 0.1,
            ..paper.clone()
        };
        let text = intro(&changed, &changed.exact().unwrap());
        assert!(text.contains("h = 0.03 fixed"), "{text}");
        assert!(text.contains("dt = 0.0025, 40 steps to t = 0.1, free ends"));
        assert!(text.contains("have not reached by t = 0.1;"));
        let longer = RiemannScene {
            t_end: 0.25,
            ..paper
        };
        let text = intro(&longer, &longer.exact().unwrap());
        assert!(text.contains("dt = 0.005, 50 steps to t = 0.25, free ends"));
    }

    fn metrics(gspm_l1: f64) -> BTreeMap<String, f64> {
        BTreeMap::from([
            ("sph.l1.rho".to_string(), 0.0125),
            ("gspm.l1.rho".to_string(), gspm_l1),
            ("gspm-muscl.l1.rho".to_string(), 0.01),
        ])
    }

    #[test]
    fn a_changed_metric_changes_the_sentence() {
        // 0.03 / 0.0125 = 2.40 by hand; 0.025 / 0.0125 = 2.00
        let before = findings(&metrics(0.03), None);
        assert!(before.contains("2.40 times SPH's (3.000e-2"), "{before}");
        let after = findings(&metrics(0.025), None);
        assert!(after.contains("2.00 times SPH's (2.500e-2"), "{after}");
        assert!(!after.contains("2.40"));
    }

    #[test]
    fn a_fix_is_judged_over_the_step_sweep() {
        let sweep = StepSweep {
            labels: vec!["base".into(), "C = 0.3".into(), "C = 1".into()],
            names: vec!["gspm".into(), "fix".into()],
            survived: vec![vec![true, true, false], vec![true, false, false]],
        };
        let text = stability_caveat(Some(&sweep), "fix", "a fix");
        assert!(
            text.contains("does not show a fix") && text.contains("C = 0.3"),
            "{text}"
        );
        assert!(!text.contains("C = 1"), "gspm broke there too: {text}");
        let fixed = StepSweep {
            survived: vec![vec![true, true, false], vec![true, true, true]],
            ..sweep
        };
        let text = stability_caveat(Some(&fixed), "fix", "a fix");
        assert!(
            text.contains("survives every setting `gspm` survives"),
            "{text}"
        );
        assert!(stability_caveat(None, "fix", "a fix").contains("paper's step only"));
    }
}
