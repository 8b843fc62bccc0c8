//! A comparison the findings draw at the paper's N and step, redone at every setting the
//! study sweeps where both methods reached the end: each N of the refinements and each h of
//! the h sensitivity (issue 29, item 3: no conclusion generalises from one setting).

use super::refinement::RefinementResult;
use super::sensitivity::{Cell, Sensitivity};
use crate::evaluation::over_settings::OverSettings;
use std::collections::BTreeMap;

/// L1(rho) and the TV excess of rho of one method at one setting.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Point {
    l1_rho: f64,
    tv_excess_rho: f64,
}

/// Which side of the other method's figure a comparison claims.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Side {
    Below,
    Above,
}

impl Side {
    /// Whether `value` is on this side of `pivot`.
    fn holds(self, value: f64, pivot: f64) -> bool {
        match self {
            Side::Below => value < pivot,
            Side::Above => value > pivot,
        }
    }

    fn word(self) -> &'static str {
        match self {
            Side::Below => "below",
            Side::Above => "above",
        }
    }
}

/// One swept setting, as the sentence names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Setting {
    /// The particle count of the refinements.
    N,
    /// The smoothing length of the h sensitivity (N = 400).
    H,
}

impl Setting {
    fn format(self, value: f64) -> String {
        match self {
            Setting::N => format!("{value:.0}"),
            Setting::H => format!("{value}"),
        }
    }

    fn name(self) -> &'static str {
        match self {
            Setting::N => "N",
            Setting::H => "h",
        }
    }

    fn sweep(self) -> &'static str {
        match self {
            Setting::N => "over the refinement (fixed h/dx)",
            Setting::H => "over the h sensitivity (N = 400)",
        }
    }
}

/// A method's figures against another's over one sweep.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Versus {
    pub(super) setting: Setting,
    /// L1(rho) over the other's, at each setting where both reached the end, judged on
    /// `l1_side` of 1.
    pub(super) l1_ratio: Option<OverSettings>,
    pub(super) l1_side: Side,
    /// The TV excess of rho minus the other's, at the same settings, judged on `tv_side` of 0.
    pub(super) tv_difference: Option<OverSettings>,
    pub(super) tv_side: Side,
}

/// Each setting's figures of one method in one sweep.
type Points = BTreeMap<u64, (f64, Point)>;

/// What the comparisons are drawn from: the refinements and the h sensitivity.
pub(super) struct Sweeps<'a> {
    pub(super) refinements: Vec<&'a RefinementResult>,
    pub(super) h_sensitivity: Option<&'a Sensitivity>,
}

impl Sweeps<'_> {
    /// `v` against `other` over `setting`, claimed on `l1_side` of 1 and `tv_side` of 0.
    pub(super) fn versus(
        &self,
        v: &str,
        other: &str,
        setting: Setting,
        (l1_side, tv_side): (Side, Side),
    ) -> Versus {
        let (a, b) = (self.points(v, setting), self.points(other, setting));
        let paired: Vec<(f64, Point, Point)> = a
            .iter()
            .filter_map(|(key, (s, pa))| b.get(key).map(|(_, pb)| (*s, *pa, *pb)))
            .collect();
        let over = |value: fn(Point, Point) -> f64, holds: &dyn Fn(f64) -> bool| {
            let points: Vec<(f64, f64)> = paired
                .iter()
                .map(|(s, pa, pb)| (*s, value(*pa, *pb)))
                .collect();
            OverSettings::new(&points, holds)
        };
        Versus {
            setting,
            l1_ratio: over(|a, b| a.l1_rho / b.l1_rho, &|r| l1_side.holds(r, 1.0)),
            l1_side,
            tv_difference: over(|a, b| a.tv_excess_rho - b.tv_excess_rho, &|d| {
                tv_side.holds(d, 0.0)
            }),
            tv_side,
        }
    }

    /// The figures of `v` at each setting of the sweep where it reached the end, keyed by the
    /// setting's bits (the refinements' runs at one N are the same run).
    fn points(&self, v: &str, setting: Setting) -> Points {
        let mut points = Points::new();
        let mut add = |s: f64, p: Point| {
            points.insert(s.to_bits(), (s, p));
        };
        match setting {
            Setting::N => {
                for run in self
                    .refinements
                    .iter()
                    .flat_map(|r| &r.variants)
                    .filter(|r| r.name == v)
                    .flat_map(|r| &r.runs)
                {
                    if let Some(m) = &run.1.metrics {
                        let point = Point {
                            l1_rho: m.errors["rho"].l1,
                            tv_excess_rho: m.tv_excess_rho,
                        };
                        add(400.0 * run.0 as f64, point);
                    }
                }
            }
            Setting::H => {
                for row in self.h_sensitivity.iter().flat_map(|t| &t.rows) {
                    let cell = row.cells.iter().find(|(m, _)| m.to_string() == v);
                    if let Some((
                        _,
                        Cell::Reached {
                            l1_rho,
                            tv_excess_rho,
                        },
                    )) = cell
                    {
                        let point = Point {
                            l1_rho: *l1_rho,
                            tv_excess_rho: *tv_excess_rho,
                        };
                        add(row.value, point);
                    }
                }
            }
        }
        points
    }
}

impl Versus {
    /// "its L1(rho) is above `other`'s at every N ... (ratio a to b)", or where it is not;
    /// `None` when the sweep paired no runs.
    pub(super) fn l1_text(&self, other: &str) -> Option<String> {
        let s = self.l1_ratio.as_ref()?;
        let range = format!("ratio {:.2} to {:.2}", s.best.0, s.worst.0);
        Some(format!(
            "L1(rho) {} {other}'s {}",
            self.l1_side.word(),
            self.where_text(s, &range),
        ))
    }

