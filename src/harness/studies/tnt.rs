//! The TNT slab study (paper section 5.3, figures 12-18): SPH, CSPM and GSPM (the paper's form
//! and the conservative variant) against the exact detonation reference; the energy budget and
//! where the paper form loses energy; the particle-number study with peaks every microsecond;
//! L1 errors and their observed orders; the sensitivity to the burn model.

use super::StudyResult;
use crate::harness::plot::{Chart, Series, SeriesStyle, render_svg};
use crate::harness::report::{fixed, round6, sci, table};
use crate::harness::tnt_case::run_record;
use crate::integrator::run::RunRecord;
use crate::material::BurnSoundSpeed;
use crate::measure::order::observed_order;
use crate::methods::{GspmForm, Scheme, SchemeOptions};
use crate::neighbors::SearchMethod;
use crate::particles::Particles;
use crate::problems::tnt_slab::TntSlab;
use crate::problems::tnt_slab::measure::{
    DetonationMetrics, EnergyBudget, EnergySources, energy_sources, exact_flat_top_width,
    exact_kinetic_energy, measure, weak_detonation,
};
use crate::problems::tnt_slab::reference::{
    DetonationReference, gamma3_cj_density, gamma3_cj_pressure,
};
use rayon::prelude::*;
use serde::Deserialize;
use std::collections::BTreeMap;

impl super::CheckParams for Params {
    fn check(&self) -> Result<(), String> {
        super::need_two("order_refinement", self.order_refinement.len())?;
        super::need_two("refinement", self.refinement.len())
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
    pub variants: Vec<String>,
    /// Particle counts of the particle-number study.
    pub refinement: Vec<usize>,
    /// Variants of the particle-number study (figures 15-18 are drawn for the first).
    pub refinement_variants: Vec<String>,
    /// Particle counts of the order study of the other variants.
    pub order_refinement: Vec<usize>,
    /// Variants whose L1 orders are measured on `order_refinement` (besides
    /// `refinement_variants` on `refinement`).
    pub order_variants: Vec<String>,
    /// Times of the peak histories (s), figures 15-18.
    pub peak_times: Vec<f64>,
    /// Particles of the burn-model sensitivity runs (0: none).
    pub sensitivity_particles: usize,
    /// Burn ramp widths (in dx) of the sensitivity runs.
    pub sensitivity_burn_cells: Vec<f64>,
    /// `h0 / dx` of the sensitivity runs.
    pub sensitivity_h_ratios: Vec<f64>,
}

impl Default for Params {
    fn default() -> Self {
        Self {
            particles: 1000,
            t_end: 14.4e-6,
            snapshots: vec![4e-6, 12e-6],
            variants: ["sph", "cspm", "gspm", "gspm-conservative"]
                .map(String::from)
                .to_vec(),
            refinement: vec![250, 500, 1000, 2000, 4000],
            refinement_variants: vec!["gspm".into()],
            order_refinement: vec![250, 500, 1000, 2000],
            order_variants: ["gspm-conservative", "sph"].map(String::from).to_vec(),
            peak_times: (1..=14).map(|k| k as f64 * 1e-6).collect(),
            sensitivity_particles: 500,
            sensitivity_burn_cells: vec![0.75, 3.0],
            sensitivity_h_ratios: vec![2.0, 3.0],
        }
    }
}

/// Scheme options of a variant name (`gspm-conservative` is GSPM with the conservative form);
/// `h` evolves by eq. (28).
pub fn variant_options(name: &str) -> Result<SchemeOptions, String> {
    let (scheme, conservative) = match name {
        "sph" => (Scheme::Sph, false),
        "cspm" => (Scheme::Cspm, false),
        "gspm" => (Scheme::Gspm, false),
        "gspm-conservative" => (Scheme::Gspm, true),
        other => {
            return Err(format!(
                "unknown variant '{other}' (known: sph, cspm, gspm, gspm-conservative)"
            ));
        }
    };
    let mut o = TntSlab::options(scheme);
    if conservative {
        o.gspm_form = GspmForm::Conservative;
    }
    Ok(o)
}

fn label(variant: &str) -> String {
    match variant {
        "gspm-conservative" => "GSPM (conservative)".into(),
        "gspm" => "GSPM (paper)".into(),
        other => other.to_uppercase(),
    }
}

/// One run of the study.
struct Job {
    variant: String,
    scene: TntSlab,
    snapshots: Vec<f64>,
    tag: &'static str,
}

struct Done {
    variant: String,
    scene: TntSlab,
    tag: &'static str,
    record: RunRecord,
}

impl Done {
    fn snapshot(&self, t: f64) -> Option<&Particles> {
        self.record
            .snapshots
            .iter()
            .find(|(ts, _)| (ts - t).abs() <= 1e-9 * t)
            .map(|(_, s)| s)
    }
}

fn sorted_times(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    v.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * b.abs());
    v
}

