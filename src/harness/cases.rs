//! One `gspm run`: a named scene, a scheme and its options in; CSV snapshots and a
//! `summary.json` out (in memory; the caller writes them atomically).

use super::summary::{ConservationSummary, EnergySummary, RunSummary};
use crate::failure::FailureCause;
use crate::integrator::Budget;
use crate::integrator::run::{Outcome, RunRecord};
use crate::measure::norms::ErrorNorms;
use crate::methods::{
    ArtificialViscosity, DensityForm, GspmForm, Reconstruction, Scheme, SchemeOptions,
    ViscositySoundSpeed,
};
use crate::neighbors::SearchMethod;
use crate::particles::Particles;
use crate::problems::Problem;
use crate::problems::discontinuous_function::{Field, FunctionScene};
use crate::problems::riemann_tube::measure::measure;
use crate::problems::riemann_tube::{PAPER_PARTICLES, RiemannScene};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::time::Instant;

/// The scenes `gspm run` knows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum SceneName {
    /// Eq. (24) sampled by 40 particles (section 5.1).
    DiscontinuousFunction,
    /// The paper's uneven-layout shock tube (section 5.2).
    ShockTube,
    /// Toro's test 1 (Sod-like) on even particles.
    #[value(name = "toro-1")]
    #[serde(rename = "toro-1")]
    Toro1,
    /// Toro's test 2 (123 problem: two rarefactions, near vacuum).
    #[value(name = "toro-2")]
    #[serde(rename = "toro-2")]
    Toro2,
    /// Toro's test 3 (strong left rarefaction, strong shock).
    #[value(name = "toro-3")]
    #[serde(rename = "toro-3")]
    Toro3,
    /// Toro's test 4 (right-going strong shock from the right).
    #[value(name = "toro-4")]
    #[serde(rename = "toro-4")]
    Toro4,
    /// Toro's test 5 (collision of two shocks' products).
    #[value(name = "toro-5")]
    #[serde(rename = "toro-5")]
    Toro5,
    /// The paper's TNT slab detonation (section 5.3).
    TntSlab,
}

impl SceneName {
    /// Name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            SceneName::DiscontinuousFunction => "discontinuous-function",
            SceneName::ShockTube => "shock-tube",
            SceneName::Toro1 => "toro-1",
            SceneName::Toro2 => "toro-2",
            SceneName::Toro3 => "toro-3",
            SceneName::Toro4 => "toro-4",
            SceneName::Toro5 => "toro-5",
            SceneName::TntSlab => "tnt-slab",
        }
    }
}

/// Bad input to a run: reported with exit code 2, before any work or output.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InputError {
    /// A value outside its allowed range.
    #[error("{name} = {value} is not allowed: {allowed}")]
    OutOfRange {
        /// The parameter.
        name: String,
        /// What was given.
        value: String,
        /// What is allowed.
        allowed: String,
    },
    /// An option that does not apply to this scene.
    #[error("{option} does not apply to scene {scene}")]
    NotApplicable {
        /// The option.
        option: String,
        /// The scene.
        scene: String,
    },
}

/// The largest particle count a run accepts (about 100 bytes of state and pairs per particle).
pub const MAX_PARTICLES: i64 = 50_000_000;

pub(super) fn out_of_range(name: &str, value: impl std::fmt::Display, allowed: &str) -> InputError {
    InputError::OutOfRange {
        name: name.into(),
        value: value.to_string(),
        allowed: allowed.into(),
    }
}

