//! The study's runner `timed`: a run repeated for its wall time. It runs once, then again while
//! the time spent is below `min_seconds` and the repeats are fewer than `max_repeats`, keeping
//! the least wall time (the usual estimate least disturbed by other work on the machine) in
//! `wall_seconds` and the count in `timing_repeats`. Every repeat must make the same steps and
//! pair interactions; one that does not ends the run in a panic with [`NOT_REPEATABLE`], which
//! the evaluation turns back into [`StudyError::NotRepeatable`].

use crate::integrator::Forcing;
use crate::integrator::run::{RunRecord, RunSpec, run_forced};
use crate::material::Material;
use crate::pipeline::{PlannedRun, StudyRuns, UndeclaredRun};
use crate::verify::studies::StudyError;
use std::sync::Arc;

/// The runner's name in a run's identity.
pub(super) const RUNNER: &str = "timed";

/// The panic of a repeat that differed, and the study's error for it.
pub(super) const NOT_REPEATABLE: &str = "a repeated run differed: runs must be deterministic";

/// The timing policy of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Timing {
    /// Repeat until the repeats add up to this many seconds ...
    pub min_seconds: f64,
    /// ... but at most this many times.
    pub max_repeats: usize,
}

impl Timing {
    /// The identity's settings: the scene's and the policy's (both change the record).
    pub(super) fn settings(self, scene: &str) -> String {
        format!(
            "{scene}; min_timing_seconds {:?}; max_repeats {}",
            self.min_seconds, self.max_repeats
        )
    }

    /// The runner: run `spec`, repeated for its wall time (see the module documentation).
    pub(super) fn runner(
        self,
    ) -> impl Fn(&RunSpec, &dyn Material, Option<&dyn Forcing>) -> RunRecord + Send + Sync + 'static
    {
        move |spec, material, forcing| {
            let mut record = run_forced(spec, material, forcing);
            let mut spent = record.wall_seconds;
            let mut repeats = 1;
            while spent < self.min_seconds && repeats < self.max_repeats {
                let again = run_forced(spec, material, forcing);
                if again.pair_interactions != record.pair_interactions
                    || again.steps != record.steps
                {
                    panic!("{NOT_REPEATABLE}");
                }
                record.wall_seconds = record.wall_seconds.min(again.wall_seconds);
                spent += again.wall_seconds;
                repeats += 1;
            }
            record.timing_repeats = repeats;
            record
        }
    }
}

/// The record of the timed run `run`: a repeat that differed is
/// [`StudyError::NotRepeatable`], another panic the run's.
pub(super) fn timed_record(
    runs: &StudyRuns,
    run: &PlannedRun,
) -> Result<Arc<RunRecord>, StudyError> {
    match runs.result(run)? {
        Ok(record) => Ok(record),
        Err(message) if message == NOT_REPEATABLE => Err(StudyError::NotRepeatable(NOT_REPEATABLE)),
        Err(message) => Err(UndeclaredRun::Panicked {
            run: run.line(),
            message,
        }
        .into()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::neighbors::SearchMethod;
    use crate::pipeline::{Plan, RunDescription, Runs};
    use crate::problems::Problem as _;
    use crate::problems::riemann_tube::RiemannScene;

    fn timed(min_seconds: f64, max_repeats: usize) -> RunRecord {
        let scene = RiemannScene::paper(1);
        let spec = scene.run_spec("sph".parse().unwrap(), &[], SearchMethod::Sorted);
        let timing = Timing {
            min_seconds,
            max_repeats,
        };
        timing.runner()(&spec, &scene.material(), None)
    }

    #[test]
    fn a_timed_run_repeats_until_its_time_or_its_limit() {
        let once = timed(0.0, 3);
        assert_eq!(once.timing_repeats, 1);
        let thrice = timed(f64::INFINITY, 3);
        assert_eq!(thrice.timing_repeats, 3);
        assert_eq!(
            (thrice.steps, thrice.pair_interactions),
            (once.steps, once.pair_interactions)
        );
        assert_eq!(thrice.final_state, once.final_state);
    }

    #[test]
    fn a_repeat_that_differed_is_not_repeatable_and_another_panic_is_the_runs() {
        let run = |message: &'static str| {
            let d = RunDescription {
                runner: RUNNER,
                ..RunDescription::for_test(1, message)
            };
            PlannedRun::new(d, 1.0, move || panic!("{message}"))
        };
        let declared = [run(NOT_REPEATABLE), run("boom")];
        let mut plan = Plan::new();
        plan.add("work-precision", &declared);
        let runs = Runs::execute(&plan);
        let view = runs.for_study(&declared);
        assert!(matches!(
            timed_record(&view, &declared[0]),
            Err(StudyError::NotRepeatable(NOT_REPEATABLE))
        ));
        assert!(matches!(
            timed_record(&view, &declared[1]),
            Err(StudyError::Run(UndeclaredRun::Panicked { message, .. })) if message == "boom"
        ));
    }
}
