//! The plan: every run the selected studies declare, equal runs merged into one, in the order
//! first declared, each with the studies that ask for it.

use super::planned_run::{PlannedRun, RunKey};
use serde::Serialize;
use std::collections::HashMap;

/// One unique run of the plan and the studies that declare it.
#[derive(Debug, Clone)]
pub struct PlanEntry {
    /// The run.
    pub run: PlannedRun,
    /// The studies that declare it, in catalog order, each once.
    pub studies: Vec<String>,
}

/// The runs of a catalog, deduplicated by [`RunKey`].
#[derive(Debug, Clone, Default)]
pub struct Plan {
    entries: Vec<PlanEntry>,
    index: HashMap<RunKey, usize>,
    declared: usize,
}

#[derive(Serialize)]
struct EntryJson<'a> {
    key: &'a RunKey,
    cost: f64,
    studies: &'a [String],
    run: &'a super::RunDescription,
}

impl Plan {
    /// An empty plan.
    pub fn new() -> Self {
        Self::default()
    }

    /// Add the runs `study` declares (a run declared again, by it or another study, is merged).
    pub fn add(&mut self, study: &str, runs: &[PlannedRun]) {
        for run in runs {
            self.declared += 1;
            match self.index.get(&run.key) {
                Some(&i) => {
                    let studies = &mut self.entries[i].studies;
                    if !studies.iter().any(|s| s == study) {
                        studies.push(study.to_string());
                    }
                }
                None => {
                    self.index.insert(run.key.clone(), self.entries.len());
                    self.entries.push(PlanEntry {
                        run: run.clone(),
                        studies: vec![study.to_string()],
                    });
                }
            }
        }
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
            out.push_str(&format!("{} [{}]\n", e.run.line(), e.studies.join(", ")));
        }
        out.push_str(&format!(
            "{} runs declared, {} unique, estimated cost {:.3e} particle-steps\n",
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
