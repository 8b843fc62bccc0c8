//! What a study finds for the index's opening summary, typed: the index formats these and
//! computes nothing (issue 33, "the answer first"): the method to use at each level and where
//! a method fails.

/// The cheapest method that reaches an accuracy level on a scene, as a work-precision study
/// ranks it: its measured cost and how its finer runs fared.
#[derive(Debug, Clone, PartialEq)]
pub struct MethodChoice {
    /// The study that ranked it (its catalog name: its report is `<study>.md`).
    pub study: String,
    /// The scene.
    pub scene: String,
    /// The error measure (`L1(rho)`).
    pub measure: String,
    /// The accuracy level.
    pub level: f64,
    /// The cheapest variant with a measured cost at the level; `None` if no variant's cost is
    /// measured there.
    pub method: Option<String>,
    /// Its cost in pair interactions (interpolated between the two runs that bracket the level).
    pub pairs: f64,
    /// Its first run that meets the level: `(N, steps, error)`.
    pub first_meeting: Option<(usize, usize, f64)>,
    /// The next cheapest and its cost over the cheapest's.
    pub next: Option<(String, f64)>,
    /// Its first finer run that broke down, `(N, breakdown)`, or `None` if every finer run
    /// reached its end time, to `finest` particles.
    pub fails: Option<(usize, String)>,
    /// `N` of its finest run.
    pub finest: usize,
}

/// Where a variant first fails along one axis of a stability map (a setting swept one at a
/// time around the scene's base setting), as the stability study scans it.
#[derive(Debug, Clone, PartialEq)]
pub struct FailingSetting {
    /// The study that mapped it (its catalog name).
    pub study: String,
    /// The scene.
    pub scene: String,
    /// The variant.
    pub variant: String,
    /// The map's particle count.
    pub particles: usize,
    /// The swept setting, as the index's column names it (`C`, `h/dx`, `δ`).
    pub axis: String,
    /// Where it fails along the axis.
    pub failure: AxisFailure,
}

/// Where a run first breaks down along one axis.
#[derive(Debug, Clone, PartialEq)]
pub enum AxisFailure {
    /// The base setting itself broke down, with this cause.
    AtBase(String),
    /// Scanned from the base over the swept `range`: the first failing value below the base
    /// (`lower`, failing at that value and under) and above it (`upper`), each with its cause;
    /// both `None` when no run broke down on the range.
    Swept {
        /// The first breakdown scanning down from the base, `(value, cause)`.
        lower: Option<(f64, String)>,
        /// The first breakdown scanning up (from the base or the smallest value).
        upper: Option<(f64, String)>,
        /// The swept values' smallest and largest.
        range: (f64, f64),
    },
}

/// The cheapest estimate that reaches an accuracy level on a static scene (no time steps):
/// the scheme whose first resolution meeting the level has the fewest interacting pairs.
#[derive(Debug, Clone, PartialEq)]
pub struct EstimateChoice {
    /// The study (its catalog name).
    pub study: String,
    /// The scene.
    pub scene: String,
    /// The field the levels are measured on, in words.
    pub field: String,
    /// The error measure (`L1(f)`).
    pub measure: String,
    /// The accuracy level.
    pub level: f64,
    /// The cheapest scheme meeting it and its first resolution that does: `(scheme,
    /// particles, pairs, error)`; `None` if no resolution of any scheme meets it.
    pub method: Option<(String, usize, usize, f64)>,
    /// The next cheapest: `(scheme, particles, pairs)`.
    pub next: Option<(String, usize, usize)>,
    /// The finest resolution estimated.
    pub finest: usize,
}

/// One finding.
#[derive(Debug, Clone, PartialEq)]
pub enum Finding {
    /// The method to use at an accuracy level.
    Choice(MethodChoice),
    /// Where a variant fails along an axis of a stability map.
    Failing(FailingSetting),
    /// The estimate to use at an accuracy level on a static scene.
    Estimate(EstimateChoice),
}
