//! The corrected reading of the TNT study (issue 14), built from the study's typed results:
//! the error floor of each method that does not converge and what sets it, why CSPM loses
//! energy and oscillates, where each front's peak state lies against the Rayleigh line and the
//! products' Hugoniot, and what forcing the front at `D` rather than `D_cj` changes.
//! [`evaluate`] selects the families each bullet names; [`reading`] only writes them.

use super::family::{FamilyResult, order_text};
use super::params::{Params, variant_options};
use super::sections::Sections;
use super::{Family, families};
use crate::evaluation::verdict::Verdict;
use crate::kernel::lattice_sum;
use crate::methods::DensityForm;
use crate::problems::tnt_slab::FRONT_BAND_H0;
use crate::report::{fixed, joined, round6, sci};

/// What the corrected reading's bullets select: indices into the particle-number families.
#[derive(Debug, Clone)]
pub(super) struct Corrected {
    /// The main scene's `h0/dx` (rounded), the lattice sum's excess there and the pressure
    /// bias (%) it gives the plateau through its stiffness.
    base: f64,
    bias: f64,
    p_bias_percent: f64,
    /// The families (no candidates) whose order misses, each with whether it uses summation
    /// density and the share of its floor the plateau's offset accounts for
    /// ([`plateau_share`]).
    stalled: Vec<(usize, bool, f64)>,
    /// The candidates, each with the lattice sum's excess at its finest N.
    candidates: Vec<(usize, f64)>,
    /// CSPM's family and its N with an oscillation recorded.
    cspm: Option<(usize, Vec<usize>)>,
    /// The families with a peak state at the finest N, each on the weak side (less dense
    /// than `rho_cj`) or not.
    front_states: Vec<(usize, bool)>,
    /// The families whose finest peak over `p_cj` exceeds the weak detonation's.
    above_weak: Vec<usize>,
}

fn uses_summation(f: &Family) -> bool {
    variant_options(&f.variant.to_string()).is_ok_and(|v| v.density == DensityForm::Summation)
}

/// The corrected reading's selections over the sections `s`.
pub(super) fn evaluate(p: &Params, s: &Sections) -> Corrected {
    let fams = &s.particle_number.families;
    let scene = &s.set.scene;
    let base = round6(scene.h0 / scene.dx());
    let stalled = families(p)
        .iter()
        .zip(fams)
        .enumerate()
        .filter(|(_, (f, r))| f.candidate.is_none() && r.judged.order_verdict() == Verdict::Fail)
        .map(|(i, (f, r))| (i, uses_summation(f), plateau_share(s, r)))
        .collect();
    let candidates = families(p)
        .iter()
        .enumerate()
        .filter_map(|(i, f)| f.candidate.map(|c| (i, f, c)))
        .map(|(i, f, c)| {
            let finest = f.ns.last().copied().unwrap_or(0);
            (i, lattice_sum(c.h_ratio_at(base, finest)) - 1.0)
        })
        .collect();
    let cspm = fams.iter().position(|f| f.key == "cspm").map(|i| {
        let f = &fams[i];
        let ns =
            f.ns.iter()
                .copied()
                .filter(|&n| f.ran(n).is_some_and(|r| r.at_late.is_some()))
                .collect();
        (i, ns)
    });
    let front_states = fams
        .iter()
        .enumerate()
        .filter_map(|(i, f)| f.finest_peak_state.map(|ps| (i, ps[0] < 1.0)))
        .collect();
    let above_weak = s.set.weak.map_or(vec![], |(weak_p, _, _)| {
        (0..fams.len())
            .filter(|&i| finest_peak_over_cj(&fams[i]) > weak_p / s.set.cj.p)
            .collect()
    });
    let bias = lattice_sum(base) - 1.0;
    Corrected {
        base,
        bias,
        p_bias_percent: 100.0 * bias * s.setup.stiffness,
        stalled,
        candidates,
        cspm,
        front_states,
        above_weak,
    }
}

