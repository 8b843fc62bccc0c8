//! The TNT slab study (paper section 5.3, figures 12-18): SPH, CSPM and GSPM (the paper's form
//! and the conservative variant) against the exact detonation reference; the energy budget and
//! where the paper form loses energy; the particle-number study with peaks every microsecond;
//! L1 errors and their observed orders; the sensitivity to the burn model.

use super::{StudyError, StudyResult, StudyRuns};
use crate::integrator::run::RunRecord;
use crate::methods::MethodName;
use crate::particles::Particles;
use crate::pipeline::PlannedRun;
use crate::problems::tnt_slab::TntSlab;
use crate::problems::tnt_slab::measure::{DetonationMetrics, measure};
use crate::problems::tnt_slab::reference::DetonationReference;
use crate::report::{Report, round6};
use comparison::{against_sph_metrics, main_comparison_section};
use energy::energy_section;
use fluctuation::fluctuation_section;
use jobs::run_all;
pub use params::{Candidate, H_REFERENCE_PARTICLES, Params, variant_options};
use params::{check, label, scene_at};
use particle_number::particle_number_section;
use profiles::profiles_section;
use reading::reading;
use results::Results;
use sections::Sections;
use sensitivity::sensitivity_section;
use setting::Setting;
use setup::{methods_text, setup_section};

mod comparison;
mod corrected;
mod energy;
mod family;
mod flat_top_sweep;
mod fluctuation;
mod jobs;
mod like_for_like;
mod params;
mod particle_number;
mod profiles;
mod reading;
mod results;
mod sections;
mod sensitivity;
mod setting;
mod setup;
mod similarity;

/// The study of kind `tnt-slab`.
pub struct TntSlabStudy;

inventory::submit! { super::Kind::of::<TntSlabStudy>() }

impl super::Study for TntSlabStudy {
    const KIND: &'static str = "tnt-slab";
    type Params = Params;

    fn validate(p: &Params) -> Result<(), StudyError> {
        super::need_two("order_refinement", p.order_refinement.len())?;
        super::need_two("refinement", p.refinement.len())?;
        check(p)
    }

    fn plan(p: &Params, _name: &str) -> Result<Vec<PlannedRun>, StudyError> {
        let main_scene = scene_at(p, p.particles);
        Ok(jobs::plan(p, &main_scene, late_time(p)))
    }

    fn metrics(p: &Params, _name: &str) -> super::MetricNames {
        let mut m = super::MetricNames::new();
        m.extend(setup::SETUP_METRICS.map(String::from));
        let variants: Vec<String> = p.variants.iter().map(|v| v.to_string()).collect();
        comparison::comparison_metrics(&mut m, &variants);
        fluctuation::fluctuation_metrics(&mut m, p);
        energy::energy_metrics(&mut m, &variants);
        let families: Vec<(String, Vec<usize>)> = families(p)
            .iter()
            .map(|f| (f.key.clone(), f.ns.to_vec()))
            .collect();
        particle_number::particle_number_metrics(&mut m, &families);
        sensitivity::sensitivity_metrics(&mut m, &jobs::sensitivity_runs(p, late_time(p)));
        m
    }

    type Results = Results;

    fn evaluate(p: &Params, _name: &str, runs: &StudyRuns) -> Result<Results, StudyError> {
        evaluate(p, runs)
    }

    fn render(p: &Params, name: &str, results: &Results) -> StudyResult {
        render(p, name, results)
    }
}

/// The last snapshot time (the sensitivity runs' one snapshot).
fn late_time(p: &Params) -> f64 {
    *p.snapshots.last().expect("checked")
}

/// A finished run of the study: its job's names and scene, and the run's record.
struct Done {
    variant: String,
    family: String,
    scene: TntSlab,
    tag: &'static str,
    record: std::sync::Arc<RunRecord>,
}

impl Done {
    /// The snapshot the run took for the requested time `t`: the state at the first step
    /// boundary at or after `t` (at most one step later, when the summed steps fall short of
    /// `t` by round-off, as at N = 16 000). It is measured against the reference at `t`.
    fn snapshot(&self, t: f64) -> Option<&Particles> {
        self.record.snapshot_for(t).map(|(_, s)| s)
    }
}

/// A time in whole microseconds (to 6 digits), as the report writes it.
fn us(t: f64) -> String {
    format!("{}", round6(t * 1e6))
}

/// A family of the particle-number and order studies: a method, its particle counts and, for
/// a candidate, its scene settings.
struct Family<'a> {
    key: String,
    variant: &'a MethodName,
    ns: &'a [usize],
    candidate: Option<&'a Candidate>,
}

