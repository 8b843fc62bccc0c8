//! What the study finds, typed: per scene its setting, its runs (each variant's points, its
//! pair slope, whether it broke down everywhere), the peers' points and, per accuracy level and
//! cost, every variant's cost and the ranking by it. [`scene_results`] computes them from the
//! runs' points, with no I/O; the report's sections (`scene_section.rs`, `costs.rs`) only
//! format them.

use super::WorkPoint;
use super::accuracy::{Accuracy, accuracy};
use super::params::Params;
use crate::evaluation::ranking::{self, Cheapest, LevelCost, Measured, cost_at_level};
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
    /// `N` of the runs one refinement beyond the studied range.
    pub beyond_particles: usize,
    /// The runs one refinement beyond the studied range that broke down.
    pub failed_beyond: usize,
    /// Per accuracy level (in the order of `levels`), the costs and the ranking by pair
    /// interactions, with the wall seconds beside (unranked).
    pub by_pairs: Vec<LevelRanking>,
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
    /// Its run one refinement beyond the studied range: not on the charts, not in any cost,
    /// only to show whether the variant survives refinement.
    pub beyond: WorkPoint,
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

/// One accuracy level: every variant's costs, the ranking by measured pair interactions and
/// its head, and the variants that reach the level only below the coarsest run (bounds, not
/// ranked).
#[derive(Debug, Clone, PartialEq)]
pub struct LevelRanking {
    /// The level of the scene's error.
    pub level: f64,
    /// Each variant's cost at it in pair interactions, in the order of the lines.
    pub pairs: Vec<(String, LevelCost)>,
    /// Each variant's cost at it in wall seconds, in the order of the lines: shown, never
    /// ranked (one timing per run, no paired repeats, so no interval).
    pub wall: Vec<(String, LevelCost)>,
    /// When `sph`'s cost is measured: each other variant's measured cost over SPH's.
    pub over_sph: Vec<(String, f64)>,
    /// The variants with a measured cost in pair interactions, cheapest first
    /// ([`ranking::by_cost`]).
    pub ranked: Vec<Ranked>,
    /// The variants that reach the level already at the coarsest run, with their bounds, in
    /// the order of the lines: not ranked.
    pub below_coarsest: Vec<Bound>,
    /// The variants that do not reach it.
    pub not_reached: Vec<String>,
    /// The head of the ranking.
    pub head: Head,
}

/// A variant that meets a level already at its coarsest run: its cost is at most that run's.
#[derive(Debug, Clone, PartialEq)]
pub struct Bound {
    /// The variant.
    pub variant: String,
    /// The coarsest run's pair interactions.
    pub pairs: f64,
    /// Its wall seconds at the level (a bound too).
    pub wall: LevelCost,
}

/// A ranked variant at one level.
#[derive(Debug, Clone, PartialEq)]
pub struct Ranked {
    /// The variant.
    pub variant: String,
    /// Its measured cost in pair interactions.
    pub pairs: Measured,
    /// That cost over the cheapest's (1 for the cheapest).
    pub over_cheapest: f64,
    /// Its wall seconds at the level (unranked, beside).
    pub wall: LevelCost,
    /// How its runs finer than the two its cost is read from fared, to one refinement beyond
    /// the studied range.
    pub finer: Finer,
}

/// How a variant's runs finer than those a level's cost is read from fared, the run one
/// refinement beyond the studied range included.
#[derive(Debug, Clone, PartialEq)]
pub enum Finer {
    /// Every one reached its end time, the finest with this many particles.
    Held {
        /// `N` of the run beyond the range.
        particles: usize,
    },
    /// The first that did not.
    Failed {
        /// Its `N`.
        particles: usize,
        /// Its breakdown.
        failure: String,
        /// Whether it is the run beyond the studied range.
        beyond: bool,
    },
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
/// Per variant, its points over the studied resolutions and its run one refinement beyond.
pub(super) type Lines = Vec<(String, Vec<WorkPoint>, WorkPoint)>;

pub(super) fn scene_results(
    p: &Params,
    (scene, setting): (SceneName, Setting),
    lines: Lines,
    peers: Vec<PeerLine>,
) -> SceneResults {
    let names: Vec<String> = lines.iter().map(|(v, _, _)| v.clone()).collect();
    let coverage = Coverage::of(&names, |m| crate::problems::refuses(scene, m));
    let lines: Vec<Line> = lines
        .into_iter()
        .map(|(variant, points, beyond)| line(variant, points, beyond))
        .collect();
    let failed_runs = lines
        .iter()
        .flat_map(|l| &l.points)
        .filter(|pt| pt.error.is_none())
        .count();
    let failed_beyond = lines.iter().filter(|l| l.beyond.error.is_none()).count();
    SceneResults {
        scene,
        accuracy: accuracy(scene),
        setting,
        coverage,
        by_pairs: p
            .levels
            .iter()
            .map(|&level| level_ranking(&lines, level))
            .collect(),
        beyond_particles: lines.first().map_or(0, |l| l.beyond.particles),
        lines,
        peers,
        failed_runs,
        failed_beyond,
    }
}

/// A variant's line: its points, its pair slope, whether it broke down everywhere, and its
/// run beyond the range.
fn line(variant: String, points: Vec<WorkPoint>, beyond: WorkPoint) -> Line {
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
        beyond,
    }
}

