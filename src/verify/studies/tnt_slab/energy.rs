//! The energy budget (figure 14) and where the energy goes: the audited rates of change at
//! the front and behind it, and the paper form's loss at the front.

use super::comparison::{MainComparison, variant_key};
use super::params::{Params, label, peak_spacing, variant_options};
use super::setting::Setting;
use super::{Done, Study, us};
use crate::particles::Particles;
use crate::problems::tnt_slab::measure::{
    END_BAND_H0, EnergyBudget, EnergySources, energy_sources, exact_kinetic_energy,
};
use crate::problems::tnt_slab::{FRONT_BAND_H0, PAPER_E0_PER_VOLUME_GJ};
use crate::report::plot::{Chart, Series, SeriesStyle};
use crate::report::{Report, sci};
use crate::verify::studies::MetricNames;

/// Kinetic energy per unit mass of the exact solution at 29 times from 0 to `t_end`.
type ExactKinetic = Vec<(f64, f64)>;

/// The energy section's results: figure 14's lines, the drift of every variant, the audited
/// rates of every main run and what the paper-form GSPM's reading quotes.
#[derive(Debug, Clone)]
pub(super) struct Energy {
    /// Figure 14 of each GSPM form that ran through: the form and its lines.
    figures: Vec<(&'static str, Vec<Series>)>,
    /// The relative drift of the total energy of every variant that ran through.
    drift: Vec<Series>,
    /// The audited rates of every main run with a peak time audited.
    pub(super) rows: Vec<RatesRow>,
    /// The exact rate, +-(kinetic energy at the end)/t_end, in % of E(0) per us.
    exact_rate: f64,
    /// What the paper-form GSPM's reading quotes, when it ran and was audited.
    gspm: Option<GspmFront>,
}

/// Where the paper-form GSPM's front is when the reading explains its loss.
#[derive(Debug, Clone)]
struct GspmFront {
    /// Its audited rates.
    rates: RatesRow,
    /// The relative change of its total energy over the run.
    final_relative_change: f64,
    /// When the fronts first reach an end (s).
    arrival: f64,
    /// The largest pressure jump at the front and its velocity ([`largest_jump`]).
    jump: Option<(f64, f64)>,
}

/// The energy section of the study `s`, from the main comparison `main`.
pub(super) fn evaluate(s: &Study, main: &MainComparison) -> Energy {
    let (p, scene) = (s.p, &s.set.scene);
    let exact_k: ExactKinetic = (0..=28)
        .map(|k| {
            let t = p.t_end * k as f64 / 28.0;
            (
                t,
                exact_kinetic_energy(scene, &s.reference, t, 4000) / scene.particles().total_mass(),
            )
        })
        .collect();
    let figures = ["gspm", "gspm-conservative"]
        .into_iter()
        .filter_map(|v| {
            let run = main.ran(v)?;
            Some((v, energy_series(scene.e0, &run.budget, &exact_k)))
        })
        .collect();
    let rows: Vec<RatesRow> = p
        .variants
        .iter()
        .filter_map(|v| {
            let run = main.ran(v)?;
            let d = s.find(v, p.particles)?;
            energy_sources_row(s, v, d, &run.budget)
        })
        .collect();
    let exact_rate =
        100.0 * exact_k.last().map(|e| e.1).unwrap_or(f64::NAN) / scene.e0 / (p.t_end * 1e6);
    let gspm = rows.iter().find(|row| row.variant == "gspm").map(|rates| {
        let (left, right) = scene.arrival_at_ends();
        let jump = s
            .find("gspm", p.particles)
            .and_then(|d| d.snapshot(s.set.late))
            .and_then(|st| largest_jump(st, scene.detonation_point));
        GspmFront {
            rates: rates.clone(),
            final_relative_change: main
                .ran("gspm")
                .map_or(f64::NAN, |r| r.values.final_relative_change),
            arrival: left.min(right),
            jump,
        }
    });
    Energy {
        figures,
        drift: drift_series(p, main),
        rows,
        exact_rate,
        gspm,
    }
}

fn stride(len: usize) -> usize {
    (len / 300).max(1)
}

/// The relative drift of the total energy of every main variant that ran through.
fn drift_series(p: &Params, main: &MainComparison) -> Vec<Series> {
    p.variants
        .iter()
        .filter_map(|v| main.ran(v).map(|run| (v, &run.budget)))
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
        .collect()
}

/// The energy section: figure 14, the drifts, where the energy goes and its reading.
pub(super) fn energy_section(p: &Params, set: &Setting, name: &str, e: &Energy, r: &mut Report) {
    let scene = &set.scene;
    r.push(&format!(
        "## Energy budget (figure 14)\n\nInternal, kinetic and total energy per unit mass at every whole time level \
         (every step), N = {}. Per initial volume multiply by rho0 = {} kg/m^3: the initial {:.4} MJ/kg is \
         {:.4} GJ/m^3, the paper's \"{PAPER_E0_PER_VOLUME_GJ}\".\n\n",
        p.particles,
        scene.jwl.rho0,
        scene.e0 / 1e6,
        scene.jwl.rho0 * scene.e0 / 1e9
    ));
    for (v, series) in &e.figures {
        let chart = Chart {
            title: format!("Energy per unit mass, {} (N = {})", label(v), p.particles),
            x_label: "t (us)".into(),
            y_label: "energy per unit mass (MJ/kg)".into(),
            series: series.clone(),
            ..Chart::default()
        };
        r.chart(&chart, &format!("{}-energy-{v}.svg", name));
    }
    let chart = Chart {
        title: format!("|E(t) - E(0)| / E(0), N = {}", p.particles),
        x_label: "t (us)".into(),
        y_label: "relative drift of the total energy (dimensionless)".into(),
        log_y: true,
        series: e.drift.clone(),
        ..Chart::default()
    };
    r.chart(&chart, &format!("{}-energy-drift.svg", name));
    energy_sources_section(p, e, r);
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

/// The metrics of the audited rates of one variant, when a peak time could be audited, in
/// the order [`energy_sources_row`] writes them (the first only with two times or more, the
/// audit only for a measurable change).
const RATE_METRICS: [&str; 8] = [
    "energy_rate.late_over_early",
    "energy_rate.ends_max_per_us",
    "energy_rate.total_per_us",
    "energy_rate.front_per_us",
    "energy_rate.behind_per_us",
    "energy_audit.integrated_rate_over_change",
    "energy.kinetic_change_over_exact",
    "energy.internal_change_over_exact",
];

/// The metrics of the energy section: the audited rates of every main variant that ran
/// through.
pub(super) fn energy_metrics(m: &mut MetricNames, variants: &[String]) {
    for v in variants {
        m.extend_measured(RATE_METRICS.map(|what| variant_key(v, what)));
    }
}

/// Mean rates of change of the energy, in % of E(0) per us: total, kinetic term, internal
/// term, at the front, behind it.
#[derive(Debug, Clone, Copy)]
pub(super) struct EnergyRates {
    pub(super) total: f64,
    kinetic: f64,
    internal: f64,
    pub(super) front: f64,
    pub(super) behind: f64,
}

/// The audited energy rates of one main run over the peak times, and the changes of its
/// kinetic and internal energy over the exact ones.
#[derive(Debug, Clone)]
pub(super) struct RatesRow {
    /// The variant.
    pub(super) variant: String,
    /// The mean rates.
    pub(super) rates: EnergyRates,
    /// The largest |rate| within [`END_BAND_H0`] h0 of an end.
    ends: f64,
    /// The mean rate over the second half of the times over the first half (two times or more).
    late_over_early: Option<f64>,
    /// The audited rate integrated over the run over the budget's change (a measurable change).
    audit: Option<f64>,
    /// The kinetic energy's change over the exact.
    kinetic_change: f64,
    /// The internal energy's change over the exact.
    internal_change: f64,
}

/// Where the energy goes: the table of rates and, for the paper-form GSPM, its reading.
fn energy_sources_section(p: &Params, e: &Energy, r: &mut Report) {
    let exact_rate = e.exact_rate;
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
    let rows: Vec<Vec<String>> = e.rows.iter().map(|row| rates_row(r, row)).collect();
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
    if let Some(g) = &e.gspm {
        r.push(&gspm_energy_reading(g, exact_rate));
    }
}

/// The audited energy rates of one variant over the peak times; `None` when no peak time
/// could be audited.
fn energy_sources_row(s: &Study, v: &str, d: &Done, b: &EnergyBudget) -> Option<RatesRow> {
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
    let avg = |x: &[EnergySources]| x.iter().map(|s| s.total).sum::<f64>() / x.len() as f64;
    let late_over_early =
        (half > 0).then(|| avg(&sources[sources.len() - half..]) / avg(&sources[..half]));
    // the audited rate, integrated over the run, against the budget's change (for schemes
    // that change the energy measurably)
    let change = b.final_relative_change;
    let audit = (change.abs() > 1e-3).then(|| rates.total * p.t_end * 1e6 / change);
    let k_exact = b.exact_final_kinetic_per_mass(&d.scene, &s.reference);
    let dk = b.kinetic_per_mass.last().unwrap_or(&f64::NAN) - b.kinetic_per_mass[0];
    let di = b.internal_per_mass.last().unwrap_or(&f64::NAN) - b.internal_per_mass[0];
    Some(RatesRow {
        variant: v.to_string(),
        rates,
        ends,
        late_over_early,
        audit,
        kinetic_change: dk / k_exact,
        internal_change: di / -k_exact,
    })
}

/// One variant's row of the table *where the energy goes*, with its metrics.
fn rates_row(r: &mut Report, row: &RatesRow) -> Vec<String> {
    let (v, rates) = (row.variant.as_str(), &row.rates);
    let [
        late_over_early,
        ends_key,
        total_key,
        front_key,
        behind_key,
        audit_key,
        kinetic_key,
        internal_key,
    ] = RATE_METRICS.map(|what| variant_key(v, what));
    if let Some(x) = row.late_over_early {
        r.metric(late_over_early, x);
    }
    r.metric(ends_key, row.ends);
    r.metric(total_key, rates.total);
    r.metric(front_key, rates.front);
    r.metric(behind_key, rates.behind);
    if let Some(x) = row.audit {
        r.metric(audit_key, x);
    }
    r.metric(kinetic_key, row.kinetic_change);
    r.metric(internal_key, row.internal_change);
    let pct = |x: f64| format!("{:+.3} %", 100.0 * x);
    vec![
        label(v),
        pct(rates.total),
        pct(rates.kinetic),
        pct(rates.internal),
        pct(rates.front),
        pct(rates.behind),
        format!("{} %", sci(100.0 * row.ends)),
        format!("{:+.2} / {:+.2}", row.kinetic_change, row.internal_change),
    ]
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

fn gspm_energy_reading(g: &GspmFront, exact_rate: f64) -> String {
    let (rates, arrival) = (&g.rates.rates, g.arrival);
    let (jump_gpa, jump_velocity) = g.jump.map_or(("n/a".into(), "n/a".into()), |(dp, u)| {
        (
            crate::verify::studies::prose::about(dp / 1e9),
            crate::verify::studies::prose::about(u),
        )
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
        100.0 * g.final_relative_change,
        100.0 * rates.total,
        g.rates.late_over_early.unwrap_or(f64::NAN),
        100.0 * rates.front,
        100.0 * rates.behind,
        sci(100.0 * g.rates.ends),
        arrival * 1e6,
        100.0 * rates.internal,
        100.0 * rates.kinetic,
        exact_rate,
        exact_rate,
    )
}
