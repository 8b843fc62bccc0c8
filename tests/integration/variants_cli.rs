//! `gspm variants` and `gspm run --variant`: the registry on the command line, names that
//! round-trip through a run's summary, and the bad-input messages.

use crate::cli::gspm_in as gspm;
use serde_json::Value;

fn scratch(tag: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("gspm-variants-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn listed(args: &[&str]) -> Vec<Value> {
    let o = gspm(&std::env::temp_dir(), args);
    assert_eq!(o.status.code(), Some(0), "{o:?}");
    let json: Value = serde_json::from_slice(&o.stdout).expect("JSON on stdout");
    json.as_array().expect("an array").clone()
}

#[test]
fn the_registry_lists_every_field_and_the_scene_filter_narrows_it() {
    let all = listed(&["variants", "--json"]);
    let names: Vec<&str> = all.iter().map(|v| v["name"].as_str().unwrap()).collect();
    for name in ["sph", "cspm", "gspm", "gspm-conservative-muscl+summation"] {
        assert!(names.contains(&name), "{name} missing from {names:?}");
    }
    for v in &all {
        for key in ["name", "scheme", "options", "description", "reference"] {
            assert!(!v[key].is_null(), "{key} missing in {v}");
        }
        assert_eq!(v["scheme"], v["options"]["scheme"]);
    }
    let tnt = listed(&["variants", "--scene", "tnt-slab", "--json"]);
    assert!(tnt.iter().all(|v| v["name"] != "sph+book-c"));
    // GSPH's Riemann solvers need a gamma on each side: the JWL slab refuses every form
    let gsph = all.iter().filter(|v| v["scheme"] == "gsph").count();
    assert!(gsph > 0 && tnt.iter().all(|v| v["scheme"] != "gsph"));
    assert_eq!(
        tnt.len(),
        all.len() - 1 - gsph,
        "only the gas-only variants (book c, GSPH) are left out"
    );
    let function = listed(&["variants", "--scene", "discontinuous-function", "--json"]);
    let names: Vec<&str> = function
        .iter()
        .map(|v| v["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["sph", "cspm", "gspm"]);
}

#[test]
fn a_variant_runs_under_its_name_and_the_flags_override_it() {
    let dir = scratch("run");
    let out = dir.join("out");
    let run = |extra: &[&str]| {
        let mut args = vec!["run", "shock-tube", "--t-end", "0.02", "--out"];
        args.push(out.to_str().unwrap());
        args.extend_from_slice(extra);
        let o = gspm(&dir, &args);
        assert_eq!(o.status.code(), Some(0), "{o:?}");
        let summary: Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap())
                .unwrap();
        summary["scheme"].as_str().unwrap().to_string()
    };
    assert_eq!(
        run(&["--variant", "gspm-conservative-muscl+summation"]),
        "gspm-conservative-muscl+summation"
    );
    assert_eq!(
        run(&[
            "--variant",
            "gspm-conservative-muscl+summation",
            "--density",
            "continuity"
        ]),
        "gspm-conservative-muscl"
    );
    assert_eq!(run(&["--variant", "sph", "--viscosity", "off"]), "sph-noav");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_variants_exit_2_saying_why_and_write_nothing() {
    let dir = scratch("bad");
    let out = dir.join("out");
    for (args, needles) in [
        (
            vec!["run", "shock-tube", "--variant", "gspm-fast"],
            vec![
                "'-fast'",
                "registered variants",
                "gspm-conservative-muscl+summation",
            ],
        ),
        (
            vec!["run", "shock-tube", "--variant", "spx"],
            vec!["must start with a scheme", "sph, cspm, gspm"],
        ),
        (
            vec!["run", "tnt-slab", "--variant", "sph+book-c"],
            vec!["cannot run on scene tnt-slab", "ideal gases"],
        ),
        (
            vec!["run", "discontinuous-function", "--variant", "gspm-muscl"],
            vec!["static operators"],
        ),
    ] {
        let mut args = args.clone();
        args.extend_from_slice(&["--out", out.to_str().unwrap()]);
        let o = gspm(&dir, &args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
        for n in needles {
            assert!(err.contains(n), "{args:?}: stderr lacks {n:?}: {err}");
        }
        assert!(!out.exists(), "{args:?} left {}", out.display());
    }
    let _ = std::fs::remove_dir_all(&dir);
}
