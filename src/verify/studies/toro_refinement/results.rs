//! The study's typed results: every run's class and errors, every fit with its verdict, the
//! selection of the best forms, and the conclusions built from them.

use crate::evaluation::verdict::Verdict;
use crate::measure::stability::{Breakdown, Classification};
use crate::problems::riemann_tube::measure::ShockMetrics;
use crate::verify::studies::riemann_case::QuantityOrder;

/// What the study found.
pub struct Results {
    /// The rule's pick in each family.
    pub(super) selection: Vec<FamilyPick>,
    /// Whether every family refines the rule's pick.
    pub(super) selection_agrees: bool,
    /// Each Toro test's refinement, in the catalog's order.
    pub(super) tests: Vec<TestRefinement>,
    /// Per refined method, what its fits and runs show over every test.
    pub(super) conclusions: Vec<MethodConclusion>,
    /// Runs that panicked inside the harness.
    pub(super) panicked: usize,
    /// The choices made on other problems checked on Toro's tests: the adaptive-h variants'
    /// eta, then the TNT candidate's h/dx.
    pub(super) sweeps: Vec<super::sweep::SettingSweep>,
}

/// One candidate of the selection rule on the shock tube.
pub(super) struct Candidate {
    pub(super) method: String,
    /// L1(rho) at the selection resolution, when the run completed.
    pub(super) l1_rho: Option<f64>,
    /// Why it did not complete.
    pub(super) breakdown: Option<Breakdown>,
}

/// The rule's pick in one family, beside the form the catalog refines.
pub(super) struct FamilyPick {
    pub(super) family: String,
    pub(super) candidates: Vec<Candidate>,
    /// The completed candidate of lowest L1(rho) (`None` if none completed).
    pub(super) pick: Option<String>,
    /// The form refined on Toro's tests as the family's best.
    pub(super) refined: String,
    /// Whether the catalog refines the rule's pick.
    pub(super) agrees: bool,
}

/// One Toro test's refinement.
pub(super) struct TestRefinement {
    /// Toro's number (1-5).
    pub(super) test: usize,
    /// The scene's name (`toro-1`).
    pub(super) name: &'static str,
    pub(super) t_end: f64,
    pub(super) methods: Vec<MethodRefinement>,
}

/// One method's runs on one test, and its fits.
pub(super) struct MethodRefinement {
    pub(super) method: String,
    /// Coarse to fine.
    pub(super) runs: Vec<RunOutcome>,
    /// How many of them broke down.
    pub(super) broke_down: usize,
    /// Per quantity, over the runs that completed.
    pub(super) orders: Vec<JudgedOrder>,
}

/// One run of the refinement.
pub(super) struct RunOutcome {
    pub(super) per_unit: usize,
    pub(super) particles: usize,
    pub(super) steps: usize,
    pub(super) class: Classification,
    /// Its measurements, when it completed (did not break down).
    pub(super) metrics: Option<ShockMetrics>,
}

/// An observed order of L1 and its verdict by the interval rule.
pub(super) struct JudgedOrder {
    pub(super) order: QuantityOrder,
    /// The resolutions fitted (the runs that completed), coarse to fine.
    pub(super) fitted: Vec<usize>,
    /// Whether runs that broke down were left out of the fit.
    pub(super) leaves_out: bool,
    /// "L1 converges" by the interval rule.
    pub(super) verdict: Verdict,
}

/// A method over every test: where its L1(rho) is established to converge, where it is
/// established not to, where it is not established, and where it broke down.
pub(super) struct MethodConclusion {
    pub(super) method: String,
    pub(super) converges: Vec<usize>,
    pub(super) does_not: Vec<usize>,
    /// Not established with an interval: it straddles the threshold (or the fit spans too
    /// few refinements).
    pub(super) not_established: Vec<usize>,
    /// Not established for want of an interval: fewer than three runs completed.
    pub(super) no_interval: Vec<usize>,
    /// `(test, per unit, breakdown)` of every run that broke down.
    pub(super) breakdowns: Vec<(usize, usize, Breakdown)>,
    /// `(test, per unit)` of every run that finished oscillatory.
    pub(super) oscillatory: Vec<(usize, usize)>,
}