/// The share of L1(p) behind the front that the plateau's mean offset accounts for, at the
/// last peak time of the family's finest run that reached it: the offset `|p - p_plateau|`
/// (the plateau's volume-weighted mean against the exact one) over the quiescent region
/// `|x| < c_plateau t`, over L1(p) over the measured region `|x| <= D t - 4 h0` (the exact
/// profile's half-widths: L1 is a volume-weighted mean). NaN without such a run.
fn plateau_share(s: &Sections, f: &FamilyResult) -> f64 {
    let scene = &s.set.scene;
    let (_, p_plateau, c_plateau, _) = s.setup.plateau;
    let last = f.ns.iter().rev().find_map(|&n| {
        let run = f.ran(n)?;
        let m = &run.last.as_ref()?.m;
        Some((n, m.clone()))
    });
    let Some((n, m)) = last else {
        return f64::NAN;
    };
    let (Some(plateau), Some(l1)) = (m.plateau, m.errors.get("p").map(|e| e.l1)) else {
        return f64::NAN;
    };
    let h0 = scene.h0 / scene.dx() * (scene.domain.1 - scene.domain.0) / n as f64;
    let measured = scene.detonation_speed * m.time - FRONT_BAND_H0 * h0;
    let quiescent = c_plateau * m.time;
    (plateau.p_relative_error.abs() * p_plateau * quiescent) / (l1 * measured)
}

/// The finest N's peak over `p_cj` (NaN without one).
fn finest_peak_over_cj(f: &FamilyResult) -> f64 {
    f.finest.map_or(f64::NAN, |v| v[0])
}

/// The bullets, in order.
pub(super) fn reading(p: &Params, s: &Sections, c: &Corrected) -> String {
    [
        reading_floors(s, c),
        reading_cspm(p, s, c),
        reading_front_states(s, c),
        reading_front_speed(s, c),
    ]
    .concat()
}

fn p_order(f: &FamilyResult) -> String {
    format!("order {}", order_text(f.order("p")))
}

/// The families whose order misses (its interval wholly below the target) and what sets
/// their floor; the candidates run at other `h0/dx` beside them.
fn reading_floors(s: &Sections, c: &Corrected) -> String {
    if c.stalled.is_empty() {
        return String::new();
    }
    let fams = &s.particle_number.families;
    let (base, bias) = (c.base, c.bias);
    let stiffness = s.setup.stiffness;
    let rows = joined(&c.stalled, |&(i, summation, share)| {
        let f = &fams[i];
        format!(
            "{} {} ({}, largest plateau error {:.2} %, the plateau's offset {:.0} % of L1(p){})",
            f.label,
            sci(f.finest.map_or(f64::NAN, |v| v[2])),
            p_order(f),
            100.0 * f.judged.plateau,
            100.0 * share,
            if summation { ", summation density" } else { "" }
        )
    });
    let others: Vec<String> = c
        .candidates
        .iter()
        .map(|&(i, excess)| {
            let f = &fams[i];
            let finest = f.ns.last().copied().unwrap_or(0);
            format!(
                "{} (lattice-sum excess {} at N = {finest}): {}",
                f.label,
                sci(excess),
                p_order(f)
            )
        })
        .collect();
    let mut out = format!(
        "- **Error floors** at h0 = {base} dx (L1(p) behind the front at t_end and the finest N, over p_cj): \
         {rows}. At this h0/dx the cubic spline's lattice sum dx W exceeds one by {bias:.4} \
         (`kernel::lattice_sum`); summation density over-counts a uniform state by as much, and the plateau's \
         stiffness rho c^2/p = {stiffness:.2} turns that into a pressure bias of {:.2} %, the size of the plateau \
         errors of the summation-density methods above: an O(1) error at fixed h/dx that refinement does not \
         remove. It is a part of each floor, not all of it: *the plateau's offset* is that mean offset over the \
         quiescent region |x| < c t as a share of L1(p) over the measured region |x| <= D t - 4 h0, at the last \
         peak time of the finest run (the exact profile's widths); the rest is the plateau's variation about its \
         mean and the error in the Taylor wave (c t < |x| <= D t - 4 h0).",
        c.p_bias_percent
    );
    if !others.is_empty() {
        out.push_str(&format!(
            " The candidates, at other h0/dx: {}.",
            others.join("; ")
        ));
    }
    out.push('\n');
    out
}