    /// "TV excess below `other`'s at ..."; `None` when the sweep paired no runs.
    pub(super) fn tv_text(&self, other: &str) -> Option<String> {
        let s = self.tv_difference.as_ref()?;
        let range = format!("difference {:+.4} to {:+.4}", s.best.0, s.worst.0);
        Some(format!(
            "TV excess {} {other}'s {}",
            self.tv_side.word(),
            self.where_text(s, &range),
        ))
    }

    /// Whether both comparisons hold at every paired setting (false when nothing paired).
    pub(super) fn both_hold_everywhere(&self) -> bool {
        let everywhere =
            |s: &Option<OverSettings>| s.as_ref().is_some_and(|s| s.fails_at.is_empty());
        everywhere(&self.l1_ratio) && everywhere(&self.tv_difference)
    }

    /// Whether the sweep paired any runs.
    pub(super) fn paired(&self) -> bool {
        self.l1_ratio.is_some()
    }

    /// Whether L1(rho) is on its side at every setting of the sweep (true when nothing
    /// paired: then no setting contradicts the one measured).
    pub(super) fn l1_holds_where_paired(&self) -> bool {
        self.l1_ratio.as_ref().is_none_or(|s| s.fails_at.is_empty())
    }

    /// The settings at which the comparison holds, and those at which it does not, with the
    /// `range` of its values.
    fn where_text(&self, s: &OverSettings, range: &str) -> String {
        let name = self.setting.name();
        let list = |xs: &[f64]| {
            xs.iter()
                .map(|x| self.setting.format(*x))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let holds: Vec<f64> = s
            .points
            .iter()
            .map(|p| p.0)
            .filter(|x| !s.fails_at.contains(x))
            .collect();
        let all = list(&s.points.iter().map(|p| p.0).collect::<Vec<_>>());
        let sweep = self.setting.sweep();
        if s.fails_at.is_empty() {
            format!("at every {name} {sweep} where both ran ({name} = {all}; {range})")
        } else if holds.is_empty() {
            format!("at no {name} {sweep} where both ran ({name} = {all}; {range})")
        } else {
            format!(
                "{sweep} at {name} = {} only, not at {name} = {} ({range})",
                list(&holds),
                list(&s.fails_at)
            )
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::sensitivity::SensitivityRow;
    use super::*;
    use crate::methods::Method;

    /// An h table with `a` and `b` (L1, TV) at three h, `b` failing at the last.
    fn table() -> Sensitivity {
        let m = |name: &str| name.parse::<Method>().unwrap();
        let reached = |l1_rho, tv_excess_rho| Cell::Reached {
            l1_rho,
            tv_excess_rho,
        };
        let row = |value, cells| SensitivityRow {
            value,
            h_over_dx: None,
            cells,
        };
        Sensitivity {
            rows: vec![
                row(
                    0.01,
                    vec![
                        (m("sph"), reached(0.02, 0.05)),
                        (m("gspm"), reached(0.01, 0.01)),
                    ],
                ),
                row(
                    0.02,
                    vec![
                        (m("sph"), reached(0.02, 0.05)),
                        (m("gspm"), reached(0.03, 0.01)),
                    ],
                ),
                row(
                    0.03,
                    vec![
                        (m("sph"), Cell::Failed("x".into())),
                        (m("gspm"), reached(0.5, 0.0)),
                    ],
                ),
            ],
        }
    }

    fn over_h(t: &Sensitivity) -> Sweeps<'_> {
        Sweeps {
            refinements: vec![],
            h_sensitivity: Some(t),
        }
    }

    #[test]
    fn a_comparison_is_judged_where_both_ran_and_names_where_it_fails() {
        let t = table();
        let sweeps = over_h(&t);
        let v = sweeps.versus("gspm", "sph", Setting::H, (Side::Below, Side::Below));
        // ratios by hand: 0.01/0.02 = 0.5 at h = 0.01, 0.03/0.02 = 1.5 at h = 0.02; h = 0.03
        // is not paired (SPH failed there)
        let l1 = v.l1_ratio.as_ref().unwrap();
        assert_eq!(l1.points, vec![(0.01, 0.5), (0.02, 1.5)]);
        assert_eq!(l1.fails_at, vec![0.02]);
        let text = v.l1_text("SPH").unwrap();
        assert!(
            text.contains("at h = 0.01 only, not at h = 0.02 (ratio 0.50 to 1.50)"),
            "{text}"
        );
        assert!(!v.both_hold_everywhere() && !v.l1_holds_where_paired());
        // the TV excess is below SPH's at both paired h: -0.04 and -0.04
        let tv = v.tv_text("SPH").unwrap();
        assert!(
            tv.contains("at every h") && tv.contains("h = 0.01, 0.02;"),
            "{tv}"
        );
        // claimed the other way round, the L1 comparison holds nowhere
        let above = sweeps.versus("gspm", "sph", Setting::H, (Side::Above, Side::Above));
        assert!(above.l1_text("SPH").unwrap().contains("at h = 0.02 only"));
        assert!(above.tv_text("SPH").unwrap().contains("at no h"));
    }

    #[test]
    fn a_sweep_that_ran_one_method_pairs_nothing() {
        let t = table();
        let sweeps = over_h(&t);
        let v = sweeps.versus("gspm-muscl", "sph", Setting::H, (Side::Below, Side::Below));
        assert!(!v.paired() && v.l1_text("SPH").is_none() && v.tv_text("SPH").is_none());
        assert!(v.l1_holds_where_paired() && !v.both_hold_everywhere());
        let over_n = sweeps.versus("gspm", "sph", Setting::N, (Side::Below, Side::Below));
        assert!(!over_n.paired());
    }
}
