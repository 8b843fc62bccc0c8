//! The cost charts (pair interactions, wall seconds) and the tables of the cheapest variant
//! at each accuracy level.

use super::accuracy::Accuracy;
use super::levels::level_key;
use super::params::Params;
use super::{Lines, WorkPoint};
use crate::evaluation::ranking::{self, Cheapest, LevelCost, cost_at_level};
use crate::measure::stability::short;
use crate::report::plot::{Chart, Series, SeriesStyle};
use crate::report::{Report, round6};

fn pairs_text(c: f64) -> String {
    format!("{:.3e}", c)
}

fn seconds_text(c: f64) -> String {
    format!("{} s", short(c))
}

/// The metric of variant `v`'s cost `cost` at the accuracy `level` on scene `scene_name`.
pub(super) fn cost_key(scene_name: &str, v: &str, cost: Cost, level: f64) -> String {
    let metric = match cost {
        Cost::Pairs => "pairs_at",
        Cost::Wall => "wall_at",
    };
    format!("{scene_name}.{v}.{metric}.{}", level_key(level))
}

/// The metric of variant `v`'s pair interactions over SPH's at the accuracy `level`.
pub(super) fn over_sph_key(scene_name: &str, v: &str, level: f64) -> String {
    format!("{scene_name}.{v}_over_sph.pairs_at.{}", level_key(level))
}

/// The two costs of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Cost {
    Pairs,
    Wall,
}

impl Cost {
    pub(super) fn of(self, pt: &WorkPoint) -> f64 {
        match self {
            Cost::Pairs => pt.pairs as f64,
            Cost::Wall => pt.wall,
        }
    }
}

/// The scene's error against each cost, one line per scheme.
pub(super) fn cost_charts(
    r: &mut Report,
    scene_name: &str,
    acc: Accuracy,
    lines: &Lines,
    peers: &[Series],
) {
    for (cost, file_suffix, x_label, title) in [
        (
            Cost::Pairs,
            "pairs",
            "pair interactions (count)",
            "pair interactions",
        ),
        (
            Cost::Wall,
            "wall",
            "wall time on this machine (s)",
            "wall time",
        ),
    ] {
        let mut series: Vec<Series> = lines
            .iter()
            .map(|(v, pts)| {
                let ok: Vec<&WorkPoint> = pts.iter().filter(|pt| pt.error.is_some()).collect();
                Series {
                    label: v.clone(),
                    x: ok.iter().map(|pt| cost.of(pt)).collect(),
                    y: ok.iter().filter_map(|pt| pt.error).collect(),
                    style: SeriesStyle::LineAndPoints,
                }
            })
            .collect();
        if cost == Cost::Pairs {
            series.extend(peers.iter().cloned());
        }
        let chart = Chart {
            title: format!(
                "{scene_name}: {} against {title}, one line per scheme",
                acc.symbol
            ),
            x_label: x_label.into(),
            y_label: acc.axis.into(),
            log_x: true,
            log_y: true,
            series,
            ..Chart::default()
        };
        let file = format!("work-precision-{scene_name}-{file_suffix}.svg");
        r.chart_with(
            &chart,
            &file,
            &format!(
                "![{scene_name}: {} against {title}]({file})\n\n",
                acc.symbol
            ),
        );
    }
}

/// The cheapest scheme per accuracy level by `cost`, with its metrics (and, by pairs, its
/// golden ranking in `gcheap`).
pub(super) fn cheapest_table(
    r: &mut Report,
    p: &Params,
    (scene_name, acc): (&str, Accuracy),
    lines: &Lines,
    cost: Cost,
    gcheap: &mut serde_json::Map<String, serde_json::Value>,
) {
    r.push(&format!(
        "### Cheapest scheme for a given {}, by {}\n\n",
        acc.symbol,
        match cost {
            Cost::Pairs => "pair interactions",
            Cost::Wall => "wall time (this machine)",
        }
    ));
    let mut header: Vec<String> = vec![format!("{} level", acc.symbol)];
    header.extend(lines.iter().map(|(v, _)| format!("`{v}`")));
    header.push("cheapest".into());
    header.push("next cheapest costs".into());
    let trows: Vec<Vec<String>> = p
        .levels
        .iter()
        .map(|&level| level_row(r, scene_name, lines, cost, level, gcheap))
        .collect();
    r.table_owned(&header, &trows);
    r.push("\n");
}

/// One accuracy level: each variant's cost, the cheapest and the factor to the next.
fn level_row(
    r: &mut Report,
    scene_name: &str,
    lines: &Lines,
    cost: Cost,
    level: f64,
    gcheap: &mut serde_json::Map<String, serde_json::Value>,
) -> Vec<String> {
    let costs: Vec<(String, LevelCost)> = lines
        .iter()
        .map(|(v, pts)| {
            let xy: Vec<(f64, f64)> = pts
                .iter()
                .filter_map(|pt| pt.error.map(|e| (cost.of(pt), e)))
                .collect();
            (v.clone(), cost_at_level(&xy, level))
        })
        .collect();
    let key = level_key(level);
    for (v, c) in &costs {
        if let Some(value) = c.value() {
            r.metric(cost_key(scene_name, v, cost, level), value);
        }
    }
    if cost == Cost::Pairs
        && let Some(sph) = costs
            .iter()
            .find(|(v, _)| v == "sph")
            .and_then(|(_, c)| c.value())
    {
        for (v, c) in costs.iter().filter(|(v, _)| v != "sph") {
            if let Some(value) = c.value() {
                r.metric(over_sph_key(scene_name, v, level), value / sph);
            }
        }
    }
    let ranked = ranking::by_cost(&costs);
    let (cheapest, factor) = match ranking::cheapest(&ranked) {
        Cheapest::None => ("none reaches it".to_string(), String::new()),
        Cheapest::Only(v) => (format!("`{v}` (only one)"), String::new()),
        Cheapest::Ahead {
            cheapest: v,
            next: w,
            factor,
        } => (format!("`{v}`"), format!("{factor:.2}× (`{w}`)")),
    };
    if cost == Cost::Pairs {
        gcheap.insert(
            key.clone(),
            serde_json::json!({
                "ranking": ranked.iter().map(|(v, _)| v.to_string()).collect::<Vec<_>>(),
                "pairs": ranked.iter().map(|(_, c)| round6(*c)).collect::<Vec<_>>(),
            }),
        );
    }
    let text_of: &dyn Fn(f64) -> String = match cost {
        Cost::Pairs => &pairs_text,
        Cost::Wall => &seconds_text,
    };
    let mut row = vec![format!("{level:.1e}")];
    row.extend(costs.iter().map(|(_, c)| c.text(text_of)));
    row.push(cheapest);
    row.push(factor);
    row
}
