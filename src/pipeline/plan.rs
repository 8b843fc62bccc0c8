//! The plan: every run the selected studies declare, equal runs merged into one, in the order
//! first declared, each with the studies that ask for it. Declared runs of one trajectory that
//! differ only in their snapshots, budgets or timing are merged into one shared run
//! ([`super::shared_run`]) that serves each of them.

use super::planned_run::{PlannedRun, RunKey};
use super::shared_run::{Request, Shareable, merge};
use serde::Serialize;
use std::collections::HashMap;

/// One unique run of the plan and the studies that declare it.
#[derive(Debug, Clone)]
pub struct PlanEntry {
    /// The run.
    pub run: PlannedRun,
    /// The studies that declare it, in catalog order, each once.
    pub studies: Vec<String>,
    /// The declared runs it serves when it is a shared run of several, in the order first
    /// declared (empty when it is the one run declared).
    pub serves: Vec<PlannedRun>,
}

/// The runs of a catalog, deduplicated by [`RunKey`] and shared by trajectory.
#[derive(Debug, Clone, Default)]
pub struct Plan {
    entries: Vec<PlanEntry>,
    /// The entry of each declared key (and of each entry's own key).
    index: HashMap<RunKey, usize>,
    /// The entry of each shareable trajectory.
    trajectories: HashMap<RunKey, usize>,
    declared: usize,
}

#[derive(Serialize)]
struct EntryJson<'a> {
    key: &'a RunKey,
    cost: f64,
    studies: &'a [String],
    run: &'a super::RunDescription,
    /// The keys of the declared runs a shared run serves (omitted for a run declared alone).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    serves: Vec<&'a RunKey>,
}

impl Plan {
    /// An empty plan.
    pub fn new() -> Self {
        Self::default()
    }

    /// Add the runs `study` declares (a run declared again, by it or another study, is merged;
    /// so is a run of a trajectory already planned, into that trajectory's shared run).
    pub fn add(&mut self, study: &str, runs: &[PlannedRun]) {
        for run in runs {
            self.declared += 1;
            let i = match self.index.get(&run.key) {
                Some(&i) => i,
                None => self.insert(run),
            };
            let studies = &mut self.entries[i].studies;
            if !studies.iter().any(|s| s == study) {
                studies.push(study.to_string());
            }
        }
    }

    /// Plan `run`, not yet planned: into the shared run of its trajectory if there is one, else
    /// as a new entry. Its entry's index.
    fn insert(&mut self, run: &PlannedRun) -> usize {
        let trajectory = run.shareable().map(|s| s.trajectory.clone());
        if let Some(&i) = trajectory.as_ref().and_then(|t| self.trajectories.get(t)) {
            self.join(i, run);
            return i;
        }
        let i = self.entries.len();
        self.index.insert(run.key.clone(), i);
        if let Some(t) = trajectory {
            self.trajectories.insert(t, i);
        }
        self.entries.push(PlanEntry {
            run: run.clone(),
            studies: Vec::new(),
            serves: Vec::new(),
        });
        i
    }

    /// Make entry `i` serve `run` too: its shared run is merged again from all it serves.
    fn join(&mut self, i: usize, run: &PlannedRun) {
        let entry = &mut self.entries[i];
        if entry.serves.is_empty() {
            entry.serves.push(entry.run.clone());
        } else {
            self.index.remove(&entry.run.key);
        }
        entry.serves.push(run.clone());
        let members: Vec<&Shareable> = entry
            .serves
            .iter()
            .map(|r| r.shareable().expect("only shareable runs are shared"))
            .collect();
        entry.run = merge(&members);
        self.index.insert(run.key.clone(), i);
        self.index.insert(entry.run.key.clone(), i);
    }

    /// What each declared run that a shared run serves reads: the shared run's key and the
    /// declared run's request, by the declared run's key.
    pub(super) fn served(&self) -> HashMap<RunKey, (RunKey, Request)> {
        self.entries
            .iter()
            .flat_map(|e| {
                e.serves.iter().map(|r| {
                    let request = r.shareable().expect("a served run is shareable").request();
                    (r.key.clone(), (e.run.key.clone(), request))
                })
            })
            .collect()
    }

    /// The unique runs, in the order first declared.
    pub fn entries(&self) -> &[PlanEntry] {
        &self.entries
    }

    /// Runs declared, counting a run once for every declaration.
    pub fn declared(&self) -> usize {
        self.declared
    }

    /// The estimated cost of the unique runs, in particle-steps.
    pub fn total_cost(&self) -> f64 {
        self.entries.iter().map(|e| e.run.cost).sum()
    }

