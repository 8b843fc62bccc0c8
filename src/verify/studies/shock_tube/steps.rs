//! The step sweep: each variant at steps of given Courant numbers, whether it stays clean,
//! and its section.

use super::params::Params;
use crate::evaluation::classification;
use crate::neighbors::SearchMethod;
use crate::pipeline::PlannedRun;
use crate::problems::riemann_tube::RiemannScene;
use crate::problems::riemann_tube::cfl::{dt_at_cfl, fastest_signal};
use crate::report::Report;
use crate::riemann::exact::RiemannSolution;
use crate::verify::studies::{MetricNames, StudyError, StudyRuns};
use std::collections::BTreeMap;

/// The metrics of variant `v` in the sweep: the settings it survived, and those it broke
/// at that the first variant survived.
fn step_keys(v: &str) -> [String; 2] {
    [
        format!("{v}.steps.survived"),
        format!("{v}.steps.broke_where_first_survived"),
    ]
}

/// The metric of the number of settings of the sweep.
const SETTINGS: &str = "steps.settings";

/// The metrics of the sweep (none with fewer than two variants, when it does not run).
pub(super) fn step_metrics(m: &mut MetricNames, p: &Params) {
    if p.step_variants.len() >= 2 {
        for v in &p.step_variants {
            m.extend(step_keys(&v.to_string()));
        }
        m.add(SETTINGS);
    }
}

/// One setting of the step sweep.
#[derive(Debug, Clone)]
pub(super) struct StepSetting {
    /// How the report names it.
    pub(super) label: String,
    pub(super) scene: RiemannScene,
}

