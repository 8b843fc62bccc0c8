//! The TNT slab study (paper section 5.3, figures 12-18): SPH, CSPM and GSPM (the paper's form
//! and the conservative variant) against the exact detonation reference; the energy budget and
//! where the paper form loses energy; the particle-number study with peaks every microsecond;
//! L1 errors and their observed orders; the sensitivity to the burn model.

use super::over_settings::OverSettings;
use super::tnt_properties::{self, PerN, Targets};
use super::{StudyError, StudyResult};
use crate::integrator::run::RunRecord;
use crate::kernel::lattice_sum;
use crate::material::{BurnModel, BurnModelName, BurnSoundSpeed};
use crate::methods::registry::{self, names};
use crate::methods::{Method, MethodName, UnknownMethod, parse_method};
use crate::neighbors::SearchMethod;
use crate::particles::Particles;
use crate::problems::Problem;
use crate::problems::tnt_slab::measure::{
    DetonationMetrics, END_BAND_H0, EnergyBudget, EnergySources, FLAT_TOP_LEVEL, PLATEAU_FRACTION,
    energy_sources, exact_flat_top_width, exact_kinetic_energy, measure, weak_detonation,
};
use crate::problems::tnt_slab::reference::{
    CjState, DetonationReference, ESTIMATE_GAMMA, PAPER_P_CJ_GPA, PAPER_RHO_CJ, gamma3_cj_density,
    gamma3_cj_pressure,
};
use crate::problems::tnt_slab::{
    BURN_RAMP, FRONT_BAND_H0, PAPER_DT, PAPER_E0_PER_VOLUME_GJ, PAPER_PARTICLES, TntSlab,
    WILKINS_BURN_CELLS,
};
use crate::report::plot::{Chart, Series, SeriesStyle};
use crate::report::{OrderCells, Report, fixed, joined, round6, sci};
use rayon::prelude::*;
use serde::Deserialize;
use std::collections::BTreeMap;

#[path = "tnt_corrected.rs"]
mod corrected;

/// The study of kind `tnt-slab`.
pub struct TntSlabStudy;

impl super::Study for TntSlabStudy {
    const KIND: &'static str = "tnt-slab";
    type Params = Params;

    fn validate(p: &Params) -> Result<(), StudyError> {
        super::need_two("order_refinement", p.order_refinement.len())?;
        super::need_two("refinement", p.refinement.len())?;
        check(p)
    }

    fn run(p: &Params, name: &str, _runs: &super::StudyRuns) -> Result<StudyResult, StudyError> {
        run(p, name)
    }
}

/// Parameters of the study.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    /// Particles of the main comparison (the paper's 1000).
    pub particles: usize,
    /// End time (s).
    pub t_end: f64,
    /// Profile snapshot times (s), figures 12-13; the last one is the "late" time of the
    /// metrics.
    pub snapshots: Vec<f64>,
    /// Variants of the main comparison: `sph`, `cspm`, `gspm`, `gspm-conservative`.
    pub variants: Vec<MethodName>,
    /// Particle counts of the particle-number study.
    pub refinement: Vec<usize>,
    /// Variants of the particle-number study (figures 15-18 are drawn for the first).
    pub refinement_variants: Vec<MethodName>,
    /// Particle counts of the order study of the other variants.
    pub order_refinement: Vec<usize>,
    /// Variants whose L1 orders are measured on `order_refinement` (besides
    /// `refinement_variants` on `refinement`).
    pub order_variants: Vec<MethodName>,
    /// Times of the peak histories (s), figures 15-18.
    pub peak_times: Vec<f64>,
    /// Particles of the burn-model sensitivity runs (0: none).
    pub sensitivity_particles: usize,
    /// Burn ramp widths (in dx) of the sensitivity runs.
    pub sensitivity_burn_cells: Vec<f64>,
    /// `h0 / dx` of the sensitivity runs.
    pub sensitivity_h_ratios: Vec<f64>,
    /// Times (s) at which the main comparison's fluctuations are compared (empty: the
    /// snapshot times): the fluctuation claims hold over these, not at one snapshot.
    pub fluctuation_times: Vec<f64>,
    /// Candidate schemes for the four properties: a method with one scene setting (h0/dx, burn)
    /// at every N, run on `candidate_refinement`.
    pub candidates: Vec<Candidate>,
    /// Particle counts of the candidates.
    pub candidate_refinement: Vec<usize>,
    /// The thresholds of the four properties.
    pub targets: Targets,
}

/// A candidate scheme: a method and the scene settings it runs with, the same at every N.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Candidate {
    /// Its key in metrics and tables (no dots).
    pub name: String,
    /// The method.
    pub variant: MethodName,
    /// `h0 / dx` at N = [`H_REFERENCE_PARTICLES`] (default: the scene's).
    #[serde(default)]
    pub h_ratio: Option<f64>,
    /// `h0/dx` grows as `(N / H_REFERENCE_PARTICLES)^h_exponent` (0: fixed `h0/dx`).
    #[serde(default)]
    pub h_exponent: f64,
    /// The burn model (the beta burn completes at this JWL set's C-J volume).
    #[serde(default)]
    pub burn_model: BurnModelName,
    /// Burn ramp width in dx (default: the scene's).
    #[serde(default)]
    pub burn_cells: Option<f64>,
    /// Its particle counts (default: the study's `candidate_refinement`).
    #[serde(default)]
    pub refinement: Option<Vec<usize>>,
}

/// The particle count at which a candidate's `h_ratio` applies as given.
pub const H_REFERENCE_PARTICLES: f64 = 1000.0;

impl Candidate {
    /// Its particle counts.
    fn ns<'a>(&'a self, p: &'a Params) -> &'a [usize] {
        self.refinement
            .as_deref()
            .unwrap_or(&p.candidate_refinement)
    }

    /// `h0 / dx` at `n` particles.
    fn h_ratio_at(&self, base: f64, n: usize) -> f64 {
        self.h_ratio.unwrap_or(base) * (n as f64 / H_REFERENCE_PARTICLES).powf(self.h_exponent)
    }

    /// `scene` with this candidate's settings.
    fn apply(&self, mut scene: TntSlab) -> TntSlab {
        let dx = scene.dx();
        scene.h0 = self.h_ratio_at(scene.h0 / dx, scene.particles) * dx;
        if let Some(k) = self.burn_cells {
            scene.burn_width = k * dx;
        }
        if self.burn_model == BurnModelName::Beta {
            scene.burn_model = BurnModel::Beta(scene.beta_at_cj().expect("validated"));
        }
        scene
    }

    /// The label of tables and charts.
    fn label(&self) -> String {
        let h = match (self.h_ratio, self.h_exponent) {
            (None, 0.0) => String::new(),
            (Some(r), 0.0) => format!(", h0 = {} dx", round6(r)),
            (r, e) => format!(
                ", h0/dx = {} (N/{H_REFERENCE_PARTICLES})^{}",
                round6(r.unwrap_or(1.5)),
                round6(e)
            ),
        };
        let w = self
            .burn_cells
            .map(|k| format!(", w = {} dx", round6(k)))
            .unwrap_or_default();
        let burn = match self.burn_model {
            BurnModelName::Programmed => "",
            BurnModelName::Beta => ", beta burn",
        };
        format!("{}{h}{w}{burn}", label(&self.variant.to_string()))
    }
}

impl Default for Params {
    fn default() -> Self {
        Self {
            particles: 1000,
            t_end: 14.4e-6,
            snapshots: vec![4e-6, 12e-6],
            variants: names(&["sph", "cspm", "gspm", "gspm-conservative"]),
            refinement: vec![250, 500, 1000, 2000, 4000],
            refinement_variants: names(&["gspm"]),
            order_refinement: vec![250, 500, 1000, 2000],
            order_variants: names(&["gspm-conservative", "sph", "cspm"]),
            peak_times: (1..=14).map(|k| k as f64 * 1e-6).collect(),
            sensitivity_particles: 500,
            sensitivity_burn_cells: vec![0.75, 3.0],
            sensitivity_h_ratios: vec![2.0, 3.0],
            fluctuation_times: vec![],
            candidates: vec![],
            candidate_refinement: vec![250, 500, 1000, 2000],
            targets: Targets::default(),
        }
    }
}

/// The method of a name as the slab runs it (`h` evolved by eq. 28; see [`Problem::method`]).
pub fn variant_options(name: &str) -> Result<Method, UnknownMethod> {
    let method = parse_method(name)?;
    Ok(TntSlab::default().method(method))
}

/// The chart label of a method name (the registry's).
fn label(variant: &str) -> String {
    variant_options(variant).map_or_else(|_| variant.to_uppercase(), |m| registry::label(&m))
}

/// One run of the study.
struct Job {
    variant: String,
    family: String,
    scene: TntSlab,
    snapshots: Vec<f64>,
    tag: &'static str,
}

struct Done {
    variant: String,
    family: String,
    scene: TntSlab,
    tag: &'static str,
    record: RunRecord,
}

impl Done {
    /// The snapshot the run took for the requested time `t`: the state at the first step
    /// boundary at or after `t` (at most one step later, when the summed steps fall short of
    /// `t` by round-off, as at N = 16 000). It is measured against the reference at `t`.
    fn snapshot(&self, t: f64) -> Option<&Particles> {
        self.record.snapshot_for(t).map(|(_, s)| s)
    }
}

fn sorted_times(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    v.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * b.abs());
    v
}

fn check(p: &Params) -> Result<(), StudyError> {
    if p.snapshots.is_empty() {
        return Err(StudyError::parameter("snapshots: at least one time"));
    }
    for &t in p
        .snapshots
        .iter()
        .chain(&p.peak_times)
        .chain(&p.fluctuation_times)
    {
        if !(t > 0.0 && t <= p.t_end) {
            return Err(StudyError::parameter(format!(
                "snapshot/peak time {t} is not positive and at most t_end = {}",
                p.t_end
            )));
        }
    }
    for &n in p
        .refinement
        .iter()
        .chain(&p.order_refinement)
        .chain([&p.particles])
    {
        let mut s = TntSlab::with_particles(n);
        s.t_end = p.t_end;
        s.validate()
            .map_err(|e| StudyError::parameter(format!("particles = {n}: {e}")))?;
    }
    check_candidates(p)
}

/// Each candidate's name is a metric key of its own, and its scene is valid at every N.
fn check_candidates(p: &Params) -> Result<(), StudyError> {
    for (k, c) in p.candidates.iter().enumerate() {
        let taken = p
            .variants
            .iter()
            .chain(&p.refinement_variants)
            .chain(&p.order_variants);
        if c.name.is_empty()
            || c.name.contains('.')
            || p.candidates[..k].iter().any(|o| o.name == c.name)
            || taken.map(|v| v.to_string()).any(|v| v == c.name)
        {
            return Err(StudyError::parameter(format!(
                "candidate name '{}': non-empty, without dots, and unlike every other candidate and variant",
                c.name
            )));
        }
        for &n in c.ns(p) {
            let base = scene_at(p, n);
            base.validate()
                .and_then(|_| c.apply(base).validate())
                .map_err(|e| {
                    StudyError::parameter(format!("candidate {} at N = {n}: {e}", c.name))
                })?;
        }
    }
    Ok(())
}

fn exact_profile(
    reference: &DetonationReference,
    t: f64,
    pick: impl Fn(&crate::problems::tnt_slab::reference::DetonationSample) -> f64,
) -> (Vec<f64>, Vec<f64>) {
    let x: Vec<f64> = (0..=2000).map(|k| 0.1 * k as f64 / 2000.0).collect();
    let y = x.iter().map(|&x| pick(&reference.sample(x, t))).collect();
    (x, y)
}

/// The spacing of the peak times (from 0 when there is one).
fn peak_spacing(p: &Params) -> f64 {
    match p.peak_times[..] {
        [a, b, ..] => b - a,
        [a] => a,
        [] => p.t_end,
    }
}

fn us(t: f64) -> String {
    format!("{}", round6(t * 1e6))
}