/// Everything `gspm run` can set; `None` means the scene's default.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CaseRequest {
    /// Scene.
    pub scene: Option<SceneName>,
    /// Scheme (default GSPM).
    pub scheme: Option<Scheme>,
    /// Particle count.
    pub particles: Option<i64>,
    /// End time.
    pub t_end: Option<f64>,
    /// Snapshot times, with the text the user wrote (used in file names).
    pub snapshots: Vec<(String, f64)>,
    /// Pair search.
    pub neighbors: SearchMethod,
    /// `h / dx` (function scene) or an `h` override (particle scenes, via `h`).
    pub h_ratio: Option<f64>,
    /// Smoothing length override (particle scenes).
    pub h: Option<f64>,
    /// Step override.
    pub dt: Option<f64>,
    /// Artificial viscosity on or off (default: the scheme's paper form).
    pub viscosity: Option<bool>,
    /// Viscosity sound speed.
    pub viscosity_sound_speed: Option<ViscositySoundSpeed>,
    /// Density form.
    pub density: Option<DensityForm>,
    /// GSPM variant.
    pub gspm_form: Option<GspmForm>,
    /// GSPM reconstruction.
    pub reconstruction: Option<Reconstruction>,
    /// Ratio of specific heats (Riemann scenes).
    pub gamma: Option<f64>,
    /// Left state `[rho, v, p]` (Riemann scenes).
    pub left: Option<[f64; 3]>,
    /// Right state `[rho, v, p]` (Riemann scenes).
    pub right: Option<[f64; 3]>,
    /// TNT-slab parameters (JWL set, burn, detonation point).
    pub detonation: super::tnt_case::DetonationRequest,
}

/// The files and summary of a finished case.
#[derive(Debug, Clone)]
pub struct CaseOutput {
    /// `(file name, contents)` in writing order, `summary.json` last.
    pub files: Vec<(String, String)>,
    /// The summary.
    pub summary: RunSummary,
}

impl CaseOutput {
    /// True if the simulation broke down.
    pub fn failed(&self) -> bool {
        self.summary.outcome.failed()
    }
}

fn positive(name: &str, value: Option<f64>) -> Result<Option<f64>, InputError> {
    match value {
        Some(v) if !(v.is_finite() && v > 0.0) => Err(out_of_range(name, v, "a finite number > 0")),
        other => Ok(other),
    }
}

/// Scheme options from the request (the paper's form, then the overrides).
pub fn scheme_options(req: &CaseRequest) -> SchemeOptions {
    let mut options = SchemeOptions::paper(req.scheme.unwrap_or(Scheme::Gspm));
    if let Some(on) = req.viscosity {
        options.viscosity = on.then(ArtificialViscosity::default);
    }
    if let (Some(sound), Some(v)) = (req.viscosity_sound_speed, options.viscosity.as_mut()) {
        v.sound_speed = sound;
    }
    if let Some(d) = req.density {
        options.density = d;
    }
    if let Some(f) = req.gspm_form {
        options.gspm_form = f;
    }
    if let Some(r) = req.reconstruction {
        options.reconstruction = r;
    }
    options
}

/// The canonical name of a method (see [`crate::methods::grammar`]).
pub fn variant_name(options: &SchemeOptions) -> String {
    options.to_string()
}

/// The method of a name (see [`crate::methods::grammar`]); the error lists the registry.
pub fn parse_variant(name: &str) -> Result<SchemeOptions, String> {
    crate::methods::parse_method(name).map_err(|e| e.to_string())
}

/// A validated request, ready to run.
#[derive(Debug, Clone)]
pub enum PreparedCase {
    /// The static function scene with its scheme.
    Function(FunctionScene, Scheme),
    /// A Riemann-problem scene with its scheme options.
    Riemann(RiemannScene, SchemeOptions),
    /// The TNT slab with its scheme options.
    Tnt(Box<crate::problems::tnt_slab::TntSlab>, SchemeOptions),
}

/// Validate the request completely, without running anything.
pub fn prepare(req: &CaseRequest) -> Result<PreparedCase, InputError> {
    let scene = req.scene.unwrap_or(SceneName::ShockTube);
    positive("--t-end", req.t_end)?;
    positive("--h-ratio", req.h_ratio)?;
    positive("--h", req.h)?;
    positive("--dt", req.dt)?;
    for (text, t) in &req.snapshots {
        if !(t.is_finite() && *t > 0.0) {
            return Err(out_of_range("--snapshots", text, "finite times > 0"));
        }
    }
    if scene != SceneName::TntSlab {
        super::tnt_case::reject_for_other_scenes(req, scene.name())?;
    }
    match scene {
        SceneName::DiscontinuousFunction => Ok(PreparedCase::Function(
            function_scene(req)?,
            req.scheme.unwrap_or(Scheme::Gspm),
        )),
        SceneName::TntSlab => {
            if req.gamma.is_some() || req.left.is_some() || req.right.is_some() {
                return Err(InputError::NotApplicable {
                    option: "[gas]".into(),
                    scene: scene.name().into(),
                });
            }
            let (scene, options) = super::tnt_case::prepare(req)?;
            Ok(PreparedCase::Tnt(Box::new(scene), options))
        }
        _ => Ok(PreparedCase::Riemann(
            riemann_scene(scene, req)?,
            scheme_options(req),
        )),
    }
}

