//! The throughput targets of issue 32 beside what `gspm performance` measured in the same run.
//!
//! Each row is built from a measurement of this run; a target that was not measured (the C
//! loop without `gcc`, the default catalog with `--no-verify` or `--quick`, the Fortran code,
//! which is not part of gspm) says so instead of carrying a number. The ratios are paired
//! ([`PairedRatio`]): a range that straddles its target is not established.

use super::one_core::{H_OVER_DX, OneCore};
use super::paired_ratio::PairedRatio;
use crate::evaluation::verdict::Limits;

/// gspm's SPH whole step per pair on one core against the C loop's at the same N and h/dx.
pub const SPH_OVER_C_LOOP: f64 = 0.5;
/// gspm's GSPM whole step per pair on one core against gspm's SPH step.
pub const GSPM_OVER_SPH: f64 = 1.25;
/// One step of the paper's TNT slab (N = 1000), seconds.
pub const TNT_STEP: f64 = 20e-6;
/// The default `gspm verify`, user plus system CPU seconds.
pub const VERIFY_CPU: f64 = 60.0;
/// `gspm verify --quick`, wall seconds.
pub const VERIFY_QUICK_WALL: f64 = 15.0;
/// Two threads against one at the largest N (one rate evaluation).
pub const THREAD_GAIN: f64 = 1.7;
/// gspm against the book's Fortran with its grid search at [`FORTRAN_N`] particles.
pub const FORTRAN_RATIO: f64 = 10.0;
/// The particle count of the Fortran comparison.
pub const FORTRAN_N: usize = 12_800;

