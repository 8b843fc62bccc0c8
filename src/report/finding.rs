//! What a study finds for the index's opening summary, typed: the index formats these and
//! computes nothing (issue 33, "the answer first").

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

/// One finding.
#[derive(Debug, Clone, PartialEq)]
pub enum Finding {
    /// The method to use at an accuracy level.
    Choice(MethodChoice),
}
