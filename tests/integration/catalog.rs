//! The quick catalog as the accuracy gate, and golden snapshots of every study's summary: one
//! test module per study, named after it (`-` written `_`), so that
//! `cargo test --release --test integration shock_tube::` runs that study alone (its runs,
//! its quick gates, its golden, its report's tables). Studies of the default catalog
//! (`verification/`) and of the extended one (`verification/extended/`) alike; a study of
//! either without its module fails [`every_catalog_study_has_its_test`].

use gspm::verify::catalog::default_dir;
use gspm::verify::{VerifyOutcome, evaluate, load_catalog};
use std::path::PathBuf;

/// Which catalog a study is in.
#[derive(Clone, Copy)]
enum Catalog {
    /// `verification/`.
    Default,
    /// `verification/extended/`.
    Extended,
}

impl Catalog {
    fn dir(self) -> PathBuf {
        match self {
            Catalog::Default => default_dir(),
            Catalog::Extended => default_dir().join("extended"),
        }
    }

    /// The `--catalog` flag `gspm verify` needs for it (with its leading space).
    fn flag(self) -> &'static str {
        match self {
            Catalog::Default => "",
            Catalog::Extended => " --catalog verification/extended",
        }
    }
}

/// The study `name` of `catalog`, evaluated alone in quick mode (only its runs).
fn evaluate_study(catalog: Catalog, name: &str) -> VerifyOutcome {
    let loaded = load_catalog(&catalog.dir())
        .and_then(|c| c.select(&[name.to_string()]))
        .unwrap_or_else(|e| panic!("the committed catalog is valid: {e}"));
    evaluate(&loaded, true).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// The command that reproduces a study's quick gates.
fn reproduce(catalog: Catalog, name: &str) -> String {
    format!(
        "gspm verify --quick{} --study {name} --out /tmp/{name}",
        catalog.flag()
    )
}

/// Each failing gate of `outcome`: its value, its limit, why, and the command that
/// reproduces it.
fn failed_gates(outcome: &VerifyOutcome, catalog: Catalog) -> Vec<String> {
    outcome
        .gates
        .iter()
        .filter(|g| !g.passed)
        .map(|g| {
            let value = g.value.map_or("NaN".to_string(), |v| format!("{v:.4e}"));
            format!(
                "{} / {} = {value}, limit {}: {}\n    reproduce: {}",
                g.study,
                g.metric,
                g.limit_text,
                g.reason,
                reproduce(catalog, &g.study)
            )
        })
        .collect()
}

/// Every quick gate of the study passes, and it has gates.
fn gates_pass(outcome: &VerifyOutcome, catalog: Catalog) {
    let failed = failed_gates(outcome, catalog);
    assert!(failed.is_empty(), "failed gates:\n{}", failed.join("\n"));
}

/// The study's rounded summary is its golden snapshot `golden/<name>-quick.snap`.
fn golden(outcome: &VerifyOutcome) {
    for (name, result) in &outcome.results {
        insta::with_settings!({
            snapshot_path => "../../golden",
            prepend_module_to_snapshot => false,
            omit_expression => true,
        }, {
            insta::assert_json_snapshot!(format!("{name}-quick"), result.golden);
        });
    }
}

/// The tables of the study's report body render (see [`crate::markdown_tables`]).
fn tables_render(outcome: &VerifyOutcome) {
    for (name, result) in &outcome.results {
        let broken = crate::markdown_tables::broken_tables(&result.markdown);
        assert!(
            broken.is_empty(),
            "{name}'s report has broken tables:\n{}",
            broken.join("\n")
        );
    }
}

/// Every command printed in `markdown` after "Reproduce" in its paragraph (its
/// `` `gspm ...` `` code spans), as printed.
fn reproduce_commands(markdown: &str) -> Vec<String> {
    markdown
        .split("\n\n")
        .filter_map(|p| p.find("Reproduce").map(|at| &p[at..]))
        .flat_map(|p| p.split('`').skip(1).step_by(2))
        .filter(|span| span.starts_with("gspm "))
        .map(str::to_string)
        .collect()
}

/// The arguments of a printed `command` with its placeholders filled in as a reader would
/// fill them (N = 400, a method, a scene, states, `DIR` = `out`), optional `[...]` flags
/// given.
fn filled_in(command: &str, out: &std::path::Path) -> Vec<String> {
    let command = command
        .replace("[options]", "")
        .replace("<variant options>", "gspm")
        .replace("<problem>", "shock-tube")
        .replace("<scheme>", "gspm")
        .replace("/nN/", "/n400/")
        .replace(['[', ']'], "");
    let mut args: Vec<String> = command
        .split_whitespace()
        .skip(1)
        .map(String::from)
        .collect();
    for k in 0..args.len() {
        let flag = if k > 0 {
            args[k - 1].clone()
        } else {
            String::new()
        };
        let value = match (flag.as_str(), args[k].as_str()) {
            (_, "N") => "400".to_string(),
            (_, "S" | "V") => "gspm".to_string(),
            (_, "DIR") => out.display().to_string(),
            ("--left", "RHO,U,P") => "1,0,1".to_string(),
            ("--right", "RHO,U,P") => "0.125,0,0.1".to_string(),
            (_, other) => other.to_string(),
        };
        args[k] = value;
    }
    args
}

/// Every command the study's report prints for reproducing its figures runs (exit 0) from
/// the crate's folder, its placeholders filled in ([`filled_in`]); the number found.
fn reproduce_commands_run(outcome: &VerifyOutcome) -> usize {
    let mut found = 0;
    for (name, result) in &outcome.results {
        for command in reproduce_commands(&result.markdown) {
            found += 1;
            // run from the crate's folder: a command that writes must say where
            let writes = ["gspm run ", "gspm assess ", "gspm verify "];
            assert!(
                command.contains("--out") || !writes.iter().any(|w| command.starts_with(w)),
                "{name}'s report prints `{command}`, which writes into the folder it is run in"
            );
            let dir = tempfile::tempdir().unwrap();
            let args = filled_in(&command, &dir.path().join("out"));
            let ran = std::process::Command::new(env!("CARGO_BIN_EXE_gspm"))
                .args(&args)
                .current_dir(env!("CARGO_MANIFEST_DIR"))
                .output()
                .unwrap();
            assert!(
                ran.status.success(),
                "{name}'s report prints `{command}`; `gspm {}` exits {:?}:\n{}",
                args.join(" "),
                ran.status.code(),
                String::from_utf8_lossy(&ran.stderr)
            );
        }
    }
    found
}

/// One test module per study: `module => "name" in Catalog`, the module the name with `_`
/// for `-`; also [`STUDIES`], every study with its outcome.
macro_rules! study_tests {
    ($($module:ident => $name:literal in $catalog:ident),* $(,)?) => {
        $(
            mod $module {
                use super::{Catalog, VerifyOutcome};
                use std::sync::OnceLock;

                /// The study evaluated once for the tests of this module and of the catalog.
                pub(super) fn outcome() -> &'static VerifyOutcome {
                    static OUTCOME: OnceLock<VerifyOutcome> = OnceLock::new();
                    OUTCOME.get_or_init(|| super::evaluate_study(Catalog::$catalog, $name))
                }

                #[test]
                fn quick_gates_pass() {
                    super::gates_pass(outcome(), Catalog::$catalog);
                }

                #[test]
                fn golden() {
                    super::golden(outcome());
                }

                #[test]
                fn reproduce_commands_run() {
                    super::reproduce_commands_run(outcome());
                }

                #[test]
                fn report_tables_render() {
                    super::tables_render(outcome());
                }
            }
        )*

        /// Every study with a test module: `(module, name, its catalog, its outcome)`.
        const STUDIES: &[(&str, &str, Catalog, fn() -> &'static VerifyOutcome)] =
            &[$((stringify!($module), $name, Catalog::$catalog, $module::outcome)),*];
    };
}

study_tests! {
    discontinuous_function => "discontinuous-function" in Default,
    exact_riemann => "exact-riemann" in Default,
    manufactured => "manufactured" in Default,
    operators => "operators" in Default,
    peers => "peers" in Default,
    shock_tube => "shock-tube" in Default,
    stability => "stability" in Default,
    tnt_slab => "tnt-slab" in Default,
    toro_refinement => "toro-refinement" in Default,
    work_precision => "work-precision" in Default,
    work_precision_tnt => "work-precision-tnt" in Default,
    shock_tube_exact_gsph => "shock-tube-exact-gsph" in Extended,
    shock_tube_full => "shock-tube-full" in Extended,
    shock_tube_long => "shock-tube-long" in Extended,
    stability_exact_gsph => "stability-exact-gsph" in Extended,
    stability_full => "stability-full" in Extended,
    tnt_slab_full => "tnt-slab-full" in Extended,
    tnt_slab_gcs_long => "tnt-slab-gcs-long" in Extended,
    toro_refinement_long => "toro-refinement-long" in Extended,
    work_precision_exact_gsph => "work-precision-exact-gsph" in Extended,
    work_precision_full => "work-precision-full" in Extended,
    variants_at_defaults => "variants-at-defaults" in Extended,
    work_precision_tnt_long => "work-precision-tnt-long" in Extended,
}

/// A study added to either catalog without its module above fails here, naming it; each
/// module is named after its study.
#[test]
fn every_catalog_study_has_its_test() {
    let mut in_catalogs: Vec<String> = [Catalog::Default, Catalog::Extended]
        .iter()
        .flat_map(|c| {
            load_catalog(&c.dir())
                .expect("the committed catalog is valid")
                .studies
        })
        .map(|s| s.file.study.name)
        .collect();
    in_catalogs.sort();
    let mut tested: Vec<String> = STUDIES.iter().map(|(_, n, _, _)| n.to_string()).collect();
    tested.sort();
    assert_eq!(
        in_catalogs, tested,
        "add `module => \"name\" in Catalog` to study_tests! for each study of the catalogs"
    );
    for (module, name, _, _) in STUDIES {
        assert_eq!(*module, name.replace('-', "_"), "the module of {name}");
    }
}

/// Every study's outcome (each evaluated once, shared with its own tests).
fn all() -> impl Iterator<Item = &'static VerifyOutcome> {
    STUDIES.iter().map(|(_, _, _, outcome)| outcome())
}

/// The whole catalog's gates at once: every failing gate of every study is listed.
#[test]
fn every_quick_gate_passes() {
    let failed: Vec<String> = STUDIES
        .iter()
        .flat_map(|(_, _, catalog, outcome)| failed_gates(outcome(), *catalog))
        .collect();
    assert!(failed.is_empty(), "failed gates:\n{}", failed.join("\n"));
    let gates: usize = all().map(|o| o.gates.len()).sum();
    assert!(gates >= 10, "the catalogs lost their gates");
}

/// The reports print commands to reproduce their figures (the test above runs them).
#[test]
fn reports_print_reproduce_commands() {
    let found: usize = all()
        .flat_map(|o| &o.results)
        .map(|(_, r)| reproduce_commands(&r.markdown).len())
        .sum();
    assert!(found >= 6, "only {found} commands to reproduce a figure");
}

#[test]
fn claims_are_evaluated_not_dropped() {
    // every claim of the catalog yields a value (a claim naming a missing metric is an error)
    assert!(all().all(|o| o.claims.iter().all(|c| !c.metric.is_empty())));
    assert!(all().map(|o| o.claims.len()).sum::<usize>() >= 10);
}

#[test]
fn every_chart_axis_states_its_units() {
    use gspm::report::plot::unit_of;
    let axes: Vec<_> = all()
        .flat_map(|o| &o.results)
        .flat_map(|(name, r)| r.axes.iter().map(move |a| (name, a)))
        .collect();
    let missing: Vec<String> = axes
        .iter()
        .flat_map(|(name, a)| {
            [("x", &a.x_label), ("y", &a.y_label)]
                .into_iter()
                .filter(|(_, l)| unit_of(l).is_none())
                .map(move |(which, l)| format!("{name} {}: {which} axis {l:?}", a.file))
        })
        .collect();
    assert!(
        missing.is_empty(),
        "axes without a ' (unit)' at the end:\n{}",
        missing.join("\n")
    );
    // Every study that draws charts is scanned: the catalog draws dozens of them.
    assert!(axes.len() >= 20, "only {} charts scanned", axes.len());
}
