//! The index's method choices from the ranking: per scene and accuracy level, the cheapest
//! variant with a measured cost, its first run that meets the level, the next cheapest, and
//! its finer runs' fate. Typed, from [`Results`]; the index formats them.

use super::results::{Finer, LevelRanking, Results, SceneResults};
use crate::report::finding::{Finding, MethodChoice};

/// Every scene's choices, level by level.
pub(super) fn findings(study: &str, results: &Results) -> Vec<Finding> {
    results
        .scenes
        .iter()
        .flat_map(|s| s.by_pairs.iter().map(move |l| choice(study, s, l)))
        .map(Finding::Choice)
        .collect()
}

fn choice(study: &str, s: &SceneResults, l: &LevelRanking) -> MethodChoice {
    let head = l.ranked.first();
    let line = head.and_then(|h| s.lines.iter().find(|line| line.variant == h.variant));
    let first_meeting = line.and_then(|line| {
        line.points
            .iter()
            .find(|pt| pt.error.is_some_and(|e| e <= l.level))
            .map(|pt| (pt.particles, pt.steps, pt.error.unwrap_or(f64::NAN)))
    });
    let (fails, finest) = match head.map(|h| &h.finer) {
        Some(Finer::Failed {
            particles, failure, ..
        }) => (Some((*particles, failure.clone())), *particles),
        Some(Finer::Held { particles }) => (None, *particles),
        None => (None, 0),
    };
    MethodChoice {
        study: study.into(),
        scene: s.scene.name().into(),
        measure: s.accuracy.symbol.into(),
        level: l.level,
        method: head.map(|h| h.variant.clone()),
        pairs: head.map_or(f64::NAN, |h| h.pairs.value()),
        first_meeting,
        next: l
            .ranked
            .get(1)
            .map(|n| (n.variant.clone(), n.over_cheapest)),
        fails,
        finest,
    }
}