fn scene_at(p: &Params, n: usize) -> TntSlab {
    let mut s = TntSlab::with_particles(n);
    s.t_end = p.t_end;
    s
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

/// What every section reads: the parameters, the exact reference and the finished runs.
struct Study<'a> {
    p: &'a Params,
    name: &'a str,
    main_scene: TntSlab,
    reference: DetonationReference,
    cj: CjState,
    /// The gamma = 3 estimate of the C-J pressure.
    g3p: f64,
    weak: Option<(f64, f64, f64)>,
    /// The last snapshot time.
    late: f64,
    flat_exact: f64,
    done: Vec<Done>,
}

impl<'a> Study<'a> {
    /// The reference, then every run, in parallel.
    fn new(p: &'a Params, name: &'a str) -> Result<Self, StudyError> {
        let main_scene = scene_at(p, p.particles);
        let reference = main_scene.reference()?;
        let cj = reference.cj();
        let g3p = gamma3_cj_pressure(main_scene.jwl.rho0, main_scene.detonation_speed);
        let weak = weak_detonation(
            &main_scene.jwl,
            main_scene.e0,
            main_scene.detonation_speed,
            main_scene.jwl.rho0 / cj.rho,
        );
        let late = *p.snapshots.last().expect("checked");
        let flat_exact = exact_flat_top_width(&reference, late);
        let mut jobs = main_and_refinement_jobs(p, &main_scene);
        jobs.extend(sensitivity_jobs(p, late));
        Ok(Self {
            p,
            name,
            main_scene,
            reference,
            cj,
            g3p,
            weak,
            late,
            flat_exact,
            done: run_jobs(jobs),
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

    fn weak_p_gpa(&self) -> String {
        self.weak
            .map(|w| fixed(w.0 / 1e9, 3))
            .unwrap_or("n/a".into())
    }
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

fn run_jobs(mut jobs: Vec<Job>) -> Vec<Done> {
    // biggest first, for load balance
    jobs.sort_by_key(|j| std::cmp::Reverse(j.scene.particles * j.scene.particles));
    jobs.into_par_iter()
        .map(|j| {
            let options = variant_options(&j.variant).expect("checked");
            let record = j.scene.run(options, &j.snapshots, SearchMethod::Sorted);
            Done {
                variant: j.variant,
                family: j.family,
                scene: j.scene,
                tag: j.tag,
                record,
            }
        })
        .collect()
}

/// Run the study.
pub fn run(p: &Params, name: &str) -> Result<StudyResult, StudyError> {
    let s = Study::new(p, name)?;
    let mut r = Report::new();
    setup_section(&s, &mut r);
    r.push(&methods_text(&s));
    let budgets = main_comparison_section(&s, &mut r);
    against_sph(&mut r);
    fluctuation_section(&s, &mut r);
    profiles_section(&s, &mut r);
    energy_section(&s, &mut r, &budgets);
    particle_number_section(&s, &mut r);
    sensitivity_section(&s, &mut r);
    let reading = reading(&s, &r.metrics);
    r.push(&reading);
    Ok(r.finish())
}

// ---- setup ----

fn setup_section(s: &Study, r: &mut Report) {
    let (p, scene) = (s.p, &s.main_scene);
    let (a, b) = scene.domain;
    r.push(&format!(
        "A {} m TNT slab on [{a}, {b}] m detonated at x = {} (the paper's section 5.3). {} particles at the centres \
         of equal cells (dx = {} m), at rest, rho0 = {} kg/m^3, e = e0 = {:.4e} J/kg everywhere initially (the chemical \
         energy is in e from the start, so internal + kinetic energy must stay constant); LLNL JWL set A = {:.4e} Pa, \
         B = {:.4e} Pa, R1 = {}, R2 = {}, omega = {} (eq. 27 with e per unit mass); free ends.\n\n",
        round6(b - a),
        scene.detonation_point,
        p.particles,
        scene.dx(),
        scene.jwl.rho0,
        scene.e0,
        scene.jwl.a,
        scene.jwl.b,
        scene.jwl.r1,
        scene.jwl.r2,
        scene.jwl.omega
    ));
    r.push(&modelling_choices(s));
    r.push(&reference_text(s));
    r.push(&measurements(scene));
    r.push(&format!(
        "Reproduce one run: `gspm run tnt-slab --scheme S [--gspm-form conservative] --particles N --snapshots {} --out DIR` \
         (its summary.json holds the same errors, energy block and metrics).\n\n",
        p.snapshots
            .iter()
            .map(|t| format!("{t:e}"))
            .collect::<Vec<_>>()
            .join(",")
    ));
    let (cj, (_, p_p, _, _)) = (s.cj, s.reference.plateau());
    r.metric("reference.p_cj_gpa", cj.p / 1e9);
    r.metric("reference.rho_cj", cj.rho);
    r.metric("reference.d_cj", cj.d);
    r.metric("reference.flat_top_mm", s.flat_exact * 1e3);
    r.metric("reference.plateau_stiffness", plateau_stiffness(s));
    let bias = lattice_sum(scene.h0 / scene.dx()) - 1.0;
    r.metric("kernel.sum_dx_w_minus_one", bias);
    r.metric("sph.expected_plateau_p_bias", bias * plateau_stiffness(s));
    r.golden(
        "reference",
        serde_json::json!({"p_cj": round6(cj.p), "rho_cj": round6(cj.rho), "d_cj": round6(cj.d), "p_plateau": round6(p_p),
            "weak_p": s.weak.map(|w| round6(w.0))}),
    );
}

/// The modelling choices, from the main scene's settings.
fn modelling_choices(s: &Study) -> String {
    let scene = &s.main_scene;
    let dx = scene.dx();
    let cj = s.cj;
    // the Courant number at the C-J state: u + c = D_cj there, h compressed by eq. (28)
    let h_cj = scene.h0 * scene.jwl.rho0 / cj.rho;
    format!(
        "**Modelling choices** (the paper is silent on them; `src/problems/tnt_slab/mod.rs`, `src/material.rs`):\n\n\
     - *Programmed burn*: fronts leave x_d = {x_d} initially, at D = {} m/s. Particle i burns with the linear ramp \
     {BURN_RAMP} of its **initial** position X_i (a Lagrangian label: the \
     explosive ahead of the front is at rest, so nothing depends on how a scheme moves unburnt particles); \
     p_i = F_i p_JWL(rho_i, e_i). The ramp is centred on the particle (half burnt when the front passes its \
     centre) and w = {} dx, the {WILKINS_BURN_CELLS} cells of Wilkins' lighting-time burn as hydrocodes use it; the front takes \
     w/D to cross a particle. The two particles next to x = {x_d} start with F = {}: that is the initiation.\n\
     - *Sound speed* of a partly burnt particle: the adiabatic one of F p_JWL at frozen F, \
     c^2 = F((dp/drho)_e + F p (dp/de)_rho / rho^2). It vanishes with F, so the unreacted explosive is \
     pressureless with zero impedance, as in the reference (p0 = {}): neither SPH's viscosity nor GSPM's interface \
     solver (eqs 15-17) can load it before the front arrives. The alternative (the products' sound speed for every \
     particle) is in the sensitivity table.\n\
     - *Smoothing length*: h0 = {} dx, evolved by eq. (28) for every scheme.\n\
     - *Time step*: dt = {PAPER_DT:e} s at N = {PAPER_PARTICLES} (the paper's) and dt = {PAPER_DT:e} ({PAPER_PARTICLES}/N) s in general, so dt/dx and the \
     Courant number (c + |v|) dt / h (about {:.2} at the C-J state) are the same at every N.\n\
     - *Schemes*: SPH as in Liu & Liu (summation density, Monaghan viscosity {}); CSPM eqs 11-13 \
     (continuity density, no viscosity); GSPM (paper) eqs 18-23; GSPM (conservative) the pairwise antisymmetric \
     exchange through p*, v* of `src/methods/gspm.rs`. All-pairs and sorted neighbour searches give identical \
     pairs; the sorted one is used.\n\n",
        scene.detonation_speed,
        round6(scene.burn_width / dx),
        super::prose::fraction(0.5 - dx / (2.0 * scene.burn_width)),
        s.reference.sample(0.0, 0.0).p,
        round6(scene.h0 / dx),
        cj.d * scene.dt / h_cj,
        super::prose::viscosity_coefficients(),
        x_d = scene.detonation_point,
    )
}

/// What is measured and where, from the scene's bands.
fn measurements(scene: &TntSlab) -> String {
    let arrival = scene.arrival_at_ends();
    format!(
        "**Measurements** (`src/problems/tnt_slab/measure.rs`): L1 (volume weighted) and L∞ of p, rho, v *behind the \
     front* (|x| <= D t - {FRONT_BAND_H0} h0, two kernel supports behind each front, and clear of the free ends; nothing reaches \
     the ends before the fronts do, at {:.2} us) and over the *whole slab* (front included); peaks max p, max |v|, \
     max rho, max e over all particles; the front position where p falls through p_cj/2 searching from the ends, \
     minus D t (positive: ahead); the plateau, volume-weighted means over |x| <= {PLATEAU_FRACTION} c t; the *fluctuation* of q: \
     on each side, from x = {} out to the particle of highest pressure the exact profile rises monotonically, so \
     (TV(q) - |q_last - q_first|) / (q_cj - q_plateau) is the spurious variation (nothing for a monotone profile), \
     averaged over the two sides.\n\n",
        arrival.0.min(arrival.1) * 1e6,
        scene.detonation_point,
    )
}

fn reference_text(s: &Study) -> String {
    let (cj, scene) = (s.cj, &s.main_scene);
    let (rho_p, p_p, c_p, _) = s.reference.plateau();
    format!(
        "**Reference** (`src/problems/tnt_slab/reference.rs`): the C-J state of this JWL set on its Hugoniot, p_cj = {:.4} GPa, \
         rho_cj = {:.1} kg/m^3, u_cj = {:.1} m/s, e_cj = {:.4e} J/kg, D_cj = {:.1} m/s; the Taylor wave along the \
         isentrope through it down to the plateau at rest, p = {:.4} GPa, rho = {:.1} kg/m^3, filling |x| < c t with \
         c = {:.1} m/s. The paper's {PAPER_P_CJ_GPA} GPa and {PAPER_RHO_CJ} kg/m^3 are the gamma = {ESTIMATE_GAMMA} estimates rho0 D^2/{g1} = {:.4} GPa and \
         {g1} rho0/{ESTIMATE_GAMMA} = {:.1} kg/m^3. The fronts are placed at D t; since D = {} m/s is {:.1} m/s above D_cj, the \
         reference puts a C-J sliver between the Taylor wave's head and the front. Note: a front *forced* at D > D_cj \
         is a weak detonation, whose state (the Rayleigh line at D crossing the Hugoniot on the weak side) is \
         p = {} GPa, rho = {} kg/m^3; near the C-J point that state moves as the square root of the speed excess, so \
         a numerical front whose effective speed exceeds D_cj by a few tens of m/s already sits {} GPa below \
         p_cj (see the reading below).\n\n",
        cj.p / 1e9,
        cj.rho,
        cj.u,
        cj.e,
        cj.d,
        p_p / 1e9,
        rho_p,
        c_p,
        s.g3p / 1e9,
        gamma3_cj_density(scene.jwl.rho0),
        scene.detonation_speed,
        scene.detonation_speed - cj.d,
        s.weak_p_gpa(),
        s.weak.map(|w| fixed(w.1, 1)).unwrap_or("n/a".into()),
        weak_deficits(scene, &cj),
        g1 = ESTIMATE_GAMMA + 1.0,
    )
}

/// "A few tens of m/s": the speed excesses over `D_cj` at which the reference text quotes the
/// weak detonation's pressure deficit.
const FEW_TENS_OF_M_S: [f64; 2] = [20.0, 40.0];

/// `p_cj` less the weak detonation's pressure at `D_cj` plus each of [`FEW_TENS_OF_M_S`], in
/// whole GPa (`2-3`).
fn weak_deficits(scene: &TntSlab, cj: &CjState) -> String {
    FEW_TENS_OF_M_S
        .iter()
        .map(|excess| {
            weak_detonation(&scene.jwl, scene.e0, cj.d + excess, scene.jwl.rho0 / cj.rho)
                .map_or("n/a".into(), |w| format!("{:.0}", (cj.p - w.0) / 1e9))
        })
        .collect::<Vec<_>>()
        .join("-")
}

/// `rho c^2 / p` on the exact plateau: how much a relative density error there moves p.
fn plateau_stiffness(s: &Study) -> f64 {
    let (rho, p, c, _) = s.reference.plateau();
    rho * c * c / p
}

/// The methods of each part of the study against the registry (nothing left out silently).
fn methods_text(s: &Study) -> String {
    let scene = &s.main_scene;
    let refuses = |m: &Method| scene.refuses(m);
    let family_names: Vec<String> = families(s.p)
        .iter()
        .filter(|f| f.candidate.is_none())
        .map(|f| f.key.clone())
        .collect();
    let main: Vec<String> = s.p.variants.iter().map(|v| v.to_string()).collect();
    let file = "verification/tnt-slab.toml";
    super::coverage::Coverage::of(&main, refuses).markdown("the main comparison", file, "variants")
        + &super::coverage::Coverage::of(&family_names, refuses).markdown(
            "the particle-number and order study",
            file,
            "refinement_variants` and `order_variants",
        )
}

// ---- main comparison ----

/// The main comparison's table and metrics; returns the energy budget of every variant that
/// ran through.
fn main_comparison_section(s: &Study, r: &mut Report) -> BTreeMap<String, EnergyBudget> {
    let p = s.p;
    r.push(&format!("## Main comparison, N = {}\n\n", p.particles));
    let mut rows = Vec::new();
    let mut budgets = BTreeMap::new();
    for v in &p.variants {
        let Some(d) = s.find(v, p.particles) else {
            continue;
        };
        if let Some(f) = &d.record.failure {
            rows.push(vec![label(v), format!("failed: {f}")]);
            r.metric(format!("{v}.failed"), 1.0);
            continue;
        }
        r.metric(format!("{v}.failed"), 0.0);
        let (row, budget) = main_run(s, r, v, d);
        rows.push(row);
        budgets.insert(v.to_string(), budget);
    }
    main_table(s, r, &rows);
    budgets
}

/// One variant of the main comparison: its metrics, golden values and table row.
fn main_run(s: &Study, r: &mut Report, v: &str, d: &Done) -> (Vec<String>, EnergyBudget) {
    let (p, cj, late) = (s.p, s.cj, s.late);
    let budget = EnergyBudget::new(&d.scene, &d.record.budgets);
    let late_m = s.measure(d, d.snapshot(late).expect("snapshot"), late);
    let final_m = d
        .record
        .final_state
        .as_ref()
        .map(|st| s.measure(d, st, p.t_end));
    main_metrics(s, r, v, d, &late_m, final_m.as_ref(), &budget);
    let e_exact_k = exact_kinetic_energy(
        &d.scene,
        &s.reference,
        *budget.time.last().unwrap_or(&0.0),
        20_000,
    ) / budget.mass;
    let k_final = *budget.kinetic_per_mass.last().unwrap_or(&f64::NAN);
    r.metric(format!("{v}.kinetic_over_exact"), k_final / e_exact_k);
    let pm = |m: &DetonationMetrics| fixed(m.peaks.p / 1e9, 3);
    let early_m = p
        .snapshots
        .first()
        .and_then(|&t| d.snapshot(t).map(|st| s.measure(d, st, t)));
    let row = vec![
        label(v),
        early_m.as_ref().map(pm).unwrap_or_default(),
        pm(&late_m),
        fixed(late_m.peaks.p / cj.p, 3),
        fixed(late_m.peaks.rho, 1),
        fixed(late_m.peaks.v, 1),
        late_m
            .plateau
            .map(|pl| {
                format!(
                    "{:+.2} % / {:+.2} %",
                    100.0 * pl.p_relative_error,
                    100.0 * pl.rho_relative_error
                )
            })
            .unwrap_or("n/a".into()),
        late_m
            .front_position_error
            .map(|e| fixed(e / d.scene.dx(), 2))
            .unwrap_or("n/a".into()),
        late_m
            .fluctuation
            .map(|f| format!("{} / {}", sci(f.p), sci(f.rho)))
            .unwrap_or("n/a".into()),
        late_m
            .flat_top
            .map(|f| format!("{:.2} mm / {:+.0} m/s", f.width * 1e3, f.sonic_excess))
            .unwrap_or("n/a".into()),
        sci(budget.max_relative_drift),
        fixed(k_final / e_exact_k, 3),
        final_m
            .as_ref()
            .and_then(|m| m.errors.get("p"))
            .map(|n| sci(n.l1 / cj.p))
            .unwrap_or_default(),
        format!("{:.2}", d.record.wall_seconds),
    ];
    r.golden(
        v,
        serde_json::json!({
            "peak_p_late": round6(late_m.peaks.p),
            "peak_rho_late": round6(late_m.peaks.rho),
            "peak_v_late": round6(late_m.peaks.v),
            "plateau_p_rel": late_m.plateau.map(|x| round6(x.p_relative_error)),
            "front_error_over_dx": late_m.front_position_error.map(|e| round6(e / d.scene.dx())),
            "fluctuation_p": late_m.fluctuation.map(|f| round6(f.p)),
            "fluctuation_rho": late_m.fluctuation.map(|f| round6(f.rho)),
            "energy_drift": round6(budget.max_relative_drift),
            "l1_final": final_m.as_ref().map(|m| m.errors.iter().filter(|(k, _)| !k.contains('.')).map(|(k, n)| (k.clone(), round6(n.l1))).collect::<BTreeMap<_, _>>()),
            "profile_p_late": d.snapshot(late).map(|s| s.p.iter().step_by((s.len() / 20).max(1)).map(|v| round6(*v)).collect::<Vec<_>>()),
        }),
    );
    (row, budget)
}

/// The metrics of one variant of the main comparison at the late time and at `t_end`.
fn main_metrics(
    s: &Study,
    r: &mut Report,
    v: &str,
    d: &Done,
    late_m: &DetonationMetrics,
    final_m: Option<&DetonationMetrics>,
    budget: &EnergyBudget,
) {
    let (cj, g3p) = (s.cj, s.g3p);
    let key = |k: &str| format!("{v}.{k}");
    r.metric(key("energy.max_relative_drift"), budget.max_relative_drift);
    r.metric(
        key("energy.final_relative_change"),
        budget.final_relative_change,
    );
    r.metric(key("peak_p_gpa"), late_m.peaks.p / 1e9);
    r.metric(key("peak_p_over_cj"), late_m.peaks.p / cj.p);
    r.metric(key("peak_rho_over_cj"), late_m.peaks.rho / cj.rho);
    r.metric(key("peak_v_over_cj"), late_m.peaks.v / cj.u);
    r.metric(
        key("peak_p_error_over_cj"),
        (late_m.peaks.p - cj.p).abs() / cj.p,
    );
    r.metric(
        key("peak_p_error_over_gamma3"),
        (late_m.peaks.p - g3p).abs() / g3p,
    );
    if let Some(pl) = late_m.plateau {
        r.metric(key("plateau.p_relative_error"), pl.p_relative_error);
        r.metric(key("plateau.rho_relative_error"), pl.rho_relative_error);
    }
    if let Some(e) = late_m.front_position_error {
        r.metric(key("front_position_error_over_dx"), e / d.scene.dx());
    }
    if let Some(f) = late_m.fluctuation {
        r.metric(key("fluctuation.p"), f.p);
        r.metric(key("fluctuation.rho"), f.rho);
    }
    if let Some(f) = late_m.flat_top {
        r.metric(key("flat_top.width_over_exact"), f.width / s.flat_exact);
        r.metric(key("flat_top.sonic_excess"), f.sonic_excess);
        r.metric(key("flat_top.density_over_spacing"), f.density_over_spacing);
    }
    if let Some(f) = late_m.fluctuation {
        r.metric(key("oscillation"), f.oscillation);
    }
    peak_state_metrics(r, v, late_m, &cj);
    if let Some(m) = final_m {
        for (q, n) in &m.errors {
            r.metric(key(&format!("l1.{q}")), n.l1);
        }
        if let Some(f) = m.fluctuation {
            r.metric(key("final.fluctuation.p"), f.p);
        }
    }
}

/// `{prefix}.peak_state.*`: the right-hand peak's density over `rho_cj` and its pressure over
/// the Rayleigh line's and the Hugoniot's at that density.
fn peak_state_metrics(r: &mut Report, prefix: &str, m: &DetonationMetrics, cj: &CjState) {
    if let Some(ps) = m.peak_state {
        r.metric(format!("{prefix}.peak_state.rho_over_cj"), ps.rho / cj.rho);
        r.metric(
            format!("{prefix}.peak_state.p_over_rayleigh"),
            ps.p / ps.rayleigh_p,
        );
        r.metric(
            format!("{prefix}.peak_state.p_over_hugoniot"),
            ps.p / ps.hugoniot_p,
        );
    }
}

fn main_table(s: &Study, r: &mut Report, rows: &[Vec<String>]) {
    let (p, cj, late) = (s.p, s.cj, s.late);
    r.push(&format!(
        "Peaks at {} us and {} us; the other columns at the late time ({} us) except the energy drift (whole run), the \
         kinetic energy (at the last level) and L1(p) (at t_end = {} us, behind the front, relative to p_cj).\n\n",
        us(p.snapshots[0]),
        us(late),
        us(late),
        us(p.t_end)
    ));
    r.table(
        &[
            "variant",
            &format!("max p at {} us (GPa)", us(p.snapshots[0])),
            &format!("max p at {} us (GPa)", us(late)),
            "/ p_cj",
            "max rho",
            "max |v|",
            "plateau p / rho error",
            "front error / dx",
            "fluctuation p / rho",
            "flat top: width / u+c-D",
            "max energy drift",
            "kinetic / exact",
            "L1(p)/p_cj",
            "wall s",
        ],
        rows,
    );
    r.push(&format!(
        "\nExact: max p = {:.3} GPa (C-J; weak detonation at D: {} GPa; gamma = {ESTIMATE_GAMMA}: {:.3} GPa), max rho = {:.1}, \
         max |v| = {:.1} m/s, flat top {:.2} mm / {:.0} m/s (u + c = D at the C-J point). *Flat top*: from the particle of \
         highest pressure inward while p stays above {} % of it, with u + c - D at its middle particle (negative: \
         the flow behind the front is supersonic relative to it, as behind a weak detonation, and the rarefaction \
         cannot reach the front).\n\n",
        cj.p / 1e9,
        s.weak_p_gpa(),
        s.g3p / 1e9,
        cj.rho,
        cj.u,
        s.flat_exact * 1e3,
        // u + c - D at the C-J point to the metre per second (+ 0.0 turns a rounded -0 into 0)
        (cj.u + cj.c - cj.d).round() + 0.0,
        round6(100.0 * FLAT_TOP_LEVEL),
    ));
}

/// The GSPM forms' fluctuations and peak errors over SPH's.
fn against_sph(r: &mut Report) {
    for (a, b) in [("gspm", "sph"), ("gspm-conservative", "sph")] {
        for k in [
            "fluctuation.p",
            "fluctuation.rho",
            "peak_p_error_over_cj",
            "peak_p_error_over_gamma3",
        ] {
            if let (Some(x), Some(y)) = (r.get(&format!("{a}.{k}")), r.get(&format!("{b}.{k}"))) {
                r.metric(format!("{a}_over_{b}.{k}"), x / y);
            }
        }
    }
}

// ---- fluctuation over snapshot times ----

/// The times the fluctuation claims are judged over.
fn fluctuation_times(p: &Params) -> Vec<f64> {
    if p.fluctuation_times.is_empty() {
        p.snapshots.clone()
    } else {
        sorted_times(p.fluctuation_times.clone())
    }
}

/// The fluctuation of `q` of the main run of `v` at each of `times` (NaN where not measured).
fn fluctuation_history(s: &Study, v: &str, q: &str, times: &[f64]) -> Vec<(f64, f64)> {
    let Some(d) = s.find(v, s.p.particles) else {
        return vec![];
    };
    times
        .iter()
        .map(|&t| {
            let f = d
                .snapshot(t)
                .and_then(|st| s.measure(d, st, t).fluctuation)
                .map_or(f64::NAN, |f| if q == "p" { f.p } else { f.rho });
            (t, f)
        })
        .collect()
}

/// The GSPM forms' fluctuation over SPH's at every fluctuation time: median, worst and the
/// fraction of times it is below 1 (`A_over_sph.fluctuation.q.median`, ...), and a table.
fn fluctuation_section(s: &Study, r: &mut Report) {
    let times = fluctuation_times(s.p);
    let pairs: Vec<&str> = ["gspm", "gspm-conservative"]
        .into_iter()
        .filter(|v| s.find(v, s.p.particles).is_some() && s.find("sph", s.p.particles).is_some())
        .collect();
    if pairs.is_empty() {
        return;
    }
    let mut columns = Vec::new();
    for v in &pairs {
        for q in ["p", "rho"] {
            let sph = fluctuation_history(s, "sph", q, &times);
            let ratio: Vec<(f64, f64)> = fluctuation_history(s, v, q, &times)
                .iter()
                .zip(&sph)
                .map(|((t, a), (_, b))| (*t, a / b))
                .collect();
            if let Some(stat) = OverSettings::new(&ratio, |x| x < 1.0) {
                stat.record(r, &format!("{v}_over_sph.fluctuation.{q}"));
                r.metric(
                    format!("{v}_over_sph.fluctuation.{q}.worst_time_us"),
                    stat.worst.1 * 1e6,
                );
            }
            columns.push((format!("{} / SPH, {q}", label(v)), ratio));
        }
    }
    r.push(&format!(
        "## Fluctuation over time\n\nThe fluctuation behind the front (as in the main table) of each GSPM \
         form over SPH's, N = {}, at {} times from {} to {} us: a claim that one scheme is smoother is judged \
         over these times (median, worst, fraction of times smaller than SPH's), not at one snapshot.\n\n",
        s.p.particles,
        times.len(),
        us(times[0]),
        us(*times.last().expect("not empty"))
    ));
    let mut header = vec!["t (us)".to_string()];
    header.extend(columns.iter().map(|c| c.0.clone()));
    let rows: Vec<Vec<String>> = times
        .iter()
        .enumerate()
        .map(|(i, &t)| {
            let mut row = vec![us(t)];
            row.extend(columns.iter().map(|c| fixed(c.1[i].1, 3)));
            row
        })
        .collect();
    r.table_owned(&header, &rows);
    r.push("\n");
}

// ---- profiles, figures 12-13 ----

fn profiles_section(s: &Study, r: &mut Report) {
    let p = s.p;
    r.push("## Profiles (figures 12-13)\n\nThe positive half of the slab (the negative half is its mirror image).\n\n");
    for (q, unit, scale) in [("p", "p (GPa)", 1e-9), ("rho", "rho (kg/m^3)", 1.0)] {
        for &t in &p.snapshots {
            let chart = Chart {
                title: format!("{q} at {} us, N = {}", us(t), p.particles),
                x_label: "x (cm)".into(),
                y_label: unit.into(),
                series: profile_series(s, q, scale, t),
                ..Chart::default()
            };
            r.chart(&chart, &format!("{}-{q}-{}us.svg", s.name, us(t)));
        }
    }
}

/// The exact profile of `q` at `t` and every variant's but CSPM's, on the positive half.
fn profile_series(s: &Study, q: &str, scale: f64, t: f64) -> Vec<Series> {
    let pick = |st: &Particles, i: usize| if q == "p" { st.p[i] } else { st.rho[i] };
    let (ex, ey) = exact_profile(&s.reference, t, |e| if q == "p" { e.p } else { e.rho });
    let mut series = vec![Series {
        label: "exact".into(),
        x: ex.iter().map(|x| x * 100.0).collect(),
        y: ey.iter().map(|y| y * scale).collect(),
        style: SeriesStyle::Dashed,
    }];
    for v in s.p.variants.iter().filter(|v| v.as_str() != "cspm") {
        if let Some(st) = s.find(v, s.p.particles).and_then(|d| d.snapshot(t)) {
            let idx: Vec<usize> = (0..st.len()).filter(|&i| st.x[i] >= 0.0).collect();
            series.push(Series {
                label: label(v),
                x: idx.iter().map(|&i| st.x[i] * 100.0).collect(),
                y: idx.iter().map(|&i| pick(st, i) * scale).collect(),
                style: SeriesStyle::Line,
            });
        }
    }
    series
}

// ---- energy ----

/// Kinetic energy per unit mass of the exact solution at 29 times from 0 to `t_end`.
type ExactKinetic = Vec<(f64, f64)>;

fn energy_section(s: &Study, r: &mut Report, budgets: &BTreeMap<String, EnergyBudget>) {
    let (p, scene) = (s.p, &s.main_scene);
    r.push(&format!(
        "## Energy budget (figure 14)\n\nInternal, kinetic and total energy per unit mass at every whole time level \
         (every step), N = {}. Per initial volume multiply by rho0 = {} kg/m^3: the initial {:.4} MJ/kg is \
         {:.4} GJ/m^3, the paper's \"{PAPER_E0_PER_VOLUME_GJ}\".\n\n",
        p.particles,
        scene.jwl.rho0,
        scene.e0 / 1e6,
        scene.jwl.rho0 * scene.e0 / 1e9
    ));
    let exact_k: ExactKinetic = (0..=28)
        .map(|k| {
            let t = p.t_end * k as f64 / 28.0;
            (
                t,
                exact_kinetic_energy(scene, &s.reference, t, 4000) / scene.particles().total_mass(),
            )
        })
        .collect();
    energy_charts(s, r, budgets, &exact_k);
    energy_sources_section(s, r, budgets, &exact_k);
}

fn stride(len: usize) -> usize {
    (len / 300).max(1)
}

/// Figure 14 for both GSPM forms, then every variant's drift.
fn energy_charts(
    s: &Study,
    r: &mut Report,
    budgets: &BTreeMap<String, EnergyBudget>,
    exact_k: &ExactKinetic,
) {
    let p = s.p;
    for v in ["gspm", "gspm-conservative"] {
        let Some(b) = budgets.get(v) else {
            continue;
        };
        let chart = Chart {
            title: format!("Energy per unit mass, {} (N = {})", label(v), p.particles),
            x_label: "t (us)".into(),
            y_label: "energy per unit mass (MJ/kg)".into(),
            series: energy_series(s.main_scene.e0, b, exact_k),
            ..Chart::default()
        };
        r.chart(&chart, &format!("{}-energy-{v}.svg", s.name));
    }
    let drift_series = p
        .variants
        .iter()
        .filter_map(|v| budgets.get(v.as_str()).map(|b| (v, b)))
        .map(|(v, b)| {
            let st = stride(b.time.len());
            let e0 = b.total_per_mass[0];
            Series {
                label: label(v),
                x: b.time.iter().step_by(st).map(|t| t * 1e6).collect(),
                y: b.total_per_mass
                    .iter()
                    .step_by(st)
                    .map(|e| ((e - e0) / e0).abs())
                    .collect(),
                style: SeriesStyle::Line,
            }
        })
        .collect();
    let chart = Chart {
        title: format!("|E(t) - E(0)| / E(0), N = {}", p.particles),
        x_label: "t (us)".into(),
        y_label: "relative drift of the total energy (dimensionless)".into(),
        log_y: true,
        series: drift_series,
        ..Chart::default()
    };
    r.chart(&chart, &format!("{}-energy-drift.svg", s.name));
}

/// Internal, kinetic and total energy of a run against the exact internal and kinetic.
fn energy_series(e0: f64, b: &EnergyBudget, exact_k: &ExactKinetic) -> Vec<Series> {
    let st = stride(b.time.len());
    let t_us: Vec<f64> = b.time.iter().step_by(st).map(|t| t * 1e6).collect();
    let pick = |x: &[f64]| x.iter().step_by(st).map(|e| e / 1e6).collect::<Vec<_>>();
    let line = |label: &str, y: Vec<f64>| Series {
        label: label.into(),
        x: t_us.clone(),
        y,
        style: SeriesStyle::Line,
    };
    let exact = |label: &str, y: Vec<f64>| Series {
        label: label.into(),
        x: exact_k.iter().map(|e| e.0 * 1e6).collect(),
        y,
        style: SeriesStyle::Dashed,
    };
    vec![
        line("internal", pick(&b.internal_per_mass)),
        line("kinetic", pick(&b.kinetic_per_mass)),
        line("total", pick(&b.total_per_mass)),
        exact(
            "exact internal",
            exact_k.iter().map(|e| (e0 - e.1) / 1e6).collect(),
        ),
        exact("exact kinetic", exact_k.iter().map(|e| e.1 / 1e6).collect()),
    ]
}

/// Mean rates of change of the energy, in % of E(0) per us: total, kinetic term, internal
/// term, at the front, behind it.
#[derive(Debug, Clone, Copy)]
struct EnergyRates {
    total: f64,
    kinetic: f64,
    internal: f64,
    front: f64,
    behind: f64,
}

/// Where the energy goes: the table of rates and, for the paper-form GSPM, its reading.
fn energy_sources_section(
    s: &Study,
    r: &mut Report,
    budgets: &BTreeMap<String, EnergyBudget>,
    exact_k: &ExactKinetic,
) {
    let p = s.p;
    let mut rows = Vec::new();
    let mut source_summary: BTreeMap<String, EnergyRates> = BTreeMap::new();
    for v in &p.variants {
        let Some(d) = s.find(v, p.particles) else {
            continue;
        };
        if d.record.failure.is_some() {
            continue;
        }
        if let Some((row, rates)) = energy_sources_row(s, r, v, d, &budgets[v.as_str()]) {
            rows.push(row);
            source_summary.insert(v.to_string(), rates);
        }
    }
    let exact_rate =
        100.0 * exact_k.last().map(|e| e.1).unwrap_or(f64::NAN) / s.main_scene.e0 / (p.t_end * 1e6);
    r.push(&format!(
        "\n**Where the energy goes.** The semi-discrete rate dE/dt = sum m_i (v_i dv_i/dt + de_i/dt) evaluated on \
         the synchronised state at each peak time ({} us apart) and averaged, in % of E(0) per us: split by term (the \
         work of the momentum equation, sum m v dv/dt, and of the internal-energy equation, sum m de/dt) and in space \
         (particles ahead of the cut |x| = D t - {FRONT_BAND_H0} h0, i.e. the front, against those behind it, each corrected by the \
         physical flux p v through the cut so that a correct transfer is not counted; the conservative schemes show \
         the size of what that correction misses). *ends*: the largest |sum| over the particles within {END_BAND_H0} h0 of an end. \
         The exact rates are +-(kinetic energy at the end)/t_end = +-{exact_rate:.3} % per us. The last column compares \
         the kinetic and internal changes over the run with the exact ones (one is exact).\n\n",
        us(peak_spacing(p)),
    ));
    r.table(
        &[
            "variant",
            "dE/dt",
            "kinetic term",
            "internal term",
            "front",
            "behind",
            "ends",
            "dK, dI / exact",
        ],
        &rows,
    );
    r.push("\n");
    if let Some(rates) = source_summary.get("gspm") {
        let (left, right) = s.main_scene.arrival_at_ends();
        let jump = s
            .find("gspm", p.particles)
            .and_then(|d| d.snapshot(s.late))
            .and_then(|st| largest_jump(st, s.main_scene.detonation_point));
        let reading = gspm_energy_reading(r, rates, exact_rate, left.min(right), jump);
        r.push(&reading);
    }
}

/// The audited energy rates of one variant over the peak times, with their metrics; `None`
/// when no peak time could be audited.
fn energy_sources_row(
    s: &Study,
    r: &mut Report,
    v: &str,
    d: &Done,
    b: &EnergyBudget,
) -> Option<(Vec<String>, EnergyRates)> {
    let p = s.p;
    let options = variant_options(v).expect("checked");
    let e0 = d.record.budgets[0].total_energy();
    let sources: Vec<EnergySources> = p
        .peak_times
        .iter()
        .filter_map(|&t| {
            d.snapshot(t)
                .and_then(|st| energy_sources(&d.scene, &options, st, t))
        })
        .collect();
    if sources.is_empty() {
        return None;
    }
    let k = sources.len() as f64;
    let mean =
        |f: &dyn Fn(&EnergySources) -> f64| sources.iter().map(f).sum::<f64>() / k / e0 * 1e-6;
    let rates = EnergyRates {
        total: mean(&|s| s.total),
        kinetic: mean(&|s| s.kinetic),
        internal: mean(&|s| s.internal),
        front: mean(&|s| s.front),
        behind: mean(&|s| s.behind),
    };
    let ends = sources.iter().map(|s| s.ends.abs()).fold(0.0, f64::max) / e0 * 1e-6;
    // steadiness: the mean rate over the second half of the times against the first half
    let half = sources.len() / 2;
    if half > 0 {
        let avg = |x: &[EnergySources]| x.iter().map(|s| s.total).sum::<f64>() / x.len() as f64;
        r.metric(
            format!("{v}.energy_rate.late_over_early"),
            avg(&sources[sources.len() - half..]) / avg(&sources[..half]),
        );
    }
    r.metric(format!("{v}.energy_rate.ends_max_per_us"), ends);
    r.metric(format!("{v}.energy_rate.total_per_us"), rates.total);
    r.metric(format!("{v}.energy_rate.front_per_us"), rates.front);
    r.metric(format!("{v}.energy_rate.behind_per_us"), rates.behind);
    let change = r.get_or_nan(&format!("{v}.energy.final_relative_change"));
    // the audited rate, integrated over the run, against the budget's change (for schemes
    // that change the energy measurably)
    if change.abs() > 1e-3 {
        r.metric(
            format!("{v}.energy_audit.integrated_rate_over_change"),
            rates.total * p.t_end * 1e6 / change,
        );
    }
    let t_last = *b.time.last().unwrap_or(&0.0);
    let k_exact = exact_kinetic_energy(&d.scene, &s.reference, t_last, 20_000) / b.mass;
    let dk = b.kinetic_per_mass.last().unwrap_or(&f64::NAN) - b.kinetic_per_mass[0];
    let di = b.internal_per_mass.last().unwrap_or(&f64::NAN) - b.internal_per_mass[0];
    r.metric(
        format!("{v}.energy.kinetic_change_over_exact"),
        dk / k_exact,
    );
    r.metric(
        format!("{v}.energy.internal_change_over_exact"),
        di / -k_exact,
    );
    let pct = |x: f64| format!("{:+.3} %", 100.0 * x);
    let row = vec![
        label(v),
        pct(rates.total),
        pct(rates.kinetic),
        pct(rates.internal),
        pct(rates.front),
        pct(rates.behind),
        format!("{} %", sci(100.0 * ends)),
        format!("{:+.2} / {:+.2}", dk / k_exact, di / -k_exact),
    ];
    Some((row, rates))
}

/// The largest pressure jump between neighbours right of `xd` (at the front), `(p_i - p_j)`,
/// with the pressure-jump term of eq. (15) it drives there, `(p_i - p_j)/(Z_i + Z_j)`,
/// `Z = rho c`.
fn largest_jump(st: &Particles, xd: f64) -> Option<(f64, f64)> {
    (1..st.len())
        .filter(|&i| st.x[i - 1] >= xd)
        .map(|i| {
            let dp = (st.p[i] - st.p[i - 1]).abs();
            let z = st.rho[i] * st.c[i] + st.rho[i - 1] * st.c[i - 1];
            (dp, dp / z)
        })
        .max_by(|a, b| a.0.total_cmp(&b.0))
}

fn gspm_energy_reading(
    r: &Report,
    rates: &EnergyRates,
    exact_rate: f64,
    arrival: f64,
    jump: Option<(f64, f64)>,
) -> String {
    let (jump_gpa, jump_velocity) = jump.map_or(("n/a".into(), "n/a".into()), |(dp, u)| {
        (super::prose::about(dp / 1e9), super::prose::about(u))
    });
    format!(
        "Reading: the paper-form GSPM changes the total energy by {:+.2} % over the run, at a mean {:+.3} % per us \
         (mean rate over the second half of the run / first half = {:.3}: a rate that does not grow with the \
         burnt length belongs to the fronts, whose strength is steady in 1D), {:+.3} % per us of it ahead of \
         the cut (the fronts) against {:+.3} % behind it, at most {} % per us within {END_BAND_H0} h0 of the free ends (the \
         fronts reach them only at {:.2} us). By term, its internal-energy equation (eq. 23) takes {:+.3} % per us \
         while its momentum equation (eq. 22) gives the kinetic energy {:+.3} % (exact: -{:.3} % and +{:.3} %). \
         The interface velocity v* of eq. (15) that drives eqs (21) and (23) carries the pressure-jump term \
         (p_i - p_j)/(Z_i + Z_j); where p jumps by about {jump_gpa} GPa between neighbours at the front it is of the \
         order of the particle velocity itself (p/Z is about {jump_velocity} m/s), so eq. (23) sees an expansion that the \
         momentum equation (eq. 22), driven by p*, does not pay for.\n\n",
        100.0 * r.get_or_nan("gspm.energy.final_relative_change"),
        100.0 * rates.total,
        r.get_or_nan("gspm.energy_rate.late_over_early"),
        100.0 * rates.front,
        100.0 * rates.behind,
        sci(100.0 * r.get_or_nan("gspm.energy_rate.ends_max_per_us")),
        arrival * 1e6,
        100.0 * rates.internal,
        100.0 * rates.kinetic,
        exact_rate,
        exact_rate,
    )
}

// ---- particle-number study ----

/// The peaks of figures 15-18: quantity, axis label, scale and exact (C-J) value.
/// The SI unit of a state field of the slab, as its errors are measured.
fn si_unit(q: &str) -> &'static str {
    match q {
        "p" => "Pa",
        "rho" => "kg/m^3",
        "v" => "m/s",
        "e" => "J/kg",
        _ => "unknown unit",
    }
}

fn peak_fields(cj: &CjState) -> [(&'static str, &'static str, f64, f64); 4] {
    [
        ("p", "max p (GPa)", 1e-9, cj.p),
        ("v", "max |v| (m/s)", 1.0, cj.u),
        ("rho", "max rho (kg/m^3)", 1.0, cj.rho),
        ("e", "max e (MJ/kg)", 1e-6, cj.e),
    ]
}

fn peak_of(m: &DetonationMetrics, q: &str) -> f64 {
    match q {
        "p" => m.peaks.p,
        "v" => m.peaks.v,
        "rho" => m.peaks.rho,
        _ => m.peaks.e,
    }
}

/// The mean peak from the second peak time on (the first is still marked by the initiation).
fn mean_peak(h: &[DetonationMetrics], q: &str) -> f64 {
    let later = if h.len() > 1 { &h[1..] } else { h };
    later.iter().map(|m| peak_of(m, q)).sum::<f64>() / later.len() as f64
}

/// The tables the families fill: the particle-number rows, the order rows and the L1 lines.
#[derive(Default)]
struct FamilyTables {
    nstudy_rows: Vec<Vec<String>>,
    order_rows: Vec<Vec<String>>,
    l1_series: BTreeMap<String, Vec<Series>>,
    property_rows: Vec<Vec<String>>,
    /// L1(p) behind the front against pair interactions and against wall seconds.
    work_series: [Vec<Series>; 2],
    /// Each family's label and what it misses of the four properties.
    shortfalls: Vec<(String, Vec<String>)>,
    /// The similarity check over every family.
    similarity: Similarity,
    /// Half the range of the first particle-number variant's peak p (Pa) at the main N, from
    /// the second peak time on.
    peak_jitter: Option<f64>,
}

/// Half the range of the peak pressure over a history, from its second time on (the first
/// is still marked by the initiation).
fn peak_jitter(h: &[DetonationMetrics]) -> f64 {
    let later = if h.len() > 1 { &h[1..] } else { h };
    let (lo, hi) = later
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), m| {
            (lo.min(m.peaks.p), hi.max(m.peaks.p))
        });
    0.5 * (hi - lo)
}

/// The measurements of a family's runs: peak histories per N, and L1 errors at `t_end`
/// against dx.
#[derive(Default)]
struct FamilyRuns {
    histories: Vec<(usize, Vec<DetonationMetrics>)>,
    dxs: Vec<f64>,
    /// Pair interactions and wall seconds of each run (the work of the work-precision charts).
    pairs: Vec<f64>,
    wall: Vec<f64>,
    l1: BTreeMap<String, Vec<f64>>,
    /// The late snapshot's measurements at each N, for the four properties.
    per_n: PerN,
}

fn particle_number_section(s: &Study, r: &mut Report) {
    let p = s.p;
    r.push(&format!(
        "## Particle-number study (figures 15-18)\n\nN = {:?}, dt = {PAPER_DT:e} ({PAPER_PARTICLES}/N) s, h0 = {} dx, w = {} dx; peaks every \
         {} us from {} to {} us.\n\n",
        p.refinement,
        round6(s.main_scene.h0 / s.main_scene.dx()),
        round6(s.main_scene.burn_width / s.main_scene.dx()),
        us(peak_spacing(p)),
        us(p.peak_times[0]),
        us(*p.peak_times.last().unwrap_or(&p.t_end))
    ));
    let mut tables = FamilyTables::default();
    for f in families(p) {
        let runs = family_runs(s, r, &f, &mut tables.nstudy_rows);
        family_trends(s, r, &f.key, &runs.histories);
        if f.candidate.is_none() && Some(f.variant) == p.refinement_variants.first() {
            peak_charts(s, r, &f.key, &runs.histories);
            tables.peak_jitter = runs
                .histories
                .iter()
                .find(|(n, _)| *n == p.particles)
                .map(|(_, h)| peak_jitter(h));
        }
        family_orders(r, &f, &runs, &mut tables);
        // the same h0/dx, ramp and layout about the detonation point in cells (N odd puts a
        // particle on it; a candidate's h0/dx may grow with N), and nothing of the coarse run
        // has met an end
        let similar = |n: usize, t: f64| {
            let (coarse, fine) = (f.scene(p, n), f.scene(p, 2 * n));
            let cells = |s: &TntSlab| (s.h0 / s.dx(), s.burn_width / s.dx(), s.grid_offset());
            let ((h, w, o), (h2, w2, o2)) = (cells(&coarse), cells(&fine));
            let same = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(1.0);
            same(h, h2) && same(w, w2) && same(o, o2) && coarse.front_far_from_ends(t)
        };
        tables
            .similarity
            .add(similarity(r, &f.key, &runs.histories, s.cj.p, &similar));
        let judged = tnt_properties::judge(r, &f.key, &f.label(), &runs.per_n, &p.targets);
        tables.property_rows.push(judged.row);
        tables.shortfalls.push((f.label(), judged.shortfalls));
    }
    particle_number_tables(s, r, &tables);
    similarity_text(r, &tables.similarity);
    properties_section(s, r, &tables);
}

/// How far the runs are from the scene's similarity: with `h0`, the burn ramp and `dt` all in
/// proportion to `dx` and no other length before the fronts reach the ends, run `2N` at `t/2`
/// is run `N` at `t` with every length halved, so its peak pressure is the same.
#[derive(Debug, Default, Clone, Copy, PartialEq)]
struct Similarity {
    /// Largest `|peak p(2N, t/2) - peak p(N, t)| / p_cj` over the compared pairs.
    max_diff: f64,
    /// Pairs of runs and times compared.
    pairs: usize,
}

impl Similarity {
    fn add(&mut self, other: Similarity) {
        self.max_diff = self.max_diff.max(other.max_diff);
        self.pairs += other.pairs;
    }
}

/// A family's [`Similarity`] over its doubling N's and the peak times `t` with `t/2` also a
/// peak time, where the runs `n` and `2n` at `t` are comparable (`comparable(n, t)`: the same
/// settings and layout in cells, nothing yet at the ends); its metrics `{v}.similarity.*`.
fn similarity(
    r: &mut Report,
    v: &str,
    histories: &[(usize, Vec<DetonationMetrics>)],
    p_cj: f64,
    comparable: &dyn Fn(usize, f64) -> bool,
) -> Similarity {
    let at = |h: &[DetonationMetrics], t: f64| {
        h.iter()
            .find(|m| (m.time - t).abs() <= 1e-9 * t)
            .map(|m| m.peaks.p)
    };
    let mut out = Similarity::default();
    for (coarse, fine) in histories.iter().flat_map(|a| {
        histories
            .iter()
            .filter(move |b| b.0 == 2 * a.0)
            .map(move |b| (a, b))
    }) {
        for m in coarse.1.iter().filter(|m| comparable(coarse.0, m.time)) {
            if let Some(p_fine) = at(&fine.1, 0.5 * m.time) {
                out.add(Similarity {
                    max_diff: (p_fine - m.peaks.p).abs() / p_cj,
                    pairs: 1,
                });
            }
        }
    }
    r.metric(format!("{v}.similarity.max_peak_p_diff"), out.max_diff);
    r.metric(format!("{v}.similarity.pairs"), out.pairs as f64);
    out
}

/// The similarity check's paragraph and its study-wide metrics.
fn similarity_text(r: &mut Report, sim: &Similarity) {
    r.metric("similarity.max_peak_p_diff", sim.max_diff);
    r.metric("similarity.pairs", sim.pairs as f64);
    r.push(&format!(
        "**Similarity.** h0, the burn ramp and dt are all in proportion to dx, and nothing else has a \
         length until the fronts reach the ends, so the run with 2N particles at t/2 is the run with N at t \
         with every length halved: D t / dx, the cells the front has run, is the one variable. Over \
         {} pairs of runs and peak times of every family (N and 2N, t and t/2 both peak times, N even so \
         that both layouts straddle the detonation point alike, the coarse run's fronts still farther \
         than the ramp and two front bands from the ends), the peak \
         pressures differ by at most {} p_cj. So refining N at a fixed time is running the same discrete front \
         longer, and the peak at the finest N is the peak of the front that has run the most cells.\n\n",
        sim.pairs,
        sci(sim.max_diff)
    ));
}

/// The TNT slab's work-precision charts: L1(p) behind the front at t_end against the pair
/// interactions of the run (deterministic) and against its wall seconds (this machine, its
/// load: charted, never gated).
fn work_precision_charts(s: &Study, r: &mut Report, tables: &FamilyTables) {
    r.push(
        "Work against precision for every family: L1(p) behind the front at t_end against the pair interactions \
         of each run and against its wall time on this machine (charts *work-pairs* and *work-wall*).\n\n",
    );
    for (k, (suffix, x_label)) in [
        ("pairs", "pair interactions (count)"),
        ("wall", "wall time on this machine (s)"),
    ]
    .into_iter()
    .enumerate()
    {
        let chart = Chart {
            title: format!("L1(p) behind the front at t_end against {x_label}"),
            x_label: x_label.into(),
            y_label: "L1(p) (Pa)".into(),
            log_x: true,
            log_y: true,
            series: tables.work_series[k].clone(),
            ..Chart::default()
        };
        r.chart(&chart, &format!("{}-work-{suffix}.svg", s.name));
    }
}

/// The four properties of every family, and what each one misses.
fn properties_section(s: &Study, r: &mut Report, tables: &FamilyTables) {
    r.push(&tnt_properties::reading_preamble(&s.p.targets, &us(s.late)));
    r.table(&tnt_properties::HEADER, &tables.property_rows);
    let complete: Vec<&String> = tables
        .shortfalls
        .iter()
        .filter(|(_, short)| short.is_empty())
        .map(|(l, _)| l)
        .collect();
    let mut text = if complete.is_empty() {
        "\nNo family has all of them. What each misses or leaves unestablished:\n\n".to_string()
    } else {
        format!(
            "\nEvery target holds for: {}. What the others miss or leave unestablished:\n\n",
            joined(&complete, |l| l.to_string())
        )
    };
    for (l, short) in tables.shortfalls.iter().filter(|(_, v)| !v.is_empty()) {
        text.push_str(&format!("- {l}: {}.\n", short.join("; ")));
    }
    text.push('\n');
    r.push(&text);
}

/// Measure a family's runs, with their table rows, metrics and golden values.
fn family_runs(
    s: &Study,
    r: &mut Report,
    f: &Family,
    nstudy_rows: &mut Vec<Vec<String>>,
) -> FamilyRuns {
    let (p, cj) = (s.p, s.cj);
    let v = f.key.as_str();
    let mut runs = FamilyRuns::default();
    for &n in f.ns {
        let Some(d) = s.find(v, n) else { continue };
        if let Some(failure) = &d.record.failure {
            nstudy_rows.push(vec![f.label(), n.to_string(), format!("failed: {failure}")]);
            r.metric(format!("{v}.n{n}.failed"), 1.0);
            continue;
        }
        let hist: Vec<DetonationMetrics> = p
            .peak_times
            .iter()
            .filter_map(|&t| d.snapshot(t).map(|st| s.measure(d, st, t)))
            .collect();
        let Some(final_state) = &d.record.final_state else {
            continue;
        };
        let fm = s.measure(d, final_state, p.t_end);
        runs.dxs.push(d.scene.dx());
        runs.pairs.push(d.record.pair_interactions as f64);
        runs.wall.push(d.record.wall_seconds);
        for q in ["p", "rho", "v", "p.all", "rho.all", "v.all"] {
            runs.l1
                .entry(q.into())
                .or_default()
                .push(fm.errors.get(q).map(|e| e.l1).unwrap_or(f64::NAN));
        }
        let budget = EnergyBudget::new(&d.scene, &d.record.budgets);
        if let Some(m) = hist
            .iter()
            .find(|m| (m.time - s.late).abs() <= 1e-9 * s.late)
        {
            let pn = &mut runs.per_n;
            pn.n.push(n);
            pn.peak_over_cj.push(m.peaks.p / cj.p);
            pn.plateau_error
                .push(m.plateau.map_or(f64::NAN, |pl| pl.p_relative_error));
            pn.drift.push(budget.max_relative_drift);
            pn.oscillation
                .push(m.fluctuation.map_or(f64::NAN, |fl| fl.oscillation));
            r.metric(
                format!("{v}.n{n}.oscillation"),
                m.fluctuation.map_or(f64::NAN, |fl| fl.oscillation),
            );
            // the finest N's (the last to write it)
            peak_state_metrics(r, &format!("{v}.finest"), m, &cj);
            r.metric(format!("{v}.finest.peak_p_over_cj"), m.peaks.p / cj.p);
            r.metric(format!("{v}.finest.peak_p_gpa"), m.peaks.p / 1e9);
            let l1 = fm.errors.get("p").map_or(f64::NAN, |e| e.l1);
            r.metric(format!("{v}.finest.l1_p_over_cj"), l1 / cj.p);
        }
        if let Some(m) = hist.last() {
            nstudy_rows.push(vec![
                f.label(),
                n.to_string(),
                fixed(m.peaks.p / 1e9, 3),
                fixed(mean_peak(&hist, "p") / 1e9, 3),
                fixed(m.peaks.v, 1),
                fixed(m.peaks.rho, 1),
                fixed(m.peaks.e / 1e6, 4),
                m.plateau
                    .map(|pl| format!("{:+.2} %", 100.0 * pl.p_relative_error))
                    .unwrap_or("n/a".into()),
                m.fluctuation.map(|f| sci(f.p)).unwrap_or("n/a".into()),
                sci(budget.max_relative_drift),
                fm.errors
                    .get("p")
                    .map(|e| sci(e.l1 / cj.p))
                    .unwrap_or_default(),
                format!("{:.2}", d.record.wall_seconds),
            ]);
            r.metric(format!("{v}.n{n}.peak_p_over_cj"), m.peaks.p / cj.p);
            r.metric(
                format!("{v}.n{n}.energy.max_relative_drift"),
                budget.max_relative_drift,
            );
        }
        r.golden(
            format!("{v}.n{n}"),
            serde_json::json!({
                "peaks_p": hist.iter().map(|m| round6(m.peaks.p)).collect::<Vec<_>>(),
                "peaks_rho": hist.iter().map(|m| round6(m.peaks.rho)).collect::<Vec<_>>(),
                "l1_p": fm.errors.get("p").map(|e| round6(e.l1)),
                "drift": round6(budget.max_relative_drift),
            }),
        );
        runs.histories.push((n, hist));
    }
    runs
}

/// The trend of the time-averaged peak errors with N (coarsest against finest).
fn family_trends(
    s: &Study,
    r: &mut Report,
    v: &str,
    histories: &[(usize, Vec<DetonationMetrics>)],
) {
    let (Some(first), Some(last)) = (histories.first(), histories.last()) else {
        return;
    };
    for (q, _, _, exact) in peak_fields(&s.cj) {
        let (a, b) = (mean_peak(&first.1, q), mean_peak(&last.1, q));
        let (ea, eb) = ((a - exact).abs(), (b - exact).abs());
        r.metric(format!("{v}.nstudy.{q}_peak_error_ratio"), eb / ea);
        r.metric(format!("{v}.nstudy.finest.{q}_peak_over_exact"), b / exact);
    }
    let drift = |n: usize| {
        s.find(v, n)
            .map(|d| EnergyBudget::new(&d.scene, &d.record.budgets).max_relative_drift)
            .unwrap_or(f64::NAN)
    };
    r.metric(
        format!("{v}.nstudy.drift_ratio"),
        drift(last.0) / drift(first.0),
    );
}

/// Figures 15-18: the peaks every microsecond at each N against the exact ones.
fn peak_charts(s: &Study, r: &mut Report, v: &str, histories: &[(usize, Vec<DetonationMetrics>)]) {
    let p = s.p;
    for (q, unit, scale, exact) in peak_fields(&s.cj) {
        let mut series: Vec<Series> = histories
            .iter()
            .map(|(n, h)| Series {
                label: format!("N = {n}"),
                x: h.iter().map(|m| m.time * 1e6).collect(),
                y: h.iter().map(|m| peak_of(m, q) * scale).collect(),
                style: SeriesStyle::LineAndPoints,
            })
            .collect();
        let (t0, t1) = (
            p.peak_times[0] * 1e6,
            p.peak_times.last().unwrap_or(&p.t_end) * 1e6,
        );
        series.push(Series {
            label: "exact (C-J)".into(),
            x: vec![t0, t1],
            y: vec![exact * scale; 2],
            style: SeriesStyle::Dashed,
        });
        if q == "p" {
            series.push(Series {
                label: format!("gamma = {ESTIMATE_GAMMA} estimate ({:.2} GPa)", s.g3p / 1e9),
                x: vec![t0, t1],
                y: vec![s.g3p * scale; 2],
                style: SeriesStyle::Dashed,
            });
        }
        let chart = Chart {
            title: format!("Peak {q} every microsecond, {}", label(v)),
            x_label: "t (us)".into(),
            y_label: unit.into(),
            series,
            ..Chart::default()
        };
        r.chart(&chart, &format!("{}-peak-{q}-{v}.svg", s.name));
    }
}

/// The observed L1 orders of a family, and its lines of the L1 charts.
fn family_orders(r: &mut Report, f: &Family, runs: &FamilyRuns, tables: &mut FamilyTables) {
    let v = f.key.as_str();
    for (q, errs) in &runs.l1 {
        let ok: Vec<(f64, f64)> = runs
            .dxs
            .iter()
            .zip(errs)
            .filter(|(_, e)| e.is_finite() && **e > 0.0)
            .map(|(h, e)| (*h, *e))
            .collect();
        let hs: Vec<f64> = ok.iter().map(|x| x.0).collect();
        let es: Vec<f64> = ok.iter().map(|x| x.1).collect();
        if q == "p" {
            for (k, work) in [&runs.pairs, &runs.wall].into_iter().enumerate() {
                let pts: Vec<(f64, f64)> = work
                    .iter()
                    .zip(errs)
                    .filter(|(w, e)| e.is_finite() && **e > 0.0 && **w > 0.0)
                    .map(|(w, e)| (*w, *e))
                    .collect();
                tables.work_series[k].push(Series {
                    label: f.label(),
                    x: pts.iter().map(|x| x.0).collect(),
                    y: pts.iter().map(|x| x.1).collect(),
                    style: SeriesStyle::LineAndPoints,
                });
            }
        }
        if !q.contains('.') {
            tables.l1_series.entry(q.clone()).or_default().push(Series {
                label: f.label(),
                x: hs.clone(),
                y: es.clone(),
                style: SeriesStyle::LineAndPoints,
            });
        }
        let row = r.order_row(
            format!("{v}.order.l1.{q}"),
            &hs,
            &es,
            OrderCells::WithPairwise,
            vec![f.label(), q.clone()],
            vec![joined(&es, |e| sci(*e))],
        );
        tables.order_rows.push(row);
    }
}

fn particle_number_tables(s: &Study, r: &mut Report, tables: &FamilyTables) {
    let (p, cj) = (s.p, s.cj);
    r.push(&format!(
        "\nAt the last peak time ({} us); *mean max p* averages the peaks from the second peak time on (the first \
         is still marked by the initiation): the peak of a single snapshot jitters by about +-{} GPa with the phase \
         of the burn ramp against the particle spacing.\n\n",
        us(*p.peak_times.last().unwrap_or(&p.t_end)),
        tables
            .peak_jitter
            .map_or("n/a".into(), |j| super::prose::about(j / 1e9)),
    ));
    r.table(
        &[
            "variant",
            "N",
            "max p (GPa)",
            "mean max p (GPa)",
            "max |v|",
            "max rho",
            "max e (MJ/kg)",
            "plateau p error",
            "fluctuation p",
            "max energy drift",
            "L1(p)/p_cj at t_end",
            "wall s",
        ],
        &tables.nstudy_rows,
    );
    r.push(&format!(
        "\nExact: max p = {:.3} GPa, max |v| = {:.1} m/s, max rho = {:.1} kg/m^3, max e = {:.4} MJ/kg (the C-J state).\n\n",
        cj.p / 1e9,
        cj.u,
        cj.rho,
        cj.e / 1e6
    ));
    r.push(&format!(
        "### L1 errors against the exact reference and observed orders\n\nAt t_end = {} us. Order = least-squares slope \
         of log L1 against log dx with its 95 % confidence interval (Student t), and the pairwise orders from coarse to \
         fine. `q` = behind the front (|x| <= D t - {FRONT_BAND_H0} h0); `q.all` = the whole slab clear of the ends, front \
         included.\n\n",
        us(p.t_end)
    ));
    r.table(
        &[
            "variant",
            "quantity",
            "order",
            "95 % CI",
            "pairwise",
            "L1 (coarse to fine)",
        ],
        &tables.order_rows,
    );
    r.push("\n");
    work_precision_charts(s, r, tables);
    for (q, series) in tables.l1_series.clone() {
        let chart = Chart {
            title: format!("L1({q}) behind the front at t_end against dx"),
            x_label: "dx (m)".into(),
            y_label: format!("L1({q}) ({})", si_unit(&q)),
            log_x: true,
            log_y: true,
            series,
            ..Chart::default()
        };
        r.chart(&chart, &format!("{}-l1-{q}.svg", s.name));
    }
}

// ---- sensitivity ----

fn sensitivity_section(s: &Study, r: &mut Report) {
    let sens: Vec<&Done> = s.done.iter().filter(|d| d.tag == "sensitivity").collect();
    if sens.is_empty() {
        return;
    }
    r.push(&format!(
        "## Sensitivity to the burn model (N = {}, at {} us)\n\n",
        s.p.sensitivity_particles,
        us(s.late)
    ));
    let rows: Vec<Vec<String>> = sens.iter().map(|d| sensitivity_row(s, r, d)).collect();
    r.table(
        &[
            "variant",
            "burn model",
            "sum dx W",
            "max p (GPa)",
            "plateau p error",
            "front error / dx",
            "fluctuation p",
            "max energy drift",
        ],
        &rows,
    );
    r.push("\n");
}

fn sensitivity_row(s: &Study, r: &mut Report, d: &Done) -> Vec<String> {
    let late = s.late;
    let (h_ratio, w_ratio) = (d.scene.h0 / d.scene.dx(), d.scene.burn_width / d.scene.dx());
    let model = format!(
        "h0 = {} dx, w = {} dx, c {}",
        fixed(h_ratio, 1),
        fixed(w_ratio, 2),
        match d.scene.burn_sound_speed {
            BurnSoundSpeed::Frozen => "frozen",
            BurnSoundSpeed::Products => "of the products",
        }
    );
    let Some(st) = d.snapshot(late) else {
        let why = d
            .record
            .failure
            .as_ref()
            .map_or("failed".to_string(), |f| format!("failed: {f}"));
        r.metric(
            format!("sensitivity.{}.h{}.failed", d.variant, round6(h_ratio)),
            1.0,
        );
        return vec![
            label(&d.variant),
            model,
            fixed(lattice_sum(h_ratio), 4),
            why,
        ];
    };
    let m = s.measure(d, st, late);
    let b = EnergyBudget::new(&d.scene, &d.record.budgets);
    let tag = format!(
        "sensitivity.{}.h{}.w{}.{}",
        d.variant,
        round6(h_ratio),
        round6(w_ratio),
        match d.scene.burn_sound_speed {
            BurnSoundSpeed::Frozen => "frozen",
            BurnSoundSpeed::Products => "products",
        }
    );
    r.metric(format!("{tag}.peak_p_gpa"), m.peaks.p / 1e9);
    if let Some(pl) = m.plateau {
        r.metric(
            format!("{tag}.plateau.p_relative_error"),
            pl.p_relative_error,
        );
    }
    r.metric(
        format!("{tag}.energy.max_relative_drift"),
        b.max_relative_drift,
    );
    vec![
        label(&d.variant),
        model,
        fixed(lattice_sum(h_ratio), 4),
        fixed(m.peaks.p / 1e9, 3),
        m.plateau
            .map(|pl| format!("{:+.2} %", 100.0 * pl.p_relative_error))
            .unwrap_or("n/a".into()),
        m.front_position_error
            .map(|e| fixed(e / d.scene.dx(), 2))
            .unwrap_or("n/a".into()),
        m.fluctuation.map(|f| sci(f.p)).unwrap_or("n/a".into()),
        sci(b.max_relative_drift),
    ]
}

// ---- reading ----

/// The metrics the reading quotes, over the methods of the main comparison.
struct Metrics<'a> {
    m: &'a BTreeMap<String, f64>,
    variants: Vec<String>,
}