/// The cost at `level` of line `l` by `cost`.
fn level_cost(l: &Line, cost: Cost, level: f64) -> LevelCost {
    cost_at_level(&curve_points(l.curve(cost)), level)
}

fn curve_points(c: &Curve) -> Vec<(f64, f64)> {
    c.x.iter().copied().zip(c.y.iter().copied()).collect()
}

/// How line `l`'s runs finer than the first run at or below `level` (by pair interactions)
/// fared, the run beyond the range last.
fn finer(l: &Line, level: f64) -> Finer {
    let measured: Vec<&WorkPoint> = l.points.iter().filter(|pt| pt.error.is_some()).collect();
    let bracket = ranking::first_at_level(&curve_points(&l.by_pairs), level)
        .and_then(|i| measured.get(i))
        .map_or(0, |pt| pt.particles);
    let finer_runs = l.points.iter().filter(|pt| pt.particles > bracket);
    match finer_runs
        .chain(std::iter::once(&l.beyond))
        .find(|pt| pt.error.is_none())
    {
        Some(pt) => Finer::Failed {
            particles: pt.particles,
            failure: pt
                .failure
                .clone()
                .unwrap_or_else(|| "no finite error".into()),
            beyond: std::ptr::eq(pt, &l.beyond),
        },
        None => Finer::Held {
            particles: l.beyond.particles,
        },
    }
}

