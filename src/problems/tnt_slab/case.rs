//! `gspm run tnt-slab`: the TNT slab of section 5.3 ([`TntSlab`]) as a case: validation of the
//! request, the run, CSV snapshots and `summary.json` with the energy block and the
//! measurements of [`crate::problems::tnt_slab::measure`].

use super::measure::QUANTITIES;
use super::measure::{DetonationMetrics, EnergyBudget, measure, weak_detonation};
use super::reference::{DetonationReference, gamma3_cj_density, gamma3_cj_pressure};
use super::{
    BEHIND_FRONT, CLEAR_OF_ENDS, MAX_PARTICLES, MIN_PARTICLES, TntSlab, TntSlabError,
    particles_rule,
};
use crate::eos::Jwl;
use crate::material::{BetaBurn, BurnModel, BurnModelName};
use crate::measure::coverage::RegionCoverage;
use crate::measure::norms::ErrorNorms;
use crate::methods::Method;
use crate::particles::Particles;
use crate::problems::Problem;
use crate::run::output::{
    CaseOutput, RunIdentity, finish, particle_summary, particles_csv, request_details,
    snapshot_files, unmeasured,
};
use crate::run::request::{DetonationRequest, InputError, RunRequest, Snapshot, out_of_range};
use std::collections::BTreeMap;

/// Refuse the TNT-slab options for another scene.
pub fn reject_for_other_scenes(req: &RunRequest, scene: &str) -> Result<(), InputError> {
    if req.detonation.any() {
        return Err(InputError::NotApplicable {
            option: "--jwl/--e0/--detonation-speed/--detonation-point/--burn-*/--beta-*".into(),
            scene: scene.into(),
        });
    }
    Ok(())
}

fn from_scene_error(e: TntSlabError) -> InputError {
    match e {
        TntSlabError::Jwl(e) => out_of_range(&format!("--jwl {}", e.name), e.value, e.allowed),
        TntSlabError::OutOfRange {
            name,
            value,
            allowed,
        } => {
            let flag = match name {
                "particles" => "--particles",
                "detonation point" => "--detonation-point",
                "detonation speed" => "--detonation-speed",
                "e0" => "--e0",
                "h0" => "--h",
                "burn width" => "--burn-cells",
                "beta V0" => "--beta-v0",
                "beta V_cj" => "--beta-v-cj",
                "dt" => "--dt",
                "t_end" => "--t-end",
                other => other,
            };
            out_of_range(flag, value, &allowed)
        }
        TntSlabError::Reference(e) => out_of_range(
            "the JWL set, --e0 and --detonation-speed",
            "(given)",
            &format!("a set with an exact detonation reference: {e}"),
        ),
    }
}

/// The burn model a request names; the beta burn's volumes default to `1/rho0` and this JWL
/// set's `1/rho_cj`, and are refused without it.
fn burn_model(scene: &TntSlab, d: &DetonationRequest) -> Result<BurnModel, InputError> {
    match d.burn_model.unwrap_or_default() {
        BurnModelName::Programmed => {
            if let Some((flag, v)) = [("--beta-v0", d.beta_v0), ("--beta-v-cj", d.beta_v_cj)]
                .into_iter()
                .find_map(|(f, v)| v.map(|v| (f, v)))
            {
                return Err(out_of_range(
                    flag,
                    v,
                    "given only with --burn-model beta (the programmed burn has no volumes)",
                ));
            }
            Ok(BurnModel::Programmed)
        }
        BurnModelName::Beta => {
            let at_cj = scene.beta_at_cj().map_err(|e| from_scene_error(e.into()))?;
            Ok(BurnModel::Beta(BetaBurn {
                v0: d.beta_v0.unwrap_or(at_cj.v0),
                v_cj: d.beta_v_cj.unwrap_or(at_cj.v_cj),
            }))
        }
    }
}

