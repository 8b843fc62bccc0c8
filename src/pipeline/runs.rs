//! The executed plan: every unique run's result, and the view a study reads its runs through.

use super::external::EXTERNAL_RUNNER;
use super::plan::Plan;
use super::planned_run::{PlannedRun, RunDescription, RunKey};
use super::recorded::RunResult;
use super::recorded::{ExternalState, Recorded};
use super::shared_run::{Request, project};
use super::store::{Store, StoreError};
use crate::integrator::run::RunRecord;
use rayon::prelude::*;
use std::collections::{HashMap, HashSet};
use std::sync::{Arc, Mutex};

/// A run a study could not have (it did not declare it, or it ended in a panic), or runs it
/// declared and never read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum UndeclaredRun {
    /// The study asked for a run its plan does not hold: a defect of the study.
    #[error("a study read a run it did not declare in its plan: {0}")]
    Undeclared(String),
    /// The study declared runs it never read (its plan and its evaluation disagree).
    #[error("the study declared {0} runs it never read (its plan and its evaluation disagree)")]
    Unread(usize),
    /// The study read a run's whole record, or the measurements of a run, against how it
    /// declared the run (measured or whole): a defect of the study.
    #[error("a study read the run {run} as {read}, but declared it otherwise")]
    Kept {
        /// The run, as the plan prints it.
        run: String,
        /// What it read: a whole record, or measurements (and why they did not read).
        read: String,
    },
    /// The run panicked (a defect of the code it ran).
    #[error("the run {run} panicked: {message}")]
    Panicked {
        /// The run, as the plan prints it.
        run: String,
        /// The panic's message.
        message: String,
    },
}

/// The results of a plan's unique runs, by key.
#[derive(Debug, Default)]
pub struct Runs {
    results: HashMap<RunKey, Recorded>,
    /// The shared run and the request of each declared run that a shared run serves.
    served: HashMap<RunKey, (RunKey, Request)>,
}

impl Runs {
    /// Run every unique run of `plan` once, in parallel, the costliest first (for balance;
    /// each run is deterministic, so the order changes nothing but the wall time).
    pub fn execute(plan: &Plan) -> Self {
        let mut order: Vec<&PlannedRun> = plan.entries().iter().map(|e| &e.run).collect();
        order.sort_by(|a, b| b.cost.total_cmp(&a.cost));
        let results = costliest_first(&order, |run| (run.key.clone(), run.execute()))
            .into_iter()
            .collect();
        Self {
            results,
            served: plan.served(),
        }
    }

    /// Run the entries of `plan` that `chosen` selects, keeping each record in `store`: a run
    /// whose record the store already holds is read, not run again (resume); every other one
    /// is run and its record written the moment it finishes. `catalog` is the hash of the
    /// catalog, the records' provenance.
    pub fn execute_into(
        plan: &Plan,
        store: &Store,
        catalog: &str,
        chosen: impl Fn(&PlannedRun) -> bool,
    ) -> Result<(Self, usize), StoreError> {
        let mut order: Vec<&PlannedRun> = plan
            .entries()
            .iter()
            .map(|e| &e.run)
            .filter(|r| chosen(r))
            .collect();
        order.sort_by(|a, b| b.cost.total_cmp(&a.cost));
        let done: Vec<(RunKey, Recorded, bool)> =
            costliest_first(&order, |run| match store.load(run)? {
                Some(result) => Ok((run.key.clone(), result, false)),
                None => {
                    let result = run.execute();
                    store.save(run, &result, catalog)?;
                    Ok((run.key.clone(), result, true))
                }
            })
            .into_iter()
            .collect::<Result<_, StoreError>>()?;
        let ran = done.iter().filter(|(_, _, ran)| *ran).count();
        let results = done.into_iter().map(|(k, r, _)| (k, r)).collect();
        let served = plan.served();
        Ok((Self { results, served }, ran))
    }

    /// Every run of `plan`, read from `stores`: each must be in exactly one of them (a missing
    /// or duplicated run is an error naming it). Records of runs the plan does not hold are
    /// left alone.
    pub fn from_stores(plan: &Plan, stores: &[Store]) -> Result<Self, StoreError> {
        let results = plan
            .entries()
            .par_iter()
            .map(|e| {
                let holders: Vec<&Store> = stores.iter().filter(|s| s.has(&e.run)).collect();
                match holders.as_slice() {
                    [one] => one
                        .load(&e.run)?
                        .map(|r| (e.run.key.clone(), r))
                        .ok_or_else(|| missing(e, stores)),
                    [] => Err(missing(e, stores)),
                    [first, second, ..] => Err(StoreError {
                        path: second.dir().to_path_buf(),
                        reason: format!(
                            "the run {} [{}] is also in {}: a run must come from one store",
                            e.run.line(),
                            e.studies.join(", "),
                            first.dir().display()
                        ),
                    }),
                }
            })
            .collect::<Result<_, _>>()?;
        Ok(Self {
            results,
            served: plan.served(),
        })
    }