    /// The keys of the `k`-th (1-based) of `n` slices, balanced by estimated cost: the runs,
    /// costliest first (ties by key), each go to the slice with the least cost so far (the
    /// lowest-numbered of equals). Every process that builds the same plan cuts the same
    /// slices.
    pub fn shard(&self, k: usize, n: usize) -> std::collections::HashSet<RunKey> {
        let mut order: Vec<&PlannedRun> = self.entries.iter().map(|e| &e.run).collect();
        order.sort_by(|a, b| b.cost.total_cmp(&a.cost).then_with(|| a.key.cmp(&b.key)));
        let mut load = vec![0.0f64; n];
        let mut mine = std::collections::HashSet::new();
        for run in order {
            let lightest = (0..n)
                .min_by(|&a, &b| load[a].total_cmp(&load[b]).then(a.cmp(&b)))
                .expect("at least one shard");
            load[lightest] += run.cost;
            if lightest + 1 == k {
                mine.insert(run.key.clone());
            }
        }
        mine
    }

    /// The entries whose keys are in `keys`, in plan order (a shard's slice); the count of
    /// declarations is that of the entries' studies.
    pub fn only(&self, keys: &std::collections::HashSet<RunKey>) -> Plan {
        let mut slice = Plan::new();
        for e in self.entries.iter().filter(|e| keys.contains(&e.run.key)) {
            for study in &e.studies {
                slice.add(study, std::slice::from_ref(&e.run));
            }
        }
        slice
    }

    /// The plan as JSON: the counts, and every unique run with its key, cost and studies.
    pub fn to_json(&self) -> serde_json::Value {
        let runs: Vec<EntryJson> = self
            .entries
            .iter()
            .map(|e| EntryJson {
                key: &e.run.key,
                cost: e.run.cost,
                studies: &e.studies,
                run: &e.run.description,
                serves: e.serves.iter().map(|r| &r.key).collect(),
            })
            .collect();
        serde_json::json!({
            "declared": self.declared,
            "unique": self.entries.len(),
            "cost": self.total_cost(),
            "cost_unit": "particle-steps (particles times steps)",
            "runs": runs,
        })
    }

    /// The plan as text: one line per unique run, then the counts.
    pub fn to_text(&self) -> String {
        let mut out = String::new();
        for e in &self.entries {
            let serves = match e.serves.len() {
                0 => String::new(),
                n => format!(" (shared: serves {n} declared runs)"),
            };
            out.push_str(&format!(
                "{} [{}]{serves}\n",
                e.run.line(),
                e.studies.join(", ")
            ));
        }
        let shared = self.entries.iter().filter(|e| !e.serves.is_empty()).count();
        out.push_str(&format!(
            "{} runs declared, {} unique ({shared} of them shared by runs of one trajectory), \
             estimated cost {:.3e} particle-steps\n",
            self.declared,
            self.entries.len(),
            self.total_cost()
        ));
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrator::run::RunRecord;
    use crate::pipeline::RunDescription;

    fn run(particles: usize) -> PlannedRun {
        let d = RunDescription::for_test(particles, "");
        PlannedRun::new(d, 10.0, || -> RunRecord { unreachable!("not run") })
    }

    #[test]
    fn equal_runs_merge_and_keep_every_study_once() {
        let mut plan = Plan::new();
        plan.add("a", &[run(1), run(2), run(1)]);
        plan.add("b", &[run(2), run(3)]);
        assert_eq!(plan.declared(), 5);
        assert_eq!(plan.entries().len(), 3);
        let studies: Vec<Vec<String>> = plan.entries().iter().map(|e| e.studies.clone()).collect();
        assert_eq!(studies, [vec!["a"], vec!["a", "b"], vec!["b"]]);
        assert_eq!(plan.total_cost(), 60.0);
    }

    #[test]
    fn shards_cover_the_plan_once_and_balance_it() {
        let mut plan = Plan::new();
        let runs: Vec<PlannedRun> = (1..=7).map(run).collect();
        plan.add("a", &runs);
        let slices: Vec<_> = (1..=3).map(|k| plan.shard(k, 3)).collect();
        let mut all: Vec<&RunKey> = slices.iter().flatten().collect();
        all.sort();
        all.dedup();
        assert_eq!(all.len(), 7);
        assert_eq!(slices.iter().map(|s| s.len()).sum::<usize>(), 7);
        assert!(slices.iter().all(|s| !s.is_empty()));
        assert_eq!(plan.shard(1, 1).len(), 7);
    }
}