/// The settings: the paper's step, each Courant number, each fixed step, each adaptive step,
/// each Toro test.
pub(super) fn step_settings(
    p: &Params,
    scene: &RiemannScene,
    sol: &RiemannSolution,
) -> Vec<StepSetting> {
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

/// The runs of the sweep: each variant at each setting, with its `(variant, setting)`.
pub(super) fn step_jobs(p: &Params, settings: &[StepSetting]) -> Vec<(PlannedRun, (usize, usize))> {
    (0..p.step_variants.len())
        .flat_map(|v| (0..settings.len()).map(move |s| (v, s)))
        .map(|(v, s)| {
            let run = PlannedRun::problem(
                &settings[s].scene,
                p.step_variants[v],
                &[],
                SearchMethod::Sorted,
            );
            (run, (v, s))
        })
        .collect()
}

/// Whether each variant survives each setting (`survived[v][s]`).
fn step_runs(
    p: &Params,
    settings: &[StepSetting],
    runs: &StudyRuns,
) -> Result<Vec<Vec<bool>>, StudyError> {
    let ok: Vec<bool> = step_jobs(p, settings)
        .iter()
        .map(|(run, _)| runs.record(run).map(|r| classification::survived(&r)))
        .collect::<Result<_, _>>()?;
    Ok(ok
        .chunks(settings.len().max(1))
        .map(<[bool]>::to_vec)
        .collect())
}

/// The step sweep: which variant survives which step, and at which settings each broke down
/// (`None` with fewer than two variants, when it does not run).
pub(super) fn step_sweep(
    p: &Params,
    scene: &RiemannScene,
    sol: &RiemannSolution,
    runs: &StudyRuns,
) -> Result<Option<StepSweep>, StudyError> {
    if p.step_variants.len() < 2 {
        return Ok(None);
    }
    let settings = step_settings(p, scene, sol);
    let survived = step_runs(p, &settings, runs)?;
    let labels: Vec<String> = settings.into_iter().map(|s| s.label).collect();
    let names = p.step_variants.iter().map(|v| v.to_string()).collect();
    Ok(Some(StepSweep::new(labels, names, survived)))
}

/// The step sweep's section, metrics (`v.steps.survived`, `v.steps.broke_where_first_survived`,
/// `steps.settings`) and golden values.
pub(super) fn step_section(r: &mut Report, scene: &RiemannScene, sweep: &StepSweep) {
    let names = &sweep.names;
    for (v, steps) in names.iter().zip(&sweep.variants) {
        let [survived_key, broke_key] = step_keys(v);
        r.metric(survived_key, steps.survived as f64);
        r.metric(broke_key, steps.broke_where_first_survived.len() as f64);
    }
    r.metric(SETTINGS, sweep.labels.len() as f64);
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
    let rows: Vec<Vec<String>> = sweep
        .labels
        .iter()
        .enumerate()
        .map(|(i, label)| {
            let mut row = vec![label.clone()];
            row.extend(
                sweep
                    .survived
                    .iter()
                    .map(|v| if v[i] { "ok" } else { "broke" }.to_string()),
            );
            row
        })
        .collect();
    r.table(&header, &rows);
    r.push("\n");
    r.golden(
        "steps",
        serde_json::json!(
            names
                .iter()
                .zip(&sweep.survived)
                .map(|(n, v)| (n.clone(), v.clone()))
                .collect::<BTreeMap<_, _>>()
        ),
    );
}

/// What the step sweep found.
pub(super) struct StepSweep {
    /// The settings' labels.
    pub(super) labels: Vec<String>,
    /// The variants' names, the plain form first.
    pub(super) names: Vec<String>,
    /// `survived[v][s]`.
    pub(super) survived: Vec<Vec<bool>>,
    /// Per variant, what it survived and where it broke down.
    pub(super) variants: Vec<VariantSteps>,
}

/// One variant over the step sweep.
pub(super) struct VariantSteps {
    /// How many settings it survived.
    pub(super) survived: usize,
    /// The settings at which it broke down.
    pub(super) broke: Vec<String>,
    /// Those of them the first variant survived.
    pub(super) broke_where_first_survived: Vec<String>,
}

/// Whether a claim about a variant holds over the step sweep ([`StepSweep::caveat`]).
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Caveat {
    /// No step sweep ran the variant.
    NotSwept,
    /// It survives every setting the first variant (named) survives; it broke at `broke`.
    Holds { first: String, broke: Vec<String> },
    /// It broke at `settings`, each of which the first variant (named) survives.
    BreaksWhereFirstSurvives {
        first: String,
        settings: Vec<String>,
    },
}

impl StepSweep {
    /// The sweep of the settings `labels` and the variants `names` (the plain form first)
    /// from `survived[v][s]`.
    pub(super) fn new(labels: Vec<String>, names: Vec<String>, survived: Vec<Vec<bool>>) -> Self {
        let pick = |f: &dyn Fn(usize) -> bool| -> Vec<String> {
            (0..labels.len())
                .filter(|&s| f(s))
                .map(|s| labels[s].clone())
                .collect()
        };
        let variants = survived
            .iter()
            .map(|row| VariantSteps {
                survived: row.iter().filter(|&&ok| ok).count(),
                broke: pick(&|s| !row[s]),
                broke_where_first_survived: pick(&|s| !row[s] && survived[0][s]),
            })
            .collect();
        StepSweep {
            labels,
            names,
            survived,
            variants,
        }
    }

    /// Whether `v` survives every setting the plain form survives.
    pub(super) fn caveat(sweep: Option<&StepSweep>, v: &str) -> Caveat {
        let Some((sweep, i)) = sweep.and_then(|s| Some((s, s.names.iter().position(|n| n == v)?)))
        else {
            return Caveat::NotSwept;
        };
        let first = sweep.names[0].clone();
        let steps = &sweep.variants[i];
        if steps.broke_where_first_survived.is_empty() {
            Caveat::Holds {
                first,
                broke: steps.broke.clone(),
            }
        } else {
            Caveat::BreaksWhereFirstSurvives {
                first,
                settings: steps.broke_where_first_survived.clone(),
            }
        }
    }
}
