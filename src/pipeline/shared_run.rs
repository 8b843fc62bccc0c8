//! One run that serves every declared run of the same trajectory (issue 32, rule 2: no run is
//! computed twice).
//!
//! Two fixed-step runs of the same scene, method, step, end time, search and initial state
//! follow the same trajectory whatever snapshots they take, whether they record their energy
//! budgets, and however often a timed runner repeats them: a snapshot is taken at the step
//! boundary at or just after its time, without shortening a step, and a budget is a sum over
//! the state, written beside it. So the plan runs such declarations once, as a *shared* run with
//! the union of their snapshots, a budget if any of them asks for one and the widest of their
//! timings ([`merge`]); each declared run then reads its own record from it ([`project`]): its
//! snapshots, its budgets or none, exactly as its own run would have made them. Only the
//! timing differs: it is the shared run's (with its snapshots, budgets and repeats).
//!
//! A run with an adaptive step is never shared: a snapshot shortens the step that would pass
//! it, so the snapshots are part of its trajectory.

use super::integrator_run::steps;
use super::planned_run::{PlannedRun, RunDescription, RunKey};
use super::timing::Timing;
use crate::integrator::Forcing;
use crate::integrator::run::{RunRecord, RunSpec, run_forced};
use crate::material::Material;
use std::sync::Arc;

/// The runner's name of a shared run.
pub const SHARED_RUNNER: &str = "shared";

/// What builds a run's material and forcing.
pub(super) type Setup = dyn Fn() -> (Box<dyn Material>, Option<Box<dyn Forcing>>) + Send + Sync;

/// What a declared run needs to be merged with others of its trajectory.
#[derive(Clone)]
pub(super) struct Shareable {
    /// The identity of its trajectory: its description without its runner, snapshots, budgets
    /// and timing.
    pub trajectory: RunKey,
    /// The trajectory's description (runner and snapshots empty).
    pub description: RunDescription,
    /// Its spec.
    pub spec: RunSpec,
    /// Its material and forcing.
    pub setup: Arc<Setup>,
    /// Its timing policy, if it is timed.
    pub timing: Option<Timing>,
}

/// What one declared run reads from the record of the shared run that serves it.
#[derive(Debug, Clone, PartialEq)]
pub struct Request {
    /// Its snapshot times, ascending.
    pub snapshots: Vec<f64>,
    /// Whether it records its budgets.
    pub budgets: bool,
}

impl Shareable {
    /// Run it (its spec, once or timed).
    pub(super) fn run(&self) -> RunRecord {
        let (material, forcing) = (self.setup)();
        let forcing = forcing.as_deref();
        match self.timing {
            None => run_forced(&self.spec, material.as_ref(), forcing),
            Some(timing) => timing.run(&self.spec, material.as_ref(), forcing),
        }
    }

    /// What the declared run of this spec reads.
    pub(super) fn request(&self) -> Request {
        Request {
            snapshots: self.spec.snapshots.clone(),
            budgets: self.spec.record_budgets,
        }
    }
}

/// The sorted union of snapshot times (equal times once).
fn union(times: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut all: Vec<f64> = times.collect();
    all.sort_by(f64::total_cmp);
    all.dedup();
    all
}

/// The one run that serves `members` (at least one; all [`Shareable`] with one trajectory):
/// the first one's spec with every member's snapshots, a budget if any records one, and the
/// widest timing of the timed ones.
pub(super) fn merge(members: &[&Shareable]) -> PlannedRun {
    let first = members
        .first()
        .expect("a shared run serves at least one run");
    debug_assert!(members.iter().all(|m| m.trajectory == first.trajectory));
    let mut spec = first.spec.clone();
    spec.snapshots = union(
        members
            .iter()
            .flat_map(|m| m.spec.snapshots.iter().copied()),
    );
    spec.record_budgets = members.iter().any(|m| m.spec.record_budgets);
    let timing = members
        .iter()
        .filter_map(|m| m.timing)
        .reduce(Timing::widest);
    let description = RunDescription {
        runner: SHARED_RUNNER,
        snapshots: spec.snapshots.clone(),
        settings: format!(
            "{}; budgets {}; timing {timing:?}",
            first.description.settings, spec.record_budgets
        ),
        ..first.description.clone()
    };
    let shared = Shareable {
        spec,
        timing,
        ..(*first).clone()
    };
    let steps = steps(shared.spec.time_step, shared.spec.t_end);
    PlannedRun::new(description, steps, move || shared.run())
}

