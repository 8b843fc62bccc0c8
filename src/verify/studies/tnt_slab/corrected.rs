//! The corrected reading of the TNT study (issue 14), built from the study's metrics: the
//! error floor of each method that does not converge and what sets it, why CSPM loses energy
//! and oscillates, where each front's peak state lies against the Rayleigh line and the
//! products' Hugoniot, and what forcing the front at `D` rather than `D_cj` changes.

use super::params::variant_options;
use super::particle_number::order_key;
use super::quoted::Metrics;
use super::{Family, Study, families};
use crate::kernel::lattice_sum;
use crate::methods::DensityForm;
use crate::report::{fixed, joined, round6, sci};

/// The bullets, in order.
pub(super) fn reading(s: &Study, m: &Metrics) -> String {
    [
        reading_floors(s, m),
        reading_cspm(s, m),
        reading_front_states(s, m),
        reading_front_speed(s, m),
    ]
    .concat()
}

fn uses_summation(f: &Family) -> bool {
    variant_options(&f.variant.to_string()).is_ok_and(|v| v.density == DensityForm::Summation)
}

fn order_text(m: &Metrics, key: &str) -> String {
    format!("order {}", m.order(&order_key(key, "p")))
}

/// The families whose order misses (its interval wholly below the target) and what sets
/// their floor; the candidates run at other `h0/dx` beside them.
fn reading_floors(s: &Study, m: &Metrics) -> String {
    let fams = families(s.p);
    let stalled: Vec<&Family> = fams
        .iter()
        .filter(|f| f.candidate.is_none() && m.g(&format!("{}.four.order", f.key)) == 0.0)
        .collect();
    if stalled.is_empty() {
        return String::new();
    }
    let base = round6(s.set.scene.h0 / s.set.scene.dx());
    let bias = lattice_sum(base) - 1.0;
    let stiffness = m.g("reference.plateau_stiffness");
    let rows = joined(&stalled, |f| {
        format!(
            "{} {} ({}, largest plateau error {:.2} %{})",
            f.label(),
            sci(m.g(&format!("{}.finest.l1_p_over_cj", f.key))),
            order_text(m, &f.key),
            100.0 * m.g(&format!("{}.four.max_abs_plateau_p_error", f.key)),
            if uses_summation(f) {
                ", summation density"
            } else {
                ""
            }
        )
    });
    let others: Vec<String> = fams
        .iter()
        .filter_map(|f| f.candidate.map(|c| (f, c)))
        .map(|(f, c)| {
            let finest = f.ns.last().copied().unwrap_or(0);
            let r = c.h_ratio_at(base, finest);
            format!(
                "{} (lattice-sum excess {} at N = {finest}): {}",
                f.label(),
                sci(lattice_sum(r) - 1.0),
                order_text(m, &f.key)
            )
        })
        .collect();
    let mut out = format!(
        "- **Error floors** at h0 = {base} dx (L1(p) behind the front at t_end and the finest N, over p_cj): \
         {rows}. At this h0/dx the cubic spline's lattice sum dx W exceeds one by {bias:.4} \
         (`kernel::lattice_sum`); summation density over-counts a uniform state by as much, and the plateau's \
         stiffness rho c^2/p = {stiffness:.2} turns that into a pressure bias of {:.2} %, the size of the plateau \
         errors of the summation-density methods above: an O(1) error at fixed h/dx that refinement does not \
         remove.",
        100.0 * bias * stiffness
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
fn reading_cspm(s: &Study, m: &Metrics) -> String {
    let fams = families(s.p);
    let Some(f) = fams.iter().find(|f| f.key == "cspm") else {
        return String::new();
    };
    let ns: Vec<usize> =
        f.ns.iter()
            .copied()
            .filter(|n| m.m.contains_key(&format!("cspm.n{n}.oscillation")))
            .collect();
    let (Some(&first), Some(&last)) = (ns.first(), ns.last()) else {
        return String::new();
    };
    let at = |q: &str, n: usize| m.g(&format!("cspm.n{n}.{q}"));
    let rate = |part: &str| sci(m.g(&format!("cspm.energy_rate.{part}_per_us")));
    format!(
        "- **CSPM** ({} over N = {:?}) loses energy and oscillates. Its largest energy drift is {} at N = {first} \
         and {} at N = {last}: it does not fall as the particles are refined. At N = {} its energy rate is {} in \
         all, {} at the front and {} behind it (table *where the energy goes*). Its oscillation grows from {} to {} \
         over the same N. CSPM has no viscosity and no interface solver, so nothing dissipates at the front, and its \
         normalised sums (eqs 11-13) weigh the pair (i, j) differently from (j, i), so the exchange is not \
         antisymmetric and does not conserve energy; undamped, the ringing behind the front spans more particles \
         as N grows, and so adds up to a larger excess variation.\n",
        order_text(m, "cspm"),
        ns,
        sci(at("energy.max_relative_drift", first)),
        sci(at("energy.max_relative_drift", last)),
        s.p.particles,
        rate("total"),
        rate("front"),
        rate("behind"),
        fixed(at("oscillation", first), 3),
        fixed(at("oscillation", last), 3),
    )
}

/// Where the peak state of each family's finest run lies: against `rho_cj`, the Rayleigh line
/// of `D` and the products' Hugoniot.
fn reading_front_states(s: &Study, m: &Metrics) -> String {
    let fams = families(s.p);
    let with: Vec<&Family> = fams
        .iter()
        .filter(|f| {
            m.m.contains_key(&format!("{}.finest.peak_state.rho_over_cj", f.key))
        })
        .collect();
    if with.is_empty() {
        return String::new();
    }
    let g = |f: &Family, q: &str| m.g(&format!("{}.finest.peak_state.{q}", f.key));
    let side = |weak: bool| -> Vec<String> {
        with.iter()
            .filter(|f| (g(f, "rho_over_cj") < 1.0) == weak)
            .map(|f| f.label())
            .collect()
    };
    let (weak_side, strong_side) = (side(true), side(false));
    let rows = joined(&with, |f| {
        format!(
            "{} (N = {}) rho/rho_cj {:.4}, p/p_Rayleigh {:.4}, p/p_Hugoniot {:.4}",
            f.label(),
            f.ns.last().copied().unwrap_or(0),
            g(f, "rho_over_cj"),
            g(f, "p_over_rayleigh"),
            g(f, "p_over_hugoniot")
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
fn reading_front_speed(s: &Study, m: &Metrics) -> String {
    let Some((weak_p, _, _)) = s.set.weak else {
        return String::new();
    };
    let d = s.set.scene.detonation_speed;
    let fams = families(s.p);
    let above: Vec<String> = fams
        .iter()
        .filter(|f| m.g(&format!("{}.finest.peak_p_over_cj", f.key)) > weak_p / s.set.cj.p)
        .map(|f| {
            format!(
                "{} {:.4}",
                f.label(),
                m.g(&format!("{}.finest.peak_p_over_cj", f.key))
            )
        })
        .collect();
    format!(
        "- **D against D_cj.** The burn forces the fronts at D = {d} m/s, {:.1} m/s above this JWL set's D_cj = \
         {:.1} m/s. Near the C-J point the weak-detonation state moves as the square root of the speed excess, so \
         that excess alone would leave p = {:.3} GPa behind a steady front ({:.2} % below p_cj); the reference \
         keeps the C-J state with a sliver between the Taylor wave's head and the front. Peaks over p_cj at the \
         finest N above that weak pressure: {}: those fronts are not the weak detonation of D.\n",
        d - s.set.cj.d,
        s.set.cj.d,
        weak_p / 1e9,
        100.0 * (1.0 - weak_p / s.set.cj.p),
        if above.is_empty() {
            "none".to_string()
        } else {
            above.join(", ")
        },
    )
}
