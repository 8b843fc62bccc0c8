//! Rankings: the cost of a variant at an accuracy level (interpolated in log-log between the two
//! runs whose errors bracket it, a bound when the coarsest run already meets it, or not
//! reached), the variants ranked by that cost, and the cheapest of them with its lead over the
//! next.
//!
//! Only measured costs are ranked. A bound ("at most the coarsest run's cost") says nothing of
//! what the level really costs, so it cannot be ordered against a measured cost or another
//! bound: a [`Ranking`] holds [`Measured`] costs only, and a [`Measured`] can be made only by
//! [`cost_at_level`] from two bracketing runs. The variants that reach a level below the
//! coarsest run are listed apart ([`Ranking::below_coarsest`]), with their bounds.

/// A cost measured between two runs whose errors bracket the level: the only cost a ranking
/// orders. Made by [`cost_at_level`] alone (its field is private), so a bound cannot become
/// one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measured(f64);

impl Measured {
    /// The cost.
    pub fn value(self) -> f64 {
        self.0
    }
}

/// The cost of reaching an accuracy level.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LevelCost {
    /// Interpolated between two resolutions.
    Interpolated(Measured),
    /// Already met by the coarsest resolution: at most this (a bound, never ranked).
    AtMost(f64),
    /// Not met by any resolution.
    NotReached,
}

impl LevelCost {
    /// The measured cost (`None` for a bound or a level not reached).
    pub fn measured(self) -> Option<Measured> {
        match self {
            LevelCost::Interpolated(c) => Some(c),
            LevelCost::AtMost(_) | LevelCost::NotReached => None,
        }
    }

    /// The bound, when the coarsest run already meets the level.
    pub fn bound(self) -> Option<f64> {
        match self {
            LevelCost::AtMost(c) => Some(c),
            LevelCost::Interpolated(_) | LevelCost::NotReached => None,
        }
    }

    /// The cost as a table cell, its number written by `fmt`.
    pub fn text(self, fmt: impl Fn(f64) -> String) -> String {
        match self {
            LevelCost::Interpolated(c) => fmt(c.value()),
            LevelCost::AtMost(c) => format!("≤ {}", fmt(c)),
            LevelCost::NotReached => "not reached".into(),
        }
    }
}

/// The points `(cost, error)` a level is read from, each with its index in `points`: those
/// with a finite, positive cost and error, in their order.
fn usable(points: &[(f64, f64)]) -> Vec<(usize, f64, f64)> {
    points
        .iter()
        .enumerate()
        .filter(|(_, (c, e))| c.is_finite() && *c > 0.0 && e.is_finite() && *e > 0.0)
        .map(|(i, &(c, e))| (i, c, e))
        .collect()
}

/// The index in `points` of the first usable point whose error is at or below `level` (the
/// first crossing from the coarse end; see [`cost_at_level`]).
pub fn first_at_level(points: &[(f64, f64)], level: f64) -> Option<usize> {
    usable(points)
        .into_iter()
        .find(|&(_, _, e)| e <= level)
        .map(|(i, _, _)| i)
}

/// The cost at which the error first falls to `level`, from points `(cost, error)` in order of
/// increasing resolution (see the module documentation). Points with a non-finite or
/// non-positive cost or error are skipped.
pub fn cost_at_level(points: &[(f64, f64)], level: f64) -> LevelCost {
    let pts = usable(points);
    let Some(i) = pts.iter().position(|&(_, _, e)| e <= level) else {
        return LevelCost::NotReached;
    };
    if i == 0 {
        return LevelCost::AtMost(pts[0].1);
    }
    let ((_, c0, e0), (_, c1, e1)) = (pts[i - 1], pts[i]);
    let t = (level.ln() - e0.ln()) / (e1.ln() - e0.ln());
    LevelCost::Interpolated(Measured((c0.ln() + t * (c1.ln() - c0.ln())).exp()))
}

/// The variants at one level, sorted by what their costs allow: the measured ones ranked,
/// the bounds apart, the rest not reached.
#[derive(Debug, Clone, PartialEq)]
pub struct Ranking<'a> {
    /// The variants with a measured cost, cheapest first (equal costs by name).
    pub ranked: Vec<(&'a str, Measured)>,
    /// The variants that reach the level already at the coarsest run, with the bound (that
    /// run's cost), in the order given: not ranked.
    pub below_coarsest: Vec<(&'a str, f64)>,
    /// The variants that do not reach it, in the order given.
    pub not_reached: Vec<&'a str>,
}

/// The variants' costs at one level, ranked where measured (see [`Ranking`]).
pub fn by_cost(costs: &[(String, LevelCost)]) -> Ranking<'_> {
    let mut ranked: Vec<(&str, Measured)> = costs
        .iter()
        .filter_map(|(v, c)| c.measured().map(|m| (v.as_str(), m)))
        .collect();
    ranked.sort_by(|a, b| a.1.0.total_cmp(&b.1.0).then(a.0.cmp(b.0)));
    Ranking {
        ranked,
        below_coarsest: costs
            .iter()
            .filter_map(|(v, c)| c.bound().map(|b| (v.as_str(), b)))
            .collect(),
        not_reached: costs
            .iter()
            .filter(|(_, c)| *c == LevelCost::NotReached)
            .map(|(v, _)| v.as_str())
            .collect(),
    }
}

/// The head of a ranking.
#[derive(Debug, Clone, PartialEq)]
pub enum Cheapest<'a> {
    /// No variant has a measured cost at the level.
    None,
    /// One variant alone has one.
    Only(&'a str),
    /// The cheapest, the next and the factor by which the next costs more.
    Ahead {
        /// The cheapest variant.
        cheapest: &'a str,
        /// The next cheapest.
        next: &'a str,
        /// `cost(next) / cost(cheapest)`.
        factor: f64,
    },
}

