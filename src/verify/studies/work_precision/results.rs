//! What the study finds, typed: per scene its setting, its runs (each variant's points, its
//! pair slope, whether it broke down everywhere), the peers' points and, per accuracy level and
//! cost, every variant's cost and the ranking by it. [`scene_results`] computes them from the
//! runs' points, with no I/O; the report's sections (`scene_section.rs`, `costs.rs`) only
//! format them.

use super::WorkPoint;
use super::accuracy::{Accuracy, accuracy};
use super::params::Params;
use crate::evaluation::ranking::{self, Cheapest, LevelCost, cost_at_level};
use crate::measure::order::observed_order;
use crate::run::SceneName;
use crate::verify::studies::coverage::Coverage;

/// What the study finds: one entry per scene, in the order of `scenes`.
#[derive(Debug, Clone, PartialEq)]
pub struct Results {
    /// Each scene's results.
    pub scenes: Vec<SceneResults>,
}

/// One scene's results.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneResults {
    /// The scene.
    pub scene: SceneName,
    /// Its error measure.
    pub accuracy: Accuracy,
    /// How it is refined.
    pub setting: Setting,
    /// The registered methods against the variants run on it.
    pub coverage: Coverage,
    /// Every variant over the resolutions, in the order of `variants`.
    pub lines: Vec<Line>,
    /// The peers' lines (error only), in the order of `peers`; a peer without output on
    /// this scene has none.
    pub peers: Vec<PeerLine>,
    /// The runs that broke down.
    pub failed_runs: usize,
    /// Per accuracy level (in the order of `levels`), the costs in pair interactions.
    pub by_pairs: Vec<LevelRanking>,
    /// Per accuracy level, the costs in wall seconds.
    pub by_wall: Vec<LevelRanking>,
}

impl SceneResults {
    /// The rankings by `cost`.
    pub fn by(&self, cost: Cost) -> &[LevelRanking] {
        match cost {
            Cost::Pairs => &self.by_pairs,
            Cost::Wall => &self.by_wall,
        }
    }
}

/// How a scene is refined: its count at `k = 1` and what the report says of its setting.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Setting {
    /// The paper's shock tube: `N = base k`, `h` and `dt` scaled by `1/k`.
    Tube {
        /// `N` at `k = 1`.
        base: usize,
    },
    /// The TNT slab at the TNT study's base setting.
    Tnt {
        /// `N` at `k = 1`.
        base: usize,
        /// The initial smoothing length over the spacing at the base count.
        h0_over_dx: f64,
        /// The paper's step (at the paper's count).
        paper_dt: f64,
        /// The paper's count, which the step scales with.
        paper_particles: usize,
    },
}

/// One variant over the resolutions.
#[derive(Debug, Clone, PartialEq)]
pub struct Line {
    /// The variant's name.
    pub variant: String,
    /// Its runs, coarse to fine.
    pub points: Vec<WorkPoint>,
    /// The slope of its pair interactions against N in log-log (`None` without a fit).
    pub pairs_slope: Option<f64>,
    /// When it broke down at every resolution: the first run's breakdown (`failed` when it
    /// has none to tell).
    pub broke_down: Option<String>,
    /// Its line on the chart of pair interactions: the runs that did not break down,
    /// `(pairs, error)`, coarse to fine.
    pub by_pairs: Curve,
    /// Its line on the chart of wall time.
    pub by_wall: Curve,
}

impl Line {
    /// Its line on the chart of `cost`.
    pub fn curve(&self, cost: Cost) -> &Curve {
        match cost {
            Cost::Pairs => &self.by_pairs,
            Cost::Wall => &self.by_wall,
        }
    }
}

/// A line of a chart: its points' abscissae (a cost) and ordinates (an error).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Curve {
    /// The costs.
    pub x: Vec<f64>,
    /// The errors, `y[i]` at `x[i]`.
    pub y: Vec<f64>,
}