impl Family<'_> {
    fn label(&self) -> String {
        self.candidate
            .map_or_else(|| label(&self.key), |c| c.label())
    }

    fn scene(&self, p: &Params, n: usize) -> TntSlab {
        let s = scene_at(p, n);
        self.candidate.map_or(s.clone(), |c| c.apply(s))
    }
}

fn families(p: &Params) -> Vec<Family<'_>> {
    let mut out: Vec<Family> = p
        .refinement_variants
        .iter()
        .map(|v| (v, &p.refinement))
        .chain(p.order_variants.iter().map(|v| (v, &p.order_refinement)))
        .map(|(v, ns)| Family {
            key: v.to_string(),
            variant: v,
            ns,
            candidate: None,
        })
        .collect();
    out.extend(p.candidates.iter().map(|c| Family {
        key: c.name.clone(),
        variant: &c.variant,
        ns: c.ns(p),
        candidate: Some(c),
    }));
    out
}

/// What every section reads: the parameters, the exact reference, the setting computed from
/// them and the finished runs.
struct Study<'a> {
    p: &'a Params,
    reference: DetonationReference,
    set: Setting,
    done: Vec<Done>,
}

impl<'a> Study<'a> {
    /// The reference, then every run, read from the pipeline.
    fn new(p: &'a Params, runs: &StudyRuns) -> Result<Self, StudyError> {
        let main_scene = scene_at(p, p.particles);
        let reference = main_scene.reference()?;
        let set = Setting::new(p, main_scene, &reference);
        let done = run_all(p, &set.scene, set.late, runs)?;
        Ok(Self {
            p,
            reference,
            set,
            done,
        })
    }

    /// The main or refinement run of `v` at `n` particles.
    fn find(&self, v: &str, n: usize) -> Option<&Done> {
        self.done.iter().find(|d| {
            d.family == v && d.scene.particles == n && (d.tag == "main" || d.tag == "refinement")
        })
    }

    fn measure(&self, d: &Done, state: &Particles, t: f64) -> DetonationMetrics {
        measure(&d.scene, &self.reference, state, t)
    }
}

/// Evaluate the study from its runs: every section's results, then the reading's
/// judgements over them.
fn evaluate(p: &Params, runs: &StudyRuns) -> Result<Results, StudyError> {
    let s = Study::new(p, runs)?;
    let main = comparison::evaluate(&s);
    let energy = energy::evaluate(&s, &main);
    let sections = Sections {
        setup: setup::evaluate(&s),
        main,
        fluctuation: fluctuation::evaluate(&s),
        profiles: profiles::evaluate(&s),
        energy,
        particle_number: particle_number::evaluate(&s),
        sensitivity: sensitivity::evaluate(&s),
        set: s.set,
    };
    let reading = reading::evaluate(p, &sections);
    Ok(Results { sections, reading })
}

/// Write the results as the report's sections, in order.
fn render(p: &Params, name: &str, results: &Results) -> StudyResult {
    let s = &results.sections;
    let mut r = Report::new();
    setup_section(p, &s.set, &s.setup, &mut r);
    r.push(&methods_text(&s.setup));
    main_comparison_section(p, &s.set, &s.main, &mut r);
    against_sph_metrics(&s.main, &mut r);
    if let Some(f) = &s.fluctuation {
        fluctuation_section(p, f, &mut r);
    }
    profiles_section(p, name, &s.profiles, &mut r);
    energy_section(p, &s.set, name, &s.energy, &mut r);
    particle_number_section(p, &s.set, name, &s.particle_number, &mut r);
    sensitivity_section(p, &s.set, &s.sensitivity, &mut r);
    r.push(&reading(p, s, &results.reading));
    r.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::verify::catalog;

    #[test]
    fn quick_study_produces_every_checked_metric_and_passes_its_gates() {
        let file =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("verification/tnt-slab.toml");
        let study = catalog::load_file(&file).unwrap();
        let params: Params = toml::Value::Table(study.effective_parameters(true))
            .try_into()
            .unwrap();
        let result = super::super::alone::<TntSlabStudy>(&params, "tnt-slab").unwrap();
        for check in study.gates.iter().chain(&study.claims).filter(|c| c.quick) {
            assert!(
                result.metrics.contains_key(&check.metric),
                "quick run lacks {}",
                check.metric
            );
        }
        for gate in study.gates.iter().filter(|c| c.quick) {
            let v = result.metrics[&gate.metric];
            assert!(
                gate.passes(v),
                "{} = {v} ({})",
                gate.metric,
                gate.limit_text()
            );
        }
        assert!(result.charts.len() >= 10);
        assert!(result.markdown.contains("## Reading"));
        assert!(result.golden.get("reference").is_some());
    }
}