impl Metrics<'_> {
    fn g(&self, k: &str) -> f64 {
        self.m.get(k).copied().unwrap_or(f64::NAN)
    }

    /// `slope [low, high]` of the order metric `k`.
    fn order(&self, k: &str) -> String {
        format!(
            "{:.2} [{:.2}, {:.2}]",
            self.g(k),
            self.g(&format!("{k}.ci_low")),
            self.g(&format!("{k}.ci_high"))
        )
    }

    /// `<label> <value>` for every method of the main comparison that has `key`.
    fn list(&self, key: &str, fmt: &dyn Fn(f64) -> String) -> String {
        let with: Vec<&String> = self
            .variants
            .iter()
            .filter(|v| self.m.contains_key(&format!("{v}.{key}")))
            .collect();
        joined(with, |v| {
            format!("{} {}", label(v), fmt(self.g(&format!("{v}.{key}"))))
        })
    }
}

fn reading(s: &Study, m: &BTreeMap<String, f64>) -> String {
    let m = Metrics {
        m,
        variants: s.p.variants.iter().map(|v| v.to_string()).collect(),
    };
    let mut out = format!(
        "## Reading\n\nStatements about the methods below cover the main comparison's methods ({}; N = {}, late \
         snapshot {} us) unless a bullet names another set.\n\n",
        joined(&m.variants, |v| label(v)),
        s.p.particles,
        us(s.late)
    );
    out.push_str(&format!(
        "- **Energy.** Largest relative drift of the total: {}. SPH and the conservative GSPM exchange energy \
         pairwise, so what they show is the leapfrog's error; the paper-form GSPM ends {:+.1} % away from its \
         initial energy, far from the paper's claim (see the claims table): the table *where the energy goes* puts \
         the loss at the front and in the internal-energy equation (eq. 23); from the coarsest to the finest N of \
         the particle-number study its drift changes by a factor {:.3}.\n",
        m.list("energy.max_relative_drift", &|v| sci(v)),
        100.0 * m.g("gspm.energy.final_relative_change"),
        m.g("gspm.nstudy.drift_ratio"),
    ));
    out.push_str(&reading_peak(s, &m));
    out.push_str(&reading_sph_h(s, &m));
    out.push_str(&reading_convergence(s, &m));
    out.push_str(&corrected::reading(s, &m));
    out.push_str(&reading_fluctuation(s, &m));
    out.push_str(&format!(
        "- **The conservative GSPM** conserves energy, but its density is integrated with the interface velocity \
         v* (`src/methods/gspm.rs`), whose pressure-jump term is large at the front, so the density stops \
         following the particles: at the middle of the flat top rho_i times the mean spacing of its two \
         neighbours over m_i is {:.3} (SPH {:.3}, GSPM paper {:.3}), which lowers its pressure there and in the plateau \
         (error {:+.1} %).\n",
        m.g("gspm-conservative.flat_top.density_over_spacing"),
        m.g("sph.flat_top.density_over_spacing"),
        m.g("gspm.flat_top.density_over_spacing"),
        100.0 * m.g("gspm-conservative.plateau.p_relative_error"),
    ));
    out
}

