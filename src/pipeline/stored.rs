//! A finished run as a JSON record, exact to the bit: the readable part (key, description,
//! provenance, outcome, cost) for people and tools, and the data the studies read back
//! ([`RunRecord`]) with every number in [`super::exact_bits`]'s exact form.

use super::exact_bits::{array, from_array, from_scalar, scalar};
use crate::failure::{FailureCause, SimulationFailure};
use crate::integrator::run::RunRecord;
use crate::integrator::{Budget, Crossings};
use crate::particles::Particles;
use serde::{Deserialize, Serialize};

/// The version of the record format; a record of another format is refused.
pub const FORMAT: u32 = 2;

/// A particle state: every field as exact base64.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct StoredParticles {
    x: String,
    v: String,
    m: String,
    rho: String,
    e: String,
    p: String,
    c: String,
    h: String,
    alpha: String,
}

impl StoredParticles {
    fn of(s: &Particles) -> Self {
        Self {
            x: array(&s.x),
            v: array(&s.v),
            m: array(&s.m),
            rho: array(&s.rho),
            e: array(&s.e),
            p: array(&s.p),
            c: array(&s.c),
            h: array(&s.h),
            alpha: array(&s.alpha),
        }
    }

    fn read(&self) -> Result<Particles, String> {
        Ok(Particles {
            x: from_array(&self.x)?,
            v: from_array(&self.v)?,
            m: from_array(&self.m)?,
            rho: from_array(&self.rho)?,
            e: from_array(&self.e)?,
            p: from_array(&self.p)?,
            c: from_array(&self.c)?,
            h: from_array(&self.h)?,
            alpha: from_array(&self.alpha)?,
        })
    }
}

/// A state at a time.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct StoredTimed {
    time: u64,
    state: StoredParticles,
}

impl StoredTimed {
    fn of((t, s): &(f64, Particles)) -> Self {
        Self {
            time: scalar(*t),
            state: StoredParticles::of(s),
        }
    }

    fn read(&self) -> Result<(f64, Particles), String> {
        Ok((from_scalar(self.time), self.state.read()?))
    }
}

/// The failure of a run.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct StoredFailure {
    cause: FailureCause,
    time: u64,
    particle: usize,
    x: u64,
    value: u64,
}

/// The crossings of a run (`first` as `[time bits, particle]`).
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct StoredCrossings {
    steps: usize,
    max_inverted_pairs: usize,
    max_depth_over_h: u64,
    first: Option<(u64, usize)>,
}

/// Everything of a [`RunRecord`], exactly.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StoredRun {
    final_state: Option<StoredParticles>,
    snapshots: Vec<StoredTimed>,
    requested: String,
    /// Absent from a record written before the field existed: none counted.
    #[serde(default)]
    snapshot_pairs: Vec<u64>,
    steps: usize,
    wall_seconds: u64,
    timing_repeats: usize,
    pair_interactions: u64,
    /// The budgets as five exact arrays: time, mass, momentum, internal, kinetic.
    budgets: [String; 5],
    failure: Option<StoredFailure>,
    crossings: StoredCrossings,
    last_good: Option<StoredTimed>,
}

impl StoredRun {
    /// The exact form of `r`.
    pub fn of(r: &RunRecord) -> Self {
        let column = |f: fn(&Budget) -> f64| array(&r.budgets.iter().map(f).collect::<Vec<_>>());
        Self {
            final_state: r.final_state.as_ref().map(StoredParticles::of),
            snapshots: r.snapshots.iter().map(StoredTimed::of).collect(),
            requested: array(&r.requested),
            snapshot_pairs: r.snapshot_pairs.clone(),
            steps: r.steps,
            wall_seconds: scalar(r.wall_seconds),
            timing_repeats: r.timing_repeats,
            pair_interactions: r.pair_interactions,
            budgets: [
                column(|b| b.time),
                column(|b| b.mass),
                column(|b| b.momentum),
                column(|b| b.internal),
                column(|b| b.kinetic),
            ],
            failure: r.failure.map(|f| StoredFailure {
                cause: f.cause,
                time: scalar(f.time),
                particle: f.particle,
                x: scalar(f.x),
                value: scalar(f.value),
            }),
            crossings: StoredCrossings {
                steps: r.crossings.steps,
                max_inverted_pairs: r.crossings.max_inverted_pairs,
                max_depth_over_h: scalar(r.crossings.max_depth_over_h),
                first: r.crossings.first.map(|f| (scalar(f.time), f.particle)),
            },
            last_good: r.last_good.as_ref().map(StoredTimed::of),
        }
    }

