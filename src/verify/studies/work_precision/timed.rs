//! The study's runner `timed`: a run repeated for its wall time ([`Timing`]). A repeat that
//! differed ends the run in a panic with [`NOT_REPEATABLE`], which the evaluation turns back
//! into [`StudyError::NotRepeatable`].

use crate::integrator::run::RunRecord;
pub(super) use crate::pipeline::Timing;
use crate::pipeline::{NOT_REPEATABLE, PlannedRun, StudyRuns, UndeclaredRun};
use crate::verify::studies::StudyError;
use std::sync::Arc;

/// The runner's name in a run's identity.
pub(super) const RUNNER: &str = "timed";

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
    use crate::pipeline::{Plan, RunDescription, Runs};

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