/// A peer code's error at its harness twin's pair interactions.
#[derive(Debug, Clone, PartialEq)]
pub struct PeerLine {
    /// The peer (a folder of `data/peers/`).
    pub name: String,
    /// Its harness twin, whose pairs place the points.
    pub twin: String,
    /// Its line on the chart of pair interactions: the twin's pairs against the peer's
    /// L1(rho), coarse to fine.
    pub curve: Curve,
}

/// The two costs of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Cost {
    /// Pair interactions.
    Pairs,
    /// Wall seconds.
    Wall,
}

impl Cost {
    /// The cost of the run `pt`.
    pub fn of(self, pt: &WorkPoint) -> f64 {
        match self {
            Cost::Pairs => pt.pairs as f64,
            Cost::Wall => pt.wall,
        }
    }
}

/// One accuracy level by one cost: every variant's cost, the ranking and its head.
#[derive(Debug, Clone, PartialEq)]
pub struct LevelRanking {
    /// The level of the scene's error.
    pub level: f64,
    /// Each variant's cost at it, in the order of the lines.
    pub costs: Vec<(String, LevelCost)>,
    /// By pair interactions, and when `sph` reaches the level: each other variant that
    /// reaches it, its cost over SPH's.
    pub over_sph: Vec<(String, f64)>,
    /// The variants that reach it, cheapest first ([`ranking::by_cost`]).
    pub ranked: Vec<(String, f64)>,
    /// The head of the ranking.
    pub head: Head,
}

/// The head of a ranking ([`Cheapest`], owned).
#[derive(Debug, Clone, PartialEq)]
pub enum Head {
    /// No variant reaches the level.
    None,
    /// One variant alone reaches it.
    Only(String),
    /// The cheapest, the next and the factor by which the next costs more.
    Ahead {
        /// The cheapest variant.
        cheapest: String,
        /// The next cheapest.
        next: String,
        /// `cost(next) / cost(cheapest)`.
        factor: f64,
    },
}

impl From<Cheapest<'_>> for Head {
    fn from(c: Cheapest<'_>) -> Self {
        match c {
            Cheapest::None => Head::None,
            Cheapest::Only(v) => Head::Only(v.into()),
            Cheapest::Ahead {
                cheapest,
                next,
                factor,
            } => Head::Ahead {
                cheapest: cheapest.into(),
                next: next.into(),
                factor,
            },
        }
    }
}

/// Scene `scene`'s results from its setting, its variants' `lines` (`(variant, points)`,
/// coarse to fine) and its peers' points.
pub(super) fn scene_results(
    p: &Params,
    (scene, setting): (SceneName, Setting),
    lines: Vec<(String, Vec<WorkPoint>)>,
    peers: Vec<PeerLine>,
) -> SceneResults {
    let names: Vec<String> = lines.iter().map(|(v, _)| v.clone()).collect();
    let coverage = Coverage::of(&names, |m| crate::problems::refuses(scene, m));
    let lines: Vec<Line> = lines
        .into_iter()
        .map(|(variant, points)| line(variant, points))
        .collect();
    let failed_runs = lines
        .iter()
        .flat_map(|l| &l.points)
        .filter(|pt| pt.error.is_none())
        .count();
    let rank = |cost| {
        p.levels
            .iter()
            .map(|&level| level_ranking(&lines, cost, level))
            .collect()
    };
    SceneResults {
        scene,
        accuracy: accuracy(scene),
        setting,
        coverage,
        by_pairs: rank(Cost::Pairs),
        by_wall: rank(Cost::Wall),
        lines,
        peers,
        failed_runs,
    }
}

/// A variant's line: its points, its pair slope and whether it broke down everywhere.
fn line(variant: String, points: Vec<WorkPoint>) -> Line {
    let ns: Vec<f64> = points.iter().map(|pt| pt.particles as f64).collect();
    let pairs: Vec<f64> = points.iter().map(|pt| pt.pairs as f64).collect();
    let pairs_slope = observed_order(&ns, &pairs).ok().map(|fit| fit.slope);
    let broke_down = points.iter().all(|pt| pt.error.is_none()).then(|| {
        points
            .first()
            .and_then(|pt| pt.failure.clone())
            .unwrap_or_else(|| "failed".into())
    });
    let curve = |cost: Cost| {
        let (x, y) = points
            .iter()
            .filter_map(|pt| pt.error.map(|e| (cost.of(pt), e)))
            .unzip();
        Curve { x, y }
    };
    Line {
        by_pairs: curve(Cost::Pairs),
        by_wall: curve(Cost::Wall),
        variant,
        points,
        pairs_slope,
        broke_down,
    }
}