/// The scene a request describes, validated.
pub fn scene(req: &RunRequest) -> Result<(TntSlab, DetonationReference), InputError> {
    let d = &req.detonation;
    let n = req.particles.unwrap_or(1000);
    if !(MIN_PARTICLES as i64..=MAX_PARTICLES as i64).contains(&n) {
        return Err(out_of_range("--particles", n, &particles_rule()));
    }
    let mut s = TntSlab::with_particles(n as usize);
    if let Some(values) = &d.jwl {
        let [a, b, r1, r2, omega, rho0] = values[..] else {
            return Err(out_of_range(
                "--jwl",
                values
                    .iter()
                    .map(|v| v.to_string())
                    .collect::<Vec<_>>()
                    .join(","),
                &format!("six numbers A,B,R1,R2,OMEGA,RHO0 (got {})", values.len()),
            ));
        };
        s.jwl = Jwl {
            a,
            b,
            r1,
            r2,
            omega,
            rho0,
        };
    }
    if let Some(e0) = d.e0 {
        s.e0 = e0;
    }
    if let Some(v) = d.detonation_speed {
        s.detonation_speed = v;
    }
    if let Some(x) = d.detonation_point {
        s.detonation_point = x;
    }
    if let Some(k) = d.burn_cells {
        s.burn_width = k * s.dx();
    }
    if let Some(c) = d.burn_sound_speed {
        s.burn_sound_speed = c;
    }
    s.burn_model = burn_model(&s, d)?;
    match (req.h, req.h_ratio) {
        (Some(_), Some(_)) => {
            return Err(out_of_range(
                "--h",
                "given with --h-ratio",
                "one of --h (h0 in m) and --h-ratio (h0/dx)",
            ));
        }
        (Some(h), None) => s.h0 = h,
        (None, Some(r)) => s.h0 = r * s.dx(),
        (None, None) => {}
    }
    if let Some(t) = req.t_end {
        s.t_end = t;
    }
    if let Some(dt) = req.dt {
        s.dt = dt;
    }
    let reference = s.validate().map_err(from_scene_error)?;
    if let Some(Snapshot { text, .. }) = req.snapshots.iter().find(|snap| snap.t > s.t_end) {
        return Err(out_of_range(
            "--snapshots",
            text,
            &format!("times in (0, t_end = {}]", s.t_end),
        ));
    }
    Ok((s, reference))
}

/// Validate a `tnt-slab` request: the scene, its exact reference (built once) and the method
/// as the slab runs it (`h` evolved by eq. 28); a method the slab refuses is bad input.
pub fn prepare(req: &RunRequest) -> Result<(TntSlab, DetonationReference, Method), InputError> {
    if req.gas.any() {
        return Err(InputError::NotApplicable {
            option: "[gas]".into(),
            scene: "tnt-slab".into(),
        });
    }
    let (scene, reference) = scene(req)?;
    let method = scene.method(req.method());
    if let Some(reason) = scene.refuses(&method) {
        return Err(InputError::MethodNotApplicable {
            method: method.to_string(),
            scene: "tnt-slab".into(),
            reason,
        });
    }
    Ok((scene, reference, method))
}

/// The reference figures of a scene for `summary.json` and reports.
pub fn reference_details(scene: &TntSlab, reference: &DetonationReference) -> serde_json::Value {
    let cj = reference.cj();
    let (rho_p, p_p, c_p, e_p) = reference.plateau();
    let weak = weak_detonation(
        &scene.jwl,
        scene.e0,
        scene.detonation_speed,
        scene.jwl.rho0 / cj.rho,
    );
    serde_json::json!({
        "cj": {"p": cj.p, "rho": cj.rho, "u": cj.u, "c": cj.c, "e": cj.e, "d": cj.d},
        "plateau": {"p": p_p, "rho": rho_p, "c": c_p, "e": e_p},
        "front_speed": scene.detonation_speed,
        "gamma3_estimate": {
            "p": gamma3_cj_pressure(scene.jwl.rho0, scene.detonation_speed),
            "rho": gamma3_cj_density(scene.jwl.rho0),
        },
        "weak_detonation_at_front_speed": weak.map(|(p, rho, u)| serde_json::json!({"p": p, "rho": rho, "u": u})),
    })
}

fn metrics_json(m: &DetonationMetrics) -> serde_json::Value {
    serde_json::to_value(m).expect("metrics serialise")
}

