//! The report's reading: what the main comparison, the sensitivity runs and the
//! particle-number study say. [`evaluate`] makes every judgement the bullets state (which
//! orders fall or grow measurably, which fronts are supersonic, whether SPH's peak follows
//! the kernel's over-count); [`reading`] only writes them.

use super::corrected::{self, Corrected};
use super::family::{FamilyOrder, FamilyResult, order_text};
use super::flat_top_sweep::{FlatTopSweep, flat_tops, supersonic_text};
use super::fluctuation::{AtN, fluctuation_times, over_n};
use super::jobs::sorted_times;
use super::like_for_like;
use super::params::{Params, label};
use super::sections::Sections;
use super::sensitivity::SensitivityRun;
use super::us;
use crate::evaluation::verdict::{Limits, Verdict};
use crate::kernel::lattice_sum;
use crate::report::{fixed, joined, round6, sci};

/// Whether an error falls or grows measurably with N.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Trend {
    /// The 95 % interval of its order lies wholly above 0.
    Falls,
    /// The 95 % interval of its order lies wholly below 0.
    Grows,
    /// Neither, or no interval.
    Unclear,
}

/// The trend of an error by its observed order: the interval rule
/// ([`Limits::verdict`]) refutes "the error does not fall" (order <= 0) when the whole
/// interval lies above 0, and "the error does not grow" (order >= 0) when it lies below.
pub(super) fn trend(order: Option<&FamilyOrder>) -> Trend {
    let Some((slope, lo, hi)) = order.map(FamilyOrder::triple) else {
        return Trend::Unclear;
    };
    if !(lo.is_finite() && hi.is_finite()) {
        return Trend::Unclear;
    }
    let refuted = |limits: Limits| limits.verdict(slope, Some((lo, hi))) == Verdict::Fail;
    if refuted(Limits {
        min: None,
        max: Some(0.0),
    }) {
        Trend::Falls
    } else if refuted(Limits {
        min: Some(0.0),
        max: None,
    }) {
        Trend::Grows
    } else {
        Trend::Unclear
    }
}

/// SPH's peak and the kernel over-count at each `h0/dx` of the sensitivity runs.
#[derive(Debug, Clone, Copy)]
pub(super) struct HRun {
    ratio: f64,
    bias: f64,
    sph_peak: f64,
    gspm_peak: f64,
}

/// What the bullet *SPH and h0* concludes over the sensitivity runs.
#[derive(Debug, Clone)]
pub(super) struct SphAndH {
    /// SPH's and GSPM's peak at each `h0/dx`.
    runs: Vec<HRun>,
    /// Pairs of finished runs ordered as the bias predicts, and the other way.
    concordant: usize,
    discordant: usize,
    /// The range of the paper-form GSPM's peaks (GPa).
    gspm_range: (f64, f64),
    /// Whether every GSPM peak lies below every SPH peak.
    gspm_below_sph: bool,
}