fn reading_peak(s: &Study, m: &Metrics) -> String {
    let all_supersonic = m
        .variants
        .iter()
        .filter_map(|v| m.m.get(&format!("{v}.flat_top.sonic_excess")))
        .all(|&x| x < 0.0);
    format!(
        "- **C-J peak** at the late time: {} GPa, against {:.2} GPa (the C-J state of this JWL set), {} GPa (the \
         weak detonation a front forced at D = {} m/s would leave) and the paper's {:.2} GPa (the gamma-law \
         estimate). Behind each numerical front the pressure stays on a flat top (defined under the main table) \
         of width (relative to the exact profile's {:.2} mm) {}, with u + c - D at its middle of {} m/s: {}\n",
        m.list("peak_p_gpa", &|v| fixed(v, 2)),
        s.cj.p / 1e9,
        s.weak_p_gpa(),
        s.main_scene.detonation_speed,
        s.g3p / 1e9,
        m.g("reference.flat_top_mm"),
        m.list("flat_top.width_over_exact", &|v| fixed(v, 1)),
        m.list("flat_top.sonic_excess", &|v| format!("{v:+.0}")),
        if all_supersonic {
            "the flow behind each of these fronts is supersonic relative to it, as behind a weak detonation, so the \
             Taylor wave cannot reach the front and a constant state grows between them."
        } else {
            "not every front is supersonic behind (see the table)."
        }
    )
}

