//! A run repeated for its wall time: it runs once, then again while the time spent is below
//! `min_seconds` and the repeats are fewer than `max_repeats`, keeping the least wall time (the
//! usual estimate least disturbed by other work on the machine) in `wall_seconds` and the count
//! in `timing_repeats`. Every repeat must make the same steps and pair interactions; one that
//! does not ends the run in a panic with [`NOT_REPEATABLE`].

use crate::integrator::Forcing;
use crate::integrator::run::{RunRecord, RunSpec, run_forced};
use crate::material::Material;

/// The panic of a repeat that differed.
pub const NOT_REPEATABLE: &str = "a repeated run differed: runs must be deterministic";

/// The timing policy of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timing {
    /// Repeat until the repeats add up to this many seconds ...
    pub min_seconds: f64,
    /// ... but at most this many times.
    pub max_repeats: usize,
}

impl Timing {
    /// The identity's settings: the scene's and the policy's (both change the record).
    pub fn settings(self, scene: &str) -> String {
        format!(
            "{scene}; min_timing_seconds {:?}; max_repeats {}",
            self.min_seconds, self.max_repeats
        )
    }

    /// The policy that serves both `self` and `other`: the longer time and the more repeats
    /// (the record is the same whatever the repeats; only its timing is better estimated).
    pub fn widest(self, other: Timing) -> Timing {
        Timing {
            min_seconds: self.min_seconds.max(other.min_seconds),
            max_repeats: self.max_repeats.max(other.max_repeats),
        }
    }

    /// Run `spec` with `material` and `forcing`, repeated for its wall time (see the module
    /// documentation).
    pub fn run(
        self,
        spec: &RunSpec,
        material: &dyn Material,
        forcing: Option<&dyn Forcing>,
    ) -> RunRecord {
        let mut record = run_forced(spec, material, forcing);
        let mut spent = record.wall_seconds;
        let mut repeats = 1;
        while spent < self.min_seconds && repeats < self.max_repeats {
            let again = run_forced(spec, material, forcing);
            if again.pair_interactions != record.pair_interactions || again.steps != record.steps {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::neighbors::SearchMethod;
    use crate::problems::Problem as _;
    use crate::problems::riemann_tube::RiemannScene;

    fn timed(min_seconds: f64, max_repeats: usize) -> RunRecord {
        let scene = RiemannScene::paper(1);
        let spec = scene.run_spec("sph".parse().unwrap(), &[], SearchMethod::Sorted);
        let timing = Timing {
            min_seconds,
            max_repeats,
        };
        timing.run(&spec, &scene.material(), None)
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
    fn the_widest_policy_takes_the_longer_time_and_the_more_repeats() {
        let a = Timing {
            min_seconds: 0.5,
            max_repeats: 1,
        };
        let b = Timing {
            min_seconds: 0.1,
            max_repeats: 3,
        };
        let w = a.widest(b);
        assert_eq!((w.min_seconds, w.max_repeats), (0.5, 3));
        assert_eq!(b.widest(a), w);
    }
}