    /// The view of the study that declared `declared`.
    pub fn for_study(&self, declared: &[PlannedRun]) -> StudyRuns<'_> {
        StudyRuns {
            runs: self,
            declared: declared.iter().map(|r| r.key.clone()).collect(),
            externals: declared
                .iter()
                .filter(|r| r.description.runner == EXTERNAL_RUNNER)
                .map(|r| (r.description.clone(), r.key.clone()))
                .collect(),
            described: declared
                .iter()
                .map(|r| (r.description.clone(), r.key.clone()))
                .collect(),
            read: Mutex::new(HashSet::new()),
        }
    }
}

impl Runs {
    /// What the plan holds for the declared run `key`: its own record, or what it reads from
    /// the shared run that serves it.
    fn of_declared(&self, key: &RunKey) -> Option<Recorded> {
        match self.served.get(key) {
            None => self.results.get(key).cloned(),
            Some((shared, request)) => Some(match self.results.get(shared)? {
                Recorded::Whole(Ok(record)) => {
                    Recorded::Whole(Ok(Arc::new(project(record, request))))
                }
                other => other.clone(),
            }),
        }
    }
}

/// `work` on every item of `order` (sorted costliest first), with each of the pool's threads
/// taking the next item as it becomes free, so that the longest runs start first and no thread
/// waits while another works through a queue of its own (the greedy longest-first schedule).
/// Results come back in `order`'s order, whatever thread made them.
fn costliest_first<T: Sync, R: Send>(order: &[T], work: impl Fn(&T) -> R + Sync) -> Vec<R> {
    use std::sync::atomic::{AtomicUsize, Ordering};
    let next = AtomicUsize::new(0);
    let slots: Vec<Mutex<Option<R>>> = order.iter().map(|_| Mutex::new(None)).collect();
    rayon::scope(|scope| {
        for _ in 0..rayon::current_num_threads() {
            scope.spawn(|_| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(item) = order.get(i) else { break };
                    let result = work(item);
                    *slots[i].lock().expect("one writer per slot") = Some(result);
                }
            });
        }
    });
    slots
        .into_iter()
        .map(|slot| {
            slot.into_inner()
                .expect("no worker panicked holding a slot")
                .expect("every item was worked")
        })
        .collect()
}

fn missing(e: &super::PlanEntry, stores: &[Store]) -> StoreError {
    let dirs: Vec<String> = stores
        .iter()
        .map(|s| s.dir().display().to_string())
        .collect();
    StoreError {
        path: stores
            .first()
            .map_or_else(Default::default, |s| s.dir().to_path_buf()),
        reason: format!(
            "the run {} [{}] is in none of the stores ({}): run its shard first",
            e.run.line(),
            e.studies.join(", "),
            dirs.join(", ")
        ),
    }
}

/// What one study may read: the runs it declared, each as often as it likes.
#[derive(Debug)]
pub struct StudyRuns<'a> {
    runs: &'a Runs,
    declared: HashSet<RunKey>,
    /// The external states declared, by description (found without reading their files
    /// again: [`StudyRuns::external_of`]).
    externals: Vec<(RunDescription, RunKey)>,
    /// Every declared run's description, in the order declared (for [`StudyRuns::failed`]).
    described: Vec<(RunDescription, RunKey)>,
    read: Mutex<HashSet<RunKey>>,
}

/// A declared run that did not reach its end: what it was, its cause and when.
#[derive(Debug, Clone, PartialEq)]
pub struct FailedRun {
    /// The run.
    pub description: RunDescription,
    /// The classified cause (`tangled-particles`, ...), or `panicked`.
    pub cause: String,
    /// The simulated time it broke down at (s), when known.
    pub time: Option<f64>,
}

