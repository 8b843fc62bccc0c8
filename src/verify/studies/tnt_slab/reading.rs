//! The report's reading: what the metrics of the main comparison, the sensitivity runs and
//! the particle-number study say.

use super::fluctuation::fluctuation_times;
use super::jobs::sorted_times;
use super::params::label;
use super::particle_number::order_key;
use super::quoted::Metrics;
use super::{Study, corrected, families, us};
use crate::kernel::lattice_sum;
use crate::report::{fixed, joined, round6, sci};
use std::collections::BTreeMap;

pub(super) fn reading(s: &Study, m: &BTreeMap<String, f64>) -> String {
    let m = Metrics::new(m, s.p.variants.iter().map(|v| v.to_string()).collect());
    let mut out = format!(
        "## Reading\n\nStatements about the methods below cover the main comparison's methods ({}; N = {}, late \
         snapshot {} us) unless a bullet names another set.\n\n",
        joined(&m.variants, |v| label(v)),
        s.p.particles,
        us(s.set.late)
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
        s.set.cj.p / 1e9,
        s.set.weak_p_gpa(),
        s.set.scene.detonation_speed,
        s.set.g3p / 1e9,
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
    let base = s.set.scene.h0 / s.set.scene.dx();
    let w = round6(s.set.scene.burn_width / s.set.scene.dx());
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
        us(s.set.late),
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
            let k = order_key(v, q);
            if falls {
                m.g(&format!("{k}.ci_low")) > 0.0
            } else {
                m.g(&format!("{k}.ci_high")) < 0.0
            }
        })
        .map(|q| format!("{q} {}", m.order(&order_key(v, q))))
        .collect()
}

fn reading_convergence(s: &Study, m: &Metrics) -> String {
    let fams = families(s.p);
    let set = joined(&fams, |f| format!("{} at N = {:?}", f.label(), f.ns));
    let p_orders = joined(&fams, |f| {
        format!("{} {}", f.label(), m.order(&order_key(&f.key, "p")))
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
                && m.g(&crate::report::ci_low_key(&order_key(&f.key, "p"))) > 0.0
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