/// The reading's judgements.
#[derive(Debug, Clone)]
pub(super) struct Reading {
    /// Whether the flow behind every main front with a flat top is supersonic relative to it.
    all_supersonic: bool,
    /// SPH's peak against the kernel's over-count, when a sensitivity run of SPH finished.
    sph_and_h: Option<SphAndH>,
    /// Per family (index into the particle-number families), the quantities of
    /// [`ORDER_QUANTITIES`] whose errors fall measurably, and those that grow.
    falling: Vec<(usize, Vec<&'static str>)>,
    rising: Vec<(usize, Vec<&'static str>)>,
    /// Families whose main front is supersonic behind (u + c - D < 0) and whose L1(p)
    /// falls measurably, with u + c - D.
    supersonic_converging: Vec<(usize, f64)>,
    /// The GSPM forms whose fluctuation of p over SPH's is measured, and those smoother
    /// than SPH in p at every time sampled.
    fluctuation_forms: Vec<&'static str>,
    smoother_always: Vec<&'static str>,
    /// The same ratio at every N of the particle-number study, over its peak times.
    fluctuation_over_n: Vec<AtN>,
    /// The main comparison's methods' flat tops over the particle-number study, from the late
    /// time on.
    flat_tops: Vec<FlatTopSweep>,
    /// The corrected reading's judgements.
    corrected: Corrected,
    /// The candidates that share their settings with another method.
    like_for_like: Vec<like_for_like::Group>,
}

/// The quantities whose L1 orders the particle-number study fits.
const ORDER_QUANTITIES: [&str; 6] = ["p", "rho", "v", "p.all", "rho.all", "v.all"];

/// The reading's judgements over the sections `s`.
pub(super) fn evaluate(p: &Params, s: &Sections) -> Reading {
    let sonic = |v: &str| {
        s.main
            .ran(v)
            .and_then(|r| r.flat_top)
            .map_or(f64::NAN, |f| f[1])
    };
    let all_supersonic = p
        .variants
        .iter()
        .filter_map(|v| s.main.ran(v).and_then(|r| r.flat_top))
        .all(|f| f[1] < 0.0);
    let fams = &s.particle_number.families;
    let by_trend = |want: Trend| -> Vec<(usize, Vec<&'static str>)> {
        fams.iter()
            .enumerate()
            .filter_map(|(i, f)| {
                let qs: Vec<&'static str> = ORDER_QUANTITIES
                    .into_iter()
                    .filter(|q| trend(f.order(q)) == want)
                    .collect();
                (!qs.is_empty()).then_some((i, qs))
            })
            .collect()
    };
    let supersonic_converging = fams
        .iter()
        .enumerate()
        .filter(|(_, f)| sonic(&f.key) < 0.0 && trend(f.order("p")) == Trend::Falls)
        .map(|(i, f)| (i, sonic(&f.key)))
        .collect();
    let fluctuation_forms: Vec<&'static str> = ["gspm", "gspm-conservative"]
        .into_iter()
        .filter(|v| {
            s.fluctuation
                .as_ref()
                .is_some_and(|f| f.stat(v, "p").is_some())
        })
        .collect();
    let from = fluctuation_times(p).first().copied().unwrap_or(0.0);
    let fluctuation_over_n = over_n(&s.particle_number, from);
    let smoother_always = fluctuation_forms
        .iter()
        .copied()
        .filter(|v| {
            let at_main = s
                .fluctuation
                .as_ref()
                .and_then(|f| f.stat(v, "p"))
                .is_some_and(|st| st.holds_fraction >= 1.0);
            let at_every_n = fluctuation_over_n
                .iter()
                .filter(|a| a.variant == *v)
                .all(|a| a.stat.holds_fraction >= 1.0);
            at_main && at_every_n
        })
        .collect();
    Reading {
        all_supersonic,
        sph_and_h: sph_and_h(p, s),
        falling: by_trend(Trend::Falls),
        rising: by_trend(Trend::Grows),
        supersonic_converging,
        fluctuation_forms,
        smoother_always,
        fluctuation_over_n,
        flat_tops: flat_tops(&p.variants, &s.particle_number, s.set.late),
        corrected: corrected::evaluate(p, s),
        like_for_like: like_for_like::evaluate(p),
    }
}

/// The peak of the sensitivity run of `v` at `h0/dx = ratio` with the base burn width `w`
/// (cells) and the frozen sound speed, NaN where it did not reach the late time (the last
/// such run, as its metric is written).
fn sensitivity_peak(runs: &[SensitivityRun], v: &str, ratio: f64, w: f64) -> f64 {
    runs.iter()
        .rev()
        .filter(|r| {
            let (h, width, frozen) = r.model();
            r.variant == v && frozen && round6(h) == round6(ratio) && round6(width) == w
        })
        .find_map(|r| r.outcome.as_ref().ok())
        .map_or(f64::NAN, |(m, _)| m.peaks.p / 1e9)
}

/// SPH's peak against the kernel's over-count at each `h0/dx` of the sensitivity runs.
fn sph_and_h(p: &Params, s: &Sections) -> Option<SphAndH> {
    let scene = &s.set.scene;
    let base = scene.h0 / scene.dx();
    let w = round6(scene.burn_width / scene.dx());
    let mut ratios = p.sensitivity_h_ratios.clone();
    ratios.push(base);
    let runs: Vec<HRun> = sorted_times(ratios)
        .into_iter()
        .map(|ratio| HRun {
            ratio,
            bias: lattice_sum(ratio) - 1.0,
            sph_peak: sensitivity_peak(&s.sensitivity, "sph", ratio, w),
            gspm_peak: sensitivity_peak(&s.sensitivity, "gspm", ratio, w),
        })
        .collect();
    if runs.iter().all(|r| !r.sph_peak.is_finite()) {
        return None;
    }
    let (concordant, discordant) = bias_pairs(&runs);
    let finite = |f: fn(&HRun) -> f64| -> Vec<f64> {
        runs.iter().map(f).filter(|p| p.is_finite()).collect()
    };
    let (gspm, sph) = (finite(|r| r.gspm_peak), finite(|r| r.sph_peak));
    let gspm_range = (
        gspm.iter().copied().fold(f64::INFINITY, f64::min),
        gspm.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    );
    let sph_lo = sph.iter().copied().fold(f64::INFINITY, f64::min);
    Some(SphAndH {
        gspm_below_sph: gspm_range.1 < sph_lo,
        runs,
        concordant,
        discordant,
        gspm_range,
    })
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

/// `<label> <value>` for every method of the main comparison that has `value`.
fn list(
    p: &Params,
    s: &Sections,
    value: impl Fn(&super::comparison::MainRun) -> Option<f64>,
    fmt: &dyn Fn(f64) -> String,
) -> String {
    let with: Vec<(String, f64)> = p
        .variants
        .iter()
        .filter_map(|v| s.main.ran(v).and_then(&value).map(|x| (v.to_string(), x)))
        .collect();
    joined(with, |(v, x)| format!("{} {}", label(&v), fmt(x)))
}

/// The reading's text.
pub(super) fn reading(p: &Params, s: &Sections, rd: &Reading) -> String {
    let main_value = |v: &str, f: fn(&super::comparison::MainRun) -> Option<f64>| {
        s.main.ran(v).and_then(f).unwrap_or(f64::NAN)
    };
    let mut out = format!(
        "## Reading\n\nStatements about the methods below cover the main comparison's methods ({}; N = {}, late \
         snapshot {} us) unless a bullet names another set.\n\n",
        joined(&p.variants, |v| label(v.as_str())),
        p.particles,
        us(s.set.late)
    );
    out.push_str(&format!(
        "- **Energy.** Largest relative drift of the total: {}. SPH and the conservative GSPM exchange energy \
         pairwise, so what they show is the leapfrog's error; the paper-form GSPM ends {:+.1} % away from its \
         initial energy, far from the paper's claim (see the claims table): the table *where the energy goes* puts \
         the loss at the front and in the internal-energy equation (eq. 23); from the coarsest to the finest N of \
         the particle-number study its drift changes by a factor {:.3}.{}\n",
        list(p, s, |r| Some(r.values.max_relative_drift), &|v| sci(v)),
        100.0 * main_value("gspm", |r| Some(r.values.final_relative_change)),
        s.particle_number
            .family("gspm")
            .and_then(|f| f.trends)
            .map_or(f64::NAN, |t| t.drift_ratio),
        drift_sweep_text(p, s),
    ));
    out.push_str(&reading_peak(p, s, rd));
    out.push_str(&reading_sph_h(p, s, rd));
    out.push_str(&reading_convergence(s, rd));
    out.push_str(&corrected::reading(p, s, &rd.corrected));
    out.push_str(&like_for_like::reading(s, &rd.like_for_like));
    out.push_str(&reading_fluctuation(p, s, rd));
    let density = |r: &super::comparison::MainRun| r.flat_top.map(|f| f[2]);
    out.push_str(&format!(
        "- **The conservative GSPM** conserves energy, but its density is integrated with the interface velocity \
         v* (`src/methods/gspm.rs`), whose pressure-jump term is large at the front, so the density stops \
         following the particles: at the middle of the flat top rho_i times the mean spacing of its two \
         neighbours over m_i is {:.3} (SPH {:.3}, GSPM paper {:.3}), which lowers its pressure there and in the plateau \
         (error {:+.1} %).{}\n",
        main_value("gspm-conservative", density),
        main_value("sph", density),
        main_value("gspm", density),
        100.0 * main_value("gspm-conservative", |r| r.late.plateau.map(|pl| pl.p_relative_error)),
        density_sweep_text(&rd.flat_tops, &us(s.set.late)),
    ));
    out
}

/// The range of each main-comparison method's largest energy drift over the runs of its
/// particle-number family that reached their end.
fn drift_sweep_text(p: &Params, s: &Sections) -> String {
    let ranges: Vec<(String, Vec<usize>, f64, f64)> = p
        .variants
        .iter()
        .filter_map(|v| s.particle_number.family(v))
        .filter_map(|f| {
            let ran: Vec<(usize, f64)> = f
                .runs
                .iter()
                .filter_map(|o| match o {
                    super::family::FamilyOutcome::Ran(r) => Some((r.n, r.drift)),
                    super::family::FamilyOutcome::Failed(..) => None,
                })
                .collect();
            let lo = ran.iter().map(|r| r.1).fold(f64::INFINITY, f64::min);
            let hi = ran.iter().map(|r| r.1).fold(f64::NEG_INFINITY, f64::max);
            (!ran.is_empty()).then(|| (f.key.clone(), ran.iter().map(|r| r.0).collect(), lo, hi))
        })
        .collect();
    if ranges.is_empty() {
        return String::new();
    }
    let each = joined(ranges, |(v, ns, lo, hi)| {
        format!(
            "{} {} to {} (N = {})",
            label(&v),
            sci(lo),
            sci(hi),
            joined(&ns, |n| n.to_string())
        )
    });
    format!(
        " Over the particle-number study's runs that reached their end, the largest drift ranges: {each}."
    )
}

/// The range of the flat top's density over its spacing over the particle-number study,
/// each method's, from `from_us` (us) on.
fn density_sweep_text(sweeps: &[FlatTopSweep], from_us: &str) -> String {
    if sweeps.is_empty() {
        return String::new();
    }
    let each = joined(sweeps, |s| {
        let (lo, hi) = s.density_range();
        let below = s.points.iter().filter(|p| p.3 < 1.0).count();
        format!(
            "{} {} to {} (below 1 at {below} of {} runs and times)",
            label(&s.variant),
            fixed(lo, 3),
            fixed(hi, 3),
            s.points.len()
        )
    });
    format!(
        " Over the particle-number study's N and its peak times from {from_us} us on, that ratio ranges: {each}; \
         where it is not below 1 this cause does not apply."
    )
}

fn reading_peak(p: &Params, s: &Sections, rd: &Reading) -> String {
    let set = &s.set;
    format!(
        "- **C-J peak** at the late time: {} GPa, against {:.2} GPa (the C-J state of this JWL set), {} GPa (the \
         weak detonation a front forced at D = {} m/s would leave) and the paper's {:.2} GPa (the gamma-law \
         estimate). Behind each numerical front the pressure stays on a flat top (defined under the main table) \
         of width (relative to the exact profile's {:.2} mm) {}, with u + c - D at its middle of {} m/s: {}{}\n",
        list(p, s, |r| Some(r.values.peak_p_gpa), &|v| fixed(v, 2)),
        set.cj.p / 1e9,
        set.weak_p_gpa(),
        set.scene.detonation_speed,
        set.g3p / 1e9,
        set.flat_exact * 1e3,
        list(p, s, |r| r.flat_top.map(|f| f[0]), &|v| fixed(v, 1)),
        list(p, s, |r| r.flat_top.map(|f| f[1]), &|v| format!("{v:+.0}")),
        if rd.all_supersonic {
            "the flow behind each of these fronts is supersonic relative to it, as behind a weak detonation, so the \
             Taylor wave cannot reach the front and a constant state grows between them."
        } else {
            "not every front is supersonic behind (see the table)."
        },
        supersonic_text(&rd.flat_tops, &us(s.set.late)),
    )
}

fn reading_sph_h(p: &Params, s: &Sections, rd: &Reading) -> String {
    let Some(h) = &rd.sph_and_h else {
        return String::new();
    };
    let (concordant, discordant) = (h.concordant, h.discordant);
    let verdict = format!(
        "Of the {} pairs of finished runs with different over-counts, {concordant} put the lower peak on the \
         larger over-count, as the bias of summation density predicts, and {discordant} the higher one. The \
         order of the peaks is all these runs show: they do not measure how much of the peak's variation the \
         bias accounts for.",
        concordant + discordant
    );
    format!(
        "- **SPH and h0** (sensitivity runs, N = {}, at {} us, the base burn): h0/dx with the cubic spline's \
         lattice sum dx W and SPH's peak (GPa): {}. {} The paper-form GSPM's peak over the same h0/dx lies in \
         [{:.2}, {:.2}] GPa{}.\n",
        p.sensitivity_particles,
        us(s.set.late),
        joined(&h.runs, |r| format!(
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
        h.gspm_range.0,
        h.gspm_range.1,
        if h.gspm_below_sph {
            ", below every SPH peak"
        } else {
            ""
        }
    )
}

/// `label: q order [lo, hi], ...` for each family and its quantities `qs`.
fn trend_text(fams: &[FamilyResult], which: &[(usize, Vec<&'static str>)]) -> Vec<String> {
    which
        .iter()
        .map(|(i, qs)| {
            let f = &fams[*i];
            let parts: Vec<String> = qs
                .iter()
                .map(|q| format!("{q} {}", order_text(f.order(q))))
                .collect();
            format!("{}: {}", f.label, parts.join(", "))
        })
        .collect()
}

fn reading_convergence(s: &Sections, rd: &Reading) -> String {
    let fams = &s.particle_number.families;
    let set = joined(fams, |f| format!("{} at N = {:?}", f.label, f.ns));
    let p_orders = joined(fams, |f| {
        format!("{} {}", f.label, order_text(f.order("p")))
    });
    let (falling, rising) = (trend_text(fams, &rd.falling), trend_text(fams, &rd.rising));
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
    let supersonic_converging: Vec<String> = rd
        .supersonic_converging
        .iter()
        .map(|(i, sonic)| format!("{} (u + c - D = {sonic:+.0} m/s)", fams[*i].label))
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

fn reading_fluctuation(p: &Params, s: &Sections, rd: &Reading) -> String {
    let times = fluctuation_times(p);
    let Some(f) = &s.fluctuation else {
        return String::new();
    };
    let stat = |v: &str, q: &str| {
        let nan = f64::NAN;
        let st = f.stat(v, q);
        let n = st.map_or(nan, |st| st.points.len() as f64);
        let holds = st.map_or(nan, |st| st.holds_fraction);
        format!(
            "{} / SPH, {q}: median {:.3}, worst {:.3} (at {} us), smaller than SPH's at {:.0} of {:.0} times",
            label(v),
            st.map_or(nan, |st| st.median),
            st.map_or(nan, |st| st.worst.0),
            round6(st.map_or(nan, |st| st.worst.1 * 1e6)),
            (holds * n).round(),
            n
        )
    };
    let lines: Vec<String> = rd
        .fluctuation_forms
        .iter()
        .flat_map(|v| [stat(v, "p"), stat(v, "rho")])
        .collect();
    if lines.is_empty() {
        return String::new();
    }
    let over_n = joined(&rd.fluctuation_over_n, |a| {
        let k = a.stat.points.len() as f64;
        format!(
            "{} at N = {}: smaller at {:.0} of {k:.0} times (median {:.3})",
            label(a.variant),
            a.n,
            (a.stat.holds_fraction * k).round(),
            a.stat.median
        )
    });
    let over_n = if rd.fluctuation_over_n.is_empty() {
        String::new()
    } else {
        format!(
            " Over N (the particle-number study's runs, their peak times from {} us on), the ratio in p: {over_n}.",
            us(times[0])
        )
    };
    format!(
        "- **Fluctuation** behind the front over {} times from {} to {} us (table *fluctuation over time*, N = {}): \
         {}.{over_n} {} At the late snapshot alone: {}.\n",
        times.len(),
        us(times[0]),
        us(*times.last().expect("not empty")),
        p.particles,
        lines.join("; "),
        if rd.smoother_always.is_empty() {
            "Neither GSPM form's pressure is smoother than SPH's at every time and every N sampled: the ratio \
             depends on when the snapshot is taken and on N, so the paper's claim is not borne out as a property \
             of the scheme."
                .to_string()
        } else {
            format!(
                "{} is smoother than SPH in p at every time and every N sampled.",
                rd.smoother_always
                    .iter()
                    .map(|v| label(v))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        },
        list(p, s, |r| r.late.fluctuation.map(|f| f.p), &|v| sci(v)),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::measure::order::{OrderFit, observed_order};

    /// An order `slope [lo, hi]` of L1(p) as a family records it.
    fn order(fit: Result<OrderFit, crate::measure::order::OrderError>) -> FamilyOrder {
        FamilyOrder {
            q: "p".into(),
            hs: vec![],
            es: vec![],
            fit,
            work: None,
        }
    }

    fn with_interval(slope: f64, lo: f64, hi: f64) -> FamilyOrder {
        order(Ok(OrderFit {
            slope,
            intercept: 0.0,
            ci95: Some((lo, hi)),
            std_error: None,
            points: 3,
            pairwise: vec![],
        }))
    }

    #[test]
    fn an_error_falls_or_grows_measurably_only_when_its_whole_interval_says_so() {
        let t = |slope, lo, hi| trend(Some(&with_interval(slope, lo, hi)));
        assert_eq!(t(0.7, 0.5, 0.9), Trend::Falls);
        assert_eq!(t(-0.7, -0.9, -0.5), Trend::Grows);
        assert_eq!(t(0.2, -0.1, 0.5), Trend::Unclear);
        // strictly: an interval touching 0 is not wholly positive or negative
        assert_eq!(t(0.2, 0.0, 0.4), Trend::Unclear);
        assert_eq!(t(-0.2, -0.4, 0.0), Trend::Unclear);
        // no interval (two points) or no fit
        let two = observed_order(&[1.0, 0.5], &[1.0, 0.25]).unwrap();
        assert_eq!(trend(Some(&order(Ok(two)))), Trend::Unclear);
        let none = observed_order(&[1.0], &[1.0]);
        assert_eq!(trend(Some(&order(none))), Trend::Unclear);
        assert_eq!(trend(None), Trend::Unclear);
    }
}
