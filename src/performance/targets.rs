//! The throughput targets of issue 16 beside what `gspm performance` measured in the same run.
//!
//! Each row is built from a measurement of this run; a target that was not measured (the full
//! catalog with `--no-verify`, the Fortran code, which is not part of gspm) says so instead of
//! carrying a number.

use super::thread_gain::Gain;
use crate::evaluation::verdict::Limits;

/// SPH's whole step (search, rates, leapfrog) per pair interaction on one core, seconds.
pub const SPH_STEP_PER_PAIR: f64 = 4e-9;
/// GSPM's whole step per pair interaction on one core, seconds.
pub const GSPM_STEP_PER_PAIR: f64 = 5e-9;
/// One step of the paper's TNT slab (N = 1000), seconds.
pub const TNT_STEP: f64 = 15e-6;
/// The full `gspm verify` on an idle machine, seconds.
pub const VERIFY_FULL: f64 = 15.0;
/// Two threads against one at N >= 1e5 (one rate evaluation).
pub const THREAD_GAIN: f64 = 1.7;
/// gspm against the book's Fortran with its grid search at [`FORTRAN_N`] particles.
pub const FORTRAN_RATIO: f64 = 10.0;
/// The particle count of the Fortran comparison.
pub const FORTRAN_N: usize = 12_800;

/// What this run measured for the targets.
pub struct Measured {
    /// Per scheme (`sph`, `gspm`): `(N, seconds per pair interaction)` of the whole step on one
    /// core.
    pub step_per_pair: Vec<(&'static str, Vec<(usize, f64)>)>,
    /// Per scheme: the TNT slab's seconds per step.
    pub tnt_step: Vec<(&'static str, f64)>,
    /// The full catalog's wall seconds, if it was timed.
    pub verify_full: Option<f64>,
    /// Per scheme: the pool's gain over one thread at the largest N, from paired timings
    /// (`None` if a timing was not a positive number).
    pub thread_gain: Vec<(&'static str, Option<Gain>)>,
    /// The largest N.
    pub big_n: usize,
}

/// "`measured` at most `target`", judged by the one verdict rule and written as met or missed
/// (a NaN measurement misses).
fn verdict(measured: f64, target: f64) -> String {
    let at_most = Limits {
        min: None,
        max: Some(target),
    };
    at_most.verdict(measured, None).target_text().into()
}

fn ns(seconds: f64) -> String {
    format!("{:.2} ns", seconds * 1e9)
}

/// The rows `measure | target | measured | verdict`.
pub fn rows(m: &Measured) -> Vec<Vec<String>> {
    let mut rows = Vec::new();
    for (scheme, points) in &m.step_per_pair {
        let target = if *scheme == "sph" {
            SPH_STEP_PER_PAIR
        } else {
            GSPM_STEP_PER_PAIR
        };
        let worst = points.iter().map(|p| p.1).fold(0.0, f64::max);
        let measured = points
            .iter()
            .map(|(n, t)| format!("{} at N = {n}", ns(*t)))
            .collect::<Vec<_>>()
            .join(", ");
        rows.push(vec![
            format!("{scheme} whole step per pair interaction, one core"),
            format!("<= {}", ns(target)),
            measured,
            if points.is_empty() {
                "not measured".into()
            } else {
                verdict(worst, target)
            },
        ]);
    }
    for (scheme, t) in &m.tnt_step {
        rows.push(vec![
            format!("TNT slab step, {scheme}"),
            format!("<= {:.0} us", TNT_STEP * 1e6),
            format!("{:.1} us", t * 1e6),
            verdict(*t, TNT_STEP),
        ]);
    }
    rows.push(match m.verify_full {
        Some(s) => vec![
            "full `gspm verify`".into(),
            format!("<= {VERIFY_FULL:.0} s"),
            format!("{s:.1} s"),
            verdict(s, VERIFY_FULL),
        ],
        None => vec![
            "full `gspm verify`".into(),
            format!("<= {VERIFY_FULL:.0} s"),
            "not timed in this run".into(),
            "not measured".into(),
        ],
    });
    for (scheme, gain) in &m.thread_gain {
        let (measured, standing) = match gain {
            Some(g) => (
                format!(
                    "{:.2} times, {:.2} to {:.2} ({} paired timings, {:.1} % interval of the median)",
                    g.median,
                    g.low,
                    g.high,
                    g.pairs,
                    100.0 * g.coverage()
                ),
                g.against(THREAD_GAIN).target_text().into(),
            ),
            None => ("no valid timing".into(), "not measured".into()),
        };
        rows.push(vec![
            format!("all threads against one, {scheme} rates, N = {}", m.big_n),
            format!(">= {THREAD_GAIN:.1} times"),
            measured,
            standing,
        ]);
    }
    rows.push(vec![
        format!("the book's Fortran with its grid search, N = {FORTRAN_N}"),
        format!("gspm >= {FORTRAN_RATIO:.0} times faster"),
        "not part of gspm: `scripts/fortran-comparison.sh` (docs/fortran-comparison.md)".into(),
        "not measured".into(),
    ]);
    rows
}

#[cfg(test)]
mod tests {
    use super::*;

    fn measured(sph_ns: f64, verify: Option<f64>) -> Measured {
        Measured {
            step_per_pair: vec![("sph", vec![(6400, sph_ns * 1e-9), (102_400, 3e-9)])],
            tnt_step: vec![("gspm", 20e-6)],
            verify_full: verify,
            thread_gain: vec![("sph", Gain::from_pairs(&[(1.8, 1.0), (1.9, 1.0)]))],
            big_n: 102_400,
        }
    }

    #[test]
    fn a_row_follows_its_measurement() {
        let met = rows(&measured(3.5, Some(12.0)));
        assert_eq!(met[0][3], "met");
        assert!(met[0][2].contains("3.50 ns at N = 6400"), "{:?}", met[0]);
        // the worst N decides
        let missed = rows(&measured(4.5, Some(12.0)));
        assert_eq!(missed[0][3], "missed");
        assert_eq!(missed[1][3], "missed", "20 us against 15 us");
        assert_eq!(missed[2][2], "12.0 s");
        assert_eq!(missed[3][3], "met", "1.8 to 1.9 against 1.7");
        assert!(
            missed[3][2].starts_with("1.85 times, 1.80 to 1.90"),
            "{:?}",
            missed[3]
        );
    }

    #[test]
    fn what_was_not_measured_says_so() {
        let r = rows(&measured(3.5, None));
        assert_eq!(r[2][3], "not measured");
        assert_eq!(r.last().unwrap()[3], "not measured");
        let empty = Measured {
            step_per_pair: vec![("sph", vec![])],
            ..measured(3.5, None)
        };
        assert_eq!(rows(&empty)[0][3], "not measured");
        let no_timing = Measured {
            thread_gain: vec![("sph", None)],
            ..measured(3.5, None)
        };
        assert_eq!(rows(&no_timing)[3][3], "not measured");
    }

    #[test]
    fn a_gain_whose_interval_straddles_the_target_is_not_established() {
        let straddling = Measured {
            thread_gain: vec![("gspm", Gain::from_pairs(&[(1.6, 1.0), (1.8, 1.0)]))],
            ..measured(3.5, None)
        };
        assert_eq!(rows(&straddling)[3][3], "not established");
        let below = Measured {
            thread_gain: vec![("gspm", Gain::from_pairs(&[(1.5, 1.0), (1.6, 1.0)]))],
            ..measured(3.5, None)
        };
        assert_eq!(rows(&below)[3][3], "missed");
    }
}