/// Every variant's costs at `level`, the ranking by measured pair interactions and its head,
/// and the costs over SPH's.
fn level_ranking(lines: &[Line], level: f64) -> LevelRanking {
    let costs = |cost| -> Vec<(String, LevelCost)> {
        lines
            .iter()
            .map(|l| (l.variant.clone(), level_cost(l, cost, level)))
            .collect()
    };
    let (pairs, wall) = (costs(Cost::Pairs), costs(Cost::Wall));
    let measured = |v: &str| {
        pairs
            .iter()
            .find(|(w, _)| w == v)
            .and_then(|(_, c)| c.measured())
    };
    let over_sph = match measured("sph") {
        Some(sph) => pairs
            .iter()
            .filter(|(v, _)| v != "sph")
            .filter_map(|(v, c)| c.measured().map(|m| (v.clone(), m.value() / sph.value())))
            .collect(),
        None => Vec::new(),
    };
    let r = ranking::by_cost(&pairs);
    let head = ranking::cheapest(&r.ranked).into();
    let line_of = |v: &str| lines.iter().position(|l| l.variant == v).expect("a line");
    let ranked = r
        .ranked
        .iter()
        .map(|&(v, m)| Ranked {
            variant: v.to_string(),
            pairs: m,
            over_cheapest: m.value() / r.ranked[0].1.value(),
            wall: wall[line_of(v)].1,
            finer: finer(&lines[line_of(v)], level),
        })
        .collect();
    LevelRanking {
        level,
        over_sph,
        ranked,
        below_coarsest: r
            .below_coarsest
            .iter()
            .map(|&(v, b)| Bound {
                variant: v.to_string(),
                pairs: b,
                wall: wall[line_of(v)].1,
            })
            .collect(),
        not_reached: r.not_reached.iter().map(|v| v.to_string()).collect(),
        head,
        pairs,
        wall,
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
            repeats: 1,
            failure: error.is_none().then(|| "blew up".to_string()),
        }
    }

    /// Three variants over k = 1, 2, 4, each with its run at k = 8 beyond the range. By hand
    /// (e = error, c = pairs, log-log interpolation between the bracketing runs):
    /// - `sph`: e = 0.2, 0.05, 0.0125 at c = 100, 400, 1600 (e = 20 / c): 0.1 at c = 200,
    ///   1e-2 not reached; it breaks down at k = 8;
    /// - `gspm`: e = 0.08, 0.04, 0.02 at c = 150, 600, 2400 (e = 0.08 (150 / c)^(1/2)):
    ///   0.1 met at k = 1 (a bound, 150), 3e-2 at c = 600 (4/3)^2 = 1066.67; holds at k = 8;
    /// - `bad`: breaks down everywhere.
    fn three() -> SceneResults {
        let p = Params {
            levels: vec![1e-1, 3e-2, 1e-3],
            ..Params::default()
        };
        let lines = vec![
            (
                "sph".to_string(),
                vec![
                    point(1, 100, Some(0.2)),
                    point(2, 400, Some(0.05)),
                    point(4, 1600, Some(0.0125)),
                ],
                point(8, 2000, None),
            ),
            (
                "gspm".to_string(),
                vec![
                    point(1, 150, Some(0.08)),
                    point(2, 600, Some(0.04)),
                    point(4, 2400, Some(0.02)),
                ],
                point(8, 9600, Some(0.01)),
            ),
            (
                "bad".to_string(),
                vec![point(1, 0, None), point(2, 0, None), point(4, 0, None)],
                point(8, 0, None),
            ),
        ];
        let tube = Setting::Tube { base: 400 };
        scene_results(&p, (SceneName::ShockTube, tube), lines, vec![])
    }

    #[test]
    fn lines_keep_their_runs_and_the_run_beyond_the_range_apart() {
        let s = three();
        assert_eq!(s.failed_runs, 3);
        assert_eq!(s.failed_beyond, 2);
        assert_eq!(s.beyond_particles, 3200);
        assert_eq!(s.lines[2].broke_down.as_deref(), Some("blew up"));
        assert_eq!(s.lines[0].broke_down, None);
        assert!(s.lines[2].by_pairs.x.is_empty());
        // the run beyond the range is on no chart
        assert_eq!(s.lines[1].by_pairs.x, [150.0, 600.0, 2400.0]);
        assert_eq!(s.lines[1].by_wall.y, [0.08, 0.04, 0.02]);
        let slope = s.lines[0].pairs_slope.expect("a fit");
        assert!((slope - 2.0).abs() < 1e-12, "{slope}");
    }

    #[test]
    fn a_bound_is_listed_apart_and_never_ranked_nor_divided_by_sph() {
        let s = three();
        let first = &s.by_pairs[0];
        assert_eq!(first.pairs[1].1, LevelCost::AtMost(150.0));
        // gspm's bound (150) is below sph's measured 200, yet only sph is ranked
        let ranked: Vec<&str> = first.ranked.iter().map(|r| r.variant.as_str()).collect();
        assert_eq!(ranked, ["sph"]);
        assert!((first.ranked[0].pairs.value() - 200.0).abs() < 1e-9);
        assert_eq!(first.head, Head::Only("sph".into()));
        assert_eq!(
            first.below_coarsest,
            [Bound {
                variant: "gspm".into(),
                pairs: 150.0,
                wall: LevelCost::AtMost(150.0e-8)
            }]
        );
        assert_eq!(first.not_reached, ["bad"]);
        assert!(first.over_sph.is_empty(), "{:?}", first.over_sph);
        // the wall seconds are beside, unranked: 1e-8 s per pair here
        let wall = first.ranked[0].wall.measured().expect("measured").value();
        assert!((wall - 200.0e-8).abs() < 1e-15, "{wall}");
    }

    #[test]
    fn a_finer_run_inside_the_range_that_broke_down_is_the_one_shown() {
        // e = 20 / c: 0.1 bracketed by k = 2 (N = 800); k = 4 (N = 1600) breaks down inside the
        // range, before the run beyond (which holds)
        let p = Params {
            levels: vec![1e-1],
            ..Params::default()
        };
        let lines = vec![(
            "sph".to_string(),
            vec![
                point(1, 100, Some(0.2)),
                point(2, 400, Some(0.05)),
                point(4, 1600, None),
            ],
            point(8, 6400, Some(0.003)),
        )];
        let tube = Setting::Tube { base: 400 };
        let s = scene_results(&p, (SceneName::ShockTube, tube), lines, vec![]);
        assert_eq!(
            s.by_pairs[0].ranked[0].finer,
            Finer::Failed {
                particles: 1600,
                failure: "blew up".into(),
                beyond: false
            }
        );
        assert_eq!(s.failed_beyond, 0);
    }

    #[test]
    fn each_ranked_variant_shows_how_its_finer_runs_fared() {
        let s = three();
        // sph at 0.1: bracketed by k = 2 (N = 800); k = 4 holds, k = 8 (beyond) breaks down
        assert_eq!(
            s.by_pairs[0].ranked[0].finer,
            Finer::Failed {
                particles: 3200,
                failure: "blew up".into(),
                beyond: true
            }
        );
        // at 3e-2: sph at 20 / 0.03 = 666.67, gspm at 1066.67, both bracketed by k = 4;
        // gspm's run beyond holds
        let second = &s.by_pairs[1];
        let ranked: Vec<&str> = second.ranked.iter().map(|r| r.variant.as_str()).collect();
        assert_eq!(ranked, ["sph", "gspm"]);
        let (c_sph, c_gspm) = (
            second.ranked[0].pairs.value(),
            second.ranked[1].pairs.value(),
        );
        assert!((c_sph - 20.0 / 0.03).abs() < 1e-9, "{c_sph}");
        assert!(
            (c_gspm - 600.0 * (4.0f64 / 3.0).powi(2)).abs() < 1e-9,
            "{c_gspm}"
        );
        let Head::Ahead { factor, .. } = &second.head else {
            panic!("{:?}", second.head)
        };
        assert!((factor - 1.6).abs() < 1e-9, "{factor}");
        assert!((second.ranked[1].over_cheapest - 1.6).abs() < 1e-9);
        assert_eq!(second.ranked[0].over_cheapest, 1.0);
        assert_eq!(second.ranked[1].finer, Finer::Held { particles: 3200 });
        assert!(matches!(
            second.ranked[0].finer,
            Finer::Failed { beyond: true, .. }
        ));
        assert_eq!(s.by_pairs[2].head, Head::None);
    }
}
