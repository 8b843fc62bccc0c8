//! One scene's section of the report, formatted from its results: its runs' table and
//! metrics, and its charts and tables of cost; and the metrics it declares.

use super::WorkPoint;
use super::accuracy::{Accuracy, accuracy};
use super::costs::{
    bound_key, cost_charts, cost_key, golden_ranking, over_sph_key, ranking_tables,
};
use super::params::Params;
use super::results::{Cost, SceneResults};
use crate::report::{Report, round6};
use crate::run::SceneName;
use crate::verify::studies::MetricNames;

/// The metric of the slope of variant `v`'s pair interactions against N.
fn pairs_slope_key(scene_name: &str, v: &str) -> String {
    format!("{scene_name}.{v}.pairs_slope")
}

/// The metric of the number of the scene's runs that broke down.
fn failed_runs_key(scene_name: &str) -> String {
    format!("{scene_name}.failed_runs")
}

/// The metric of the number of the scene's runs one refinement beyond the studied range that
/// broke down.
fn failed_beyond_key(scene_name: &str) -> String {
    format!("{scene_name}.failed_beyond")
}

/// The metric `what` of variant `v`'s run one refinement beyond the studied range.
fn beyond_key(scene_name: &str, v: &str, what: &str) -> String {
    format!("{scene_name}.{v}.beyond.{what}")
}

/// The metric `what` of variant `v`'s run at refinement `k`.
fn point_key(scene_name: &str, v: &str, k: usize, what: &str) -> String {
    format!("{scene_name}.{v}.k{k}.{what}")
}

/// The metrics of a scene's section with the variants `variants`: each run's costs (and its
/// error, if it did not break down), each variant's pair slope (if it has a fit), the measured
/// costs and the bounds at each level a variant reaches, and its run beyond the range (its
/// costs, whether it broke down, and its error if it did not).
pub(super) fn scene_metrics(
    m: &mut MetricNames,
    p: &Params,
    scene: SceneName,
    variants: &[String],
) {
    let (scene_name, acc) = (scene.name(), accuracy(scene));
    m.add(failed_runs_key(scene_name));
    m.add(failed_beyond_key(scene_name));
    for v in variants {
        m.add(beyond_key(scene_name, v, "pairs"));
        m.add(beyond_key(scene_name, v, "wall_seconds"));
        m.add(beyond_key(scene_name, v, "broke_down"));
        m.measured(beyond_key(scene_name, v, acc.key));
        for &k in &p.refinement {
            m.add(point_key(scene_name, v, k, "pairs"));
            m.add(point_key(scene_name, v, k, "wall_seconds"));
            m.measured(point_key(scene_name, v, k, acc.key));
        }
        m.measured(pairs_slope_key(scene_name, v));
        for &level in &p.levels {
            for cost in [Cost::Pairs, Cost::Wall] {
                m.measured(cost_key(scene_name, v, cost, level));
                m.measured(bound_key(scene_name, v, cost, level));
            }
            if variants.iter().any(|s| s == "sph") && v != "sph" {
                m.measured(over_sph_key(scene_name, v, level));
            }
        }
    }
}

/// A scene's section: its charts, the cheapest-scheme tables and every run, with their metrics
/// and golden values.
pub(super) fn scene_section(r: &mut Report, s: &SceneResults, study: &str) {
    let (scene_name, acc) = (s.scene.name(), s.accuracy);
    r.push(&format!("## {scene_name}\n\n"));
    let mut rows = Vec::new();
    let mut gscene = serde_json::Map::new();
    for l in &s.lines {
        let gv = l
            .points
            .iter()
            .map(|pt| {
                rows.push(run_row(&l.variant, pt));
                run_point_metrics(r, scene_name, acc, &l.variant, pt)
            })
            .collect();
        if let Some(slope) = l.pairs_slope {
            r.metric(pairs_slope_key(scene_name, &l.variant), slope);
        }
        gscene.insert(l.variant.clone(), serde_json::Value::Array(gv));
    }
    r.metric(failed_runs_key(scene_name), s.failed_runs as f64);
    r.metric(failed_beyond_key(scene_name), s.failed_beyond as f64);
    for l in &s.lines {
        if let Some(failure) = &l.broke_down {
            r.push(&format!(
                "`{}` broke down at every resolution ({failure}), so it has no line and reaches no level.\n\n",
                l.variant
            ));
        }
    }
    cost_charts(r, s, study);
    ranking_tables(r, s, s.beyond_particles);
    let gbeyond = beyond_table(r, s);
    r.push("### Every run\n\n");
    r.table(
        &[
            "variant",
            "N",
            "steps",
            acc.symbol,
            "pair interactions",
            "wall s (min)",
            "ns per pair",
            "repeats",
        ],
        &rows,
    );
    r.push(&format!(
        "\nReproduce a run: `gspm run {scene_name} --variant V --particles N --out DIR` \
         (its summary.json has wall_seconds and pair_interactions).\n\n"
    ));
    r.golden(
        scene_name,
        serde_json::json!({
            "runs": gscene,
            "beyond": gbeyond,
            "cheapest_by_pairs": golden_ranking(s),
        }),
    );
}