/// The record the run of `request` would have made, read from the shared run's `record`: its
/// own snapshots (those the shared run reached, as its own run would have), their pair visits
/// alone, its budgets or none; every other field is the shared run's.
pub(super) fn project(record: &RunRecord, request: &Request) -> RunRecord {
    let taken = record.snapshots.len();
    let own = |t: &f64| request.snapshots.contains(t);
    let kept: Vec<usize> = (0..taken).filter(|&k| own(&record.requested[k])).collect();
    let others: u64 = (0..taken)
        .filter(|k| !kept.contains(k))
        .map(|k| record.snapshot_pairs.get(k).copied().unwrap_or(0))
        .sum();
    RunRecord {
        final_state: record.final_state.clone(),
        snapshots: kept.iter().map(|&k| record.snapshots[k].clone()).collect(),
        requested: kept.iter().map(|&k| record.requested[k]).collect(),
        snapshot_pairs: kept
            .iter()
            .filter_map(|&k| record.snapshot_pairs.get(k).copied())
            .collect(),
        steps: record.steps,
        wall_seconds: record.wall_seconds,
        timing_repeats: record.timing_repeats,
        pair_interactions: record.pair_interactions - others,
        budgets: if request.budgets {
            record.budgets.clone()
        } else {
            Vec::new()
        },
        failure: record.failure,
        crossings: record.crossings,
        last_good: record.last_good.clone(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrator::TimeStep;
    use crate::neighbors::SearchMethod;
    use crate::pipeline::{Plan, RunOf, Runs, Store};
    use crate::problems::Problem as _;
    use crate::problems::riemann_tube::RiemannScene;

    /// The run of `method` on the paper's tube at N = 400 with `snapshots` and `budgets`,
    /// timed under `timing` if given.
    fn declared(
        method: &str,
        snapshots: &[f64],
        budgets: bool,
        timing: Option<Timing>,
    ) -> PlannedRun {
        let scene = RiemannScene::paper(1);
        let mut spec = scene.run_spec(method.parse().unwrap(), snapshots, SearchMethod::Sorted);
        spec.record_budgets = budgets;
        let of = RunOf {
            runner: if timing.is_some() { "timed" } else { "scene" },
            problem: "shock-tube",
            settings: format!("{scene:?}"),
        };
        match timing {
            None => PlannedRun::plain(of, spec, move || scene.material()),
            Some(t) => PlannedRun::timed(of, spec, move || scene.material(), t),
        }
    }

    /// A record without its timing (the one field a shared run does not reproduce).
    fn untimed(record: &RunRecord) -> RunRecord {
        RunRecord {
            wall_seconds: 0.0,
            timing_repeats: 0,
            ..record.clone()
        }
    }

    fn own_record(run: &PlannedRun) -> RunRecord {
        match run.execute() {
            super::super::Recorded::Whole(Ok(record)) => untimed(&record),
            _ => panic!("a whole record"),
        }
    }

    #[test]
    fn runs_of_one_trajectory_share_one_run_and_each_reads_the_record_its_own_run_makes() {
        let twice = Timing {
            min_seconds: f64::INFINITY,
            max_repeats: 2,
        };
        // two trajectories: sph, which finishes, and cspm, which breaks down on this tube
        // (so its later snapshots are never taken)
        let declared = [
            declared("sph", &[0.05, 0.1], true, None),
            declared("sph", &[0.1, 0.15], false, None),
            declared("sph", &[], false, Some(twice)),
            declared("cspm", &[0.001, 0.1, 0.2], true, None),
            declared("cspm", &[0.001], false, Some(twice)),
        ];
        let mut plan = Plan::new();
        plan.add("a", &declared[..2]);
        plan.add("b", &declared[2..]);
        assert_eq!(plan.declared(), 5);
        let serves: Vec<usize> = plan.entries().iter().map(|e| e.serves.len()).collect();
        assert_eq!(serves, [3, 2]);
        let shared = &plan.entries()[0].run.description;
        assert_eq!(shared.runner, SHARED_RUNNER);
        assert_eq!(shared.snapshots, [0.05, 0.1, 0.15]);
        let dir = tempfile::tempdir().unwrap();
        let store = Store::open(&dir.path().join("store")).unwrap();
        let (_, ran) = Runs::execute_into(&plan, &store, "catalog", |_| true).unwrap();
        assert_eq!(ran, 2, "one run per trajectory");
        let reread = Runs::from_stores(&plan, &[store]).unwrap();
        for runs in [&Runs::execute(&plan), &reread] {
            let view = runs.for_study(&declared);
            for run in &declared {
                let (read, own) = (untimed(&view.record(run).unwrap()), own_record(run));
                let line = run.line();
                assert_eq!(read.requested, own.requested, "{line}");
                assert_eq!(read.snapshots, own.snapshots, "{line}");
                assert_eq!(read.budgets, own.budgets, "{line}");
                assert_eq!(read.final_state, own.final_state, "{line}");
                assert_eq!(read, own, "{line}");
            }
            assert_eq!(view.unread(), 0);
            let cspm_failed = view.failed();
            assert_eq!(cspm_failed.len(), 2, "both cspm runs are listed as failed");
        }
        let own = own_record(&declared[3]);
        assert!(own.failure.is_some() && own.snapshots.len() < 3);
        assert_eq!(
            Runs::execute(&plan)
                .for_study(&declared)
                .record(&declared[2])
                .unwrap()
                .timing_repeats,
            2
        );
    }

    #[test]
    fn a_run_with_an_adaptive_step_is_never_shared() {
        let adaptive = |snapshots: &[f64]| {
            let scene = RiemannScene::paper(1);
            let mut spec = scene.run_spec("sph".parse().unwrap(), snapshots, SearchMethod::Sorted);
            spec.time_step = TimeStep::Cfl {
                number: 0.3,
                max: 0.005,
            };
            let of = RunOf {
                runner: "scene",
                problem: "shock-tube",
                settings: format!("{scene:?}"),
            };
            PlannedRun::plain(of, spec, move || scene.material())
        };
        let mut plan = Plan::new();
        plan.add("a", &[adaptive(&[0.1]), adaptive(&[0.15])]);
        assert_eq!(plan.entries().len(), 2);
        assert!(plan.entries().iter().all(|e| e.serves.is_empty()));
    }

    #[test]
    fn a_run_declared_alone_keeps_its_own_key() {
        let run = declared("sph", &[0.1], true, None);
        let mut plan = Plan::new();
        plan.add("a", std::slice::from_ref(&run));
        assert_eq!(plan.entries()[0].run.key, run.key);
        assert!(plan.served().is_empty());
    }
}
