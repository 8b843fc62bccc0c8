//! Every registered variant at its scene's default settings (issue 33, item 3): each variant
//! of the registry that a scene can run, at each particle count the catalog lists for that
//! scene, run as `gspm run SCENE --variant V --particles N` runs it (the same request, the
//! same spec). Each run finishes or breaks down; the report tables the outcome per scene,
//! variant and count, and the gates require that every breakdown is classified (no panic, no
//! `non-finite` cause that the health checks did not name).

use super::{StudyError, StudyResult, StudyRuns};
use crate::failure::FailureCause;
use crate::measure::stability::short;
use crate::methods::REGISTRY;
use crate::pipeline::{PlannedRun, RunResult};
use crate::problems::Case;
use crate::problems::{prepare, refuses};
use crate::report::Report;
use crate::run::{RunRequest, SceneName};
use serde::{Deserialize, Serialize};

/// The study of kind `variants-at-defaults`.
pub struct VariantsAtDefaults;

inventory::submit! { super::Kind::of::<VariantsAtDefaults>() }

/// One scene and the counts it runs at (as `gspm run --particles` takes them: the shock
/// tube's total, a Toro test's per unit length, the TNT slab's total).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneCounts {
    /// The scene.
    pub scene: SceneName,
    /// Its counts, ascending.
    pub particles: Vec<i64>,
}

/// Parameters of the study.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    /// The scenes and their counts.
    pub scenes: Vec<SceneCounts>,
}

/// How a run ended, as its record keeps it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Ending {
    /// It reached its end time in this many steps.
    Finished(usize),
    /// It broke down: the health check's cause and the simulated time.
    Failed(String, f64),
    /// It panicked, with this message (a bug: the breakdown was not detected).
    Panicked(String),
}

impl Ending {
    fn of(result: &RunResult) -> Self {
        match result {
            Ok(record) => match &record.failure {
                None => Self::Finished(record.steps),
                Some(f) => Self::Failed(f.cause.name().into(), f.time),
            },
            Err(message) => Self::Panicked(message.clone()),
        }
    }

    /// A breakdown that the health checks did not classify: a panic, or the catch-all
    /// `non-finite` cause.
    fn unclassified(&self) -> bool {
        match self {
            Self::Finished(_) => false,
            Self::Failed(cause, _) => cause == FailureCause::NonFinite.name(),
            Self::Panicked(_) => true,
        }
    }
}

/// One run: a variant on a scene at one count.
#[derive(Debug, Clone)]
pub struct Row {
    /// The scene.
    pub scene: SceneName,
    /// The variant's registered name.
    pub variant: &'static str,
    /// The count as requested.
    pub requested: i64,
    /// The particles the run starts with.
    pub particles: usize,
    /// Its step rule (`dt = 0.005`, `cfl = 0.3 (dt <= ...)`).
    pub step: String,
    /// How it ended.
    pub ending: Ending,
}

/// What the study finds: every run's ending, and the counts the gates read.
#[derive(Debug, Clone)]
pub struct Results {
    /// Every run, by scene (in the parameters' order), variant (the registry's) and count.
    pub rows: Vec<Row>,
    /// Runs that finished.
    pub finished: usize,
    /// Runs that broke down with a classified cause.
    pub failed: usize,
    /// Runs that panicked or broke down `non-finite`.
    pub unclassified: usize,
}

const TOTAL: &str = "runs.total";
const FINISHED: &str = "runs.finished";
const FAILED: &str = "runs.failed";
const UNCLASSIFIED: &str = "runs.unclassified";

/// The request `gspm run SCENE --variant V --particles N` makes.
fn request(scene: SceneName, variant: &str, particles: i64) -> RunRequest {
    RunRequest {
        scene: Some(scene),
        variant: Some(
            variant
                .parse()
                .unwrap_or_else(|e| panic!("registry entry '{variant}' does not parse: {e}")),
        ),
        particles: Some(particles),
        ..RunRequest::default()
    }
}

/// The variants of the registry that `scene` runs.
fn variants(scene: SceneName) -> impl Iterator<Item = &'static str> {
    REGISTRY
        .iter()
        .filter(move |v| refuses(scene, &v.method()).is_none())
        .map(|v| v.name)
}