    /// The record, bit for bit as it was; an error says what is malformed.
    pub fn read(&self) -> Result<RunRecord, String> {
        let columns = self
            .budgets
            .iter()
            .map(|c| from_array(c))
            .collect::<Result<Vec<_>, _>>()?;
        let n = columns[0].len();
        if columns.iter().any(|c| c.len() != n) {
            return Err("the budget columns differ in length".into());
        }
        let budgets = (0..n)
            .map(|i| Budget {
                time: columns[0][i],
                mass: columns[1][i],
                momentum: columns[2][i],
                internal: columns[3][i],
                kinetic: columns[4][i],
            })
            .collect();
        let c = &self.crossings;
        Ok(RunRecord {
            final_state: self.final_state.as_ref().map(|s| s.read()).transpose()?,
            snapshots: self
                .snapshots
                .iter()
                .map(StoredTimed::read)
                .collect::<Result<_, _>>()?,
            requested: from_array(&self.requested)?,
            snapshot_pairs: self.snapshot_pairs.clone(),
            steps: self.steps,
            wall_seconds: from_scalar(self.wall_seconds),
            timing_repeats: self.timing_repeats,
            pair_interactions: self.pair_interactions,
            budgets,
            failure: self.failure.as_ref().map(|f| SimulationFailure {
                cause: f.cause,
                time: from_scalar(f.time),
                particle: f.particle,
                x: from_scalar(f.x),
                value: from_scalar(f.value),
            }),
            crossings: Crossings {
                steps: c.steps,
                max_inverted_pairs: c.max_inverted_pairs,
                max_depth_over_h: from_scalar(c.max_depth_over_h),
                first: c.first.map(
                    |(t, particle)| crate::integrator::crossings::FirstCrossing {
                        time: from_scalar(t),
                        particle,
                    },
                ),
            },
            last_good: self.last_good.as_ref().map(StoredTimed::read).transpose()?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::neighbors::SearchMethod;
    use crate::problems::Problem as _;
    use crate::problems::riemann_tube::RiemannScene;

    fn round_trip(r: &RunRecord) -> RunRecord {
        let text = serde_json::to_string(&StoredRun::of(r)).unwrap();
        serde_json::from_str::<StoredRun>(&text)
            .unwrap()
            .read()
            .unwrap()
    }

    #[test]
    fn a_finished_run_survives_the_store_bit_for_bit() {
        let scene = RiemannScene::paper(1);
        let r = scene.run("gspm".parse().unwrap(), &[0.1], SearchMethod::Sorted);
        assert!(r.final_state.is_some() && !r.budgets.is_empty() && r.snapshots.len() == 1);
        assert_eq!(round_trip(&r), r);
    }

    #[test]
    fn a_failed_run_survives_the_store_bit_for_bit() {
        // CSPM without viscosity breaks down on the tube (the catalog's detector gate)
        let scene = RiemannScene::paper(1);
        let r = scene.run("cspm".parse().unwrap(), &[], SearchMethod::Sorted);
        assert!(r.failure.is_some() && r.last_good.is_some());
        let back = round_trip(&r);
        // NaN != NaN: compare the debug text, which spells every number exactly
        assert_eq!(format!("{back:?}"), format!("{r:?}"));
    }
}