/// A run's metrics; returns its golden value.
fn run_point_metrics(
    r: &mut Report,
    scene_name: &str,
    acc: Accuracy,
    v: &str,
    pt: &WorkPoint,
) -> serde_json::Value {
    r.metric(point_key(scene_name, v, pt.k, "pairs"), pt.pairs as f64);
    r.metric(point_key(scene_name, v, pt.k, "wall_seconds"), pt.wall);
    if let Some(l1) = pt.error {
        r.metric(point_key(scene_name, v, pt.k, acc.key), l1);
    }
    golden_point(acc, pt)
}

/// A run's golden value: its deterministic numbers (no wall time).
fn golden_point(acc: Accuracy, pt: &WorkPoint) -> serde_json::Value {
    let mut point = serde_json::json!({
        "k": pt.k,
        "steps": pt.steps,
        "pairs": pt.pairs,
        "failure": pt.failure,
    });
    point[acc.key] = serde_json::json!(pt.error.map(round6));
    point
}

fn run_row(v: &str, pt: &WorkPoint) -> Vec<String> {
    vec![
        format!("`{v}`"),
        pt.particles.to_string(),
        pt.steps.to_string(),
        match (&pt.error, &pt.failure) {
            (Some(l1), _) => format!("{l1:.4e}"),
            (None, Some(f)) => format!("failed ({f})"),
            (None, None) => "failed".into(),
        },
        pt.pairs.to_string(),
        format!("{:.4}", pt.wall),
        match pt.ns_per_pair() {
            Some(ns) => format!("{ns:.1}"),
            None => "failed".into(),
        },
        pt.repeats.to_string(),
    ]
}

/// Every variant's run one refinement beyond the studied range, with its metrics; returns
/// their golden values.
fn beyond_table(r: &mut Report, s: &SceneResults) -> serde_json::Value {
    let (scene_name, acc) = (s.scene.name(), s.accuracy);
    r.push(&format!(
        "### One refinement beyond the studied range\n\n\
         Every variant is run once more at N = {}, one refinement beyond the runs above; this \
         run enters no cost, chart or ranking, and shows only whether the variant survives \
         refinement ({} of {} broke down).\n\n",
        s.beyond_particles,
        s.failed_beyond,
        s.lines.len()
    ));
    let mut rows = Vec::new();
    let mut golden = serde_json::Map::new();
    for l in &s.lines {
        let pt = &l.beyond;
        r.metric(beyond_key(scene_name, &l.variant, "pairs"), pt.pairs as f64);
        r.metric(beyond_key(scene_name, &l.variant, "wall_seconds"), pt.wall);
        let broke = pt.error.is_none();
        r.metric(
            beyond_key(scene_name, &l.variant, "broke_down"),
            f64::from(u8::from(broke)),
        );
        if let Some(e) = pt.error {
            r.metric(beyond_key(scene_name, &l.variant, acc.key), e);
        }
        let row = run_row(&l.variant, pt);
        rows.push(row[..4].to_vec());
        golden.insert(l.variant.clone(), golden_point(acc, pt));
    }
    r.table(&["variant", "N", "steps", acc.symbol], &rows);
    r.push("\n");
    serde_json::Value::Object(golden)
}