/// Validate the request and run it.
pub fn run_case(req: &CaseRequest) -> Result<CaseOutput, InputError> {
    Ok(match prepare(req)? {
        PreparedCase::Function(scene, scheme) => run_function(&scene, scheme),
        PreparedCase::Riemann(scene, options) => run_riemann(&scene, options, req),
        PreparedCase::Tnt(scene, options) => super::tnt_case::run(&scene, options, req),
    })
}

fn function_scene(req: &CaseRequest) -> Result<FunctionScene, InputError> {
    let scene_name = SceneName::DiscontinuousFunction.name();
    for (given, option) in [
        (req.t_end.is_some(), "--t-end"),
        (!req.snapshots.is_empty(), "--snapshots"),
        (req.dt.is_some(), "--dt"),
        (req.h.is_some(), "--h (use --h-ratio)"),
        (
            req.gamma.is_some() || req.left.is_some() || req.right.is_some(),
            "[gas]",
        ),
    ] {
        if given {
            return Err(InputError::NotApplicable {
                option: option.into(),
                scene: scene_name.into(),
            });
        }
    }
    let mut scene = FunctionScene::default();
    if let Some(n) = req.particles {
        if !(4..=MAX_PARTICLES).contains(&n) {
            return Err(out_of_range(
                "--particles",
                n,
                &format!("an integer from 4 (two particles at each boundary) to {MAX_PARTICLES}"),
            ));
        }
        scene.particles = n as usize;
    }
    if let Some(r) = req.h_ratio {
        scene.h_ratio = r;
    }
    Ok(scene)
}

fn run_function(scene: &FunctionScene, scheme: Scheme) -> CaseOutput {
    let scene_name = SceneName::DiscontinuousFunction.name();
    let start = Instant::now();
    let result = scene.run(scheme);
    let wall = start.elapsed().as_secs_f64();
    let pairs = result.as_ref().map_or(0, |r| r.pairs as u64);
    let mut errors = BTreeMap::new();
    let (files, outcome) = match result {
        Ok(r) => {
            let e = r.errors(scene.field);
            errors.insert("f".into(), e.overall.f);
            errors.insert("fx".into(), e.overall.fx);
            errors.insert("f.boundary".into(), e.boundary.f);
            errors.insert("fx.boundary".into(), e.boundary.fx);
            if let Some(j) = e.jump {
                errors.insert("f.jump".into(), j.f);
                errors.insert("fx.jump".into(), j.fx);
            }
            errors.insert("f.interior".into(), e.interior.f);
            errors.insert("fx.interior".into(), e.interior.fx);
            let mut csv = String::from("x,f,fx,f_exact,fx_exact\n");
            for i in 0..r.x.len() {
                csv.push_str(&format!(
                    "{},{},{},{},{}\n",
                    r.x[i], r.estimate.f[i], r.estimate.fx[i], r.f_exact[i], r.fx_exact[i]
                ));
            }
            (
                vec![("final.csv".to_string(), csv)],
                Outcome::Completed { time: 0.0 },
            )
        }
        Err(_) => (
            Vec::new(),
            Outcome::Failed {
                cause: FailureCause::VanishingDenominator,
                time: 0.0,
            },
        ),
    };
    let summary = RunSummary {
        scene: scene_name.into(),
        scheme: scheme.name().into(),
        particles: scene.particles,
        steps: 0,
        t_end: 0.0,
        wall_seconds: wall,
        pair_interactions: pairs,
        errors,
        energy: None,
        conservation: None,
        outcome,
        details: serde_json::json!({
            "field": match scene.field { Field::Discontinuous => "eq-24", Field::Sine => "sine" },
            "dx": scene.dx(),
            "h": scene.h_ratio * scene.dx(),
            "h_over_dx": scene.h_ratio,
            "boundary_region": "the two particles nearest each end",
            "jump_region": "particles within 2h of x = 0.5",
            "interior_region": "particles farther than 2h from both ends and from the jump",
        }),
    };
    finish(files, summary)
}