/// SPH's peak and the kernel over-count at each `h0/dx` of the sensitivity runs.
struct HRun {
    ratio: f64,
    bias: f64,
    sph_peak: f64,
    gspm_peak: f64,
}

fn h_runs(s: &Study, m: &Metrics) -> Vec<HRun> {
    let base = s.main_scene.h0 / s.main_scene.dx();
    let w = round6(s.main_scene.burn_width / s.main_scene.dx());
    let mut ratios = s.p.sensitivity_h_ratios.clone();
    ratios.push(base);
    let ratios = sorted_times(ratios);
    let peak = |v: &str, r: f64| {
        m.g(&format!(
            "sensitivity.{v}.h{}.w{w}.frozen.peak_p_gpa",
            round6(r)
        ))
    };
    ratios
        .into_iter()
        .map(|ratio| HRun {
            ratio,
            bias: lattice_sum(ratio) - 1.0,
            sph_peak: peak("sph", ratio),
            gspm_peak: peak("gspm", ratio),
        })
        .collect()
}

/// Pairs of finished runs with different over-counts whose peaks order as the bias predicts
/// (a larger |bias|, a lower peak) and pairs that order the other way.
fn bias_pairs(runs: &[HRun]) -> (usize, usize) {
    let ok: Vec<&HRun> = runs.iter().filter(|r| r.sph_peak.is_finite()).collect();
    let (mut concordant, mut discordant) = (0, 0);
    for (i, a) in ok.iter().enumerate() {
        for b in &ok[i + 1..] {
            let (db, dp) = (b.bias.abs() - a.bias.abs(), b.sph_peak - a.sph_peak);
            if db.abs() <= 1e-6 || dp == 0.0 {
                continue;
            }
            if (db > 0.0) == (dp < 0.0) {
                concordant += 1;
            } else {
                discordant += 1;
            }
        }
    }
    (concordant, discordant)
}