/// What this run measured for the targets.
pub struct Measured {
    /// The whole step per pair on one core beside the C loop, per N.
    pub one_core: Vec<OneCore>,
    /// Per scheme: the TNT slab's seconds per step.
    pub tnt_step: Vec<(&'static str, f64)>,
    /// The default catalog's user plus system CPU seconds, if it was run.
    pub verify_cpu: Option<f64>,
    /// Per scheme: the pool's gain over one thread at the largest N, from paired timings
    /// (`None` if a timing was not a positive number).
    pub thread_gain: Vec<(&'static str, Option<PairedRatio>)>,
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

/// A paired ratio as the table writes it: median, range, the number of `pairs` (what one
/// pair is called) and coverage.
fn ratio_text(r: &PairedRatio, pairs: &str) -> String {
    format!(
        "{:.2} x, {:.2} to {:.2} ({} {pairs}, {:.1} % interval of the median)",
        r.median,
        r.low,
        r.high,
        r.pairs,
        100.0 * r.coverage()
    )
}

/// What [`ratio_text`] calls a pair of the one-core rows.
const ROUNDS: &str = "paired rounds";

/// The ratio of paired seconds `numerator[i] / denominator[i]`.
fn paired(numerator: &[f64], denominator: &[f64]) -> Option<PairedRatio> {
    let pairs: Vec<(f64, f64)> = numerator
        .iter()
        .copied()
        .zip(denominator.iter().copied())
        .collect();
    PairedRatio::from_pairs(&pairs)
}

fn median_ns(seconds: &[f64]) -> String {
    ns(super::median(seconds.to_vec()))
}

/// What a figure of `scheme`'s runs is over when a run completed fewer timed steps than the
/// `asked` (its flow broke down first), else nothing.
fn short_runs(scheme: &str, completed: usize, asked: usize) -> String {
    if completed < asked {
        format!(
            "; {scheme}'s run broke down after {completed} of its {asked} timed steps, so its figure is over the steps before the breakdown"
        )
    } else {
        String::new()
    }
}

/// The row of SPH against the C loop at one N.
fn sph_row(at: &OneCore) -> Vec<String> {
    let short = short_runs("SPH", at.sph_steps, at.steps);
    let (measured, standing) = match &at.c_loop {
        Ok(c) => match paired(&at.sph, c) {
            Some(r) => (
                format!(
                    "{}; gspm {}, C loop {} per pair (medians){short}",
                    ratio_text(&r, ROUNDS),
                    median_ns(&at.sph),
                    median_ns(c)
                ),
                r.at_most(SPH_OVER_C_LOOP).target_text().to_string(),
            ),
            None => ("no valid timing".into(), "not measured".into()),
        },
        Err(why) => (
            format!("gspm {} per pair (median){short}", median_ns(&at.sph)),
            format!("not measured ({why})"),
        ),
    };
    vec![
        format!(
            "SPH whole step per pair, one core, against the C loop (`sph1d.c`), N = {}, h/dx = {H_OVER_DX}",
            at.n
        ),
        format!("<= {SPH_OVER_C_LOOP} x the C loop"),
        measured,
        standing,
    ]
}

/// The row of GSPM against gspm's SPH at one N.
fn gspm_row(at: &OneCore) -> Vec<String> {
    let short =
        short_runs("GSPM", at.gspm_steps, at.steps) + &short_runs("SPH", at.sph_steps, at.steps);
    let (measured, standing) = match paired(&at.gspm, &at.sph) {
        Some(r) => (
            format!(
                "{}; GSPM {} per pair (median){short}",
                ratio_text(&r, ROUNDS),
                median_ns(&at.gspm)
            ),
            r.at_most(GSPM_OVER_SPH).target_text().to_string(),
        ),
        None => ("no valid timing".into(), "not measured".into()),
    };
    vec![
        format!("GSPM whole step per pair, one core, N = {}", at.n),
        format!("<= {GSPM_OVER_SPH} x gspm's SPH figure"),
        measured,
        standing,
    ]
}

/// The row of the default catalog's CPU time.
fn verify_row(cpu: Option<f64>) -> Vec<String> {
    let (measured, standing) = match cpu {
        Some(s) => (format!("{s:.1} s"), verdict(s, VERIFY_CPU)),
        None => ("not run in this run".into(), "not measured".into()),
    };
    vec![
        "default `gspm verify`, user + system CPU".into(),
        format!("<= {VERIFY_CPU:.0} s"),
        measured,
        standing,
    ]
}

/// The row of the pool's gain over one thread for one scheme.
fn thread_row(scheme: &str, gain: &Option<PairedRatio>, big_n: usize) -> Vec<String> {
    let (measured, standing) = match gain {
        Some(g) => (
            ratio_text(g, "paired timings"),
            g.at_least(THREAD_GAIN).target_text().into(),
        ),
        None => ("no valid timing".into(), "not measured".into()),
    };
    vec![
        format!("all threads against one, {scheme} rates, N = {big_n}"),
        format!(">= {THREAD_GAIN:.1} x"),
        measured,
        standing,
    ]
}

/// The rows `measure | target | measured | verdict`, in the order of issue 32's table.
pub fn rows(m: &Measured) -> Vec<Vec<String>> {
    let mut rows: Vec<Vec<String>> = m.one_core.iter().map(sph_row).collect();
    rows.extend(m.one_core.iter().map(gspm_row));
    for (scheme, t) in &m.tnt_step {
        rows.push(vec![
            format!("TNT slab step, {scheme}"),
            format!("<= {:.0} us", TNT_STEP * 1e6),
            format!("{:.1} us", t * 1e6),
            verdict(*t, TNT_STEP),
        ]);
    }
    rows.push(vec![
        format!("the book's Fortran with its grid search, N = {FORTRAN_N}"),
        format!("gspm >= {FORTRAN_RATIO:.0} x faster"),
        "not part of gspm: `scripts/fortran-comparison.sh` (docs/fortran-comparison.md)".into(),
        "not measured".into(),
    ]);
    rows.push(verify_row(m.verify_cpu));
    rows.extend(
        m.thread_gain
            .iter()
            .map(|(scheme, gain)| thread_row(scheme, gain, m.big_n)),
    );
    rows
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rounds with the C loop at `c_ns` ns per pair, SPH at `sph_ns`, GSPM at 1.2 times SPH.
    fn at(c_ns: &[f64], sph_ns: &[f64]) -> OneCore {
        OneCore {
            n: 6400,
            c_loop: Ok(c_ns.iter().map(|t| t * 1e-9).collect()),
            sph: sph_ns.iter().map(|t| t * 1e-9).collect(),
            gspm: sph_ns.iter().map(|t| 1.2 * t * 1e-9).collect(),
            steps: 200,
            sph_steps: 200,
            gspm_steps: 200,
        }
    }

    #[test]
    fn a_run_that_broke_down_says_how_many_steps_its_figure_is_over() {
        let short = OneCore {
            sph_steps: 74,
            ..at(&[10.0], &[4.0])
        };
        let r = rows(&measured(short, None));
        let said = "SPH's run broke down after 74 of its 200 timed steps";
        assert!(r[SPH][2].contains(said), "{}", r[SPH][2]);
        assert!(r[GSPM][2].contains(said), "{}", r[GSPM][2]);
        assert!(
            !r[GSPM][2].contains("GSPM's run broke down"),
            "{}",
            r[GSPM][2]
        );
        let whole = rows(&measured(at(&[10.0], &[4.0]), None));
        assert!(!whole[SPH][2].contains("broke down"), "{}", whole[SPH][2]);
    }

    fn measured(one_core: OneCore, verify: Option<f64>) -> Measured {
        Measured {
            one_core: vec![one_core],
            tnt_step: vec![("gspm", 25e-6)],
            verify_cpu: verify,
            thread_gain: vec![("sph", PairedRatio::from_pairs(&[(1.8, 1.0), (1.9, 1.0)]))],
            big_n: 102_400,
        }
    }

    /// Rows: SPH against C, GSPM against SPH, TNT, Fortran, verify, threads.
    const SPH: usize = 0;
    const GSPM: usize = 1;
    const TNT: usize = 2;
    const FORTRAN: usize = 3;
    const VERIFY: usize = 4;
    const THREADS: usize = 5;

    #[test]
    fn a_row_follows_its_measurement() {
        // ratios 0.4, 0.45, 0.3, 0.35, 0.4 (by hand): median 0.4, range 0.3 to 0.45
        let met = rows(&measured(
            at(&[10.0, 10.0, 10.0, 10.0, 10.0], &[4.0, 4.5, 3.0, 3.5, 4.0]),
            Some(50.0),
        ));
        assert_eq!(met[SPH][3], "met");
        assert!(
            met[SPH][2].starts_with("0.40 x, 0.30 to 0.45 (5 paired rounds, 93.8 %"),
            "{:?}",
            met[SPH]
        );
        assert!(met[SPH][2].contains("gspm 4.00 ns, C loop 10.00 ns"));
        assert_eq!(met[GSPM][3], "met", "1.2 against 1.25");
        assert!(met[GSPM][2].starts_with("1.20 x, 1.20 to 1.20"));
        assert_eq!(met[TNT][3], "missed", "25 us against 20 us");
        assert_eq!(met[VERIFY][2], "50.0 s");
        assert_eq!(met[VERIFY][3], "met");
        assert_eq!(met[THREADS][3], "met", "1.8 to 1.9 against 1.7");
        let missed = rows(&measured(at(&[10.0; 3], &[6.0, 7.0, 8.0]), Some(61.0)));
        assert_eq!(missed[SPH][3], "missed");
        assert_eq!(missed[VERIFY][3], "missed");
    }

    #[test]
    fn a_ratio_whose_range_straddles_the_target_is_not_established() {
        let r = rows(&measured(at(&[10.0; 5], &[4.0, 4.5, 5.5, 4.0, 6.0]), None));
        assert_eq!(r[SPH][3], "not established");
        let gspm_straddles = OneCore {
            gspm: vec![1.2e-9, 1.3e-9],
            ..at(&[10.0; 2], &[1.0, 1.0])
        };
        assert_eq!(
            rows(&measured(gspm_straddles, None))[GSPM][3],
            "not established"
        );
        let threads = Measured {
            thread_gain: vec![("gspm", PairedRatio::from_pairs(&[(1.6, 1.0), (1.8, 1.0)]))],
            ..measured(at(&[10.0], &[4.0]), None)
        };
        assert_eq!(rows(&threads)[THREADS][3], "not established");
    }

    #[test]
    fn what_was_not_measured_says_so() {
        let r = rows(&measured(at(&[10.0], &[4.0]), None));
        assert_eq!(r[VERIFY][3], "not measured");
        assert_eq!(r[FORTRAN][3], "not measured");
        assert!(r[FORTRAN][2].contains("scripts/fortran-comparison.sh"));
        let without_gcc = OneCore {
            c_loop: Err("gcc not found".into()),
            ..at(&[10.0], &[4.0])
        };
        let r = rows(&measured(without_gcc, None));
        assert_eq!(r[SPH][3], "not measured (gcc not found)");
        assert_eq!(r[SPH][2], "gspm 4.00 ns per pair (median)");
        assert_eq!(r[GSPM][3], "met", "GSPM's row needs no C loop");
        let no_timing = Measured {
            thread_gain: vec![("sph", None)],
            ..measured(at(&[f64::NAN], &[4.0]), None)
        };
        let r = rows(&no_timing);
        assert_eq!(r[SPH][3], "not measured");
        assert_eq!(r[THREADS][3], "not measured");
    }
}