/// Every variant's cost at `level` by `cost`, their ranking and its head, and by pairs the
/// costs over SPH's.
fn level_ranking(lines: &[Line], cost: Cost, level: f64) -> LevelRanking {
    let costs: Vec<(String, LevelCost)> = lines
        .iter()
        .map(|l| {
            let c = l.curve(cost);
            let points: Vec<(f64, f64)> = c.x.iter().copied().zip(c.y.iter().copied()).collect();
            (l.variant.clone(), cost_at_level(&points, level))
        })
        .collect();
    let sph = costs
        .iter()
        .find(|(v, _)| v == "sph")
        .and_then(|(_, c)| c.value())
        .filter(|_| cost == Cost::Pairs);
    let over_sph = match sph {
        Some(sph) => costs
            .iter()
            .filter(|(v, _)| v != "sph")
            .filter_map(|(v, c)| c.value().map(|value| (v.clone(), value / sph)))
            .collect(),
        None => Vec::new(),
    };
    let ranked = ranking::by_cost(&costs);
    let head = ranking::cheapest(&ranked).into();
    let ranked = ranked.into_iter().map(|(v, c)| (v.clone(), c)).collect();
    LevelRanking {
        level,
        costs,
        over_sph,
        ranked,
        head,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(k: usize, pairs: u64, error: Option<f64>) -> WorkPoint {
        WorkPoint {
            k,
            particles: 400 * k,
            steps: 10 * k,
            error,
            pairs,
            wall: pairs as f64 * 1e-8,
            ns_per_pair: Some(10.0),
            repeats: 1,
            failure: error.is_none().then(|| "blew up".to_string()),
        }
    }

    #[test]
    fn levels_are_ranked_in_evaluation_and_sph_is_the_reference_by_pairs_only() {
        let p = Params {
            levels: vec![1e-1, 1e-3],
            ..Params::default()
        };
        let lines = vec![
            (
                "sph".to_string(),
                vec![point(1, 100, Some(0.2)), point(2, 400, Some(0.05))],
            ),
            (
                "gspm".to_string(),
                vec![point(1, 150, Some(0.08)), point(2, 600, Some(0.02))],
            ),
            (
                "bad".to_string(),
                vec![point(1, 0, None), point(2, 0, None)],
            ),
        ];
        let tube = Setting::Tube { base: 400 };
        let s = scene_results(&p, (SceneName::ShockTube, tube), lines, vec![]);
        assert_eq!(s.failed_runs, 2);
        assert_eq!(s.lines[2].broke_down.as_deref(), Some("blew up"));
        assert_eq!(s.lines[0].broke_down, None);
        assert!(s.lines[2].by_pairs.x.is_empty());
        assert_eq!(s.lines[1].by_pairs.x, [150.0, 600.0]);
        assert_eq!(s.lines[1].by_wall.y, [0.08, 0.02]);
        let slope = s.lines[0].pairs_slope.expect("a fit");
        assert!((slope - 2.0).abs() < 1e-12, "{slope}");
        let first = &s.by_pairs[0];
        assert_eq!(first.costs[1].1, LevelCost::AtMost(150.0));
        assert_eq!(first.ranked[0].0, "gspm");
        let Head::Ahead { cheapest, next, .. } = &first.head else {
            panic!("{:?}", first.head)
        };
        assert_eq!((cheapest.as_str(), next.as_str()), ("gspm", "sph"));
        assert_eq!(first.over_sph.len(), 1);
        assert_eq!(first.over_sph[0].0, "gspm");
        assert!(s.by_wall[0].over_sph.is_empty());
        assert_eq!(s.by_pairs[1].head, Head::None);
    }
}