fn reading_sph_h(s: &Study, m: &Metrics) -> String {
    let runs = h_runs(s, m);
    if runs.iter().all(|r| !r.sph_peak.is_finite()) {
        return String::new();
    }
    let (concordant, discordant) = bias_pairs(&runs);
    let gspm: Vec<f64> = runs
        .iter()
        .map(|r| r.gspm_peak)
        .filter(|p| p.is_finite())
        .collect();
    let sph: Vec<f64> = runs
        .iter()
        .map(|r| r.sph_peak)
        .filter(|p| p.is_finite())
        .collect();
    let (g_lo, g_hi) = (
        gspm.iter().copied().fold(f64::INFINITY, f64::min),
        gspm.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    );
    let sph_lo = sph.iter().copied().fold(f64::INFINITY, f64::min);
    let verdict = if discordant == 0 && concordant > 0 {
        "over these runs SPH's peak falls as the kernel over-count grows.".to_string()
    } else {
        format!(
            "SPH's peak does not follow the kernel over-count: of the {} pairs of finished runs with different \
             over-counts, {discordant} put the higher peak on the larger over-count, so the bias does not set the \
             peak.",
            concordant + discordant
        )
    };
    format!(
        "- **SPH and h0** (sensitivity runs, N = {}, at {} us, the base burn): h0/dx with the cubic spline's \
         lattice sum dx W and SPH's peak (GPa): {}. {} The paper-form GSPM's peak over the same h0/dx lies in \
         [{:.2}, {:.2}] GPa{}.\n",
        s.p.sensitivity_particles,
        us(s.late),
        joined(&runs, |r| format!(
            "{} ({:.4}) {}",
            round6(r.ratio),
            1.0 + r.bias,
            if r.sph_peak.is_finite() {
                fixed(r.sph_peak, 2)
            } else {
                "broke down".into()
            }
        )),
        verdict,
        g_lo,
        g_hi,
        if g_hi < sph_lo {
            ", below every SPH peak"
        } else {
            ""
        }
    )
}