fn check(p: &Params) -> Result<(), String> {
    if p.snapshots.is_empty() {
        return Err("snapshots: at least one time".into());
    }
    for &t in p.snapshots.iter().chain(&p.peak_times) {
        if !(t > 0.0 && t <= p.t_end) {
            return Err(format!(
                "snapshot/peak time {t} is not in (0, t_end = {}]",
                p.t_end
            ));
        }
    }
    for v in p
        .variants
        .iter()
        .chain(&p.refinement_variants)
        .chain(&p.order_variants)
    {
        variant_options(v)?;
    }
    for &n in p
        .refinement
        .iter()
        .chain(&p.order_refinement)
        .chain([&p.particles])
    {
        let mut s = TntSlab::with_particles(n);
        s.t_end = p.t_end;
        s.validate().map_err(|e| format!("particles = {n}: {e}"))?;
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

fn chart_or_skip(chart: &Chart, file: &str, md: &mut String, charts: &mut Vec<(String, String)>) {
    if let Ok(svg) = render_svg(chart) {
        md.push_str(&format!("![{}]({file})\n\n", chart.title));
        charts.push((file.to_string(), svg));
    }
}

fn us(t: f64) -> String {
    format!("{}", round6(t * 1e6))
}

/// Run the study.
pub fn run(p: &Params, name: &str) -> Result<StudyResult, String> {
    check(p)?;
    let mut metrics: BTreeMap<String, f64> = BTreeMap::new();
    let mut golden = serde_json::Map::new();
    let mut md = String::new();
    let mut charts = Vec::new();
    let scene_at = |n: usize| {
        let mut s = TntSlab::with_particles(n);
        s.t_end = p.t_end;
        s
    };
    let main_scene = scene_at(p.particles);
    let reference = main_scene.reference().map_err(|e| e.to_string())?;
    let cj = reference.cj();
    let (rho_p, p_p, c_p, _) = reference.plateau();
    let g3p = gamma3_cj_pressure(main_scene.jwl.rho0, main_scene.detonation_speed);
    let weak = weak_detonation(
        &main_scene.jwl,
        main_scene.e0,
        main_scene.detonation_speed,
        main_scene.jwl.rho0 / cj.rho,
    );
    let late = *p.snapshots.last().expect("checked");
    let flat_exact = exact_flat_top_width(&reference, late);
    let all_times = sorted_times(p.snapshots.iter().chain(&p.peak_times).copied().collect());

    // ---- every run, in parallel ----
    let mut jobs = Vec::new();
    for v in &p.variants {
        jobs.push(Job {
            variant: v.clone(),
            scene: main_scene.clone(),
            snapshots: all_times.clone(),
            tag: "main",
        });
    }
    let families: Vec<(&String, &Vec<usize>)> = p
        .refinement_variants
        .iter()
        .map(|v| (v, &p.refinement))
        .chain(p.order_variants.iter().map(|v| (v, &p.order_refinement)))
        .collect();
    for &(v, ns) in &families {
        for &n in ns {
            if n == p.particles && p.variants.contains(v) {
                continue;
            }
            jobs.push(Job {
                variant: v.clone(),
                scene: scene_at(n),
                snapshots: sorted_times(p.peak_times.clone()),
                tag: "refinement",
            });
        }
    }
    if p.sensitivity_particles > 0 {
        for v in ["sph", "gspm", "gspm-conservative"] {
            let base = scene_at(p.sensitivity_particles);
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
                    scene: s,
                    snapshots: vec![late],
                    tag: "sensitivity",
                });
            }
        }
    }
    // biggest first, for load balance
    jobs.sort_by_key(|j| std::cmp::Reverse(j.scene.particles * j.scene.particles));
    let done: Vec<Done> = jobs
        .into_par_iter()
        .map(|j| {
            let options = variant_options(&j.variant).expect("checked");
            let record = run_record(&j.scene, options, &j.snapshots, SearchMethod::Sorted);
            Done {
                variant: j.variant,
                scene: j.scene,
                tag: j.tag,
                record,
            }
        })
        .collect();
    let find = |v: &str, n: usize| {
        done.iter().find(|d| {
            d.variant == v && d.scene.particles == n && (d.tag == "main" || d.tag == "refinement")
        })
    };

    // ---- setup ----
    md.push_str(&format!(
        "A 0.2 m TNT slab on [-0.1, 0.1] m detonated at x = 0 (the paper's section 5.3). {} particles at the centres \
         of equal cells (dx = {} m), at rest, rho0 = {} kg/m^3, e = e0 = {:.4e} J/kg everywhere from t = 0 (the chemical \
         energy is in e from the start, so internal + kinetic energy must stay constant); LLNL JWL set A = {:.4e} Pa, \
         B = {:.4e} Pa, R1 = {}, R2 = {}, omega = {} (eq. 27 with e per unit mass); free ends.\n\n",
        p.particles,
        main_scene.dx(),
        main_scene.jwl.rho0,
        main_scene.e0,
        main_scene.jwl.a,
        main_scene.jwl.b,
        main_scene.jwl.r1,
        main_scene.jwl.r2,
        main_scene.jwl.omega
    ));
    md.push_str(
        "**Modelling choices** (the paper is silent on them; `src/scenes/tnt_slab.rs`, `src/material.rs`):\n\n\
         - *Programmed burn*: fronts leave x_d = 0 at t = 0 at D = 6930 m/s. Particle i burns with the linear ramp \
         F_i = clamp((D t - |X_i - x_d|)/w + 1/2, 0, 1) of its **initial** position X_i (a Lagrangian label: the \
         explosive ahead of the front is at rest, so nothing depends on how a scheme moves unburnt particles); \
         p_i = F_i p_JWL(rho_i, e_i). The ramp is centred on the particle (half burnt when the front passes its \
         centre) and w = 1.5 dx, the 1.5 cells of Wilkins' lighting-time burn as hydrocodes use it; the front takes \
         w/D to cross a particle. The two particles next to x = 0 start with F = 1/6: that is the initiation.\n\
         - *Sound speed* of a partly burnt particle: the adiabatic one of F p_JWL at frozen F, \
         c^2 = F((dp/drho)_e + F p (dp/de)_rho / rho^2). It vanishes with F, so the unreacted explosive is \
         pressureless with zero impedance, as in the reference (p0 = 0): neither SPH's viscosity nor GSPM's interface \
         solver (eqs 15-17) can load it before the front arrives. The alternative (the products' sound speed for every \
         particle) is in the sensitivity table.\n\
         - *Smoothing length*: h0 = 1.5 dx, evolved by eq. (28) for every scheme.\n\
         - *Time step*: dt = 1e-9 s at N = 1000 (the paper's) and dt = 1e-9 (1000/N) s in general, so dt/dx and the \
         Courant number (c + |v|) dt / h (about 0.03 at the C-J state) are the same at every N.\n\
         - *Schemes*: SPH as in Liu & Liu (summation density, Monaghan viscosity alpha = beta = 1); CSPM eqs 11-13 \
         (continuity density, no viscosity); GSPM (paper) eqs 18-23; GSPM (conservative) the pairwise antisymmetric \
         exchange through p*, v* of `src/schemes/gspm.rs`. All-pairs and sorted neighbour searches give identical \
         pairs; the sorted one is used.\n\n",
    );
    md.push_str(&format!(
        "**Reference** (`src/reference/detonation.rs`): the C-J state of this JWL set on its Hugoniot, p_cj = {:.4} GPa, \
         rho_cj = {:.1} kg/m^3, u_cj = {:.1} m/s, e_cj = {:.4e} J/kg, D_cj = {:.1} m/s; the Taylor wave along the \
         isentrope through it down to the plateau at rest, p = {:.4} GPa, rho = {:.1} kg/m^3, filling |x| < c t with \
         c = {:.1} m/s. The paper's 19.57 GPa and 2173 kg/m^3 are the gamma = 3 estimates rho0 D^2/4 = {:.4} GPa and \
         4 rho0/3 = {:.1} kg/m^3. The fronts are placed at D t; since D = 6930 m/s is {:.1} m/s above D_cj, the \
         reference puts a C-J sliver between the Taylor wave's head and the front. Note: a front *forced* at D > D_cj \
         is a weak detonation, whose state (the Rayleigh line at D crossing the Hugoniot on the weak side) is \
         p = {} GPa, rho = {} kg/m^3; near the C-J point that state moves as the square root of the speed excess, so \
         a numerical front whose effective speed exceeds D_cj by a few tens of m/s already sits 2-3 GPa below \
         p_cj (see the reading below).\n\n",
        cj.p / 1e9,
        cj.rho,
        cj.u,
        cj.e,
        cj.d,
        p_p / 1e9,
        rho_p,
        c_p,
        g3p / 1e9,
        gamma3_cj_density(main_scene.jwl.rho0),
        main_scene.detonation_speed - cj.d,
        weak.map(|w| fixed(w.0 / 1e9, 3)).unwrap_or("n/a".into()),
        weak.map(|w| fixed(w.1, 1)).unwrap_or("n/a".into()),
    ));
    md.push_str(
        "**Measurements** (`src/harness/detonation_metrics.rs`): L1 (volume weighted) and L∞ of p, rho, v *behind the \
         front* (|x| <= D t - 4 h0, two kernel supports behind each front, and clear of the free ends; nothing reaches \
         the ends before the fronts do, at 14.43 us) and over the *whole slab* (front included); peaks max p, max |v|, \
         max rho, max e over all particles; the front position where p falls through p_cj/2 searching from the ends, \
         minus D t (positive: ahead); the plateau, volume-weighted means over |x| <= 0.8 c t; the *fluctuation* of q: \
         on each side, from x = 0 out to the particle of highest pressure the exact profile rises monotonically, so \
         (TV(q) - |q_last - q_first|) / (q_cj - q_plateau) is the spurious variation (0 for a monotone profile), \
         averaged over the two sides.\n\n",
    );
    let reproduce = format!(
        "Reproduce one run: `gspm run tnt-slab --scheme S [--gspm-form conservative] --particles N --snapshots {} --out DIR` \
         (its summary.json holds the same errors, energy block and metrics).\n\n",
        p.snapshots
            .iter()
            .map(|t| format!("{t:e}"))
            .collect::<Vec<_>>()
            .join(",")
    );
    md.push_str(&reproduce);
    metrics.insert("reference.p_cj_gpa".into(), cj.p / 1e9);
    metrics.insert("reference.rho_cj".into(), cj.rho);
    metrics.insert("reference.d_cj".into(), cj.d);
    metrics.insert("reference.flat_top_mm".into(), flat_exact * 1e3);
    golden.insert(
        "reference".into(),
        serde_json::json!({"p_cj": round6(cj.p), "rho_cj": round6(cj.rho), "d_cj": round6(cj.d), "p_plateau": round6(p_p),
            "weak_p": weak.map(|w| round6(w.0))}),
    );

    // ---- main comparison ----
    md.push_str(&format!("## Main comparison, N = {}\n\n", p.particles));
    let mut rows = Vec::new();
    let mut main_metrics: BTreeMap<
        String,
        (DetonationMetrics, Option<DetonationMetrics>, EnergyBudget),
    > = BTreeMap::new();
    for v in &p.variants {
        let Some(d) = find(v, p.particles) else {
            continue;
        };
        if let Some(f) = &d.record.failure {
            rows.push(vec![label(v), format!("failed: {f}")]);
            metrics.insert(format!("{v}.failed"), 1.0);
            continue;
        }
        metrics.insert(format!("{v}.failed"), 0.0);
        let budget = EnergyBudget::new(&d.scene, &d.record.budgets);
        let late_m = measure(
            &d.scene,
            &reference,
            d.snapshot(late).expect("snapshot"),
            late,
        );
        let final_m = d
            .record
            .final_state
            .as_ref()
            .map(|s| measure(&d.scene, &reference, s, p.t_end));
        let key = |k: &str| format!("{v}.{k}");
        metrics.insert(key("energy.max_relative_drift"), budget.max_relative_drift);
        metrics.insert(
            key("energy.final_relative_change"),
            budget.final_relative_change,
        );
        metrics.insert(key("peak_p_gpa"), late_m.peaks.p / 1e9);
        metrics.insert(key("peak_p_over_cj"), late_m.peaks.p / cj.p);
        metrics.insert(key("peak_rho_over_cj"), late_m.peaks.rho / cj.rho);
        metrics.insert(key("peak_v_over_cj"), late_m.peaks.v / cj.u);
        metrics.insert(
            key("peak_p_error_over_cj"),
            (late_m.peaks.p - cj.p).abs() / cj.p,
        );
        metrics.insert(
            key("peak_p_error_over_gamma3"),
            (late_m.peaks.p - g3p).abs() / g3p,
        );
        if let Some(pl) = late_m.plateau {
            metrics.insert(key("plateau.p_relative_error"), pl.p_relative_error);
            metrics.insert(key("plateau.rho_relative_error"), pl.rho_relative_error);
        }
        if let Some(e) = late_m.front_position_error {
            metrics.insert(key("front_position_error_over_dx"), e / d.scene.dx());
        }
        if let Some(f) = late_m.fluctuation {
            metrics.insert(key("fluctuation.p"), f.p);
            metrics.insert(key("fluctuation.rho"), f.rho);
        }
        if let Some(f) = late_m.flat_top {
            metrics.insert(key("flat_top.width_over_exact"), f.width / flat_exact);
            metrics.insert(key("flat_top.sonic_excess"), f.sonic_excess);
            metrics.insert(key("flat_top.density_over_spacing"), f.density_over_spacing);
        }
        if let Some(m) = &final_m {
            for (q, n) in &m.errors {
                metrics.insert(key(&format!("l1.{q}")), n.l1);
            }
            if let Some(f) = m.fluctuation {
                metrics.insert(key("final.fluctuation.p"), f.p);
            }
        }
        let e_exact_k = exact_kinetic_energy(
            &d.scene,
            &reference,
            *budget.time.last().unwrap_or(&0.0),
            20_000,
        ) / budget.mass;
        let k_final = *budget.kinetic_per_mass.last().unwrap_or(&f64::NAN);
        metrics.insert(key("kinetic_over_exact"), k_final / e_exact_k);
        let pm = |m: &DetonationMetrics| fixed(m.peaks.p / 1e9, 3);
        let early_m = p
            .snapshots
            .first()
            .and_then(|&t| d.snapshot(t).map(|s| measure(&d.scene, &reference, s, t)));
        rows.push(vec![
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
        ]);
        golden.insert(
            v.clone(),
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
        main_metrics.insert(v.clone(), (late_m, final_m, budget));
    }
    md.push_str(&format!(
        "Peaks at {} us and {} us; the other columns at the late time ({} us) except the energy drift (whole run), the \
         kinetic energy (at the last level) and L1(p) (at t_end = {} us, behind the front, relative to p_cj).\n\n",
        us(p.snapshots[0]),
        us(late),
        us(late),
        us(p.t_end)
    ));
    md.push_str(&table(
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
        &rows,
    ));
    md.push_str(&format!(
        "\nExact: max p = {:.3} GPa (C-J; weak detonation at D: {} GPa; gamma = 3: {:.3} GPa), max rho = {:.1}, \
         max |v| = {:.1} m/s, flat top {:.2} mm / 0 m/s (u + c = D at the C-J point). *Flat top*: from the particle of \
         highest pressure inward while p stays above 97 % of it, with u + c - D at its middle particle (negative: \
         the flow behind the front is supersonic relative to it, as behind a weak detonation, and the rarefaction \
         cannot reach the front).\n\n",
        cj.p / 1e9,
        weak.map(|w| fixed(w.0 / 1e9, 3)).unwrap_or("n/a".into()),
        g3p / 1e9,
        cj.rho,
        cj.u,
        flat_exact * 1e3
    ));
    for (a, b) in [("gspm", "sph"), ("gspm-conservative", "sph")] {
        for k in [
            "fluctuation.p",
            "fluctuation.rho",
            "peak_p_error_over_cj",
            "peak_p_error_over_gamma3",
        ] {
            if let (Some(x), Some(y)) = (
                metrics.get(&format!("{a}.{k}")).copied(),
                metrics.get(&format!("{b}.{k}")).copied(),
            ) {
                metrics.insert(format!("{a}_over_{b}.{k}"), x / y);
            }
        }
    }

    // ---- profiles, figures 12-13 ----
    md.push_str("## Profiles (figures 12-13)\n\nThe positive half of the slab (the negative half is its mirror image).\n\n");
    let profile_variants: Vec<&String> =
        p.variants.iter().filter(|v| v.as_str() != "cspm").collect();
    for (q, unit, scale) in [("p", "p (GPa)", 1e-9), ("rho", "rho (kg/m^3)", 1.0)] {
        for &t in &p.snapshots {
            let (ex, ey) = exact_profile(&reference, t, |s| if q == "p" { s.p } else { s.rho });
            let mut series = vec![Series {
                label: "exact".into(),
                x: ex.iter().map(|x| x * 100.0).collect(),
                y: ey.iter().map(|y| y * scale).collect(),
                style: SeriesStyle::Dashed,
            }];
            for v in &profile_variants {
                if let Some(s) = find(v, p.particles).and_then(|d| d.snapshot(t)) {
                    let idx: Vec<usize> = (0..s.len()).filter(|&i| s.x[i] >= 0.0).collect();
                    series.push(Series {
                        label: label(v),
                        x: idx.iter().map(|&i| s.x[i] * 100.0).collect(),
                        y: idx
                            .iter()
                            .map(|&i| if q == "p" { s.p[i] } else { s.rho[i] } * scale)
                            .collect(),
                        style: SeriesStyle::Line,
                    });
                }
            }
            let chart = Chart {
                title: format!("{q} at {} us, N = {}", us(t), p.particles),
                x_label: "x (cm)".into(),
                y_label: unit.into(),
                series,
                ..Chart::default()
            };
            chart_or_skip(
                &chart,
                &format!("{name}-{q}-{}us.svg", us(t)),
                &mut md,
                &mut charts,
            );
        }
    }

    // ---- energy ----
    md.push_str(&format!(
        "## Energy budget (figure 14)\n\nInternal, kinetic and total energy per unit mass at every whole time level \
         (every step), N = {}. Per initial volume multiply by rho0 = {} kg/m^3: the initial {:.4} MJ/kg is \
         {:.4} GJ/m^3, the paper's \"6.9927\".\n\n",
        p.particles,
        main_scene.jwl.rho0,
        main_scene.e0 / 1e6,
        main_scene.jwl.rho0 * main_scene.e0 / 1e9
    ));
    let stride = |len: usize| (len / 300).max(1);
    let mut drift_series = Vec::new();
    for v in &p.variants {
        if let Some((_, _, b)) = main_metrics.get(v) {
            let s = stride(b.time.len());
            let e0 = b.total_per_mass[0];
            drift_series.push(Series {
                label: label(v),
                x: b.time.iter().step_by(s).map(|t| t * 1e6).collect(),
                y: b.total_per_mass
                    .iter()
                    .step_by(s)
                    .map(|e| ((e - e0) / e0).abs())
                    .collect(),
                style: SeriesStyle::Line,
            });
        }
    }
    let exact_k: Vec<(f64, f64)> = (0..=28)
        .map(|k| {
            let t = p.t_end * k as f64 / 28.0;
            (
                t,
                exact_kinetic_energy(&main_scene, &reference, t, 4000)
                    / main_scene.particles().total_mass(),
            )
        })
        .collect();
    for v in ["gspm", "gspm-conservative"] {
        let Some((_, _, b)) = main_metrics.get(v) else {
            continue;
        };
        let s = stride(b.time.len());
        let t_us: Vec<f64> = b.time.iter().step_by(s).map(|t| t * 1e6).collect();
        let pick = |x: &[f64]| x.iter().step_by(s).map(|e| e / 1e6).collect::<Vec<_>>();
        let series = vec![
            Series {
                label: "internal".into(),
                x: t_us.clone(),
                y: pick(&b.internal_per_mass),
                style: SeriesStyle::Line,
            },
            Series {
                label: "kinetic".into(),
                x: t_us.clone(),
                y: pick(&b.kinetic_per_mass),
                style: SeriesStyle::Line,
            },
            Series {
                label: "total".into(),
                x: t_us.clone(),
                y: pick(&b.total_per_mass),
                style: SeriesStyle::Line,
            },
            Series {
                label: "exact internal".into(),
                x: exact_k.iter().map(|e| e.0 * 1e6).collect(),
                y: exact_k
                    .iter()
                    .map(|e| (main_scene.e0 - e.1) / 1e6)
                    .collect(),
                style: SeriesStyle::Dashed,
            },
            Series {
                label: "exact kinetic".into(),
                x: exact_k.iter().map(|e| e.0 * 1e6).collect(),
                y: exact_k.iter().map(|e| e.1 / 1e6).collect(),
                style: SeriesStyle::Dashed,
            },
        ];
        let chart = Chart {
            title: format!("Energy per unit mass, {} (N = {})", label(v), p.particles),
            x_label: "t (us)".into(),
            y_label: "MJ/kg".into(),
            series,
            ..Chart::default()
        };
        chart_or_skip(
            &chart,
            &format!("{name}-energy-{v}.svg"),
            &mut md,
            &mut charts,
        );
    }
    let chart = Chart {
        title: format!("|E(t) - E(0)| / E(0), N = {}", p.particles),
        x_label: "t (us)".into(),
        y_label: "relative drift of the total energy".into(),
        log_y: true,
        series: drift_series,
        ..Chart::default()
    };
    chart_or_skip(
        &chart,
        &format!("{name}-energy-drift.svg"),
        &mut md,
        &mut charts,
    );
    // where the paper form's energy goes
    let mut rows = Vec::new();
    let mut source_summary: BTreeMap<String, (f64, f64, f64, f64, f64)> = BTreeMap::new();
    for v in &p.variants {
        let Some(d) = find(v, p.particles) else {
            continue;
        };
        if d.record.failure.is_some() {
            continue;
        }
        let options = variant_options(v).expect("checked");
        let e0 = d.record.budgets[0].total_energy();
        let sources: Vec<EnergySources> = p
            .peak_times
            .iter()
            .filter_map(|&t| {
                d.snapshot(t)
                    .and_then(|s| energy_sources(&d.scene, &options, s, t))
            })
            .collect();
        if sources.is_empty() {
            continue;
        }
        let k = sources.len() as f64;
        let mean =
            |f: &dyn Fn(&EnergySources) -> f64| sources.iter().map(f).sum::<f64>() / k / e0 * 1e-6;
        let (tot, kin, int, front, behind) = (
            mean(&|s| s.total),
            mean(&|s| s.kinetic),
            mean(&|s| s.internal),
            mean(&|s| s.front),
            mean(&|s| s.behind),
        );
        let ends = sources.iter().map(|s| s.ends.abs()).fold(0.0, f64::max) / e0 * 1e-6;
        // steadiness: the mean rate over the second half of the times against the first half
        let half = sources.len() / 2;
        if half > 0 {
            let avg = |x: &[EnergySources]| x.iter().map(|s| s.total).sum::<f64>() / x.len() as f64;
            metrics.insert(
                format!("{v}.energy_rate.late_over_early"),
                avg(&sources[sources.len() - half..]) / avg(&sources[..half]),
            );
        }
        metrics.insert(format!("{v}.energy_rate.ends_max_per_us"), ends);
        source_summary.insert(v.clone(), (tot, kin, int, front, behind));
        metrics.insert(format!("{v}.energy_rate.total_per_us"), tot);
        metrics.insert(format!("{v}.energy_rate.front_per_us"), front);
        metrics.insert(format!("{v}.energy_rate.behind_per_us"), behind);
        let change = metrics
            .get(&format!("{v}.energy.final_relative_change"))
            .copied()
            .unwrap_or(f64::NAN);
        // the audited rate, integrated over the run, against the budget's change (for schemes
        // that change the energy measurably)
        if change.abs() > 1e-3 {
            metrics.insert(
                format!("{v}.energy_audit.integrated_rate_over_change"),
                tot * p.t_end * 1e6 / change,
            );
        }
        let b = &main_metrics[v].2;
        let t_last = *b.time.last().unwrap_or(&0.0);
        let k_exact = exact_kinetic_energy(&d.scene, &reference, t_last, 20_000) / b.mass;
        let dk = b.kinetic_per_mass.last().unwrap_or(&f64::NAN) - b.kinetic_per_mass[0];
        let di = b.internal_per_mass.last().unwrap_or(&f64::NAN) - b.internal_per_mass[0];
        metrics.insert(
            format!("{v}.energy.kinetic_change_over_exact"),
            dk / k_exact,
        );
        metrics.insert(
            format!("{v}.energy.internal_change_over_exact"),
            di / -k_exact,
        );
        rows.push(vec![
            label(v),
            format!("{:+.3} %", 100.0 * tot),
            format!("{:+.3} %", 100.0 * kin),
            format!("{:+.3} %", 100.0 * int),
            format!("{:+.3} %", 100.0 * front),
            format!("{:+.3} %", 100.0 * behind),
            format!("{} %", sci(100.0 * ends)),
            format!("{:+.2} / {:+.2}", dk / k_exact, di / -k_exact),
        ]);
    }
    md.push_str(
        "\n**Where the energy goes.** The semi-discrete rate dE/dt = sum m_i (v_i dv_i/dt + de_i/dt) evaluated on \
         the synchronised state at each peak time (1 us apart) and averaged, in % of E(0) per us: split by term (the \
         work of the momentum equation, sum m v dv/dt, and of the internal-energy equation, sum m de/dt) and in space \
         (particles ahead of the cut |x| = D t - 4 h0, i.e. the front, against those behind it, each corrected by the \
         physical flux p v through the cut so that a correct transfer is not counted; the conservative schemes show \
         the size of what that correction misses). *ends*: the largest |sum| over the particles within 4 h0 of an end. \
         The exact rates are +-(kinetic energy at the end)/t_end = +-{exact_rate} % per us. The last column compares \
         the kinetic and internal changes over the run with the exact ones (1 = exact).\n\n"
            .replace(
                "{exact_rate}",
                &format!(
                    "{:.3}",
                    100.0 * exact_k.last().map(|e| e.1).unwrap_or(f64::NAN) / main_scene.e0
                        / (p.t_end * 1e6)
                ),
            )
            .as_str(),
    );
    md.push_str(&table(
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
    ));
    md.push('\n');
    if let Some(&(tot, kin, int, front, behind)) = source_summary.get("gspm") {
        let exact_rate = 100.0 * exact_k.last().map(|e| e.1).unwrap_or(f64::NAN)
            / main_scene.e0
            / (p.t_end * 1e6);
        let drift = metrics
            .get("gspm.energy.final_relative_change")
            .copied()
            .unwrap_or(f64::NAN);
        md.push_str(&format!(
            "Reading: the paper-form GSPM changes the total energy by {:+.2} % over the run, at a mean {:+.3} % per us \
             (mean rate over the second half of the run / first half = {:.3}: a rate that does not grow with the \
             burnt length belongs to the fronts, whose strength is steady in 1D), {:+.3} % per us of it ahead of \
             the cut (the fronts) against {:+.3} % behind it, at most {} % per us within 4 h0 of the free ends (the \
             fronts reach them only at 14.43 us). By term, its internal-energy equation (eq. 23) takes {:+.3} % per us \
             while its momentum equation (eq. 22) gives the kinetic energy {:+.3} % (exact: -{:.3} % and +{:.3} %). \
             The interface velocity v* of eq. (15) that drives eqs (21) and (23) carries the pressure-jump term \
             (p_i - p_j)/(Z_i + Z_j); where p jumps by about 10 GPa between neighbours at the front it is of the \
             order of the particle velocity itself (p/Z is about 1000 m/s), so eq. (23) sees an expansion that the \
             momentum equation (eq. 22), driven by p*, does not pay for.\n\n",
            100.0 * drift,
            100.0 * tot,
            metrics.get("gspm.energy_rate.late_over_early").copied().unwrap_or(f64::NAN),
            100.0 * front,
            100.0 * behind,
            sci(100.0 * metrics.get("gspm.energy_rate.ends_max_per_us").copied().unwrap_or(f64::NAN)),
            100.0 * int,
            100.0 * kin,
            exact_rate,
            exact_rate,
        ));
    }

    // ---- particle-number study ----
    md.push_str(&format!(
        "## Particle-number study (figures 15-18)\n\nN = {:?}, dt = 1e-9 (1000/N) s, h0 = 1.5 dx, w = 1.5 dx; peaks every \
         {} us from {} to {} us.\n\n",
        p.refinement,
        us(p.peak_times.get(1).zip(p.peak_times.first()).map(|(b, a)| b - a).unwrap_or(1e-6)),
        us(p.peak_times[0]),
        us(*p.peak_times.last().unwrap_or(&p.t_end))
    ));
    let peak_fields: [(&str, &str, f64, f64); 4] = [
        ("p", "max p (GPa)", 1e-9, cj.p),
        ("v", "max |v| (m/s)", 1.0, cj.u),
        ("rho", "max rho (kg/m^3)", 1.0, cj.rho),
        ("e", "max e (MJ/kg)", 1e-6, cj.e),
    ];
    let peak_of = |m: &DetonationMetrics, q: &str| match q {
        "p" => m.peaks.p,
        "v" => m.peaks.v,
        "rho" => m.peaks.rho,
        _ => m.peaks.e,
    };
    let mean_peak = |h: &[DetonationMetrics], q: &str| {
        let later = if h.len() > 1 { &h[1..] } else { h };
        later.iter().map(|m| peak_of(m, q)).sum::<f64>() / later.len() as f64
    };
    let mut nstudy_rows = Vec::new();
    let mut order_rows = Vec::new();
    let mut l1_series: BTreeMap<String, Vec<Series>> = BTreeMap::new();
    for &(v, ns) in &families {
        let mut histories: Vec<(usize, Vec<DetonationMetrics>)> = Vec::new();
        let mut dxs = Vec::new();
        let mut l1: BTreeMap<String, Vec<f64>> = BTreeMap::new();
        for &n in ns {
            let Some(d) = find(v, n) else { continue };
            if let Some(f) = &d.record.failure {
                nstudy_rows.push(vec![label(v), n.to_string(), format!("failed: {f}")]);
                continue;
            }
            let hist: Vec<DetonationMetrics> = p
                .peak_times
                .iter()
                .filter_map(|&t| d.snapshot(t).map(|s| measure(&d.scene, &reference, s, t)))
                .collect();
            let Some(final_state) = &d.record.final_state else {
                continue;
            };
            let fm = measure(&d.scene, &reference, final_state, p.t_end);
            dxs.push(d.scene.dx());
            for q in ["p", "rho", "v", "p.all", "rho.all", "v.all"] {
                l1.entry(q.into())
                    .or_default()
                    .push(fm.errors.get(q).map(|e| e.l1).unwrap_or(f64::NAN));
            }
            let last = hist.last();
            let budget = EnergyBudget::new(&d.scene, &d.record.budgets);
            if let Some(m) = last {
                nstudy_rows.push(vec![
                    label(v),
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
                metrics.insert(format!("{v}.n{n}.peak_p_over_cj"), m.peaks.p / cj.p);
                metrics.insert(
                    format!("{v}.n{n}.energy.max_relative_drift"),
                    budget.max_relative_drift,
                );
            }
            golden.insert(
                format!("{v}.n{n}"),
                serde_json::json!({
                    "peaks_p": hist.iter().map(|m| round6(m.peaks.p)).collect::<Vec<_>>(),
                    "peaks_rho": hist.iter().map(|m| round6(m.peaks.rho)).collect::<Vec<_>>(),
                    "l1_p": fm.errors.get("p").map(|e| round6(e.l1)),
                    "drift": round6(budget.max_relative_drift),
                }),
            );
            histories.push((n, hist));
        }
        // trend of the time-averaged peak errors with N (coarsest against finest)
        if let (Some(first), Some(last)) = (histories.first(), histories.last()) {
            for (q, _, _, exact) in peak_fields {
                let (a, b) = (mean_peak(&first.1, q), mean_peak(&last.1, q));
                let (ea, eb) = ((a - exact).abs(), (b - exact).abs());
                metrics.insert(format!("{v}.nstudy.{q}_peak_error_ratio"), eb / ea);
                metrics.insert(format!("{v}.nstudy.finest.{q}_peak_over_exact"), b / exact);
            }
            let drift = |n: usize| {
                find(v, n)
                    .map(|d| EnergyBudget::new(&d.scene, &d.record.budgets).max_relative_drift)
                    .unwrap_or(f64::NAN)
            };
            metrics.insert(
                format!("{v}.nstudy.drift_ratio"),
                drift(last.0) / drift(first.0),
            );
        }
        if Some(v) == p.refinement_variants.first() {
            for (q, unit, scale, exact) in peak_fields {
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
                        label: "gamma = 3 estimate (19.57 GPa)".into(),
                        x: vec![t0, t1],
                        y: vec![g3p * scale; 2],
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
                chart_or_skip(
                    &chart,
                    &format!("{name}-peak-{q}-{v}.svg"),
                    &mut md,
                    &mut charts,
                );
            }
        }
        // observed orders
        for (q, errs) in &l1 {
            let ok: Vec<(f64, f64)> = dxs
                .iter()
                .zip(errs)
                .filter(|(_, e)| e.is_finite() && **e > 0.0)
                .map(|(h, e)| (*h, *e))
                .collect();
            let hs: Vec<f64> = ok.iter().map(|x| x.0).collect();
            let es: Vec<f64> = ok.iter().map(|x| x.1).collect();
            if !q.contains('.') {
                l1_series.entry(q.clone()).or_default().push(Series {
                    label: label(v),
                    x: hs.clone(),
                    y: es.clone(),
                    style: SeriesStyle::LineAndPoints,
                });
            }
            let key = format!("{v}.order.l1.{q}");
            match observed_order(&hs, &es) {
                Ok(fit) => {
                    let (lo, hi) = super::record_order(&mut metrics, &mut golden, key, &fit);
                    order_rows.push(vec![
                        label(v),
                        q.clone(),
                        format!("{:.3}", fit.slope),
                        format!("[{lo:.3}, {hi:.3}]"),
                        fit.pairwise
                            .iter()
                            .map(|o| format!("{o:.2}"))
                            .collect::<Vec<_>>()
                            .join(", "),
                        es.iter().map(|e| sci(*e)).collect::<Vec<_>>().join(", "),
                    ]);
                }
                Err(e) => order_rows.push(vec![
                    label(v),
                    q.clone(),
                    format!("no fit: {e}"),
                    String::new(),
                    String::new(),
                    String::new(),
                ]),
            }
        }
    }
    md.push_str(&format!(
        "\nAt the last peak time ({} us); *mean max p* averages the peaks from the second peak time on (the first \
         is still marked by the initiation): the peak of a single snapshot jitters by about +-0.5 GPa with the phase \
         of the burn ramp against the particle spacing.\n\n",
        us(*p.peak_times.last().unwrap_or(&p.t_end))
    ));
    md.push_str(&table(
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
        &nstudy_rows,
    ));
    md.push_str(&format!(
        "\nExact: max p = {:.3} GPa, max |v| = {:.1} m/s, max rho = {:.1} kg/m^3, max e = {:.4} MJ/kg (the C-J state).\n\n",
        cj.p / 1e9,
        cj.u,
        cj.rho,
        cj.e / 1e6
    ));
    md.push_str(&format!(
        "### L1 errors against the exact reference and observed orders\n\nAt t_end = {} us. Order = least-squares slope \
         of log L1 against log dx with its 95 % confidence interval (Student t), and the pairwise orders from coarse to \
         fine. `q` = behind the front (|x| <= D t - 4 h0); `q.all` = the whole slab clear of the ends, front \
         included.\n\n",
        us(p.t_end)
    ));
    md.push_str(&table(
        &[
            "variant",
            "quantity",
            "order",
            "95 % CI",
            "pairwise",
            "L1 (coarse to fine)",
        ],
        &order_rows,
    ));
    md.push('\n');
    for (q, series) in l1_series {
        let chart = Chart {
            title: format!("L1({q}) behind the front at t_end against dx"),
            x_label: "dx (m)".into(),
            y_label: format!("L1({q})"),
            log_x: true,
            log_y: true,
            series,
            ..Chart::default()
        };
        chart_or_skip(&chart, &format!("{name}-l1-{q}.svg"), &mut md, &mut charts);
    }

    // ---- sensitivity ----
    let sens: Vec<&Done> = done.iter().filter(|d| d.tag == "sensitivity").collect();
    if !sens.is_empty() {
        md.push_str(&format!(
            "## Sensitivity to the burn model (N = {}, at {} us)\n\n",
            p.sensitivity_particles,
            us(late)
        ));
        let mut rows = Vec::new();
        for d in &sens {
            let model = format!(
                "h0 = {} dx, w = {} dx, c {}",
                fixed(d.scene.h0 / d.scene.dx(), 1),
                fixed(d.scene.burn_width / d.scene.dx(), 2),
                match d.scene.burn_sound_speed {
                    BurnSoundSpeed::Frozen => "frozen",
                    BurnSoundSpeed::Products => "of the products",
                }
            );
            let Some(s) = d.snapshot(late) else {
                rows.push(vec![label(&d.variant), model, "failed".into()]);
                continue;
            };
            let m = measure(&d.scene, &reference, s, late);
            let b = EnergyBudget::new(&d.scene, &d.record.budgets);
            let tag = format!(
                "sensitivity.{}.h{}.w{}.{}",
                d.variant,
                round6(d.scene.h0 / d.scene.dx()),
                round6(d.scene.burn_width / d.scene.dx()),
                match d.scene.burn_sound_speed {
                    BurnSoundSpeed::Frozen => "frozen",
                    BurnSoundSpeed::Products => "products",
                }
            );
            metrics.insert(format!("{tag}.peak_p_gpa"), m.peaks.p / 1e9);
            if let Some(pl) = m.plateau {
                metrics.insert(
                    format!("{tag}.plateau.p_relative_error"),
                    pl.p_relative_error,
                );
            }
            metrics.insert(
                format!("{tag}.energy.max_relative_drift"),
                b.max_relative_drift,
            );
            rows.push(vec![
                label(&d.variant),
                model,
                fixed(m.peaks.p / 1e9, 3),
                m.plateau
                    .map(|pl| format!("{:+.2} %", 100.0 * pl.p_relative_error))
                    .unwrap_or("n/a".into()),
                m.front_position_error
                    .map(|e| fixed(e / d.scene.dx(), 2))
                    .unwrap_or("n/a".into()),
                m.fluctuation.map(|f| sci(f.p)).unwrap_or("n/a".into()),
                sci(b.max_relative_drift),
            ]);
        }
        md.push_str(&table(
            &[
                "variant",
                "burn model",
                "max p (GPa)",
                "plateau p error",
                "front error / dx",
                "fluctuation p",
                "max energy drift",
            ],
            &rows,
        ));
        md.push('\n');
    }
    md.push_str(&reading(&metrics, cj.p, weak.map(|w| w.0)));
    Ok(StudyResult {
        metrics,
        markdown: md,
        charts,
        golden: serde_json::Value::Object(golden),
    })
}

fn reading(m: &BTreeMap<String, f64>, p_cj: f64, weak: Option<f64>) -> String {
    let g = |k: &str| m.get(k).copied().unwrap_or(f64::NAN);
    let variants = ["sph", "cspm", "gspm", "gspm-conservative"];
    let names = ["SPH", "CSPM", "GSPM (paper)", "GSPM (conservative)"];
    let list = |key: &str, fmt: &dyn Fn(f64) -> String| {
        variants
            .iter()
            .zip(names)
            .filter(|(v, _)| m.contains_key(&format!("{v}.{key}")))
            .map(|(v, n)| format!("{n} {}", fmt(g(&format!("{v}.{key}")))))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut out = String::from("## Reading\n\n");
    out.push_str(&format!(
        "- **Energy.** Largest relative drift of the total: {}. SPH and the conservative GSPM exchange energy \
         pairwise, so what they show is the leapfrog's error; the paper-form GSPM ends {:+.1} % away from its \
         initial energy, far from the paper's 0.01 %: the table *where the energy goes* puts the loss at the front \
         and in the internal-energy equation (eq. 23); from the coarsest to the finest N of the particle-number \
         study its drift changes by a factor {:.3}.\n",
        list("energy.max_relative_drift", &|v| sci(v)),
        100.0 * g("gspm.energy.final_relative_change"),
        g("gspm.nstudy.drift_ratio"),
    ));
    out.push_str(&format!(
        "- **C-J peak** at the late time: {} GPa, against {:.2} GPa (the C-J state of this JWL set), {} GPa (the \
         weak detonation a front forced at D = 6930 m/s would leave) and the paper's 19.57 GPa. Behind every \
         numerical front the pressure stays within 3 % of its peak over a width of (relative to the exact profile's \
         {:.2} mm) {}, \
         with u + c - D at its middle of {} m/s: {}\n",
        list("peak_p_gpa", &|v| fixed(v, 2)),
        p_cj / 1e9,
        weak.map(|w| fixed(w / 1e9, 2)).unwrap_or("n/a".into()),
        g("reference.flat_top_mm"),
        list("flat_top.width_over_exact", &|v| fixed(v, 1)),
        list("flat_top.sonic_excess", &|v| format!("{v:+.0}")),
        if variants
            .iter()
            .filter_map(|v| m.get(&format!("{v}.flat_top.sonic_excess")))
            .all(|&x| x < 0.0)
        {
            "the flow behind each front is supersonic relative to it, as behind a weak detonation, so the Taylor \
             wave cannot reach the front and a constant state grows between them. A weak detonation's state slides \
             down the Hugoniot as the square root of the excess of the front's effective speed over D_cj, so small, \
             resolution-independent biases of a scheme's fluxes at the front move the peak by GPa."
        } else {
            "not every front is supersonic behind (see the table)."
        }
    ));
    let sph15 = g("sensitivity.sph.h1.5.w1.5.frozen.peak_p_gpa");
    let sph2 = g("sensitivity.sph.h2.w1.5.frozen.peak_p_gpa");
    let sph3 = g("sensitivity.sph.h3.w1.5.frozen.peak_p_gpa");
    if sph15.is_finite() {
        out.push_str(&format!(
            "- **SPH and h0.** The cubic spline at h0 = 1.5 dx over-counts the density by 0.41 % (sum dx W = \
             1.0041; it is exactly 1 at h0 = dx and 2 dx). In the sensitivity runs SPH's peak is {:.2} GPa at \
             h0 = 1.5 dx, {:.2} at 2 dx and {:.2} at 3 dx (plateau error {:+.2} %, {:+.2} %, {:+.2} %), while the \
             paper-form GSPM's stays at {:.2}, {:.2}, {:.2} GPa: SPH's deficit is the paper's h0 = 1.5 dx, \
             GSPM's is the scheme.\n",
            sph15,
            sph2,
            sph3,
            100.0 * g("sensitivity.sph.h1.5.w1.5.frozen.plateau.p_relative_error"),
            100.0 * g("sensitivity.sph.h2.w1.5.frozen.plateau.p_relative_error"),
            100.0 * g("sensitivity.sph.h3.w1.5.frozen.plateau.p_relative_error"),
            g("sensitivity.gspm.h1.5.w1.5.frozen.peak_p_gpa"),
            g("sensitivity.gspm.h2.w1.5.frozen.peak_p_gpa"),
            g("sensitivity.gspm.h3.w1.5.frozen.peak_p_gpa"),
        ));
    }
    let ordered: Vec<&str> = ["gspm", "gspm-conservative", "sph"]
        .into_iter()
        .filter(|v| m.contains_key(&format!("{v}.order.l1.p")))
        .collect();
    let falling: Vec<String> = ordered
        .iter()
        .filter(|v| g(&format!("{v}.order.l1.p.ci_low")) > 0.0)
        .map(|v| label(v))
        .collect();
    out.push_str(&format!(
        "- **Convergence.** Observed L1 orders of p behind the front (95 % CI): {}. {}\n",
        ordered
            .iter()
            .map(|v| format!(
                "{} {:.2} [{:.2}, {:.2}]",
                label(v),
                g(&format!("{v}.order.l1.p")),
                g(&format!("{v}.order.l1.p.ci_low")),
                g(&format!("{v}.order.l1.p.ci_high"))
            ))
            .collect::<Vec<_>>()
            .join(", "),
        if falling.is_empty() {
            "No error falls measurably with N: with h0 = 1.5 dx fixed and a front whose structure scales with dx, \
             the numerical solutions approach their own weak-detonation profiles, not the reference.".to_string()
        } else {
            format!(
                "Only {} fall measurably with N (the confidence interval excludes 0).",
                falling.join(", ")
            )
        }
    ));
    out.push_str(&format!(
        "- **Fluctuation** of p behind the front: {}; GSPM (paper) / SPH = {:.3}, GSPM (conservative) / SPH = {:.3}. \
         GSPM's profiles are smoother, as the paper says, but the same dissipation flattens its top far below \
         the C-J pressure; CSPM, without viscosity, oscillates most.\n",
        list("fluctuation.p", &|v| sci(v)),
        g("gspm_over_sph.fluctuation.p"),
        g("gspm-conservative_over_sph.fluctuation.p"),
    ));
    out.push_str(&format!(
        "- **The conservative GSPM** conserves energy, but its density is integrated with the interface velocity \
         v* (drho_i/dt = 2 rho_i sum V_j (v_i - v*) dW), whose pressure-jump term is large at the front, so the \
         density stops following the particles: at the middle of the flat top rho_i (x_i+1 - x_i-1) / (2 m_i) = \
         {:.3} (SPH {:.3}, GSPM paper {:.3}), which lowers its pressure there and in the plateau (error {:+.1} %).\n",
        g("gspm-conservative.flat_top.density_over_spacing"),
        g("sph.flat_top.density_over_spacing"),
        g("gspm.flat_top.density_over_spacing"),
        100.0 * g("gspm-conservative.plateau.p_relative_error"),
    ));
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::harness::catalog;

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
        let bad = Params {
            variants: vec!["nope".into()],
            ..Params::default()
        };
        assert!(run(&bad, "x").is_err());
        let late = Params {
            snapshots: vec![20e-6],
            ..Params::default()
        };
        assert!(run(&late, "x").unwrap_err().contains("t_end"));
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
}
