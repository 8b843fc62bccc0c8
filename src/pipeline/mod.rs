//! The verdict pipeline's run layer: a study declares the simulation runs it needs as
//! [`PlannedRun`]s; the catalog's declarations are merged into one [`Plan`] (equal runs are one
//! run, shared by every study that asks for it); the plan is executed once into [`Runs`]; each
//! study then reads its runs' records from there, through a [`StudyRuns`] view that refuses a
//! run the study did not declare and reports a declared run it never read.
//!
//! ```text
//! catalog → plan (PlannedRun, deduplicated by RunKey) → Runs (executed once) → studies
//! ```
//!
//! A run's identity ([`RunKey`]) is the SHA-256 of everything that decides its record: the gspm
//! version, the runner (which code path runs it), the scene with all its settings, the method
//! with all its options, the step rule, the end time, the snapshots and the run's own flags. Two
//! studies asking for the same key share one run; the record is the same either way, because a
//! run is deterministic. Fixed-step runs that differ only in their snapshots, budgets or timing
//! are one trajectory: the plan runs them once, as a shared run that serves each of them its
//! own record ([`shared_run`]).
//!
//! A record keeps the whole run (particle states, snapshots, budgets) unless its study declares
//! that it keeps only measurements ([`PlannedRun::measured`], [`recorded`]): the run is then
//! measured as it ends and its states dropped, in memory and in a [`Store`] alike. Another
//! program's state is one more record ([`PlannedRun::external`]): its identity is its source
//! files' SHA-256 in place of a specification, so `gspm assess` and the studies that judge
//! peer codes read it through the same plan, runs and store.

mod exact_bits;
mod external;
mod integrator_run;
mod plan;
mod planned_run;
mod recorded;
mod runs;
mod shared_run;
mod store;
mod stored;
mod timing;

pub use external::{EXTERNAL_RUNNER, ExternalSource};
pub use integrator_run::{NoForcing, RunOf};
pub use plan::{Plan, PlanEntry};
pub use planned_run::{PlannedRun, RunDescription, RunKey};
pub use recorded::{ExternalState, Measure, Measured, Recorded, RunResult, exact, exact_option};
pub use runs::{FailedRun, Runs, StudyRuns, UndeclaredRun};
pub use shared_run::{Request, SHARED_RUNNER};
pub use store::{MARKER, RECORD_LIMIT, Store, StoreError};
pub use timing::{NOT_REPEATABLE, Timing};