impl StudyRuns<'_> {
    /// What the plan holds for `run`, marked read; an undeclared run is an error.
    fn recorded(&self, run: &PlannedRun) -> Result<Recorded, UndeclaredRun> {
        self.recorded_by_key(&run.key, || run.line())
    }

    /// What the plan holds for the declared run `key` (`line` names it in an error), marked
    /// read.
    fn recorded_by_key(
        &self,
        key: &RunKey,
        line: impl Fn() -> String,
    ) -> Result<Recorded, UndeclaredRun> {
        let found = self
            .declared
            .contains(key)
            .then(|| self.runs.of_declared(key))
            .flatten()
            .ok_or_else(|| UndeclaredRun::Undeclared(line()))?;
        self.read
            .lock()
            .expect("no reader panics holding the lock")
            .insert(key.clone());
        Ok(found)
    }

    /// The result of `run`: its record or its panic (for a study that classifies panics).
    pub fn result(&self, run: &PlannedRun) -> Result<RunResult, UndeclaredRun> {
        match self.recorded(run)? {
            Recorded::Whole(result) => Ok(result),
            Recorded::Measured(_) | Recorded::External(_) => Err(UndeclaredRun::Kept {
                run: run.line(),
                read: "a whole record".into(),
            }),
        }
    }

    /// The record of `run`; a panic is an error.
    pub fn record(&self, run: &PlannedRun) -> Result<Arc<RunRecord>, UndeclaredRun> {
        self.result(run)?
            .map_err(|message| UndeclaredRun::Panicked {
                run: run.line(),
                message,
            })
    }

    /// The measurements of a run declared [`PlannedRun::measured`], as the type its measuring
    /// function wrote.
    pub fn measurement<T: serde::de::DeserializeOwned>(
        &self,
        run: &PlannedRun,
    ) -> Result<T, UndeclaredRun> {
        let kept = |read: String| UndeclaredRun::Kept {
            run: run.line(),
            read,
        };
        match self.recorded(run)? {
            Recorded::Measured(m) => T::deserialize(&m.value)
                .map_err(|e| kept(format!("measurements that do not read ({e})"))),
            Recorded::Whole(_) | Recorded::External(_) => Err(kept("measurements".into())),
        }
    }

    /// The state the study declared as the external record of `label` on `problem` at
    /// `particles` ([`PlannedRun::external`]): found by what it is, so that evaluating a study
    /// never reads its source files again (they were read, and their checksums taken, when
    /// the plan was made).
    pub fn external_of(
        &self,
        problem: &str,
        label: &str,
        particles: usize,
    ) -> Result<Arc<ExternalState>, UndeclaredRun> {
        let found: Vec<&(RunDescription, RunKey)> = self
            .externals
            .iter()
            .filter(|(d, _)| d.problem == problem && d.method == label && d.particles == particles)
            .collect();
        let what = |n: usize| {
            format!("the external state of {label} on {problem} at N = {particles} ({n} declared)")
        };
        let [(_, key)] = found.as_slice() else {
            return Err(UndeclaredRun::Undeclared(what(found.len())));
        };
        match self.recorded_by_key(key, || what(1))? {
            Recorded::External(state) => Ok(state),
            _ => Err(UndeclaredRun::Kept {
                run: what(1),
                read: "an external state".into(),
            }),
        }
    }

    /// The state of an external record ([`PlannedRun::external`]).
    pub fn external(&self, run: &PlannedRun) -> Result<Arc<ExternalState>, UndeclaredRun> {
        match self.recorded(run)? {
            Recorded::External(state) => Ok(state),
            _ => Err(UndeclaredRun::Kept {
                run: run.line(),
                read: "an external state".into(),
            }),
        }
    }

    /// The wall seconds of the study's declared runs (a run shared with another study counts
    /// in both, and a shared run once for each declared run it serves).
    pub fn run_seconds(&self) -> f64 {
        self.declared
            .iter()
            .filter_map(|k| self.runs.of_declared(k))
            .map(|r| r.wall_seconds())
            .sum()
    }

    /// Every declared run that broke down or panicked, once each, in the order declared: the
    /// failures a report lists whatever its study shows (issue 29: no failure left out).
    /// Reading them does not count as reading the runs.
    pub fn failed(&self) -> Vec<FailedRun> {
        let mut seen = HashSet::new();
        self.described
            .iter()
            .filter(|(_, key)| seen.insert(key.clone()))
            .filter_map(|(description, key)| {
                let outcome = self.runs.of_declared(key)?.outcome();
                let status = outcome.get("status")?.as_str()?;
                matches!(status, "failed" | "panicked").then(|| FailedRun {
                    description: description.clone(),
                    cause: outcome
                        .get("cause")
                        .and_then(|c| c.as_str())
                        .unwrap_or(status)
                        .to_string(),
                    time: outcome.get("time").and_then(|t| t.as_f64()),
                })
            })
            .collect()
    }

    /// The declared runs the study never read (a plan that runs more than the study uses).
    pub fn unread(&self) -> usize {
        let read = self.read.lock().expect("no reader panics holding the lock");
        self.declared.difference(&read).count()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::RunDescription;
    use crate::problems::Problem as _;
    use crate::problems::riemann_tube::RiemannScene;

    fn planned(n: usize) -> PlannedRun {
        let d = RunDescription::for_test(n, "");
        PlannedRun::new(d, 40.0, || {
            RiemannScene::paper(1).run(
                "sph".parse().unwrap(),
                &[],
                crate::neighbors::SearchMethod::Sorted,
            )
        })
    }

    #[test]
    fn a_study_reads_what_it_declared_and_nothing_else() {
        let mut plan = Plan::new();
        plan.add("a", &[planned(1)]);
        let runs = Runs::execute(&plan);
        let view = runs.for_study(&[planned(1), planned(2)]);
        assert_eq!(view.unread(), 2);
        assert!(view.record(&planned(1)).unwrap().final_state.is_some());
        assert_eq!(view.unread(), 1);
        // declared but not in the plan, and in the plan but not declared by this study
        assert!(matches!(
            view.record(&planned(2)),
            Err(UndeclaredRun::Undeclared(_))
        ));
        let other = runs.for_study(&[]);
        assert!(matches!(
            other.record(&planned(1)),
            Err(UndeclaredRun::Undeclared(_))
        ));
    }

    fn measured(n: usize) -> PlannedRun {
        planned(n).measured("steps and failure".into(), |result| {
            let r = result.as_ref().unwrap();
            serde_json::json!([r.steps, r.failure.is_some()])
        })
    }

    #[test]
    fn a_measured_run_keeps_its_measurements_alone_in_memory_and_in_a_store() {
        let run = measured(1);
        assert_ne!(
            run.key,
            planned(1).key,
            "the measurement is part of the identity"
        );
        let mut plan = Plan::new();
        plan.add("a", std::slice::from_ref(&run));
        let in_memory = Runs::execute(&plan);
        let dir = tempfile::tempdir().unwrap();
        let store = Store::open(&dir.path().join("store")).unwrap();
        let (stored, ran) = Runs::execute_into(&plan, &store, "catalog", |_| true).unwrap();
        assert_eq!(ran, 1);
        let reread = Runs::from_stores(&plan, &[store]).unwrap();
        let steps = (0.2f64 / 0.005).round() as u64;
        for runs in [&in_memory, &stored, &reread] {
            let view = runs.for_study(std::slice::from_ref(&run));
            let kept: (u64, bool) = view.measurement(&run).unwrap();
            assert_eq!(kept, (steps, false));
            assert!(matches!(view.record(&run), Err(UndeclaredRun::Kept { .. })));
            assert_eq!(view.unread(), 0);
        }
        let view = in_memory.for_study(std::slice::from_ref(&run));
        assert!(matches!(
            view.measurement::<String>(&run),
            Err(UndeclaredRun::Kept { .. })
        ));
    }

    #[test]
    fn an_external_state_is_a_record_that_survives_a_store_bit_for_bit() {
        let source = crate::pipeline::ExternalSource {
            scene: "shock-tube".into(),
            label: "peer".into(),
            particles: 2,
            t: 0.2,
            source: serde_json::json!({"files": [{"file": "a.csv", "sha256": "00"}]}),
        };
        let mut state = ExternalState::default();
        state.columns.insert("x".into(), vec![0.0, 1.0 / 3.0]);
        state.columns.insert("rho".into(), vec![f64::NAN, -0.0]);
        let run = PlannedRun::external(&source, state.clone());
        let mut other = source.clone();
        other.source = serde_json::json!({"files": [{"file": "a.csv", "sha256": "01"}]});
        assert_ne!(run.key, PlannedRun::external(&other, state.clone()).key);
        let mut plan = Plan::new();
        plan.add("assess", std::slice::from_ref(&run));
        let dir = tempfile::tempdir().unwrap();
        let store = Store::open(&dir.path().join("store")).unwrap();
        Runs::execute_into(&plan, &store, "catalog", |_| true).unwrap();
        let reread = Runs::from_stores(&plan, &[store]).unwrap();
        let back = reread
            .for_study(std::slice::from_ref(&run))
            .external(&run)
            .unwrap();
        let bits = |s: &ExternalState| format!("{:?}", s.columns);
        assert_eq!(bits(&back), bits(&state));
        assert!(matches!(
            reread.for_study(std::slice::from_ref(&run)).record(&run),
            Err(UndeclaredRun::Kept { .. })
        ));
    }
}