/// The quantities whose L1 orders the particle-number study fits.
const ORDER_QUANTITIES: [&str; 6] = ["p", "rho", "v", "p.all", "rho.all", "v.all"];

/// `q order [lo, hi]` for each quantity of `v` whose interval lies above 0 (`falls`) or below.
fn measurable(m: &Metrics, v: &str, falls: bool) -> Vec<String> {
    ORDER_QUANTITIES
        .iter()
        .filter(|q| {
            let k = format!("{v}.order.l1.{q}");
            if falls {
                m.g(&format!("{k}.ci_low")) > 0.0
            } else {
                m.g(&format!("{k}.ci_high")) < 0.0
            }
        })
        .map(|q| format!("{q} {}", m.order(&format!("{v}.order.l1.{q}"))))
        .collect()
}

fn reading_convergence(s: &Study, m: &Metrics) -> String {
    let fams = families(s.p);
    let set = joined(&fams, |f| format!("{} at N = {:?}", f.label(), f.ns));
    let p_orders = joined(&fams, |f| {
        format!(
            "{} {}",
            f.label(),
            m.order(&format!("{}.order.l1.p", f.key))
        )
    });
    let falling: Vec<String> = fams
        .iter()
        .filter_map(|fam| {
            let f = measurable(m, &fam.key, true);
            (!f.is_empty()).then(|| format!("{}: {}", fam.label(), f.join(", ")))
        })
        .collect();
    let rising: Vec<String> = fams
        .iter()
        .filter_map(|fam| {
            let f = measurable(m, &fam.key, false);
            (!f.is_empty()).then(|| format!("{}: {}", fam.label(), f.join(", ")))
        })
        .collect();
    let mut out = format!(
        "- **Convergence** over the particle-number study's methods ({set}), L1 errors at t_end against dx. \
         Orders of p behind the front (95 % CI): {p_orders}. {}",
        if falling.is_empty() {
            "No error of these methods falls measurably with N (no interval is wholly positive)."
                .to_string()
        } else {
            format!(
                "Errors that fall measurably with N (the interval is wholly positive): {}.",
                falling.join("; ")
            )
        }
    );
    if !rising.is_empty() {
        out.push_str(&format!(
            " Errors that grow measurably: {}.",
            rising.join("; ")
        ));
    }
    let supersonic_converging: Vec<String> = fams
        .iter()
        .filter(|f| {
            m.g(&format!("{}.flat_top.sonic_excess", f.key)) < 0.0
                && m.g(&format!("{}.order.l1.p.ci_low", f.key)) > 0.0
        })
        .map(|f| {
            format!(
                "{} (u + c - D = {:+.0} m/s)",
                f.label(),
                m.g(&format!("{}.flat_top.sonic_excess", f.key))
            )
        })
        .collect();
    if !supersonic_converging.is_empty() {
        out.push_str(&format!(
            " A flow supersonic behind the front does not by itself stop convergence: {} {} it and {} L1(p) \
             falls.",
            supersonic_converging.join(", "),
            if supersonic_converging.len() == 1 { "has" } else { "have" },
            if supersonic_converging.len() == 1 { "its" } else { "their" }
        ));
    }
    out.push('\n');
    out
}

