//! One `gspm run`: a request validated completely into a [`Prepared`] case (once, before any
//! work or output), then run into its files and summary.

use super::discontinuous_function;
use super::riemann_tube;
pub use super::scene::Case;
use super::scene::{self, SceneKind};
use super::tnt_slab;
use crate::run::output::CaseOutput;
use crate::run::request::{InputError, RunRequest, Snapshot, out_of_range};

/// A request that has passed every check, ready to run.
#[derive(Debug, Clone)]
pub struct Prepared<'r> {
    /// The request (its snapshot texts and search are used by the run).
    pub request: &'r RunRequest,
    /// The validated case.
    pub case: Case,
}

fn positive(name: &str, value: Option<f64>) -> Result<(), InputError> {
    match value {
        Some(v) if !(v.is_finite() && v > 0.0) => Err(out_of_range(name, v, "a finite number > 0")),
        _ => Ok(()),
    }
}

/// A snapshot time given more than once (also as different texts, `0.1` and `0.10`) is
/// refused, naming the time, how often and as what: each time is taken once, and a repeat
/// would hold and write its state again.
fn refuse_repeated_snapshots(snapshots: &[Snapshot]) -> Result<(), InputError> {
    let mut sorted: Vec<&Snapshot> = snapshots.iter().collect();
    sorted.sort_by(|a, b| a.t.total_cmp(&b.t));
    let Some(w) = sorted.windows(2).find(|w| w[0].t == w[1].t) else {
        return Ok(());
    };
    let same: Vec<&str> = sorted
        .iter()
        .filter(|s| s.t == w[0].t)
        .map(|s| s.text.as_str())
        .collect();
    let mut texts = same.clone();
    texts.sort_unstable();
    texts.dedup();
    let how = match texts.as_slice() {
        [one] => format!("{one} (given {} times)", same.len()),
        _ => format!(
            "{} (given {} times, as {})",
            w[0].text,
            same.len(),
            texts.join(", ")
        ),
    };
    Err(out_of_range(
        "--snapshots",
        how,
        "each snapshot time at most once",
    ))
}

/// Validate the request completely, without running anything.
pub fn prepare(req: &RunRequest) -> Result<Prepared<'_>, InputError> {
    let name = req.scene.ok_or(InputError::NoScene)?;
    positive("--t-end", req.t_end)?;
    positive("--h-ratio", req.h_ratio)?;
    positive("--h", req.h)?;
    positive("--dt", req.dt)?;
    if let Some(s) = req
        .snapshots
        .iter()
        .find(|s| !(s.t.is_finite() && s.t > 0.0))
    {
        return Err(out_of_range("--snapshots", &s.text, "finite times > 0"));
    }
    refuse_repeated_snapshots(&req.snapshots)?;
    let kind = scene::kind(name);
    if kind != SceneKind::Tnt {
        tnt_slab::case::reject_for_other_scenes(req, name.name())?;
    }
    if req.cfl.is_some() && !matches!(kind, SceneKind::Riemann(_)) {
        return Err(InputError::NotApplicable {
            option: "--cfl".into(),
            scene: name.name().into(),
        });
    }
    if let Some(reason) = req.method().unsupported() {
        return Err(InputError::MethodNotApplicable {
            method: req.method().to_string(),
            scene: name.name().into(),
            reason,
        });
    }
    let case = scene::case(name, req)?;
    Ok(Prepared { request: req, case })
}

