//! `gspm run discontinuous-function`: the request validated into a [`FunctionScene`], the
//! static estimates, and their CSV and summary.

use super::{Field, FunctionErrors, FunctionScene, RegionErrors};
use crate::failure::FailureCause;
use crate::integrator::run::Outcome;
use crate::measure::norms::ErrorNorms;
use crate::methods::{Method, Scheme};
use crate::run::output::{CaseOutput, finish};
use crate::run::request::{InputError, MAX_PARTICLES, RunRequest, SceneName, out_of_range};
use crate::run::summary::RunSummary;
use std::collections::BTreeMap;
use std::time::Instant;

/// Validate a `discontinuous-function` request: the scene and the scheme whose static
/// operators it reads (the scene has no time loop, so no other option applies).
pub fn prepare(req: &RunRequest) -> Result<(FunctionScene, Scheme), InputError> {
    let method = req.method();
    if let Some(reason) = refuses(&method) {
        return Err(InputError::MethodNotApplicable {
            method: method.to_string(),
            scene: SceneName::DiscontinuousFunction.name().into(),
            reason,
        });
    }
    Ok((scene(req)?, method.scheme))
}

/// Why the function scene cannot evaluate `method`, if it cannot: it reads a scheme's static
/// operators only, so any option besides the scheme's paper form is refused.
pub fn refuses(method: &Method) -> Option<String> {
    if method.scheme == Scheme::Gsph {
        return Some(
            "GSPH's static estimates are SPH's (its summation density, eqs 1-2): use 'sph'".into(),
        );
    }
    (*method != Method::paper(method.scheme)).then(|| {
        format!(
            "the function scene reads only a scheme's static operators (eqs 1-2, 8-9); \
             options apply to time-dependent runs (use '{}')",
            method.scheme
        )
    })
}

fn scene(req: &RunRequest) -> Result<FunctionScene, InputError> {
    let scene_name = SceneName::DiscontinuousFunction.name();
    for (given, option) in [
        (req.t_end.is_some(), "--t-end"),
        (!req.snapshots.is_empty(), "--snapshots"),
        (req.dt.is_some(), "--dt"),
        (req.h.is_some(), "--h (use --h-ratio)"),
        (req.gas.any(), "[gas]"),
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

/// Evaluate the scene with `scheme` and build its files and summary.
pub fn run(scene: &FunctionScene, scheme: Scheme) -> CaseOutput {
    let scene_name = SceneName::DiscontinuousFunction.name();
    let start = Instant::now();
    let result = scene.run(scheme);
    let wall = start.elapsed().as_secs_f64();
    let pairs = result.as_ref().map_or(0, |r| r.pairs as u64);
    let mut errors = BTreeMap::new();
    let mut unmeasured = BTreeMap::new();
    let failure = result.as_ref().err().map(|e| e.to_string());
    let mut coverage = None;
    let (files, outcome) = match result {
        Ok(r) => {
            unmeasured = r.unmeasured_errors(scene.field);
            errors = error_keys(&r.errors(scene.field));
            coverage = Some(r.interior_coverage(scene.field));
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
    let mut summary = RunSummary {
        scene: scene_name.into(),
        scheme: scheme.name().into(),
        particles: scene.particles,
        steps: 0,
        t_end: 0.0,
        wall_seconds: wall,
        pair_interactions: pairs,
        errors,
        unmeasured,
        energy: None,
        conservation: None,
        outcome,
        details: details(scene),
    };
    if let Some(why) = failure {
        summary.details["failure"] = serde_json::json!(why);
    }
    if let Some(c) = coverage {
        summary.details["region_coverage"] = serde_json::json!({"interior": c});
    }
    finish(files, summary)
}

/// The errors of every region under their `summary.json` keys: `f`, `fx` overall, then
/// `.boundary`, `.jump` (eq. 24 only) and `.interior`.
pub fn error_keys(e: &FunctionErrors) -> BTreeMap<String, ErrorNorms> {
    let mut errors = BTreeMap::new();
    let mut region = |suffix: &str, r: &RegionErrors| {
        errors.insert(format!("f{suffix}"), r.f);
        errors.insert(format!("fx{suffix}"), r.fx);
    };
    region("", &e.overall);
    region(".boundary", &e.boundary);
    if let Some(j) = &e.jump {
        region(".jump", j);
    }
    region(".interior", &e.interior);
    errors
}

/// What `summary.json` says about the scene: its field, spacing, `h` and regions.
pub fn details(scene: &FunctionScene) -> serde_json::Value {
    serde_json::json!({
        "field": match scene.field { Field::Discontinuous => "eq-24", Field::Sine => "sine" },
        "dx": scene.dx(),
        "h": scene.h_ratio * scene.dx(),
        "h_over_dx": scene.h_ratio,
        "h0": super::DEFAULT_H_RATIO * scene.dx(),
        "boundary_region": "the two particles nearest each end",
        "jump_region": format!("particles {}", super::JUMP_REGION),
        "interior_region": format!("particles {}", super::INTERIOR_REGION),
    })
}
