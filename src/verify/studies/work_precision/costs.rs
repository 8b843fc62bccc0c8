//! The cost charts (pair interactions, wall seconds) and the tables of the ranking by measured
//! pair interactions at each accuracy level (wall time beside, unranked; the bounds apart),
//! formatted from the scene's results.

use super::levels::level_key;
use super::results::{Cost, Finer, LevelRanking, SceneResults};
use crate::measure::stability::short;
use crate::report::plot::{Chart, Series, SeriesStyle};
use crate::report::{Report, round6};

fn pairs_text(c: f64) -> String {
    format!("{:.3e}", c)
}

fn seconds_text(c: f64) -> String {
    format!("{} s", short(c))
}

/// The metric of variant `v`'s measured cost `cost` at the accuracy `level` on scene
/// `scene_name` (interpolated between two runs; never a bound).
pub(super) fn cost_key(scene_name: &str, v: &str, cost: Cost, level: f64) -> String {
    let metric = match cost {
        Cost::Pairs => "pairs_at",
        Cost::Wall => "wall_at",
    };
    format!("{scene_name}.{v}.{metric}.{}", level_key(level))
}

/// The metric of variant `v`'s bound on its cost `cost` at the accuracy `level` on scene
/// `scene_name`, when its coarsest run already meets the level (at most that run's cost).
pub(super) fn bound_key(scene_name: &str, v: &str, cost: Cost, level: f64) -> String {
    let metric = match cost {
        Cost::Pairs => "pairs_at_most",
        Cost::Wall => "wall_at_most",
    };
    format!("{scene_name}.{v}.{metric}.{}", level_key(level))
}

/// The metric of variant `v`'s measured pair interactions over SPH's at the accuracy
/// `level` (both measured, neither a bound).
pub(super) fn over_sph_key(scene_name: &str, v: &str, level: f64) -> String {
    format!("{scene_name}.{v}_over_sph.pairs_at.{}", level_key(level))
}