/// What `summary.json` says about the scene itself: its spacing and smoothing length, the
/// burn, the exact reference's figures and the measurement regions (`gspm run` adds the run's
/// step, method and energy budget; `gspm assess` uses it as it is).
pub fn scene_details(scene: &TntSlab, reference: &DetonationReference) -> serde_json::Value {
    serde_json::json!({
        "dx": scene.dx(),
        "h0": scene.h0,
        "nominal_h0": scene.nominal_h0(),
        "h_update": "eq. (28)",
        "burn": {
            "detonation_point": scene.detonation_point,
            "speed": scene.detonation_speed,
            "ramp": "F = clamp((D t - |X - x_d|) / w + 1/2, 0, 1), X the initial position",
            "width": scene.burn_width,
            "width_over_dx": scene.burn_width / scene.dx(),
            "sound_speed": scene.burn_sound_speed,
            "model": scene.burn_model,
            "e0": scene.e0,
            "jwl": {"a": scene.jwl.a, "b": scene.jwl.b, "r1": scene.jwl.r1, "r2": scene.jwl.r2,
                    "omega": scene.jwl.omega, "rho0": scene.jwl.rho0},
        },
        "reference": reference_details(scene, reference),
        "regions": {
            "errors": format!("behind the front: {BEHIND_FRONT}"),
            "errors.all": format!("every particle {CLEAR_OF_ENDS}"),
        },
    })
}

/// The measurements of `state` at `t`: the errors, with `details.metrics` (the block of
/// [`measure`]) and `details.region_coverage` ([`region_coverage`]) set. `gspm run` and
/// `gspm assess` both build their summaries from this.
pub fn measured(
    scene: &TntSlab,
    reference: &DetonationReference,
    state: &Particles,
    t: f64,
    details: &mut serde_json::Value,
) -> BTreeMap<String, ErrorNorms> {
    let m = measure(scene, reference, state, t);
    details["metrics"] = metrics_json(&m);
    details["region_coverage"] = serde_json::json!(region_coverage(scene, state, t));
    m.errors
}

/// The two error regions against those the state's own `h` would leave
/// ([`RegionCoverage`]), keyed `errors` (behind the front) and `errors.all`.
pub fn region_coverage(
    scene: &TntSlab,
    state: &Particles,
    t: f64,
) -> BTreeMap<&'static str, RegionCoverage> {
    let h0 = scene.nominal_h0();
    let x = &state.x;
    BTreeMap::from([
        (
            "errors",
            RegionCoverage::count(BEHIND_FRONT, h0, &state.h, |h, i| {
                scene.behind_front_for(h, x[i], t)
            }),
        ),
        (
            "errors.all",
            RegionCoverage::count(CLEAR_OF_ENDS, h0, &state.h, |h, i| {
                scene.clear_of_ends_for(h, x[i], t)
            }),
        ),
    ])
}

/// Run a validated TNT-slab case and build its files and summary.
pub fn run(
    scene: &TntSlab,
    reference: &DetonationReference,
    options: Method,
    req: &RunRequest,
) -> CaseOutput {
    let record = scene.run(
        options,
        &req.snapshot_times(),
        req.neighbors.unwrap_or_default(),
    );
    let mut files = snapshot_files(&record, &req.snapshots);
    if let Some(state) = &record.final_state {
        files.push(("final.csv".into(), particles_csv(state)));
    }
    let budget = EnergyBudget::new(scene, &record.budgets);
    let last = |v: &[f64]| v.last().copied().unwrap_or(f64::NAN);
    let first = |v: &[f64]| v.first().copied().unwrap_or(f64::NAN);
    let exact_kinetic = budget.exact_final_kinetic_per_mass(scene, reference);
    let mut details = scene_details(scene, reference);
    details["dt"] = serde_json::json!(scene.dt);
    details["options"] = serde_json::json!(options);
    details["energy_budget"] = serde_json::json!({
        "per_unit_mass": {
            "initial": first(&budget.total_per_mass),
            "final": last(&budget.total_per_mass),
            "internal_final": last(&budget.internal_per_mass),
            "kinetic_final": last(&budget.kinetic_per_mass),
            "kinetic_final_exact": exact_kinetic,
        },
        "per_initial_volume": {
            "initial": budget.per_initial_volume(first(&budget.total_per_mass)),
            "final": budget.per_initial_volume(last(&budget.total_per_mass)),
        },
        "final_relative_change": budget.final_relative_change,
        "levels": budget.time.len(),
    });
    let mut errors = BTreeMap::new();
    if let Some(state) = &record.final_state {
        errors = measured(scene, reference, state, scene.t_end, &mut details);
    }
    details["snapshots"] = serde_json::Value::Array(
        record
            .snapshots
            .iter()
            .map(|(t, s)| metrics_json(&measure(scene, reference, s, *t)))
            .collect(),
    );
    let memory = crate::problems::resources::estimate(scene, req.snapshot_times().len());
    request_details(&mut details, &record, req, memory.bytes);
    if let Some(f) = &record.failure {
        details["failure"] = serde_json::to_value(f).expect("failure serialises");
    }
    let id = RunIdentity {
        scene: "tnt-slab",
        method: &options,
        particles: scene.particles,
        t_end: scene.t_end,
    };
    let mut summary = particle_summary(id, &record, errors, details);
    if record.final_state.is_some() {
        summary.unmeasured = unmeasured_errors(&summary.errors);
    }
    finish(files, summary)
}