/// CSPM's energy drift and oscillation against N, and where its energy goes.
fn reading_cspm(p: &Params, s: &Sections, c: &Corrected) -> String {
    let Some((i, ns)) = &c.cspm else {
        return String::new();
    };
    let (Some(&first), Some(&last)) = (ns.first(), ns.last()) else {
        return String::new();
    };
    let f = &s.particle_number.families[*i];
    let run = |n: usize| f.ran(n).expect("a run with an oscillation");
    let drift = |n: usize| run(n).last.as_ref().map_or(f64::NAN, |_| run(n).drift);
    let oscillation = |n: usize| run(n).at_late.map_or(f64::NAN, |a| a.oscillation);
    let rates = s.energy.rows.iter().find(|r| r.variant == "cspm");
    let rate = |pick: fn(&super::energy::EnergyRates) -> f64| {
        sci(rates.map_or(f64::NAN, |r| pick(&r.rates)))
    };
    format!(
        "- **CSPM** ({} over N = {:?}) loses energy and oscillates. Its largest energy drift is {} at N = {first} \
         and {} at N = {last}: it does not fall as the particles are refined. At N = {} its energy rate is {} in \
         all, {} at the front and {} behind it (table *where the energy goes*). Its oscillation grows from {} to {} \
         over the same N. CSPM has no viscosity and no interface solver, so nothing dissipates at the front, and its \
         normalised sums (eqs 11-13) weigh the pair (i, j) differently from (j, i), so the exchange is not \
         antisymmetric and does not conserve energy; undamped, the ringing behind the front spans more particles \
         as N grows, and so adds up to a larger excess variation.\n",
        p_order(f),
        ns,
        sci(drift(first)),
        sci(drift(last)),
        p.particles,
        rate(|r| r.total),
        rate(|r| r.front),
        rate(|r| r.behind),
        fixed(oscillation(first), 3),
        fixed(oscillation(last), 3),
    )
}

/// Where the peak state of each family's finest run lies: against `rho_cj`, the Rayleigh line
/// of `D` and the products' Hugoniot.
fn reading_front_states(s: &Sections, c: &Corrected) -> String {
    if c.front_states.is_empty() {
        return String::new();
    }
    let fams = &s.particle_number.families;
    let side = |weak: bool| -> Vec<String> {
        c.front_states
            .iter()
            .filter(|(_, w)| *w == weak)
            .map(|(i, _)| fams[*i].label.clone())
            .collect()
    };
    let (weak_side, strong_side) = (side(true), side(false));
    let rows = joined(&c.front_states, |(i, _)| {
        let f = &fams[*i];
        let ps = f.finest_peak_state.expect("selected with a peak state");
        format!(
            "{} (N = {}) rho/rho_cj {:.4}, p/p_Rayleigh {:.4}, p/p_Hugoniot {:.4}",
            f.label,
            f.ns.last().copied().unwrap_or(0),
            ps[0],
            ps[1],
            ps[2]
        )
    });
    let weak_rho = s.set.weak.map_or(f64::NAN, |w| w.1 / s.set.cj.rho);
    format!(
        "- **Weak detonation?** The state of the highest-pressure particle at {} us and the finest N, against the \
         Rayleigh line of D and the products' Hugoniot at its density: {rows}. A weak detonation at D would sit on \
         both at rho/rho_cj = {weak_rho:.4}; a state denser than rho_cj lies on the strong side, where partly burnt \
         material compressed along the Rayleigh line makes a spike above p_cj. {}\n",
        round6(s.set.late * 1e6),
        [
            (
                weak_side,
                "On the weak side (less dense than rho_cj, as a weak detonation)"
            ),
            (
                strong_side,
                "On the strong side (denser than rho_cj, a spike)"
            ),
        ]
        .iter()
        .filter(|(v, _)| !v.is_empty())
        .map(|(v, what)| format!("{what}: {}.", v.join(", ")))
        .collect::<Vec<_>>()
        .join(" ")
    )
}

/// The front speed against `D_cj` and the finest peaks against the weak-detonation pressure.
fn reading_front_speed(s: &Sections, c: &Corrected) -> String {
    let Some((weak_p, _, _)) = s.set.weak else {
        return String::new();
    };
    let (d, cj) = (s.set.scene.detonation_speed, s.set.cj);
    let fams = &s.particle_number.families;
    let above: Vec<String> = c
        .above_weak
        .iter()
        .map(|&i| format!("{} {:.4}", fams[i].label, finest_peak_over_cj(&fams[i])))
        .collect();
    format!(
        "- **D against D_cj.** The burn forces the fronts at D = {d} m/s, {:.1} m/s above this JWL set's D_cj = \
         {:.1} m/s. Near the C-J point the weak-detonation state moves as the square root of the speed excess, so \
         that excess alone would leave p = {:.3} GPa behind a steady front ({:.2} % below p_cj); the reference \
         keeps the C-J state with a sliver between the Taylor wave's head and the front. Peaks over p_cj at the \
         finest N above that weak pressure: {}: those fronts are not the weak detonation of D.\n",
        d - cj.d,
        cj.d,
        weak_p / 1e9,
        100.0 * (1.0 - weak_p / cj.p),
        if above.is_empty() {
            "none".to_string()
        } else {
            above.join(", ")
        },
    )
}