pub(super) fn finish(mut files: Vec<(String, String)>, summary: RunSummary) -> CaseOutput {
    files.push(("summary.json".into(), summary.to_json()));
    CaseOutput { files, summary }
}

/// The Riemann scene a request describes (shock tube or Toro test), validated.
pub fn riemann_scene(scene: SceneName, req: &CaseRequest) -> Result<RiemannScene, InputError> {
    if req.h_ratio.is_some() {
        return Err(InputError::NotApplicable {
            option: "--h-ratio (use --h)".into(),
            scene: scene.name().into(),
        });
    }
    let mut s = match scene {
        SceneName::ShockTube => {
            let n = req.particles.unwrap_or(PAPER_PARTICLES as i64);
            if n <= 0 || n % PAPER_PARTICLES as i64 != 0 || n > MAX_PARTICLES {
                return Err(out_of_range(
                    "--particles",
                    n,
                    &format!(
                        "a positive multiple of 400 up to {MAX_PARTICLES} (N = 400k keeps the 4:1 layout; h and dt scale by 1/k)"
                    ),
                ));
            }
            RiemannScene::paper((n / PAPER_PARTICLES as i64) as usize)
        }
        _ => {
            let number = match scene {
                SceneName::Toro1 => 1,
                SceneName::Toro2 => 2,
                SceneName::Toro3 => 3,
                SceneName::Toro4 => 4,
                _ => 5,
            };
            let n = req.particles.unwrap_or(200);
            if !(20..=MAX_PARTICLES / 4).contains(&n) {
                return Err(out_of_range(
                    "--particles",
                    n,
                    &format!("particles per unit length, 20 to {}", MAX_PARTICLES / 4),
                ));
            }
            RiemannScene::toro(number, n as usize).expect("Toro tests 1-5 exist")
        }
    };
    apply_gas(&mut s, req)?;
    if let Some(t) = req.t_end {
        s.t_end = t;
    }
    if let Some(h) = req.h {
        s.h = h;
    }
    if let Some(dt) = req.dt {
        s.dt = dt;
    }
    if s.dt > s.t_end {
        return Err(out_of_range(
            "--dt",
            s.dt,
            &format!("at most t_end = {}", s.t_end),
        ));
    }
    if let Some((text, _)) = req.snapshots.iter().find(|(_, t)| *t > s.t_end) {
        return Err(out_of_range(
            "--snapshots",
            text,
            &format!("times in (0, t_end = {}]", s.t_end),
        ));
    }
    Ok(s)
}

/// Gas and initial states from the request, validated.
fn apply_gas(s: &mut RiemannScene, req: &CaseRequest) -> Result<(), InputError> {
    if let Some(g) = req.gamma {
        if !(g.is_finite() && g > 1.0) {
            return Err(out_of_range("gamma", g, "a finite number > 1"));
        }
        s.gamma = g;
        s.left.gamma = g;
        s.right.gamma = g;
    }
    for (name, given, side) in [
        ("left", req.left, &mut s.left),
        ("right", req.right, &mut s.right),
    ] {
        let Some([rho, v, p]) = given else { continue };
        if !(rho.is_finite() && rho > 0.0) {
            return Err(out_of_range(
                &format!("{name} density"),
                rho,
                "a finite number > 0",
            ));
        }
        if !v.is_finite() {
            return Err(out_of_range(
                &format!("{name} velocity"),
                v,
                "a finite number",
            ));
        }
        if !(p.is_finite() && p > 0.0) {
            return Err(out_of_range(
                &format!("{name} pressure"),
                p,
                "a finite number > 0",
            ));
        }
        side.rho = rho;
        side.u = v;
        side.p = p;
    }
    if s.exact().is_err() {
        return Err(out_of_range(
            "gas",
            "these states",
            "states the exact Riemann solver can solve",
        ));
    }
    Ok(())
}

