//! Every registered variant at its scene's default settings at N = 400 (issue 33): it reaches
//! its end time or breaks down with a classified cause, and the adaptive-h family, which takes
//! a Courant step by default, reaches it on every Riemann tube. The registry and the scenes
//! are walked, not listed.

use clap::ValueEnum;
use gspm::failure::FailureCause;
use gspm::integrator::outcome::Outcome;
use gspm::methods::REGISTRY;
use gspm::problems::{prepare, refuses};
use gspm::run::{RunRequest, SceneName};

/// `N` where the scene takes a count (the function scene has its fixed 40 particles).
fn particles(scene: SceneName) -> Option<i64> {
    (scene != SceneName::DiscontinuousFunction).then_some(400)
}

#[test]
fn every_variant_at_its_defaults_finishes_or_breaks_down_for_a_classified_cause() {
    let mut runs = 0;
    for &scene in SceneName::value_variants() {
        for v in REGISTRY
            .iter()
            .filter(|v| refuses(scene, &v.method()).is_none())
        {
            let req = RunRequest {
                scene: Some(scene),
                variant: Some(v.method()),
                particles: particles(scene),
                ..RunRequest::default()
            };
            let prepared = prepare(&req)
                .unwrap_or_else(|e| panic!("{} on {scene:?} at its defaults: {e}", v.name));
            let out = prepared.run();
            runs += 1;
            let courant = out.summary.details.pointer("/time_step/cfl").is_some();
            match out.summary.outcome {
                Outcome::Completed { .. } => {}
                Outcome::Failed { cause, time } => {
                    assert_ne!(
                        cause,
                        FailureCause::NonFinite,
                        "{} on {scene:?}: a breakdown the health checks did not classify",
                        v.name
                    );
                    assert!(
                        time > 0.0,
                        "{} on {scene:?} broke down before a step",
                        v.name
                    );
                    // the family that takes a Courant step by default reaches t_end on every
                    // Riemann tube at N = 400 (measured: issue 33's note)
                    assert!(
                        !courant,
                        "{} on {scene:?} at its default Courant step broke down: {} at t = {time}",
                        v.name,
                        cause.name()
                    );
                }
            }
            let takes_courant = v.method().default_courant().is_some()
                && !matches!(scene, SceneName::TntSlab | SceneName::DiscontinuousFunction);
            assert_eq!(
                courant, takes_courant,
                "{} on {scene:?}: the default step rule `gspm variants` states",
                v.name
            );
        }
    }
    assert!(
        runs > REGISTRY.len(),
        "every scene's variants were run ({runs})"
    );
}

/// A breakdown names the step it took and the flags that change it.
#[test]
fn a_breakdown_names_the_step_and_the_flags_that_change_it() {
    let s = crate::cli::Scratch::new("defaults-hint");
    let out = s.path().join("out");
    let o = crate::cli::gspm_in(
        s.path(),
        &[
            "run",
            "shock-tube",
            "--variant",
            "sph+grad-h",
            "--dt",
            "0.005",
            "--out",
            &out.to_string_lossy(),
        ],
    );
    assert_eq!(o.status.code(), Some(1), "{o:?}");
    let err = String::from_utf8_lossy(&o.stderr);
    for needle in [
        "smoothing-length-not-converged at t = ",
        "dt = 0.005",
        "--dt",
        "--cfl",
        "gspm variants",
    ] {
        assert!(err.contains(needle), "'{needle}' missing from: {err}");
    }
}