/// The head of `ranked` (as [`by_cost`] ranks it: measured costs only).
pub fn cheapest<'a>(ranked: &[(&'a str, Measured)]) -> Cheapest<'a> {
    match ranked {
        [] => Cheapest::None,
        [(v, _)] => Cheapest::Only(v),
        [(v, a), (w, b), ..] => Cheapest::Ahead {
            cheapest: v,
            next: w,
            factor: b.0 / a.0,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn measured(c: LevelCost) -> f64 {
        c.measured().expect("a measured cost").value()
    }

    #[test]
    fn cost_is_interpolated_in_log_log_between_the_bracketing_runs() {
        // error halves when the cost quadruples: e = c^(-1/2), so e = 2^(-3/2) at c = 8
        let pts = [(1.0, 1.0), (4.0, 0.5), (16.0, 0.25)];
        let c = measured(cost_at_level(&pts, 0.5f64.powf(1.5)));
        assert!((c - 8.0).abs() < 1e-12, "{c}");
        // exactly on a run: the interpolation ends there
        assert!((measured(cost_at_level(&pts, 0.25)) - 16.0).abs() < 1e-12);
        assert_eq!(first_at_level(&pts, 0.3), Some(2));
    }

    #[test]
    fn levels_met_at_once_are_bounds_and_never_measured() {
        let pts = [(1.0, 1.0), (4.0, 0.5)];
        assert_eq!(cost_at_level(&pts, 2.0), LevelCost::AtMost(1.0));
        assert_eq!(cost_at_level(&pts, 2.0).measured(), None);
        assert_eq!(cost_at_level(&pts, 2.0).bound(), Some(1.0));
        assert_eq!(cost_at_level(&pts, 0.1), LevelCost::NotReached);
        assert_eq!(cost_at_level(&[], 0.1), LevelCost::NotReached);
        let s = |c: f64| format!("{c} s");
        assert_eq!(LevelCost::NotReached.text(s), "not reached");
        assert_eq!(LevelCost::AtMost(1.0).text(s), "≤ 1 s");
        assert_eq!(cost_at_level(&pts, 0.5).text(s), "4 s");
    }

    #[test]
    fn the_first_crossing_counts_and_bad_points_are_skipped() {
        // non-monotone: the error dips below the level, rises, and falls again; the NaN run
        // is skipped, so 0.5 is crossed between (1, 1) and (4, 0.25): e = c^(-1), c = 2
        let pts = [
            (1.0, 1.0),
            (2.0, f64::NAN),
            (4.0, 0.25),
            (8.0, 0.6),
            (16.0, 0.1),
        ];
        let c = measured(cost_at_level(&pts, 0.5));
        assert!((c - 2.0).abs() < 1e-12, "{c}");
        // the index is the point's own, the skipped one counted
        assert_eq!(first_at_level(&pts, 0.5), Some(2));
        assert_eq!(first_at_level(&pts, 0.01), None);
    }

    #[test]
    fn only_measured_costs_are_ranked_and_bounds_are_listed_apart() {
        // cspm's bound (100) is below every measured cost: it must not head the ranking
        let pts_b = [(100.0, 1.0), (400.0, 0.25)]; // e = 100 / c: 0.5 at c = 200
        let pts_sph = [(150.0, 1.0), (600.0, 0.25)]; // 0.5 at c = 300
        let costs = vec![
            ("sph".to_string(), cost_at_level(&pts_sph, 0.5)),
            ("gspm".to_string(), LevelCost::NotReached),
            ("cspm".to_string(), LevelCost::AtMost(100.0)),
            ("b".to_string(), cost_at_level(&pts_b, 0.5)),
        ];
        let r = by_cost(&costs);
        let names: Vec<&str> = r.ranked.iter().map(|(v, _)| *v).collect();
        assert_eq!(names, ["b", "sph"]);
        assert!((r.ranked[0].1.value() - 200.0).abs() < 1e-9);
        assert!((r.ranked[1].1.value() - 300.0).abs() < 1e-9);
        assert_eq!(r.below_coarsest, [("cspm", 100.0)]);
        assert_eq!(r.not_reached, ["gspm"]);
        let Cheapest::Ahead {
            cheapest: first,
            next,
            factor,
        } = cheapest(&r.ranked)
        else {
            panic!("two measured costs")
        };
        assert_eq!((first, next), ("b", "sph"));
        assert!((factor - 1.5).abs() < 1e-9, "{factor}");
        assert_eq!(cheapest(&r.ranked[1..]), Cheapest::Only("sph"));
        assert_eq!(cheapest(&[]), Cheapest::None);
    }

    #[test]
    fn a_level_met_by_every_coarsest_run_has_no_ranking() {
        // the TNT slab's 3e-2 and 1e-2: every entry a bound, so no cheapest at all
        let costs = vec![
            ("sph".to_string(), LevelCost::AtMost(2.267e6)),
            ("cspm+av".to_string(), LevelCost::AtMost(2.225e6)),
        ];
        let r = by_cost(&costs);
        assert!(r.ranked.is_empty());
        assert_eq!(cheapest(&r.ranked), Cheapest::None);
        assert_eq!(r.below_coarsest.len(), 2);
    }

    #[test]
    fn equal_measured_costs_rank_by_name() {
        let pts = [(1.0, 1.0), (4.0, 0.25)];
        let costs = vec![
            ("z".to_string(), cost_at_level(&pts, 0.5)),
            ("a".to_string(), cost_at_level(&pts, 0.5)),
        ];
        let names: Vec<&str> = by_cost(&costs).ranked.iter().map(|(v, _)| *v).collect();
        assert_eq!(names, ["a", "z"]);
    }
}
