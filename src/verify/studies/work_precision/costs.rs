//! The cost charts (pair interactions, wall seconds) and the tables of the cheapest variant
//! at each accuracy level, formatted from the scene's results.

use super::levels::level_key;
use super::results::{Cost, Head, LevelRanking, SceneResults};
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

/// The scene's error against each cost, one line per scheme (and, against pairs, the peers').
pub(super) fn cost_charts(r: &mut Report, s: &SceneResults) {
    let (scene_name, acc) = (s.scene.name(), s.accuracy);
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
        let mut series: Vec<Series> = s
            .lines
            .iter()
            .map(|l| Series {
                label: l.variant.clone(),
                x: l.curve(cost).x.clone(),
                y: l.curve(cost).y.clone(),
                style: SeriesStyle::LineAndPoints,
            })
            .collect();
        if cost == Cost::Pairs {
            series.extend(s.peers.iter().map(|p| Series {
                label: format!("{} (error only, at {}'s pairs)", p.name, p.twin),
                x: p.curve.x.clone(),
                y: p.curve.y.clone(),
                style: SeriesStyle::Dashed,
            }));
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

/// The cheapest scheme per accuracy level by `cost`, with its metrics.
pub(super) fn cheapest_table(r: &mut Report, s: &SceneResults, cost: Cost) {
    let acc = s.accuracy;
    r.push(&format!(
        "### Cheapest scheme for a given {}, by {}\n\n",
        acc.symbol,
        match cost {
            Cost::Pairs => "pair interactions",
            Cost::Wall => "wall time (this machine)",
        }
    ));
    let mut header: Vec<String> = vec![format!("{} level", acc.symbol)];
    header.extend(s.lines.iter().map(|l| format!("`{}`", l.variant)));
    header.push("cheapest".into());
    header.push("next cheapest costs".into());
    let trows: Vec<Vec<String>> = s
        .by(cost)
        .iter()
        .map(|level| level_row(r, s.scene.name(), cost, level))
        .collect();
    r.table_owned(&header, &trows);
    r.push("\n");
}

/// The golden ranking by pair interactions: per level, the variants that reach it, cheapest
/// first, and their costs.
pub(super) fn golden_ranking(s: &SceneResults) -> serde_json::Map<String, serde_json::Value> {
    s.by_pairs
        .iter()
        .map(|l| {
            let value = serde_json::json!({
                "ranking": l.ranked.iter().map(|(v, _)| v.clone()).collect::<Vec<_>>(),
                "pairs": l.ranked.iter().map(|(_, c)| round6(*c)).collect::<Vec<_>>(),
            });
            (level_key(l.level), value)
        })
        .collect()
}

/// One accuracy level: its metrics, and its row (each variant's cost, the cheapest and the
/// factor to the next).
fn level_row(r: &mut Report, scene_name: &str, cost: Cost, l: &LevelRanking) -> Vec<String> {
    for (v, c) in &l.costs {
        if let Some(value) = c.value() {
            r.metric(cost_key(scene_name, v, cost, l.level), value);
        }
    }
    for (v, ratio) in &l.over_sph {
        r.metric(over_sph_key(scene_name, v, l.level), *ratio);
    }
    let (cheapest, factor) = match &l.head {
        Head::None => ("none reaches it".to_string(), String::new()),
        Head::Only(v) => (format!("`{v}` (only one)"), String::new()),
        Head::Ahead {
            cheapest: v,
            next: w,
            factor,
        } => (format!("`{v}`"), format!("{factor:.2}× (`{w}`)")),
    };
    let text_of: &dyn Fn(f64) -> String = match cost {
        Cost::Pairs => &pairs_text,
        Cost::Wall => &seconds_text,
    };
    let mut row = vec![format!("{:.1e}", l.level)];
    row.extend(l.costs.iter().map(|(_, c)| c.text(text_of)));
    row.push(cheapest);
    row.push(factor);
    row
}