/// The error keys a measured state lacks, each with why (its region held no particle).
pub fn unmeasured_errors(errors: &BTreeMap<String, ErrorNorms>) -> BTreeMap<String, String> {
    let keys = QUANTITIES.iter().flat_map(|q| {
        [
            (q.to_string(), BEHIND_FRONT),
            (format!("{q}.all"), CLEAR_OF_ENDS),
        ]
    });
    unmeasured(errors, keys)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::methods::{GspmForm, Scheme};
    use crate::neighbors::SearchMethod;
    use crate::problems::{Case, prepare as prepare_case};
    use crate::run::SceneName;

    fn request() -> RunRequest {
        RunRequest {
            scene: Some(SceneName::TntSlab),
            scheme: Some(Scheme::Sph),
            ..RunRequest::default()
        }
    }

    fn run_record(
        scene: &TntSlab,
        options: Method,
        snapshots: &[f64],
        search: SearchMethod,
    ) -> crate::integrator::run::RunRecord {
        scene.run(options, snapshots, search)
    }

    fn run_case(req: &RunRequest) -> Result<CaseOutput, InputError> {
        Ok(prepare_case(req)?.run())
    }

    fn rejected(req: &RunRequest) -> String {
        match prepare_case(req) {
            Err(e) => e.to_string(),
            Ok(_) => panic!("request accepted: {req:?}"),
        }
    }

    #[test]
    fn defaults_are_the_papers() {
        let Case::Tnt(scene, _, options) = prepare_case(&request()).unwrap().case else {
            panic!("not a TNT case");
        };
        assert_eq!(scene.particles, 1000);
        assert_eq!(scene.dt, 1e-9);
        assert!((scene.h0 - 3e-4).abs() < 1e-18);
        assert_eq!(scene.t_end, 14.4e-6);
        assert_eq!(scene.detonation_speed, 6930.0);
        assert!(options.evolve_smoothing_length);
        let mut req = request();
        req.particles = Some(4000);
        req.h_ratio = Some(2.0);
        req.detonation.burn_cells = Some(3.0);
        let (scene, _, _) = prepare(&req).unwrap();
        assert_eq!(scene.dt, 2.5e-10);
        assert!((scene.h0 - 2.0 * 5e-5).abs() < 1e-18);
        assert!((scene.burn_width - 1.5e-4).abs() < 1e-18);
    }

    #[test]
    fn bad_input_is_rejected_with_the_flag_named() {
        let mut req = request();
        req.particles = Some(10);
        assert!(rejected(&req).contains("--particles"), "{}", rejected(&req));
        assert!(rejected(&req).contains("kernel supports"));
        req.particles = Some(-5);
        assert!(rejected(&req).contains("--particles"));
        let mut req = request();
        req.detonation.detonation_point = Some(0.25);
        assert!(rejected(&req).contains("--detonation-point"));
        req.detonation.detonation_point = Some(f64::NAN);
        assert!(rejected(&req).contains("--detonation-point"));
        let mut req = request();
        req.detonation.jwl = Some(vec![1.0, 2.0, 3.0]);
        assert!(rejected(&req).contains("six numbers"));
        let tnt = [3.712e11, 3.231e9, 4.15, 0.95, 0.30, 1630.0];
        for (k, name) in ["A", "B", "R1", "R2", "omega", "rho0"].iter().enumerate() {
            for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
                let mut v = tnt.to_vec();
                v[k] = bad;
                let mut req = request();
                req.detonation.jwl = Some(v);
                let msg = rejected(&req);
                assert!(msg.contains(&format!("--jwl {name}")), "{msg}");
            }
        }
        let mut req = request();
        req.detonation.jwl = Some(tnt.to_vec());
        prepare_case(&req).unwrap();
        for (field, flag) in [(0, "--e0"), (1, "--detonation-speed"), (2, "--burn-cells")] {
            let mut req = request();
            match field {
                0 => req.detonation.e0 = Some(-1.0),
                1 => req.detonation.detonation_speed = Some(0.0),
                _ => req.detonation.burn_cells = Some(-2.0),
            }
            assert!(rejected(&req).contains(flag), "{}", rejected(&req));
        }
        for slow in [1000.0, 6928.0] {
            // below D_cj = 6928.8 m/s of this JWL set
            let mut req = request();
            req.detonation.detonation_speed = Some(slow);
            let msg = rejected(&req);
            assert!(
                msg.contains("--detonation-speed") && msg.contains("D_cj"),
                "{msg}"
            );
            assert!(msg.contains(&slow.to_string()), "{msg}");
        }
        let mut req = request();
        req.detonation.beta_v_cj = Some(4e-4);
        assert!(rejected(&req).contains("--beta-v-cj"), "{}", rejected(&req));
        for (v0, v_cj, flag) in [
            (Some(-1e-3), None, "--beta-v0"),
            (None, Some(0.0), "--beta-v-cj"),
            (None, Some(1.0 / 1630.0), "--beta-v-cj"),
            (Some(4e-4), None, "--beta-v-cj"),
        ] {
            let mut req = request();
            req.detonation.burn_model = Some(BurnModelName::Beta);
            req.detonation.beta_v0 = v0;
            req.detonation.beta_v_cj = v_cj;
            assert!(rejected(&req).contains(flag), "{flag}: {}", rejected(&req));
        }
        let mut req = request();
        req.detonation.burn_model = Some(BurnModelName::Beta);
        let (scene, _, _) = prepare(&req).unwrap();
        assert_eq!(
            scene.burn_model,
            BurnModel::Beta(scene.beta_at_cj().unwrap())
        );
        let mut req = request();
        req.h = Some(1e-4);
        req.h_ratio = Some(1.5);
        assert!(rejected(&req).contains("--h"));
        let mut req = request();
        req.snapshots = vec![Snapshot::parse("20e-6").unwrap()];
        assert!(rejected(&req).contains("--snapshots"));
        // the TNT options do not apply to other scenes
        let mut req = request();
        req.scene = Some(SceneName::ShockTube);
        req.detonation.detonation_point = Some(0.0);
        assert!(rejected(&req).contains("does not apply"));
    }

    #[test]
    fn a_short_run_writes_snapshots_and_the_energy_block() {
        let mut req = request();
        req.particles = Some(100);
        req.t_end = Some(2e-6);
        req.snapshots = vec![Snapshot::parse("1e-6").unwrap()];
        let out = run_case(&req).unwrap();
        assert!(!out.failed());
        let names: Vec<&str> = out.files.iter().map(|f| f.0.as_str()).collect();
        assert_eq!(names, ["t_1e-6.csv", "final.csv", "summary.json"]);
        assert!(out.files[0].1.starts_with("x,m,rho,v,p,e,h\n"));
        assert_eq!(out.files[0].1.lines().count(), 101);
        let json: serde_json::Value = serde_json::from_str(&out.files[2].1).unwrap();
        assert_eq!(json["scene"], "tnt-slab");
        assert_eq!(json["particles"], 100);
        assert_eq!(json["steps"], 200); // dt = 1e-9 * 1000/100
        let energy = &json["energy"];
        let (e0, e1) = (
            energy["initial"].as_f64().unwrap(),
            energy["final"].as_f64().unwrap(),
        );
        assert!((e0 - 1630.0 * 0.2 * 4.29e6).abs() < 1e-6 * e0);
        assert!((e1 - e0).abs() < 1e-5 * e0);
        assert!(energy["max_relative_drift"].as_f64().unwrap() < 1e-5);
        for q in ["p", "rho", "v"] {
            assert!(json["errors"][q]["l1"].as_f64().unwrap() >= 0.0, "{q}");
        }
        let per_mass = &json["details"]["energy_budget"]["per_unit_mass"];
        assert!((per_mass["initial"].as_f64().unwrap() - 4.29e6).abs() < 1e-3);
        let per_volume = &json["details"]["energy_budget"]["per_initial_volume"];
        assert!((per_volume["initial"].as_f64().unwrap() - 6.9927e9).abs() < 1.0);
        assert_eq!(json["details"]["snapshots"].as_array().unwrap().len(), 1);
        assert_eq!(json["outcome"]["status"], "ok");
    }

    #[test]
    fn conservative_schemes_keep_the_total_energy_and_the_paper_form_does_not() {
        let mut scene = TntSlab::with_particles(200);
        scene.t_end = 3e-6;
        let run = |options: Method| {
            let r = run_record(&scene, options, &[], SearchMethod::Sorted);
            assert!(r.failure.is_none(), "{:?}", r.failure);
            EnergyBudget::new(&scene, &r.budgets)
        };
        let sph = run(TntSlab::options(Scheme::Sph));
        let mut conservative = TntSlab::options(Scheme::Gspm);
        conservative.gspm_form = GspmForm::Conservative;
        let gspm_c = run(conservative);
        let gspm = run(TntSlab::options(Scheme::Gspm));
        for b in [&sph, &gspm_c] {
            assert!(
                b.max_relative_drift < 1e-5,
                "drift {}",
                b.max_relative_drift
            );
            // one level per rate evaluation (600 steps of dt = 5e-9 s at N = 200: t = 0 to
            // t_end - dt), then the final state at t_end
            assert_eq!(b.time.len(), 601);
            assert!((b.total_per_mass[0] - 4.29e6).abs() < 1e-3);
            assert!((b.per_initial_volume(b.total_per_mass[0]) - 6.9927e9).abs() < 1.0);
            // chemical energy turns into kinetic energy
            let k = *b.kinetic_per_mass.last().unwrap();
            assert!(k > 1e4 && k < 1e6, "kinetic {k}");
            let i_end = *b.internal_per_mass.last().unwrap();
            assert!((i_end + k - 4.29e6).abs() < 1e-4 * 4.29e6);
        }
        // The paper's eqs 18-23 lose energy at the front (the study's finding, 1.8 % per us).
        assert!(
            gspm.final_relative_change < -0.01,
            "{}",
            gspm.final_relative_change
        );
    }

    #[test]
    fn energy_sources_add_up_and_vanish_for_sph() {
        use crate::problems::tnt_slab::measure::energy_sources;
        let mut scene = TntSlab::with_particles(200);
        scene.t_end = 3e-6;
        for (options, conservative) in [
            (TntSlab::options(Scheme::Sph), true),
            (TntSlab::options(Scheme::Gspm), false),
        ] {
            let r = run_record(&scene, options, &[2e-6], SearchMethod::Sorted);
            let s = energy_sources(&scene, &options, &r.snapshots[0].1, 2e-6).unwrap();
            assert!((s.total - s.kinetic - s.internal).abs() <= 1e-9 * s.kinetic.abs());
            assert!((s.total - s.front - s.behind).abs() <= 1e-9 * s.kinetic.abs());
            if conservative {
                assert!(s.total.abs() <= 1e-9 * s.kinetic.abs(), "{s:?}");
            } else {
                assert!(s.total < -0.5 * s.kinetic.abs(), "{s:?}");
                assert!(s.front.abs() > 10.0 * s.behind.abs(), "{s:?}");
            }
        }
    }
}