/// The planned run of `variant` on `scene` at `particles`: `gspm run`'s spec, its record
/// keeping only how it ended.
fn planned(scene: SceneName, variant: &str, particles: i64) -> Result<PlannedRun, StudyError> {
    let req = request(scene, variant, particles);
    let prepared = prepare(&req).map_err(|e| {
        StudyError::parameter(format!(
            "scenes: {} --variant {variant} --particles {particles}: {e}",
            scene.name()
        ))
    })?;
    let search = req.neighbors.unwrap_or_default();
    let run = match &prepared.case {
        Case::Riemann(tube, _, method) => PlannedRun::problem(&**tube, *method, &[], search),
        Case::Tnt(slab, _, method) => PlannedRun::problem(&**slab, *method, &[], search),
        Case::Function(..) => {
            return Err(StudyError::parameter(format!(
                "scenes: {} is static (no time steps); the discontinuous-function study \
                 estimates its schemes",
                scene.name()
            )));
        }
    };
    Ok(run.measured("ending".into(), |r| {
        serde_json::to_value(Ending::of(r)).expect("an ending serialises")
    }))
}

/// Every `(scene, variant, count)` of the parameters, in the report's order.
fn cases(p: &Params) -> impl Iterator<Item = (SceneName, &'static str, i64)> + '_ {
    p.scenes.iter().flat_map(|s| {
        variants(s.scene).flat_map(move |v| s.particles.iter().map(move |&n| (s.scene, v, n)))
    })
}

impl super::Study for VariantsAtDefaults {
    const KIND: &'static str = "variants-at-defaults";
    type Params = Params;

    fn validate(p: &Params) -> Result<(), StudyError> {
        if p.scenes.is_empty() {
            return Err(StudyError::parameter("scenes: at least one scene"));
        }
        for (scene, variant, n) in cases(p) {
            planned(scene, variant, n)?;
        }
        Ok(())
    }

    fn plan(p: &Params, _name: &str) -> Result<Vec<PlannedRun>, StudyError> {
        cases(p).map(|(s, v, n)| planned(s, v, n)).collect()
    }

    fn metrics(_: &Params, _name: &str) -> super::MetricNames {
        let mut m = super::MetricNames::new();
        m.extend([TOTAL, FINISHED, FAILED, UNCLASSIFIED].map(String::from));
        m
    }

    type Results = Results;

    fn evaluate(p: &Params, _name: &str, runs: &StudyRuns) -> Result<Results, StudyError> {
        let rows = cases(p)
            .map(|(scene, variant, requested)| {
                let run = planned(scene, variant, requested)?;
                Ok(Row {
                    scene,
                    variant,
                    requested,
                    particles: run.description.particles,
                    step: run.description.step.clone(),
                    ending: runs.measurement(&run)?,
                })
            })
            .collect::<Result<Vec<Row>, StudyError>>()?;
        let count = |f: fn(&Ending) -> bool| rows.iter().filter(|r| f(&r.ending)).count();
        Ok(Results {
            finished: count(|e| matches!(e, Ending::Finished(_))),
            failed: count(|e| matches!(e, Ending::Failed(..)) && !e.unclassified()),
            unclassified: count(Ending::unclassified),
            rows,
        })
    }

    fn render(p: &Params, _name: &str, results: &Results) -> StudyResult {
        let mut r = Report::starting_with(intro(results));
        for s in &p.scenes {
            scene_section(&mut r, s, results);
        }
        for (key, value) in [
            (TOTAL, results.rows.len()),
            (FINISHED, results.finished),
            (FAILED, results.failed),
            (UNCLASSIFIED, results.unclassified),
        ] {
            r.metric(key, value as f64);
        }
        r.golden(
            "runs",
            serde_json::json!({
                "total": results.rows.len(),
                "finished": results.finished,
                "failed": results.failed,
                "unclassified": results.unclassified,
            }),
        );
        r.golden("failed", serde_json::json!(failed_lines(results)));
        r.finish()
    }
}

/// Each run that did not finish, as `scene variant N=count: cause` (for the golden summary).
fn failed_lines(results: &Results) -> Vec<String> {
    results
        .rows
        .iter()
        .filter_map(|row| {
            let what = match &row.ending {
                Ending::Finished(_) => return None,
                Ending::Failed(cause, _) => cause.clone(),
                Ending::Panicked(_) => "panicked".into(),
            };
            Some(format!(
                "{} {} N={}: {what}",
                row.scene.name(),
                row.variant,
                row.particles
            ))
        })
        .collect()
}

fn intro(results: &Results) -> String {
    format!(
        "Every registered variant (`gspm variants`) that a scene can run, at the scene's \
         default settings and at each count below, run as `gspm run <problem> --variant V \
         --particles N` runs it: the scene's own step, or the Courant step the variant takes \
         by default. Of {} runs, {} reached their end time, {} broke down with a cause the \
         health checks name, and {} panicked or broke down `non-finite` (unclassified).\n\n\
         Reproduce a cell: `gspm run <problem> --variant V --particles N --out DIR` (N as the \
         column's request: the shock tube's and the TNT slab's total, a Toro test's per unit \
         length).\n\n",
        results.rows.len(),
        results.finished,
        results.failed,
        results.unclassified
    )
}

/// The table of one scene: a row per variant, a column per count.
fn scene_section(r: &mut Report, s: &SceneCounts, results: &Results) {
    let rows: Vec<&Row> = results
        .rows
        .iter()
        .filter(|row| row.scene == s.scene)
        .collect();
    r.push(&format!("## {}\n\n", s.scene.name()));
    let mut header = vec!["variant".to_string(), "step at the first count".to_string()];
    header.extend(s.particles.iter().map(|n| {
        let particles = rows
            .iter()
            .find(|row| row.requested == *n)
            .map_or(0, |row| row.particles);
        format!("--particles {n} (N = {particles})")
    }));
    let table: Vec<Vec<String>> = variants(s.scene)
        .map(|v| {
            let of_v: Vec<&&Row> = rows.iter().filter(|row| row.variant == v).collect();
            let mut cells = vec![
                format!("`{v}`"),
                of_v.first()
                    .map_or_else(String::new, |row| row.step.clone()),
            ];
            cells.extend(of_v.iter().map(|row| ending_text(&row.ending)));
            cells
        })
        .collect();
    r.table(&header, &table);
    r.push("\n");
}

fn ending_text(e: &Ending) -> String {
    match e {
        Ending::Finished(steps) => format!("finished ({steps} steps)"),
        Ending::Failed(cause, t) => format!("**failed**: {cause} at t = {}", short(*t)),
        Ending::Panicked(message) => format!("**panicked**: {message}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::verify::studies::Study;

    /// A panic and the catch-all cause are unclassified; a named cause and a finished run
    /// are not.
    #[test]
    fn only_panics_and_non_finite_are_unclassified() {
        assert!(Ending::Panicked("boom".into()).unclassified());
        assert!(Ending::Failed("non-finite".into(), 0.1).unclassified());
        assert!(!Ending::Failed("tangled-particles".into(), 0.1).unclassified());
        assert!(!Ending::Finished(40).unclassified());
    }

    /// A count the scene refuses and the static scene are load errors naming the value.
    #[test]
    fn a_bad_count_or_a_static_scene_is_refused_by_name() {
        let params = |scene: SceneName, n: i64| Params {
            scenes: vec![SceneCounts {
                scene,
                particles: vec![n],
            }],
        };
        let err = VariantsAtDefaults::validate(&params(SceneName::ShockTube, 401))
            .unwrap_err()
            .to_string();
        assert!(err.contains("--particles 401"), "{err}");
        let err = VariantsAtDefaults::validate(&params(SceneName::DiscontinuousFunction, 40))
            .unwrap_err()
            .to_string();
        assert!(err.contains("discontinuous-function is static"), "{err}");
        assert!(VariantsAtDefaults::validate(&Params::default()).is_err());
    }

    /// The planned run is `gspm run`'s: the adaptive-h variants take their default Courant
    /// step on the shock tube, the others the scene's step.
    #[test]
    fn the_runs_take_the_default_step_rules() {
        let step = |v: &str| {
            planned(SceneName::ShockTube, v, 400)
                .unwrap()
                .description
                .step
        };
        assert!(
            step("sph+grad-h").starts_with("cfl = 0.3"),
            "{}",
            step("sph+grad-h")
        );
        assert_eq!(step("sph"), "dt = 0.005");
    }
}
