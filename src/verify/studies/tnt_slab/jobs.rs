//! The study's runs: the main comparison, the particle-number and order families, the
//! sensitivity runs, declared to the pipeline and read back from it.

use super::params::{Params, scene_at, variant_options};
use super::{Done, families};
use crate::material::BurnSoundSpeed;
use crate::neighbors::SearchMethod;
use crate::pipeline::PlannedRun;
use crate::problems::tnt_slab::TntSlab;
use crate::verify::studies::{StudyError, StudyRuns};

/// One run of the study.
struct Job {
    variant: String,
    family: String,
    scene: TntSlab,
    snapshots: Vec<f64>,
    tag: &'static str,
}

pub(super) fn sorted_times(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    v.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * b.abs());
    v
}

/// The main comparison at every snapshot time and the particle-number and order families at
/// the peak times.
fn main_and_refinement_jobs(p: &Params, main_scene: &TntSlab) -> Vec<Job> {
    let all_times = sorted_times(
        p.snapshots
            .iter()
            .chain(&p.peak_times)
            .chain(&p.fluctuation_times)
            .copied()
            .collect(),
    );
    let mut jobs: Vec<Job> = p
        .variants
        .iter()
        .map(|v| Job {
            variant: v.to_string(),
            family: v.to_string(),
            scene: main_scene.clone(),
            snapshots: all_times.clone(),
            tag: "main",
        })
        .collect();
    for f in families(p) {
        for &n in f.ns {
            if n == p.particles && f.candidate.is_none() && p.variants.contains(f.variant) {
                continue;
            }
            jobs.push(Job {
                variant: f.variant.to_string(),
                family: f.key.clone(),
                scene: f.scene(p, n),
                snapshots: sorted_times(p.peak_times.clone()),
                tag: "refinement",
            });
        }
    }
    jobs
}

/// Whether the study has a main or refinement run of family `family` at `n` particles (what
/// [`super::Study::find`] finds once the runs are read).
pub(super) fn has_run(p: &Params, family: &str, n: usize) -> bool {
    main_and_refinement_jobs(p, &scene_at(p, p.particles))
        .iter()
        .any(|j| j.family == family && j.scene.particles == n)
}

/// The variant and scene of every sensitivity run.
pub(super) fn sensitivity_runs(p: &Params, late: f64) -> Vec<(String, TntSlab)> {
    sensitivity_jobs(p, late)
        .into_iter()
        .map(|j| (j.variant, j.scene))
        .collect()
}

/// The burn-model sensitivity runs: the base scene, the other burn widths, the products'
/// sound speed and the other smoothing lengths, for SPH and both GSPM forms.
fn sensitivity_jobs(p: &Params, late: f64) -> Vec<Job> {
    let mut jobs = Vec::new();
    if p.sensitivity_particles == 0 {
        return jobs;
    }
    for v in ["sph", "gspm", "gspm-conservative"] {
        let base = scene_at(p, p.sensitivity_particles);
        let mut variants_of_scene = vec![base.clone()];
        for &k in &p.sensitivity_burn_cells {
            let mut s = base.clone();
            s.burn_width = k * s.dx();
            variants_of_scene.push(s);
        }
        let mut s = base.clone();
        s.burn_sound_speed = BurnSoundSpeed::Products;
        variants_of_scene.push(s);
        for &r in &p.sensitivity_h_ratios {
            let mut s = base.clone();
            s.h0 = r * s.dx();
            variants_of_scene.push(s);
        }
        for s in variants_of_scene {
            jobs.push(Job {
                variant: v.into(),
                family: v.into(),
                scene: s,
                snapshots: vec![late],
                tag: "sensitivity",
            });
        }
    }
    jobs
}

/// The run of `job`: `gspm run`'s run of its scene and variant, with its snapshots.
fn planned(job: &Job) -> PlannedRun {
    let options = variant_options(&job.variant).expect("checked");
    PlannedRun::problem(&job.scene, options, &job.snapshots, SearchMethod::Sorted)
}

/// Every job of the study: the main comparison, the families and the sensitivity runs, the
/// biggest first (the order the sections find them in).
fn all_jobs(p: &Params, main_scene: &TntSlab, late: f64) -> Vec<Job> {
    let mut jobs = main_and_refinement_jobs(p, main_scene);
    jobs.extend(sensitivity_jobs(p, late));
    jobs.sort_by_key(|j| std::cmp::Reverse(j.scene.particles * j.scene.particles));
    jobs
}

/// The runs the study reads.
pub(super) fn plan(p: &Params, main_scene: &TntSlab, late: f64) -> Vec<PlannedRun> {
    all_jobs(p, main_scene, late).iter().map(planned).collect()
}

/// Every run of the study, read from the pipeline.
pub(super) fn run_all(
    p: &Params,
    main_scene: &TntSlab,
    late: f64,
    runs: &StudyRuns,
) -> Result<Vec<Done>, StudyError> {
    all_jobs(p, main_scene, late)
        .into_iter()
        .map(|j| {
            let record = runs.record(&planned(&j))?;
            Ok(Done {
                variant: j.variant,
                family: j.family,
                scene: j.scene,
                tag: j.tag,
                record,
            })
        })
        .collect()
}
