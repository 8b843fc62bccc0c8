//! The stability maps: per family a grid of classes, a cell per problem, sweep value and
//! variant, as a chart.

use super::params::sweep_values;
use super::problems::Sweep;
use super::results::Results;
use super::runs::Point;
use super::{Params, bound_words};
use crate::measure::stability::{RunClass, short};
use crate::methods::Method;
use crate::problems::riemann_tube::measure::TV_EXCESS_RHO;
use crate::report::Report;
use crate::report::class_grid::{Cell, ClassGrid, ColumnGroup, Row, RowGroup, render_grid};

/// One stability map per family.
pub(super) fn maps_section(r: &mut Report, p: &Params, results: &Results) {
    r.push("## Stability maps\n\n");
    let (factor, drift) = bound_words();
    r.push(&format!(
        "One map per scheme: a row per problem and viscosity setting, a column per swept value; \
         green ok, amber oscillatory (`~`), red broke down with the cause's letter (N non-finite, \
         D negative density, P negative pressure, T tangled particles (a particle passed two or more others), C vanishing CSPM \
         denominator, ! panic caught by the harness; a physically impossible state, beyond \
         {factor} times the exact solution's largest speed (V), internal energy (E) or pressure \
         (X), or a total energy drift beyond {drift} % (W)); `k/n` = k of the n seeds broke down \
         (the cell shows the worst seed). Outlined: the problem's base setting. Hover a cell for \
         the numbers.\n\n",
    ));
    for (f, family) in p.families.iter().map(Method::to_string).enumerate() {
        let family = family.as_str();
        let grid = family_grid(p, results, f, family);
        let file = format!("stability-{}.svg", file_stem(family));
        r.push(&format!(
            "### {family}\n\n![stability map of {family}]({file})\n\n"
        ));
        r.charts.push((file, render_grid(&grid)));
    }
}

fn family_grid(p: &Params, results: &Results, f: usize, family: &str) -> ClassGrid {
    let variants = &results.variants;
    let members: Vec<usize> = (0..variants.len())
        .filter(|&vi| variants[vi].family == f)
        .collect();
    ClassGrid {
        title: format!("Stability map: {family} (with and without artificial viscosity)"),
        subtitle: format!(
            "CFL sweep at the base h/dx; h/dx sweep at the base CFL; disorder sweep (seeds {}) at the base setting",
            p.seeds
                .iter()
                .map(|s| s.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
        columns: Sweep::ALL
            .iter()
            .map(|&sweep| ColumnGroup {
                label: sweep.label().into(),
                columns: sweep_values(p, sweep).iter().map(|v| short(*v)).collect(),
            })
            .collect(),
        rows: results
            .problems
            .iter()
            .zip(&results.pairs)
            .map(|(problem, pairs)| RowGroup {
                label: problem.name.clone(),
                rows: members
                    .iter()
                    .map(|&vi| Row {
                        label: variants[vi].name.clone(),
                        cells: Sweep::ALL
                            .iter()
                            .flat_map(|sweep| {
                                pairs[vi].sweeps[sweep].points.iter().map(|pt| {
                                    cell(*sweep, pt, &variants[vi].name, &problem.name)
                                })
                            })
                            .collect(),
                    })
                    .collect(),
            })
            .collect(),
        legend: vec![
            "N non-finite · D negative density · P negative pressure · T tangled (a particle passed two or more others) · C vanishing CSPM denominator · ! panic".into(),
            {
                let (factor, drift) = bound_words();
                format!("physically impossible (beyond {factor} times the exact solution's largest value): V speed · E internal energy · X pressure · W energy drift beyond {drift} %")
            },
            format!("oscillatory: {TV_EXCESS_RHO} > {} (plus the disorder's own variation)", short(p.tv_limit)),
        ],
    }
}

fn file_stem(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

fn cell(sweep: Sweep, pt: &Point, variant: &str, problem: &str) -> Cell {
    let (worst, broken) = (pt.worst, pt.broken);
    let text = match worst {
        RunClass::Ok => String::new(),
        RunClass::Oscillatory => "~".into(),
        RunClass::BrokeDown => {
            let code = pt.first_breakdown.as_ref().map(|b| b.code()).unwrap_or("?");
            if pt.runs.len() > 1 && broken < pt.runs.len() {
                format!("{code}{broken}/{}", pt.runs.len())
            } else {
                code.to_string()
            }
        }
    };
    let details: Vec<String> = pt
        .runs
        .iter()
        .map(|o| match &o.class.breakdown {
            Some(b) => format!("broke down: {}", b.describe()),
            None => format!(
                "{}: TV excess {} (limit {}), L1(rho) {}",
                o.class.class.name(),
                o.class
                    .tv_excess
                    .map(short)
                    .unwrap_or_else(|| "failed".into()),
                short(o.class.tv_limit),
                o.l1_rho.map(short).unwrap_or_else(|| "failed".into())
            ),
        })
        .collect();
    Cell {
        class: Some(worst),
        text,
        tooltip: format!(
            "{problem}, {variant}, {} = {}: {}",
            sweep.label(),
            short(pt.value),
            details.join("; ")
        ),
        highlight: pt.base,
    }
}
