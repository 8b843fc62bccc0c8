//! `gspm run` on a Riemann tube (the shock tube, Toro's tests): the request validated into a
//! scene and its exact solution (solved once), the run, and its files and summary.

use super::RiemannScene;
use super::measure::{QUANTITIES, measure};
use crate::measure::coverage::RegionCoverage;
use crate::measure::norms::ErrorNorms;
use crate::methods::Method;
use crate::particles::Particles;
use crate::problems::Problem;
use crate::problems::riemann_tube::PAPER_PARTICLES;
use crate::problems::scene::Tube;
use crate::riemann::exact::RiemannSolution;
use crate::run::output::{
    CaseOutput, RunIdentity, finish, particle_summary, particles_csv, request_details,
    snapshot_files, unmeasured,
};
use crate::run::request::{
    GasRequest, InputError, MAX_PARTICLES, RunRequest, SceneName, Snapshot, out_of_range,
};
use std::collections::BTreeMap;

/// The Riemann scene a request describes (`tube`, the tube of scene `name`), validated.
pub fn scene(
    name: SceneName,
    tube: Tube,
    req: &RunRequest,
) -> Result<(RiemannScene, RiemannSolution), InputError> {
    if req.h_ratio.is_some() {
        return Err(InputError::NotApplicable {
            option: "--h-ratio (use --h)".into(),
            scene: name.name().into(),
        });
    }
    let mut s = match tube {
        Tube::Paper => paper_tube(req.particles)?,
        Tube::Toro(number) => toro_tube(number, req.particles)?,
    };
    apply_gas(&mut s, &req.gas)?;
    let exact = s.exact().map_err(|_| {
        out_of_range(
            "gas",
            "these states",
            "states the exact Riemann solver can solve",
        )
    })?;
    if let Some(t) = req.t_end {
        s.t_end = t;
    }
    if let Some(h) = req.h {
        s.h = h;
    }
    if let Some(dt) = req.dt {
        s.dt = dt;
    }
    s.cfl = checked_cfl(req)?.or(default_courant(req));
    if s.dt > s.t_end {
        return Err(out_of_range(
            "--dt",
            s.dt,
            &format!("at most t_end = {}", s.t_end),
        ));
    }
    if let Some(Snapshot { text, .. }) = req.snapshots.iter().find(|s_| s_.t > s.t_end) {
        return Err(out_of_range(
            "--snapshots",
            text,
            &format!("times in (0, t_end = {}]", s.t_end),
        ));
    }
    Ok((s, exact))
}

/// The paper's tube with `particles` (default 400), a multiple of 400 (`k` refinements).
fn paper_tube(particles: Option<i64>) -> Result<RiemannScene, InputError> {
    let n = particles.unwrap_or(PAPER_PARTICLES as i64);
    if n <= 0 || n % PAPER_PARTICLES as i64 != 0 || n > MAX_PARTICLES {
        return Err(out_of_range(
            "--particles",
            n,
            &format!(
                "a positive multiple of 400 up to {MAX_PARTICLES} (N = 400k keeps the 4:1 layout; h and dt scale by 1/k)"
            ),
        ));
    }
    Ok(RiemannScene::paper((n / PAPER_PARTICLES as i64) as usize))
}

/// Toro's test `number` with `particles` per unit length (default 200).
fn toro_tube(number: usize, particles: Option<i64>) -> Result<RiemannScene, InputError> {
    let n = particles.unwrap_or(200);
    if !(20..=MAX_PARTICLES / 4).contains(&n) {
        return Err(out_of_range(
            "--particles",
            n,
            &format!("particles per unit length, 20 to {}", MAX_PARTICLES / 4),
        ));
    }
    Ok(RiemannScene::toro(number, n as usize).expect("Toro tests 1-5 exist"))
}

/// The adaptive step's Courant number, if asked for: in `(0, 1]`, and not beside `--dt`
/// (a scene file can set both; the command line cannot).
pub(crate) fn checked_cfl(req: &RunRequest) -> Result<Option<f64>, InputError> {
    let Some(c) = req.cfl else { return Ok(None) };
    if req.dt.is_some() {
        return Err(out_of_range(
            "--cfl",
            c,
            "either a fixed step (dt) or an adaptive one (cfl), not both",
        ));
    }
    if !(c.is_finite() && c > 0.0 && c <= 1.0) {
        return Err(out_of_range("--cfl", c, "a Courant number in (0, 1]"));
    }
    Ok(Some(c))
}

/// The method's own Courant step ([`Method::default_courant`]) when the request sets no step
/// (neither `dt` nor `cfl`, on the command line or in a scene file).
fn default_courant(req: &RunRequest) -> Option<f64> {
    req.dt
        .is_none()
        .then(|| req.method().default_courant())
        .flatten()
}