fn reading_fluctuation(s: &Study, m: &Metrics) -> String {
    let times = fluctuation_times(s.p);
    let stat = |v: &str, q: &str| {
        let k = format!("{v}_over_sph.fluctuation.{q}");
        let n = m.g(&format!("{k}.settings"));
        let holds = m.g(&format!("{k}.holds_fraction"));
        format!(
            "{} / SPH, {q}: median {:.3}, worst {:.3} (at {} us), smaller than SPH's at {:.0} of {:.0} times",
            label(v),
            m.g(&format!("{k}.median")),
            m.g(&format!("{k}.worst")),
            round6(m.g(&format!("{k}.worst_time_us"))),
            (holds * n).round(),
            n
        )
    };
    let keys = ["gspm", "gspm-conservative"].into_iter().filter(|v| {
        m.m.contains_key(&format!("{v}_over_sph.fluctuation.p.median"))
    });
    let smoother_always: Vec<String> = keys
        .clone()
        .filter(|v| m.g(&format!("{v}_over_sph.fluctuation.p.holds_fraction")) >= 1.0)
        .map(label)
        .collect();
    let lines: Vec<String> = keys.flat_map(|v| [stat(v, "p"), stat(v, "rho")]).collect();
    if lines.is_empty() {
        return String::new();
    }
    format!(
        "- **Fluctuation** behind the front over {} times from {} to {} us (table *fluctuation over time*): {}. \
         {} At the late snapshot alone: {}.\n",
        times.len(),
        us(times[0]),
        us(*times.last().expect("not empty")),
        lines.join("; "),
        if smoother_always.is_empty() {
            "Neither GSPM form's pressure is smoother than SPH's at every time sampled: the ratio depends on \
             when the snapshot is taken, so the paper's claim is not borne out as a property of the scheme."
                .to_string()
        } else {
            format!(
                "{} is smoother than SPH in p at every time sampled.",
                smoother_always.join(", ")
            )
        },
        m.list("fluctuation.p", &|v| sci(v)),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::methods::{GspmForm, Scheme};

    #[test]
    fn the_measurement_prose_follows_the_scene() {
        // 0.1 m at 6930 m/s: the fronts reach the ends at 14.43 us
        let text = measurements(&TntSlab::default());
        assert!(text.contains("nothing reaches the ends before the fronts do, at 14.43 us"));
        assert!(text.contains("(|x| <= D t - 4 h0,") && text.contains("|x| <= 0.8 c t;"));
        // a slab half as long, detonated off centre at x = 0.01 m: 0.04 m / 6930 m/s = 5.77 us
        let short = TntSlab {
            domain: (-0.05, 0.05),
            detonation_point: 0.01,
            ..TntSlab::default()
        };
        let text = measurements(&short);
        assert!(text.contains("the fronts do, at 5.77 us"), "{text}");
        assert!(text.contains("from x = 0.01 out to the particle"));
    }
    use crate::verify::catalog;
    use crate::verify::studies::Study;

    #[test]
    fn variant_names() {
        assert_eq!(variant_options("sph").unwrap().scheme, Scheme::Sph);
        let c = variant_options("gspm-conservative").unwrap();
        assert_eq!(
            (c.scheme, c.gspm_form),
            (Scheme::Gspm, GspmForm::Conservative)
        );
        assert!(c.evolve_smoothing_length);
        assert!(variant_options("gspm-fast").is_err());
        let bad = toml::from_str::<Params>("variants = [\"nope\"]").unwrap_err();
        assert!(bad.to_string().contains("'nope'"), "{bad}");
        let late = Params {
            snapshots: vec![20e-6],
            ..Params::default()
        };
        assert!(
            TntSlabStudy::validate(&late)
                .unwrap_err()
                .to_string()
                .contains("t_end")
        );
    }

    #[test]
    fn quick_study_produces_every_checked_metric_and_passes_its_gates() {
        let file =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("verification/tnt-slab.toml");
        let study = catalog::load_file(&file).unwrap();
        let params: Params = toml::Value::Table(study.effective_parameters(true))
            .try_into()
            .unwrap();
        let result = run(&params, "tnt-slab").unwrap();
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

    /// A history of peak pressures `p` at times `t` (us), the rest of the metrics empty.
    fn history(points: &[(f64, f64)]) -> Vec<DetonationMetrics> {
        points
            .iter()
            .map(|&(t, p)| DetonationMetrics {
                time: t * 1e-6,
                errors: BTreeMap::new(),
                behind_particles: 0,
                peaks: crate::problems::tnt_slab::measure::Peaks {
                    p,
                    v: 0.0,
                    rho: 0.0,
                    e: 0.0,
                },
                front_position_error: None,
                fronts: (None, None),
                plateau: None,
                fluctuation: None,
                flat_top: None,
                peak_state: None,
            })
            .collect()
    }

    #[test]
    fn similarity_compares_n_at_t_with_2n_at_half_t_where_comparable() {
        let mut r = Report::new();
        // N = 250 at 2 and 4 us against N = 500 at 1 and 2 us; N = 1000 is not a double of 250
        let h = vec![
            (250, history(&[(1.0, 5.0), (2.0, 10.0), (4.0, 20.0)])),
            (500, history(&[(1.0, 10.0), (2.0, 20.5)])),
            (1000, history(&[(1.0, 20.5)])),
        ];
        let all = similarity(&mut r, "x", &h, 100.0, &|_, _| true);
        // (250, 2) ~ (500, 1): 0; (250, 4) ~ (500, 2): 0.5; (500, 2) ~ (1000, 1): 0
        assert_eq!(all.pairs, 3);
        assert!((all.max_diff - 0.005).abs() < 1e-15, "{}", all.max_diff);
        assert_eq!(r.metrics["x.similarity.pairs"], 3.0);
        // nothing comparable: no pairs, and the gate on the pair count would fail
        let none = similarity(&mut r, "y", &h, 100.0, &|_, _| false);
        assert_eq!((none.pairs, none.max_diff), (0, 0.0));
        // only the coarse times the rule lets through
        let early = similarity(&mut r, "z", &h, 100.0, &|_, t| t < 3e-6);
        assert_eq!((early.pairs, early.max_diff), (2, 0.0));
    }
}