/// The scene's error against each cost, one line per scheme (and, against pairs, the peers'),
/// in files `STUDY-SCENE-COST.svg`, so that two studies of this kind never name one file.
pub(super) fn cost_charts(r: &mut Report, s: &SceneResults, study: &str) {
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
        let file = format!("{study}-{scene_name}-{file_suffix}.svg");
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

/// Per accuracy level, the ranking by measured pair interactions with the wall time beside
/// (unranked) and how each ranked variant's finer runs fared, then the variants listed apart
/// (a bound) or not reaching the level; writes the costs' metrics.
pub(super) fn ranking_tables(r: &mut Report, s: &SceneResults, beyond_particles: usize) {
    let acc = s.accuracy;
    for l in &s.by_pairs {
        level_metrics(r, s.scene.name(), l);
    }
    r.push(&format!(
        "### Cheapest scheme for a given {}, by pair interactions\n\n\
         Only measured costs are ranked: a cost interpolated between the two runs whose errors \
         bracket the level. A variant that already meets a level at the coarsest run has only a \
         bound (its cost is at most that run's) and is listed apart, below the ranking. Wall \
         time is shown beside the ranking and is not ranked: each run is timed once per \
         invocation, in parallel with other runs on a shared machine, with no interleaved, \
         paired repeats, so it has no interval. *Finer runs*: the variant's runs finer than \
         the one that first meets the level, up to one refinement beyond the studied range \
         (N = {beyond_particles}, run for this column only and used for no cost): the first \
         that broke down, with its N and cause, or the N to which all reached t_end.\n\n",
        acc.symbol
    ));
    let header = [
        format!("{} level", acc.symbol),
        "rank".into(),
        "variant".into(),
        "pair interactions".into(),
        "× the cheapest".into(),
        "wall time (unranked)".into(),
        "finer runs".into(),
    ];
    let rows: Vec<Vec<String>> = s.by_pairs.iter().flat_map(ranked_rows).collect();
    r.table(&header, &rows);
    r.push(&format!(
        "\nNot ranked at each {} level: the variants that reach it below the coarsest run \
         (cost at most that run's, in pair interactions and wall time), and those that do not \
         reach it.\n\n",
        acc.symbol
    ));
    let header = [
        format!("{} level", acc.symbol),
        "reached below the coarsest run: cost at most …".into(),
        "not reached".into(),
    ];
    let rows: Vec<Vec<String>> = s.by_pairs.iter().map(apart_row).collect();
    r.table(&header, &rows);
    r.push("\n");
}

/// The metrics of one level: each variant's measured costs and bounds, and its measured pair
/// interactions over SPH's.
fn level_metrics(r: &mut Report, scene_name: &str, l: &LevelRanking) {
    for (cost, costs) in [(Cost::Pairs, &l.pairs), (Cost::Wall, &l.wall)] {
        for (v, c) in costs {
            if let Some(m) = c.measured() {
                r.metric(cost_key(scene_name, v, cost, l.level), m.value());
            }
            if let Some(b) = c.bound() {
                r.metric(bound_key(scene_name, v, cost, l.level), b);
            }
        }
    }
    for (v, ratio) in &l.over_sph {
        r.metric(over_sph_key(scene_name, v, l.level), *ratio);
    }
}

/// A level's ranked rows (one row saying so when no cost is measured).
fn ranked_rows(l: &LevelRanking) -> Vec<Vec<String>> {
    let level = format!("{:.1e}", l.level);
    if l.ranked.is_empty() {
        return vec![vec![
            level,
            "–".into(),
            "no measured cost".into(),
            String::new(),
            String::new(),
            String::new(),
            String::new(),
        ]];
    }
    l.ranked
        .iter()
        .enumerate()
        .map(|(i, entry)| {
            vec![
                level.clone(),
                (i + 1).to_string(),
                format!("`{}`", entry.variant),
                pairs_text(entry.pairs.value()),
                format!("{:.2}×", entry.over_cheapest),
                entry.wall.text(seconds_text),
                finer_text(&entry.finer),
            ]
        })
        .collect()
}

fn finer_text(f: &Finer) -> String {
    match f {
        Finer::Held { particles } => format!("all reached t_end, to N = {particles}"),
        Finer::Failed {
            particles,
            failure,
            beyond,
        } => format!(
            "**breaks down at N = {particles}**{}: {failure}",
            if *beyond { " (beyond the range)" } else { "" }
        ),
    }
}

/// A level's variants not ranked: the bounds (pairs, and wall seconds beside) and those not
/// reaching it.
fn apart_row(l: &LevelRanking) -> Vec<String> {
    let bounds: Vec<String> = l
        .below_coarsest
        .iter()
        .map(|b| {
            format!(
                "`{}` ≤ {} ({})",
                b.variant,
                pairs_text(b.pairs),
                b.wall.text(seconds_text)
            )
        })
        .collect();
    let not: Vec<String> = l.not_reached.iter().map(|v| format!("`{v}`")).collect();
    let or_none = |list: Vec<String>| {
        if list.is_empty() {
            "none".to_string()
        } else {
            list.join(", ")
        }
    };
    vec![format!("{:.1e}", l.level), or_none(bounds), or_none(not)]
}

/// The golden ranking by pair interactions: per level, the variants with a measured cost,
/// cheapest first, their costs and the N at which a finer run broke down (`null` if none did),
/// and the variants listed apart with their bounds.
pub(super) fn golden_ranking(s: &SceneResults) -> serde_json::Map<String, serde_json::Value> {
    s.by_pairs
        .iter()
        .map(|l| {
            let value = serde_json::json!({
                "ranking": l.ranked.iter().map(|e| e.variant.clone()).collect::<Vec<_>>(),
                "pairs": l.ranked.iter().map(|e| round6(e.pairs.value())).collect::<Vec<_>>(),
                "finer_breaks_down_at": l.ranked.iter().map(|e| match &e.finer {
                    Finer::Failed { particles, .. } => Some(*particles),
                    Finer::Held { .. } => None,
                }).collect::<Vec<_>>(),
                "below_coarsest": l.below_coarsest.iter().map(|b| b.variant.clone()).collect::<Vec<_>>(),
                "at_most_pairs": l.below_coarsest.iter().map(|b| round6(b.pairs)).collect::<Vec<_>>(),
            });
            (level_key(l.level), value)
        })
        .collect()
}
