//! Where each sweep first fails: the smallest change from the base setting at which a
//! run stops being clean, and the section that tables it.

use super::params::sweep_values;
use super::problems::Sweep;
use super::runs::Point;
use super::{Points, Study, joined_by};
use crate::measure::stability::{RunClass, short};
use crate::report::Report;

/// What the first failing settings of a sweep are, as report text.
fn first_failing(sweep: Sweep, points: &[Point], base: f64) -> String {
    let describe = |pt: &Point| {
        let b = pt
            .first_breakdown()
            .map(|b| b.describe())
            .unwrap_or_default();
        let seeds = if pt.runs.len() > 1 {
            format!(", {}/{} seeds", pt.broken(), pt.runs.len())
        } else {
            String::new()
        };
        format!("**{}** ({b}{seeds})", short(pt.value))
    };
    let scan = |pts: &mut dyn Iterator<Item = &Point>| -> (Option<String>, Option<f64>) {
        let mut osc = None;
        for pt in pts {
            if pt.worst() == RunClass::BrokeDown {
                return (Some(describe(pt)), osc);
            }
            if pt.worst() == RunClass::Oscillatory && osc.is_none() {
                osc = Some(pt.value);
            }
        }
        (None, osc)
    };
    let osc_text = |osc: Option<f64>| {
        osc.map(|v| format!("; oscillatory from {}", short(v)))
            .unwrap_or_default()
    };
    if let Some(base_point) = points.iter().find(|p| p.base)
        && base_point.worst() == RunClass::BrokeDown
    {
        return format!("already at the base: {}", describe(base_point));
    }
    match sweep {
        Sweep::HOverDx => {
            let (down, osc_down) = scan(&mut points.iter().rev().filter(|p| p.value <= base));
            let (up, osc_up) = scan(&mut points.iter().filter(|p| p.value >= base));
            let part = |r: Option<String>, osc, dir: &str, end: f64| {
                format!(
                    "{dir}: {}{}",
                    r.unwrap_or_else(|| format!("none to {}", short(end))),
                    osc_text(osc)
                )
            };
            let lo = points.first().map(|p| p.value).unwrap_or(base);
            let hi = points.last().map(|p| p.value).unwrap_or(base);
            format!(
                "{}<br>{}",
                part(down, osc_down, "smaller h", lo),
                part(up, osc_up, "larger h", hi)
            )
        }
        _ => {
            let (b, osc) = scan(&mut points.iter());
            let hi = points.last().map(|p| p.value).unwrap_or(0.0);
            let at_first = points
                .first()
                .is_some_and(|p| p.worst() == RunClass::BrokeDown);
            match b {
                Some(text) if at_first => format!("{text}, already at the smallest value"),
                Some(text) => format!("{text}{}", osc_text(osc)),
                None => format!("none to {}{}", short(hi), osc_text(osc)),
            }
        }
    }
}

/// The first failing setting per sweep, problem and variant.
pub(super) fn first_failing_section(r: &mut Report, s: &Study, all_points: &[Vec<Points>]) {
    r.push("## First failing setting per sweep\n\n");
    r.push(
        "The first swept value at which the run broke down (any seed, for disorder), with its cause \
         and simulated time, scanning upwards from the smallest CFL number or disorder, and from the \
         base h/dx outwards in both directions; then the first value that was oscillatory, if \
         earlier. `none to X`: no breakdown up to the sweep's end X.\n\n",
    );
    for sweep in Sweep::ALL {
        r.push(&format!(
            "### {} (values {})\n\n",
            sweep.label(),
            joined_by(sweep_values(s.p, sweep).iter().map(|v| short(*v)), ", ")
        ));
        let header: Vec<String> = std::iter::once("variant".to_string())
            .chain(s.problems.iter().map(|(n, pr)| match sweep {
                Sweep::Cfl => format!("{n} (base C = {})", short(pr.base_cfl)),
                Sweep::HOverDx => format!("{n} (base {})", short(pr.base_h_over_dx)),
                Sweep::Disorder => n.clone(),
            }))
            .collect();
        let rows = s.variant_rows(|pi, vi, pr| {
            first_failing(sweep, &all_points[pi][vi][&sweep], pr.base_h_over_dx)
        });
        r.table_owned(&header, &rows);
        r.push("\n");
    }
}