/// Gas and initial states from the request, validated.
fn apply_gas(s: &mut RiemannScene, gas: &GasRequest) -> Result<(), InputError> {
    if let Some(g) = gas.gamma {
        if !(g.is_finite() && g > 1.0) {
            return Err(out_of_range("gamma", g, "a finite number > 1"));
        }
        s.gamma = g;
        s.left.gamma = g;
        s.right.gamma = g;
    }
    for (name, given, side) in [
        ("left", gas.left, &mut s.left),
        ("right", gas.right, &mut s.right),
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
    Ok(())
}

/// The measurements of `state` at `t` as `summary.json` holds them: the errors, and the
/// details block with the window, `h`, whether the Riemann waves stay inside the window and
/// (for a state) the `metrics` of [`measure`]. `gspm run` and `gspm assess` both build their
/// summaries from this.
pub fn measured(
    scene: &RiemannScene,
    exact: &RiemannSolution,
    state: Option<&Particles>,
    t: f64,
) -> (BTreeMap<String, ErrorNorms>, serde_json::Value) {
    let window = scene.window(t);
    let h0 = scene.nominal_h();
    let mut details = serde_json::json!({
        "window": [window.0, window.1],
        "h": scene.h,
        "h0": h0,
        "waves_inside_window": scene.waves_inside(exact, t),
    });
    let mut errors = BTreeMap::new();
    if let Some(state) = state {
        let m = measure(state, exact, &scene.gas(), scene.x0, t, (window, h0));
        errors = m.errors.clone();
        details["metrics"] = serde_json::to_value(&m).expect("metrics serialise");
        details["region_coverage"] = serde_json::json!({
            "window": region_coverage(scene, state, t),
        });
    }
    (errors, details)
}

/// The window of `t` against the one the state's own `h` would leave ([`RegionCoverage`]).
pub fn region_coverage(scene: &RiemannScene, state: &Particles, t: f64) -> RegionCoverage {
    let inside = |h: f64, i: usize| {
        let (lo, hi) = scene.window_for(h, t);
        state.x[i] >= lo && state.x[i] <= hi
    };
    RegionCoverage::count("in the window", scene.nominal_h(), &state.h, inside)
}

/// Run a validated Riemann case and build its files and summary.
pub fn run(
    scene: &RiemannScene,
    exact: &RiemannSolution,
    method: Method,
    req: &RunRequest,
) -> CaseOutput {
    let record = scene.run(
        method,
        &req.snapshot_times(),
        req.neighbors.unwrap_or_default(),
    );
    let mut files = snapshot_files(&record, &req.snapshots);
    let mut details_last_good = None;
    if let Some((t, state)) = &record.last_good {
        // a breakdown keeps the last healthy state for diagnosis
        files.push(("last_good.csv".into(), particles_csv(state)));
        details_last_good = Some(*t);
    }
    if let Some(state) = &record.final_state {
        files.push(("final.csv".into(), particles_csv(state)));
    }
    let (errors, mut details) = measured(scene, exact, record.final_state.as_ref(), scene.t_end);
    details["dt"] = serde_json::json!(scene.dt);
    if let Some(c) = scene.cfl {
        // the adaptive step: its rule, Courant number and the steps it took
        details["time_step"] = serde_json::json!({
            "rule": "cfl: dt = C min_i h_i / (c_i + |v_i|), before each step",
            "cfl": c,
            "steps": record.steps,
            "mean_dt": scene.t_end / record.steps.max(1) as f64,
        });
    }
    details["options"] = serde_json::json!(method);
    let memory = crate::problems::resources::estimate(scene, req.snapshot_times().len());
    request_details(&mut details, &record, req, memory.bytes);
    if let Some(f) = &record.failure {
        details["failure"] = serde_json::to_value(f).expect("failure serialises");
        details["last_good_time"] = serde_json::json!(details_last_good);
    }
    let id = RunIdentity {
        scene: scene.name,
        method: &method,
        particles: scene.particle_count(),
        t_end: scene.t_end,
    };
    let mut summary = particle_summary(id, &record, errors, details);
    if record.final_state.is_some() {
        summary.unmeasured = unmeasured_errors(scene, scene.t_end, &summary.errors);
    }
    finish(files, summary)
}

/// The error keys a measured state at `t` lacks, each with why (its window held no particle).
pub fn unmeasured_errors(
    scene: &RiemannScene,
    t: f64,
    errors: &BTreeMap<String, ErrorNorms>,
) -> BTreeMap<String, String> {
    let window = scene.window(t);
    let region = format!("in the window [{}, {}] at t = {t}", window.0, window.1);
    let keys = QUANTITIES.iter().map(|q| (q.to_string(), region.as_str()));
    unmeasured(errors, keys)
}