/// Energy and conservation summaries from a run's budgets.
pub fn budget_summaries(
    budgets: &[Budget],
    final_state: Option<&Particles>,
) -> (Option<EnergySummary>, Option<ConservationSummary>) {
    let (Some(first), Some(last)) = (budgets.first(), budgets.last()) else {
        return (None, None);
    };
    let e0 = first.total_energy();
    let drift = budgets
        .iter()
        .map(|b| ((b.total_energy() - e0) / e0).abs())
        .fold(0.0, f64::max);
    let p_drift = budgets
        .iter()
        .map(|b| (b.momentum - first.momentum).abs())
        .fold(0.0, f64::max);
    let scale: f64 = final_state
        .map(|s| s.m.iter().zip(&s.v).map(|(m, v)| m * v.abs()).sum())
        .unwrap_or(f64::NAN);
    (
        Some(EnergySummary {
            initial: e0,
            final_: last.total_energy(),
            max_relative_drift: drift,
        }),
        Some(ConservationSummary {
            mass_relative_drift: ((last.mass - first.mass) / first.mass).abs(),
            momentum_max_abs_drift: p_drift,
            momentum_relative_drift: p_drift / scale,
        }),
    )
}

/// Run a Riemann scene with `options` (see [`Problem::run`]).
pub fn run_riemann_scene(
    scene: &RiemannScene,
    options: SchemeOptions,
    snapshots: &[f64],
    search: SearchMethod,
) -> RunRecord {
    scene.run(options, snapshots, search)
}

fn run_riemann(scene: &RiemannScene, options: SchemeOptions, req: &CaseRequest) -> CaseOutput {
    let times: Vec<f64> = req.snapshots.iter().map(|(_, t)| *t).collect();
    let mut sorted = times.clone();
    sorted.sort_by(f64::total_cmp);
    let record = run_riemann_scene(scene, options, &sorted, req.neighbors);
    let mut files = Vec::new();
    let mut details_last_good = None;
    for (text, t) in &req.snapshots {
        if let Some((_, state)) = record.snapshots.iter().find(|(ts, _)| ts == t) {
            files.push((format!("t_{text}.csv"), particles_csv(state)));
        }
    }
    if let Some((t, state)) = &record.last_good {
        // a breakdown keeps the last healthy state for diagnosis
        files.push(("last_good.csv".into(), particles_csv(state)));
        details_last_good = Some(*t);
    }
    if let Some(state) = &record.final_state {
        files.push(("final.csv".into(), particles_csv(state)));
    }
    let mut errors: BTreeMap<String, ErrorNorms> = BTreeMap::new();
    let window = scene.window(scene.t_end);
    let mut details = serde_json::json!({
        "window": [window.0, window.1],
        "h": scene.h,
        "dt": scene.dt,
        "options": options,
        "waves_inside_window": scene.waves_inside_window(scene.t_end),
    });
    if let (Some(state), Ok(sol)) = (&record.final_state, scene.exact()) {
        let m = measure(state, &sol, &scene.gas(), scene.x0, scene.t_end, window);
        errors = m.errors.clone();
        details["metrics"] = serde_json::to_value(&m).expect("metrics serialise");
    }
    if let Some(f) = &record.failure {
        details["failure"] = serde_json::to_value(f).expect("failure serialises");
        details["last_good_time"] = serde_json::json!(details_last_good);
    }
    let (energy, conservation) = budget_summaries(&record.budgets, record.final_state.as_ref());
    let summary = RunSummary {
        scene: scene.name.into(),
        scheme: variant_name(&options),
        particles: scene.particle_count(),
        steps: record.steps,
        t_end: scene.t_end,
        wall_seconds: record.wall_seconds,
        pair_interactions: record.pair_interactions,
        errors,
        energy,
        conservation,
        outcome: record.outcome(scene.t_end),
        details,
    };
    finish(files, summary)
}

/// `x,m,rho,v,p,e,h` rows, one per particle, in shortest round-trip form.
pub fn particles_csv(s: &Particles) -> String {
    let mut csv = String::with_capacity(64 * s.len() + 20);
    csv.push_str("x,m,rho,v,p,e,h\n");
    for i in 0..s.len() {
        csv.push_str(&format!(
            "{},{},{},{},{},{},{}\n",
            s.x[i], s.m[i], s.rho[i], s.v[i], s.p[i], s.e[i], s.h[i]
        ));
    }
    csv
}
