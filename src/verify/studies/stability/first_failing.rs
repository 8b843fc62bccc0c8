//! Where each sweep first fails: the smallest change from the base setting at which a
//! run stops being clean ([`FirstFailing::of`], when the study is evaluated), and the section
//! that tables it.

use super::params::sweep_values;
use super::problems::Sweep;
use super::results::{Failing, FirstFailing, Results, Scan};
use super::runs::Point;
use super::{Params, joined_by, variant_rows};
use crate::measure::stability::{Breakdown, RunClass, short};
use crate::report::Report;

impl Failing {
    fn of(pt: &Point) -> Self {
        Self {
            value: pt.value,
            breakdown: pt.first_breakdown.clone(),
            seeds: (pt.runs.len() > 1).then_some((pt.broken, pt.runs.len())),
        }
    }
}

impl Scan {
    /// The first breakdown among `points`, in their order, and the first oscillatory value
    /// before it.
    fn of<'a>(points: impl Iterator<Item = &'a Point>) -> Self {
        let mut oscillatory = None;
        for pt in points {
            if pt.worst == RunClass::BrokeDown {
                return Self {
                    breakdown: Some(Failing::of(pt)),
                    oscillatory,
                };
            }
            if pt.worst == RunClass::Oscillatory && oscillatory.is_none() {
                oscillatory = Some(pt.value);
            }
        }
        Self {
            breakdown: None,
            oscillatory,
        }
    }
}

impl FirstFailing {
    /// Where `sweep`, with the points `points`, first fails; `base` is the problem's base
    /// h/dx (the h/dx sweep scans outwards from it).
    pub(super) fn of(sweep: Sweep, points: &[Point], base: f64) -> Self {
        if let Some(base_point) = points.iter().find(|p| p.base)
            && base_point.worst == RunClass::BrokeDown
        {
            return Self::AtBase(Failing::of(base_point));
        }
        match sweep {
            Sweep::HOverDx => Self::BothWays {
                smaller: Scan::of(points.iter().rev().filter(|p| p.value <= base)),
                larger: Scan::of(points.iter().filter(|p| p.value >= base)),
                lo: points.first().map(|p| p.value).unwrap_or(base),
                hi: points.last().map(|p| p.value).unwrap_or(base),
            },
            _ => Self::Upwards {
                scan: Scan::of(points.iter()),
                at_first: points
                    .first()
                    .is_some_and(|p| p.worst == RunClass::BrokeDown),
                lo: points.first().map(|p| p.value).unwrap_or(0.0),
                hi: points.last().map(|p| p.value).unwrap_or(0.0),
            },
        }
    }

    /// As report text.
    fn text(&self) -> String {
        match self {
            Self::AtBase(f) => format!("already at the base: {}", f.text()),
            Self::BothWays {
                smaller,
                larger,
                lo,
                hi,
            } => {
                let part = |scan: &Scan, dir: &str, end: f64| {
                    format!(
                        "{dir}: {}{}",
                        scan.breakdown
                            .as_ref()
                            .map(Failing::text)
                            .unwrap_or_else(|| format!("none to {}", short(end))),
                        oscillatory_text(scan.oscillatory)
                    )
                };
                format!(
                    "{}<br>{}",
                    part(smaller, "smaller h", *lo),
                    part(larger, "larger h", *hi)
                )
            }
            Self::Upwards {
                scan, at_first, hi, ..
            } => match &scan.breakdown {
                Some(f) if *at_first => format!("{}, already at the smallest value", f.text()),
                Some(f) => format!("{}{}", f.text(), oscillatory_text(scan.oscillatory)),
                None => format!(
                    "none to {}{}",
                    short(*hi),
                    oscillatory_text(scan.oscillatory)
                ),
            },
        }
    }
}

impl Failing {
    /// Its breakdown's cause and time, and how many seeds broke down where there are several.
    pub(super) fn cause(&self) -> String {
        let b = self
            .breakdown
            .as_ref()
            .map(Breakdown::describe)
            .unwrap_or_default();
        let seeds = self
            .seeds
            .map(|(broken, runs)| format!(", {broken}/{runs} seeds"))
            .unwrap_or_default();
        format!("{b}{seeds}")
    }

    fn text(&self) -> String {
        format!("**{}** ({})", short(self.value), self.cause())
    }
}

fn oscillatory_text(osc: Option<f64>) -> String {
    osc.map(|v| format!("; oscillatory from {}", short(v)))
        .unwrap_or_default()
}

/// The first failing setting per sweep, problem and variant.
pub(super) fn first_failing_section(r: &mut Report, p: &Params, results: &Results) {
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
            joined_by(sweep_values(p, sweep).iter().map(|v| short(*v)), ", ")
        ));
        let header: Vec<String> = std::iter::once("variant".to_string())
            .chain(results.problems.iter().map(|pr| match sweep {
                Sweep::Cfl => format!("{} (base C = {})", pr.name, short(pr.base_cfl)),
                Sweep::HOverDx => format!("{} (base {})", pr.name, short(pr.base_h_over_dx)),
                Sweep::Disorder => pr.name.clone(),
            }))
            .collect();
        let rows = variant_rows(results, |pi, vi| {
            results.pairs[pi][vi].sweeps[&sweep].first_failing.text()
        });
        r.table(&header, &rows);
        r.push("\n");
    }
}