impl Prepared<'_> {
    /// Run the case: its files (in writing order, `summary.json` last) and summary.
    pub fn run(&self) -> CaseOutput {
        match &self.case {
            Case::Function(scene, scheme) => discontinuous_function::case::run(scene, *scheme),
            Case::Riemann(scene, exact, method) => {
                riemann_tube::case::run(scene, exact, *method, self.request)
            }
            Case::Tnt(scene, reference, method) => {
                tnt_slab::case::run(scene, reference, *method, self.request)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::run::SceneName;
    use crate::run::request::{GasRequest, Snapshot};
    use proptest::prelude::*;

    #[test]
    fn unknown_keys_name_their_line() {
        let err = RunRequest::from_toml("scene = \"shock-tube\"\n\n[options]\nviscosty = true\n")
            .unwrap_err();
        assert!(err.contains("line 4") && err.contains("viscosty"), "{err}");
        let err = RunRequest::from_toml("scene = \"shock-tub\"\n").unwrap_err();
        assert!(err.contains("shock-tub"), "{err}");
    }

    #[test]
    fn a_full_file_parses() {
        let f = RunRequest::from_toml(
            "scene = \"shock-tube\"\nscheme = \"sph\"\nparticles = 800\nt_end = 0.1\nsnapshots = [0.05]\n\
             neighbors = \"all-pairs\"\nh = 0.01\ndt = 0.001\n[options]\nviscosity = true\n\
             viscosity_sound_speed = \"book\"\ndensity = \"summation\"\ngspm_form = \"conservative\"\n\
             reconstruction = \"linear\"\n[gas]\ngamma = 1.6\nleft = [1.0, 0.0, 1.0]\nright = [0.5, 0.0, 0.2]\n",
        )
        .unwrap();
        let req = f;
        assert_eq!(req.particles, Some(800));
        assert_eq!(req.snapshots, vec![Snapshot::parse("0.05").unwrap()]);
        assert!(prepare(&req).is_ok());
    }

    fn fragment() -> impl Strategy<Value = String> {
        let key = prop::sample::select(vec![
            "scene",
            "scheme",
            "particles",
            "t_end",
            "snapshots",
            "neighbors",
            "h",
            "h_ratio",
            "dt",
            "bogus",
        ]);
        let value = prop_oneof![
            any::<i64>().prop_map(|v| v.to_string()),
            any::<f64>().prop_map(|v| format!("{v:e}")),
            prop::sample::select(vec![
                "\"shock-tube\"",
                "\"discontinuous-function\"",
                "\"toro-3\"",
                "\"sph\"",
                "\"gspm\"",
                "nan",
                "inf",
                "-inf",
                "[0.1, 0.2]",
                "[]",
                "[-1.0]",
                "\"\"",
                "true",
                "{ a = 1 }",
            ])
            .prop_map(str::to_string),
        ];
        (key, value).prop_map(|(k, v)| format!("{k} = {v}\n"))
    }

    fn table_fragment() -> impl Strategy<Value = String> {
        let table = prop::sample::select(vec!["[options]\n", "[gas]\n", "[nothing]\n"]);
        let key = prop::sample::select(vec![
            "viscosity",
            "density",
            "gamma",
            "left",
            "right",
            "gspm_form",
            "x",
        ]);
        let value = prop::sample::select(vec![
            "true",
            "\"summation\"",
            "1.0",
            "0.5",
            "-2",
            "nan",
            "[1.0, 0.0, 1.0]",
            "[0.0, 0.0, -1.0]",
            "[1e308, 1e308, 1e308]",
            "\"linear\"",
            "[1.0]",
        ]);
        (table, key, value).prop_map(|(t, k, v)| format!("{t}{k} = {v}\n"))
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(2000))]

        /// Random scene files never panic the parser or the validation.
        #[test]
        fn random_scene_files_never_panic(
            top in prop::collection::vec(fragment(), 0..8),
            tables in prop::collection::vec(table_fragment(), 0..3),
            garbage in "[ -~]{0,40}",
        ) {
            let text = format!("{}{}{}", top.concat(), tables.concat(), garbage);
            if let Ok(file) = RunRequest::from_toml(&text) {
                let _ = prepare(&file);
            }
        }

        /// Random numeric settings never panic the validation.
        #[test]
        fn random_numbers_never_panic(
            particles in any::<i64>(), t_end in any::<f64>(), h in any::<f64>(), dt in any::<f64>(),
            gamma in any::<f64>(), rho in any::<f64>(), p in any::<f64>(), scene in 0usize..7,
        ) {
            let scenes = [SceneName::DiscontinuousFunction, SceneName::ShockTube, SceneName::Toro1, SceneName::Toro2, SceneName::Toro3, SceneName::Toro4, SceneName::Toro5];
            let req = RunRequest {
                scene: Some(scenes[scene]),
                particles: Some(particles),
                t_end: Some(t_end),
                h: Some(h),
                dt: Some(dt),
                gas: GasRequest { gamma: Some(gamma), left: Some([rho, 0.0, p]), right: None },
                ..RunRequest::default()
            };
            let _ = prepare(&req);
        }
    }
}

#[cfg(test)]
mod method_tests {
    use super::*;
    use crate::methods::{DensityForm, GspmForm, Reconstruction, Scheme};
    use crate::problems::refuses;
    use crate::run::SceneName;

    fn request(text: &str) -> RunRequest {
        RunRequest::from_toml(text).unwrap()
    }

    #[test]
    fn a_variant_sets_the_method_and_flags_override_it() {
        let req =
            request("scene = \"shock-tube\"\nvariant = \"gspm-conservative-muscl+summation\"\n");
        let m = req.method();
        assert_eq!(m.gspm_form, GspmForm::Conservative);
        assert_eq!(m.reconstruction, Reconstruction::Linear);
        assert_eq!(m.density, DensityForm::Summation);
        let flags = RunRequest {
            options: crate::run::request::OptionsRequest {
                density: Some(DensityForm::Continuity),
                ..Default::default()
            },
            ..RunRequest::default()
        };
        let m = req.clone().overlay(flags).method();
        assert_eq!(m.to_string(), "gspm-conservative-muscl");
        // --scheme names another scheme: its paper form, then the flags
        let sph = RunRequest {
            scheme: Some(Scheme::Sph),
            ..RunRequest::default()
        };
        assert_eq!(req.overlay(sph).method().to_string(), "sph");
    }

    #[test]
    fn zero_or_negative_times_and_lengths_are_refused_with_their_flag() {
        let refused = |text: &str| prepare(&request(text)).unwrap_err().to_string();
        for (key, flag) in [("dt", "--dt"), ("t_end", "--t-end"), ("h", "--h")] {
            for value in ["0.0", "-1.0"] {
                let e = refused(&format!("scene = \"shock-tube\"\n{key} = {value}\n"));
                assert!(e.contains(flag), "{key} = {value}: {e}");
            }
        }
        let e = refused("scene = \"discontinuous-function\"\nh_ratio = 0.0\n");
        assert!(e.contains("--h-ratio"), "{e}");
        for t in ["0.0", "-0.1"] {
            let e = refused(&format!("scene = \"shock-tube\"\nsnapshots = [{t}]\n"));
            assert!(e.contains("--snapshots"), "{t}: {e}");
        }
        assert!(
            prepare(&request(
                "scene = \"shock-tube\"\nsnapshots = [0.1]\ndt = 0.005\n"
            ))
            .is_ok()
        );
    }

    #[test]
    fn an_unknown_variant_names_its_part_and_the_registry() {
        let err = RunRequest::from_toml("variant = \"gspm-fast\"\n").unwrap_err();
        assert!(
            err.contains("'-fast'") && err.contains("gspm-conservative"),
            "{err}"
        );
    }

    #[test]
    fn the_slab_refuses_the_gas_only_sound_speed_and_the_function_scene_any_option() {
        let refused = |text: &str| prepare(&request(text)).unwrap_err().to_string();
        let e = refused("scene = \"tnt-slab\"\nvariant = \"sph+book-c\"\n");
        assert!(e.contains("sph+book-c") && e.contains("ideal gases"), "{e}");
        let e = refused("scene = \"discontinuous-function\"\nvariant = \"gspm-muscl\"\n");
        assert!(
            e.contains("static operators") && e.contains("'gspm'"),
            "{e}"
        );
        assert!(
            prepare(&request(
                "scene = \"tnt-slab\"\nvariant = \"gspm-conservative\"\n"
            ))
            .is_ok()
        );
        assert!(refuses(SceneName::TntSlab, &"sph+book-c".parse().unwrap()).is_some());
        assert!(refuses(SceneName::ShockTube, &"sph+book-c".parse().unwrap()).is_none());
    }

    #[test]
    fn a_snapshot_time_given_twice_is_refused_naming_it() {
        let snaps = |texts: &[&str]| -> Vec<Snapshot> {
            texts.iter().map(|t| Snapshot::parse(t).unwrap()).collect()
        };
        assert!(refuse_repeated_snapshots(&snaps(&["0.1", "0.2"])).is_ok());
        let err = refuse_repeated_snapshots(&snaps(&["0.2", "0.1", "0.2"])).unwrap_err();
        assert!(err.to_string().contains("0.2 (given 2 times)"), "{err}");
        let err = refuse_repeated_snapshots(&snaps(&["0.10", "0.2", "0.1"])).unwrap_err();
        assert!(
            err.to_string().contains("(given 2 times, as 0.1, 0.10)"),
            "{err}"
        );
    }
}
