//! `gspm performance`: what the hot path costs on this machine, measured with the harness's
//! own timing (`std::time::Instant`, medians of repeats), written to `performance.md`.
//!
//! - time per step against N for the O(N) search (SPH and GSPM) and the paper's all-pairs
//!   search (SPH), with least-squares log-log slopes;
//! - throughput of one rate evaluation per scheme, in pair interactions per second, on one
//!   thread and on all, against the compute limit of the core's measured peak (`peak.rs`);
//! - the whole shock tube at N = 6400 (640 steps) with both searches;
//! - peak memory (`VmHWM`) of a run at N = 1e6;
//! - the wall and CPU time of `gspm verify` and `gspm verify --quick`;
//! - the throughput targets (`targets.rs`), the whole step on one core measured in paired
//!   rounds with the C loop yardstick (`sph1d.c`, `c_loop.rs`, `one_core.rs`).
//!
//! The quick variant stops the sweeps at N = 102 400 and shortens the all-pairs run.

use crate::integrator::run::RunRecord;
use crate::material::Material;
use crate::measure::order::observed_order;
use crate::methods::{
    Method, PairCost, RateInputs, Rates, Scheme, Workspace, evaluate, wide_simd_enabled,
};
use crate::neighbors::{NeighborSearch, Neighbours, SearchMethod};
use crate::particles::Particles;
use crate::problems::Problem;
use crate::problems::riemann_tube::RiemannScene;
use crate::report::Report;
use crate::report::plot::{Chart, Series, SeriesStyle};
use crate::verify;
use std::time::Instant;

mod c_loop;
mod cpu_time;
pub mod one_core;
mod paired_ratio;
mod peak;
mod targets;

use paired_ratio::PairedRatio;
pub use peak::Peak;

/// What `gspm performance` produced.
#[derive(Debug, Clone)]
pub struct PerformanceReport {
    /// `performance.md`.
    pub markdown: String,
    /// Charts: file name and SVG.
    pub charts: Vec<(String, String)>,
    /// The headline figures (for `performance.json`).
    pub summary: serde_json::Value,
}

/// Refinement factor of the mid-size measurements (the rates on a developed flow, the whole
/// tube with both searches): `N = 400 k`.
const MID_K: usize = 16;
/// Time to which the GSPM tube runs to give the rate measurements a developed flow.
const DEVELOPED_T: f64 = 0.1;
/// Timings per measurement; the median is reported.
const REPEATS: usize = 3;
/// Paired timings per gain of the pool over one thread: `1 - 2 / 2^6 = 96.9 %` coverage of
/// the median ([`PairedRatio::coverage`]).
const THREAD_PAIRS: usize = 6;
/// Smallest N in the fits of time per step against N.
const SLOPE_MIN_N: f64 = 1000.0;
/// The slopes of the chart's reference lines: O(N) work and the all-pairs test.
const REFERENCE_SLOPES: [i32; 2] = [1, 2];

/// Particles of the paper's shock tube at refinement `k`.
fn tube_particles(k: usize) -> usize {
    RiemannScene::paper(k).particles().len()
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Least-squares slope of `ln y` against `ln x` over the positive points (the fit of
/// [`observed_order`]); NaN with fewer than two.
pub fn log_log_slope(points: &[(f64, f64)]) -> f64 {
    let (x, y): (Vec<f64>, Vec<f64>) = points
        .iter()
        .filter(|(x, y)| *x > 0.0 && *y > 0.0)
        .copied()
        .unzip();
    observed_order(&x, &y).map_or(f64::NAN, |fit| fit.slope)
}

/// Peak resident memory of this process so far (`VmHWM`), bytes.
pub fn peak_memory_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// The window (minutes) of the load average `/proc/loadavg` gives first, which
/// [`load_average`] reads.
const LOAD_AVERAGE_MINUTES: u32 = 1;

/// The load above which other work on the machine takes time from a single-threaded
/// measurement: one busy core besides it.
const BUSY_LOAD: f64 = 1.0;

/// The [`LOAD_AVERAGE_MINUTES`]-minute load average of the machine.
fn load_average() -> Option<f64> {
    std::fs::read_to_string("/proc/loadavg")
        .ok()?
        .split_whitespace()
        .next()?
        .parse()
        .ok()
}

/// The nominal clock of this machine (`cpu MHz` of `/proc/cpuinfo`), Hz.
fn clock_hz() -> Option<f64> {
    let info = std::fs::read_to_string("/proc/cpuinfo").ok()?;
    let line = info.lines().find(|l| l.starts_with("cpu MHz"))?;
    let mhz: f64 = line.split(':').nth(1)?.trim().parse().ok()?;
    Some(mhz * 1e6)
}

/// The timing of a run's steps by [`seconds_per_step`].
#[derive(Debug, Clone, Copy, PartialEq)]
struct StepTiming {
    /// Median seconds per timed step over the repeats.
    seconds: f64,
    /// Pair interactions per timed step.
    pairs: u64,
    /// The fewest timed steps a repeat completed: the steps asked for unless the flow broke
    /// down first (a step that fails ends the timing and is not counted).
    steps: usize,
}

/// Seconds per step of a shock tube `scene`: `repeats` runs from the initial state, each two
/// warm-up steps then `steps` timed ones (fewer if the run would pass `t_end` or breaks down),
/// median per step; and the pairs per timed step.
fn seconds_per_step(
    scene: &RiemannScene,
    options: Method,
    search: SearchMethod,
    steps: usize,
    repeats: usize,
) -> StepTiming {
    let material = scene.material();
    let in_run = (scene.t_end / scene.dt).round() as usize;
    let steps = steps.min(in_run.saturating_sub(2)).max(1);
    let mut times = Vec::new();
    let (mut pairs, mut fewest) = (0, steps);
    for _ in 0..repeats {
        let mut sim = scene.simulation(&material, options, search);
        let _ = sim.step(scene.dt);
        let _ = sim.step(scene.dt);
        let p0 = sim.pair_interactions();
        let start = Instant::now();
        let (mut taken, mut spent, mut visited) = (0, 0.0, 0);
        for _ in 0..steps {
            // a step that breaks down is neither timed nor counted: the figure is over the
            // steps that completed (a flow that breaks down early has fewer of them)
            if sim.step(scene.dt).is_err() {
                break;
            }
            taken += 1;
            spent = start.elapsed().as_secs_f64();
            visited = sim.pair_interactions() - p0;
        }
        fewest = fewest.min(taken);
        if taken > 0 {
            times.push(spent / taken as f64);
            pairs = visited / taken as u64;
        }
    }
    StepTiming {
        seconds: median(times),
        pairs,
        steps: fewest,
    }
}

/// One rate evaluation of a state with a method (`methods::evaluate`, without the search),
/// ready to be timed in any pool: its band searched once, its workspace warmed.
struct RateBench<'a> {
    reference: &'a Particles,
    material: &'a dyn Material,
    dt: f64,
    options: Method,
    neighbours: Neighbours,
    state: Particles,
    work: Workspace,
    rates: Rates,
    /// Evaluations per timing (enough for about 2e6 pair interactions, 2 to 200).
    calls: usize,
}

impl<'a> RateBench<'a> {
    fn new(state: &'a Particles, material: &'a dyn Material, dt: f64, options: Method) -> Self {
        let mut neighbours = Neighbours::default();
        NeighborSearch::new(SearchMethod::Sorted).band(&state.x, &state.h, &mut neighbours);
        let pairs = neighbours.pair_count() as f64;
        let mut bench = Self {
            reference: state,
            material,
            dt,
            options,
            neighbours,
            state: state.clone(),
            work: Workspace::default(),
            rates: Rates::default(),
            calls: ((2e6 / pairs.max(1.0)).ceil() as usize).clamp(2, 200),
        };
        bench.evaluate_once();
        bench
    }

    fn pairs(&self) -> f64 {
        self.neighbours.pair_count() as f64
    }

    fn evaluate_once(&mut self) {
        self.state.rho.copy_from_slice(&self.reference.rho);
        let inputs = RateInputs {
            neighbours: &self.neighbours,
            material: self.material,
            t: 0.0,
            dt: self.dt,
        };
        let _ = evaluate(
            &self.options,
            &mut self.state,
            inputs,
            &mut self.work,
            &mut self.rates,
        );
    }

    /// Seconds per evaluation in `pool`, over [`Self::calls`] evaluations.
    fn seconds(&mut self, pool: &rayon::ThreadPool) -> f64 {
        pool.install(|| {
            let start = Instant::now();
            for _ in 0..self.calls {
                self.evaluate_once();
            }
            start.elapsed().as_secs_f64() / self.calls as f64
        })
    }

    /// Pair interactions per second in `pool`: the median of 5 timings.
    fn throughput(&mut self, pool: &rayon::ThreadPool) -> f64 {
        let times: Vec<f64> = (0..5).map(|_| self.seconds(pool)).collect();
        self.pairs() / median(times)
    }

    /// Pair interactions per second on one thread and in `pool` (medians of
    /// [`THREAD_PAIRS`] timings each), and the pool's gain: each pool timing taken right
    /// after a one-thread timing, each pair its own ratio.
    fn paired(&mut self, one: &rayon::ThreadPool, pool: &rayon::ThreadPool) -> Paired {
        let pairs: Vec<(f64, f64)> = (0..THREAD_PAIRS)
            .map(|_| (self.seconds(one), self.seconds(pool)))
            .collect();
        Paired {
            one: self.pairs() / median(pairs.iter().map(|p| p.0).collect()),
            all: self.pairs() / median(pairs.iter().map(|p| p.1).collect()),
            gain: PairedRatio::from_pairs(&pairs),
        }
    }
}

/// [`RateBench::paired`]'s throughputs and gain.
struct Paired {
    one: f64,
    all: f64,
    gain: Option<PairedRatio>,
}

/// A pool of `threads` threads.
fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("a thread pool")
}

/// The compute limit of one core for a scheme's rates, pairs per second, at the core's
/// measured `peak`: its counted flops and divisions per pair, the slower of the two.
pub fn compute_limit(scheme: Scheme, peak: &Peak) -> f64 {
    let cost = scheme.pair_cost();
    peak.pairs_per_second(cost.flops, cost.divisions)
}

fn fmt_seconds(s: f64) -> String {
    if s >= 1.0 {
        format!("{s:.2} s")
    } else if s >= 1e-3 {
        format!("{:.2} ms", s * 1e3)
    } else {
        format!("{:.1} us", s * 1e6)
    }
}

/// Run the measurements (`quick`: the reduced set) and build the report. `verify_catalog`
/// times `gspm verify` (and `--quick`) too.
pub fn run(quick: bool, verify_catalog: bool) -> anyhow::Result<PerformanceReport> {
    let threads = rayon::current_num_threads();
    let mut r = Report::starting_with(header(quick, threads));
    let mut summary = serde_json::Map::new();
    let load_at_start = load_average();
    // N = 400 k_big: 1e6 (the quick set: 102 400)
    let k_big = if quick { 256 } else { 2500 };

    // 1. peak memory at N = 1e6 (first, so the high-water mark is this run's)
    let memory_rows = measure_memory(k_big, &mut summary);
    // 2. time per step against N
    let steps = measure_steps(quick, &mut summary);
    // 3. throughput of one rate evaluation
    let rates = measure_rates(k_big, threads, &mut summary)?;
    // 4. the whole shock tube at N = 6400 with both searches
    let tube = measure_tube(quick, &mut summary);
    // 4b. the TNT slab at N = 1000 to 14.4 us (the paper's)
    let (slab_rows, slab_per_step) = measure_slab(quick, &mut summary);
    // 4c. the whole step on one core beside the C loop, for the targets
    let c_loop = c_loop::CLoop::build();
    let one_core = one_core::measure(&[tube_particles(MID_K), tube_particles(k_big)], &c_loop);
    let c_loop_state = c_loop.map(drop);
    // 5. the verification catalog
    let verify_rows = if verify_catalog {
        measure_verify(quick, &mut summary)?
    } else {
        Vec::new()
    };

    // the report
    steps_section(&mut r, &steps);
    rates_section(&mut r, &rates, threads, k_big);
    tube_section(&mut r, &tube);
    slab_section(&mut r, &slab_rows);
    memory_section(&mut r, &memory_rows, k_big);
    if !verify_rows.is_empty() {
        r.push("\n## The verification catalog\n\nWall time and user + system CPU time (`getrusage`, all of this process's threads) of `verify::run` (what `gspm verify` does), reports written to a temporary folder:\n\n");
        r.table(
            &["command", "wall", "CPU (user + system)", "target", "gates"],
            &verify_rows,
        );
    }
    let measured = targets::Measured {
        one_core,
        tnt_step: slab_per_step,
        verify_cpu: summary
            .get("cpu seconds gspm verify")
            .and_then(|v| v.as_f64()),
        thread_gain: rates.gains.clone(),
        big_n: tube_particles(k_big),
    };
    r.push(&format!(
        "\n## Targets\n\nThe throughput targets (`src/performance/targets.rs`), each measured in this run. \
         The whole step per pair on one core (a pool of one thread): the C loop `{c_source}` (shipped in \
         `src/performance/`, built here with `{build}`; {c_state}) and gspm's SPH and GSPM steps on the \
         shock tube's gases, evenly spaced with h/dx = {h_over_dx} as the C loop's, from the initial state (two \
         warm-up steps, then {steps}), in {rounds} rounds of C loop, SPH, GSPM; a ratio is the median \
         of the {rounds} per-round ratios and their range, which brackets the median with {coverage:.1} % (the C \
         loop's own timing includes the first touch of its arrays). The TNT slab's step and the \
         catalog's CPU time are from the tables above; the gain of the pool ({threads} threads) \
         over one thread is one rate evaluation at the largest N (each pool timing right after a \
         one-thread timing; the range of the paired ratios, an interval of their median). A range \
         that straddles its target is not established.\n\n",
        c_source = c_loop::SOURCE_NAME,
        build = c_loop::build_line().unwrap_or_default(),
        c_state = match &c_loop_state {
            Ok(()) => "measured".to_string(),
            Err(why) => format!("not measured: {why}"),
        },
        h_over_dx = one_core::H_OVER_DX,
        steps = one_core::steps_text(),
        rounds = one_core::ROUNDS,
        coverage = 100.0 * paired_ratio::coverage(one_core::ROUNDS),
    ));
    r.table(
        &["measure", "target", "measured", "verdict"],
        &targets::rows(&measured),
    );
    r.push(&format!(
        "\nLoad average of the machine (`/proc/loadavg`, {LOAD_AVERAGE_MINUTES} minute) at the start and the end of \
         these measurements: {} and {} on {} cores; above about {BUSY_LOAD} the other work on the machine \
         takes time from them.\n",
        load_at_start.map_or("?".into(), |l| format!("{l:.2}")),
        load_average().map_or("?".into(), |l| format!("{l:.2}")),
        std::thread::available_parallelism().map_or(0, |n| n.get()),
    ));
    r.push(&notes());
    r.push(&limits_text(&rates, threads, k_big));
    r.push(&limits_notes(&tube, &rates));
    summary.insert("gspm".into(), crate::run::provenance::BUILD.to_value());
    Ok(PerformanceReport {
        markdown: r.markdown,
        charts: r.charts,
        summary: serde_json::Value::Object(summary),
    })
}

fn header(quick: bool, threads: usize) -> String {
    let command = if quick {
        "cargo run --release -- performance --quick"
    } else {
        "cargo run --release -- performance"
    };
    format!(
        "# Performance\n\nWritten by `{command}` (gspm {}), measured with the harness's own \
         timing (`Instant`, medians of repeats) on this machine: {threads} thread(s) in the \
         pool, AVX2 path {}. The machine is shared, so wall times are noisy; instruction counts \
         (callgrind) are the stable comparison (see the notes at the end).\n\n{}",
        env!("CARGO_PKG_VERSION"),
        if wide_simd_enabled() {
            "on"
        } else {
            "off (portable)"
        },
        crate::run::provenance::BUILD.markdown_line()
    )
}

/// The headline figures of `performance.json`.
type Summary = serde_json::Map<String, serde_json::Value>;

/// Two steps of the shock tube at N = 400 `k_big` per scheme, with the peak memory after each.
fn measure_memory(k_big: usize, summary: &mut Summary) -> Vec<Vec<String>> {
    let mut memory_rows = Vec::new();
    for scheme in [Scheme::Sph, Scheme::Gspm] {
        let StepTiming {
            seconds: t, pairs, ..
        } = seconds_per_step(
            &RiemannScene::paper(k_big),
            Method::paper(scheme),
            SearchMethod::Sorted,
            2,
            1,
        );
        let hwm = peak_memory_bytes().unwrap_or(0);
        memory_rows.push(vec![
            scheme.name().to_string(),
            format!("{}", 400 * k_big),
            format!("{pairs}"),
            fmt_seconds(t),
            format!("{:.0} MiB", hwm as f64 / 1048576.0),
        ]);
        summary.insert(
            format!("peak_memory_bytes_{}", scheme.name()),
            serde_json::json!(hwm),
        );
    }
    memory_rows
}

/// Time per step against N: the table rows, the curves `(label, (N, seconds))` and the
/// slope rows.
struct StepTimes {
    rows: Vec<Vec<String>>,
    curves: Vec<(String, Vec<(f64, f64)>)>,
    slope_rows: Vec<Vec<String>>,
}

fn measure_steps(quick: bool, summary: &mut Summary) -> StepTimes {
    let ks: Vec<usize> = if quick {
        vec![1, 4, 16, 64, 256]
    } else {
        vec![1, 4, 16, 64, 256, 1024, 2500]
    };
    let all_pairs_ks: Vec<usize> = if quick {
        vec![1, 4, 16]
    } else {
        vec![1, 4, 16, 64]
    };
    let mut rows = Vec::new();
    let mut curves: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for (label, scheme, search, ks) in [
        ("SPH, O(N) search", Scheme::Sph, SearchMethod::Sorted, &ks),
        ("GSPM, O(N) search", Scheme::Gspm, SearchMethod::Sorted, &ks),
        (
            "SPH, all-pairs search",
            Scheme::Sph,
            SearchMethod::AllPairs,
            &all_pairs_ks,
        ),
    ] {
        let mut points = Vec::new();
        for &k in ks.iter() {
            let n = 400 * k;
            let steps = match search {
                SearchMethod::Sorted => (3e6 / n as f64).round().clamp(3.0, 200.0) as usize,
                SearchMethod::AllPairs => {
                    (1e8 / (n as f64 * n as f64)).round().clamp(2.0, 50.0) as usize
                }
            };
            let StepTiming {
                seconds: t,
                pairs,
                steps: timed,
            } = seconds_per_step(
                &RiemannScene::paper(k),
                Method::paper(scheme),
                search,
                steps,
                REPEATS,
            );
            points.push((n as f64, t));
            rows.push(vec![
                label.to_string(),
                format!("{n}"),
                format!("{pairs}"),
                format!("{timed} x {REPEATS}"),
                fmt_seconds(t),
                format!("{:.2e}", pairs as f64 / t),
            ]);
        }
        curves.push((label.to_string(), points));
    }
    let slope_rows = curves
        .iter()
        .map(|(label, pts)| {
            let fit: Vec<(f64, f64)> = pts.iter().copied().filter(|p| p.0 >= SLOPE_MIN_N).collect();
            let (lo, hi) = (
                fit.first().map(|p| p.0).unwrap_or(f64::NAN),
                fit.last().map(|p| p.0).unwrap_or(f64::NAN),
            );
            let slope = log_log_slope(&fit);
            summary.insert(format!("slope {label}"), serde_json::json!(slope));
            vec![
                label.clone(),
                format!("{lo:.0} .. {hi:.0}"),
                format!("{slope:.2}"),
            ]
        })
        .collect();
    StepTimes {
        rows,
        curves,
        slope_rows,
    }
}

/// Throughput of one rate evaluation per scheme, and the peak the limits read.
struct RateTimes {
    rows: Vec<Vec<String>>,
    /// The nominal clock (`/proc/cpuinfo`), Hz, or NaN.
    clock: f64,
    /// One core's measured arithmetic peak.
    peak: Peak,
    /// Per scheme: its name, pairs per second (N = 6400 one thread, all threads; the large N
    /// one thread, all threads) and its compute limit per core.
    measured: Vec<(&'static str, [f64; 4], f64)>,
    /// Per scheme: the pool's gain over one thread at the large N (paired timings), if every
    /// timing was a positive number.
    gains: Vec<(&'static str, Option<PairedRatio>)>,
    /// Particles of the developed-flow state.
    small_n: usize,
}

fn measure_rates(k_big: usize, threads: usize, summary: &mut Summary) -> anyhow::Result<RateTimes> {
    let mut scene = RiemannScene::paper(MID_K);
    scene.t_end = DEVELOPED_T;
    let developed = scene
        .run(Method::paper(Scheme::Gspm), &[], SearchMethod::Sorted)
        .final_state
        .ok_or_else(|| {
            anyhow::anyhow!(
                "the GSPM shock tube at N = {} failed before t = {DEVELOPED_T}",
                tube_particles(MID_K)
            )
        })?;
    let material = scene.material();
    let mut developed_state = developed;
    material.update(DEVELOPED_T, &mut developed_state);
    let big = RiemannScene::paper(k_big);
    let mut big_state = big.particles();
    material.update(0.0, &mut big_state);
    let clock = clock_hz().unwrap_or(f64::NAN);
    let peak = Peak::measure();
    let mut rows = Vec::new();
    let mut measured = Vec::new();
    let mut gains = Vec::new();
    let (one_pool, all_pool) = (pool(1), pool(threads));
    for scheme in Scheme::all() {
        let options = Method::paper(scheme);
        let mut developed = RateBench::new(&developed_state, &material, scene.dt, options);
        let one = developed.throughput(&one_pool);
        let all = developed.throughput(&all_pool);
        drop(developed);
        let big_run =
            RateBench::new(&big_state, &material, big.dt, options).paired(&one_pool, &all_pool);
        let (big_one, big_all) = (big_run.one, big_run.all);
        let limit = compute_limit(scheme, &peak);
        let PairCost {
            flops,
            divisions: divs,
        } = scheme.pair_cost();
        rows.push(vec![
            scheme.name().to_string(),
            format!("{one:.2e}"),
            format!("{all:.2e}"),
            format!("{big_one:.2e}"),
            format!("{big_all:.2e}"),
            format!("{flops:.0} + {divs:.0} div"),
            format!("{limit:.2e}"),
            format!("{:.0} %", 100.0 * one / limit),
        ]);
        summary.insert(
            format!("pairs_per_second_one_thread_{}", scheme.name()),
            serde_json::json!(one),
        );
        measured.push((scheme.name(), [one, all, big_one, big_all], limit));
        gains.push((scheme.name(), big_run.gain));
    }
    Ok(RateTimes {
        rows,
        clock,
        peak,
        measured,
        gains,
        small_n: scene.particle_count(),
    })
}

/// The whole SPH shock tube with both searches.
struct TubeTimes {
    t_end: f64,
    sorted: RunRecord,
    all_pairs: RunRecord,
    speedup: f64,
}

fn measure_tube(quick: bool, summary: &mut Summary) -> TubeTimes {
    let mut tube = RiemannScene::paper(MID_K);
    if quick {
        tube.t_end = 0.02;
    }
    let tube_run = |search| tube.run(Method::paper(Scheme::Sph), &[], search);
    let sorted = tube_run(SearchMethod::Sorted);
    let all_pairs = tube_run(SearchMethod::AllPairs);
    let speedup = all_pairs.wall_seconds / sorted.wall_seconds;
    summary.insert(
        "all_pairs_over_sorted_6400".into(),
        serde_json::json!(speedup),
    );
    TubeTimes {
        t_end: tube.t_end,
        sorted,
        all_pairs,
        speedup,
    }
}

/// The paper's TNT slab per scheme: the median wall time of the time loop.
fn measure_slab(
    quick: bool,
    summary: &mut Summary,
) -> (Vec<Vec<String>>, Vec<(&'static str, f64)>) {
    let slab = crate::problems::tnt_slab::TntSlab::default();
    let burn = Problem::material(&slab);
    let (mut slab_rows, mut per_step) = (Vec::new(), Vec::new());
    for scheme in [Scheme::Sph, Scheme::Gspm] {
        let mut walls = Vec::new();
        let (mut steps, mut pairs) = (0, 0);
        for _ in 0..if quick { 1 } else { REPEATS } {
            let method = slab.method(Method::paper(scheme));
            let mut sim = slab.simulation(&burn, method, SearchMethod::Sorted);
            let start = Instant::now();
            let _ = sim.run_until(slab.t_end);
            walls.push(start.elapsed().as_secs_f64());
            (steps, pairs) = (sim.steps(), sim.pair_interactions());
        }
        let wall = median(walls);
        slab_rows.push(vec![
            scheme.name().to_string(),
            format!("{}", slab.particles),
            format!("{steps}"),
            format!("{pairs}"),
            fmt_seconds(wall),
            fmt_seconds(wall / steps.max(1) as f64),
            format!("{:.2e}", pairs as f64 / wall),
        ]);
        summary.insert(
            format!("seconds tnt-slab {}", scheme.name()),
            serde_json::json!(wall),
        );
        per_step.push((scheme.name(), wall / steps.max(1) as f64));
    }
    (slab_rows, per_step)
}

/// The wall time of `gspm verify` (full and quick, or only quick).
fn measure_verify(quick: bool, summary: &mut Summary) -> anyhow::Result<Vec<Vec<String>>> {
    let mut verify_rows = Vec::new();
    let modes: &[bool] = if quick { &[true] } else { &[false, true] };
    for &q in modes {
        // removed when dropped, on success and on error alike
        let out = tempfile::Builder::new()
            .prefix("gspm-performance-verify-")
            .tempdir()?;
        let start = Instant::now();
        let cpu_start = cpu_time::process_cpu_seconds();
        let catalog = verify::load_catalog(&verify::catalog::default_dir())?;
        let outcome = verify::run(q, out.path(), &catalog)?;
        let seconds = start.elapsed().as_secs_f64();
        // every run of the catalog is in this process: its CPU time is the difference
        let cpu = cpu_start
            .zip(cpu_time::process_cpu_seconds())
            .map(|(before, after)| after - before);
        drop(out);
        let name = if q {
            "gspm verify --quick"
        } else {
            "gspm verify"
        };
        // the default catalog's target is on its CPU time, the quick one's on its wall time
        let target = if q {
            format!("{:.0} s wall", targets::VERIFY_QUICK_WALL)
        } else {
            format!("{:.0} s CPU", targets::VERIFY_CPU)
        };
        verify_rows.push(vec![
            format!("`{name}`"),
            format!("{seconds:.1} s"),
            cpu.map_or("not measured".into(), |c| format!("{c:.1} s")),
            target,
            if outcome.all_passed {
                "all gates pass"
            } else {
                "a gate fails"
            }
            .to_string(),
        ]);
        summary.insert(format!("seconds {name}"), serde_json::json!(seconds));
        if let Some(c) = cpu {
            summary.insert(format!("cpu seconds {name}"), serde_json::json!(c));
        }
    }
    Ok(verify_rows)
}

fn steps_section(r: &mut Report, steps: &StepTimes) {
    r.push(&format!(
        "## Time per step against N\n\nThe paper's shock tube (`RiemannScene::paper(k)`, \
        N = {} k, h and dt divided by k), each scheme's paper form, from the initial state \
        (two warm-up steps, then the median of {REPEATS} timings of the steps shown): search, \
        rates and leapfrog. Early steps have little flow, so the viscosity's per-pair pass \
        (skipped where no pair approaches) costs less than in a developed flow; the whole-run \
        figures below include the developed flow.\n\n",
        tube_particles(1)
    ));
    r.table(
        &[
            "run",
            "N",
            "pairs / step",
            "steps timed",
            "time / step",
            "pairs / s",
        ],
        &steps.rows,
    );
    let [linear, quadratic] = REFERENCE_SLOPES;
    r.push(&format!(
        "\nLeast-squares slopes of log(time per step) against log(N), N >= {SLOPE_MIN_N} \
        (O(N) work has slope {linear}, the all-pairs test {quadratic}):\n\n",
    ));
    r.table(&["run", "N", "slope"], &steps.slope_rows);
    let chart = Chart {
        title: "Shock tube: wall time per step against N".into(),
        x_label: "N (particles)".into(),
        y_label: "wall time per step (s)".into(),
        log_x: true,
        log_y: true,
        series: step_series(&steps.curves),
        ..Chart::default()
    };
    r.chart_with(
        &chart,
        "performance-steps.svg",
        "\n![time per step against N](performance-steps.svg)\n\n",
    );
}

/// The measured curves, with reference slopes 1 and 2 through the first point of the SPH
/// curves.
fn step_series(curves: &[(String, Vec<(f64, f64)>)]) -> Vec<Series> {
    let mut series: Vec<Series> = curves
        .iter()
        .map(|(label, pts)| Series {
            label: label.clone(),
            x: pts.iter().map(|p| p.0).collect(),
            y: pts.iter().map(|p| p.1).collect(),
            style: SeriesStyle::LineAndPoints,
        })
        .collect();
    // each reference line through the first point of its curve: O(N) SPH, all-pairs SPH
    for (slope, curve) in REFERENCE_SLOPES
        .into_iter()
        .zip([&curves[0].1, &curves[2].1])
    {
        let Some(&(x0, y0)) = curve.first() else {
            continue;
        };
        let xs: Vec<f64> = curve.iter().map(|p| p.0).collect();
        series.push(Series {
            label: format!("slope {slope}"),
            y: xs.iter().map(|x| y0 * (x / x0).powi(slope)).collect(),
            x: xs,
            style: SeriesStyle::Dashed,
        });
    }
    series
}

fn rates_section(r: &mut Report, rates: &RateTimes, threads: usize, k_big: usize) {
    let mid = tube_particles(MID_K);
    r.push(&format!(
        "## Throughput of one rate evaluation\n\nPair interactions per second of \
        `methods::evaluate` (kernel, density, momentum, energy; SPH with its viscosity), \
        without the search: at N = {mid} on the developed flow (GSPM to t = {DEVELOPED_T}) and \
        at the largest N on the initial state; one thread and the whole pool.\n\n",
    ));
    r.push(&format!(
        "Compute limit per core: flops and divisions per pair counted in the source \
         (each scheme's `PAIR_COST` in `src/methods/`: each pair's kernel, Riemann \
         solve and viscosity once, each of its two sums once per side), against this core's \
         peak, measured in this run on the rates' own SIMD path ({}) without FMA, as the \
         results must not change: {:.1e} flops per second of independent {}-lane adds and \
         multiplies and {:.1e} divisions per second (`src/performance/peak.rs`, the fastest of \
         its timings; {:.1} flops and {:.2} divisions per cycle at the nominal clock of \
         {:.2} GHz in `/proc/cpuinfo`, which a VM may not run at). The band also visits slots \
         that are not pairs (a block uses its widest particle's reach), which the limit does \
         not count.\n\n",
        if wide_simd_enabled() {
            "AVX2"
        } else {
            "portable"
        },
        rates.peak.flops_per_second,
        rates.peak.lanes,
        rates.peak.divisions_per_second,
        rates.peak.flops_per_second / rates.clock,
        rates.peak.divisions_per_second / rates.clock,
        rates.clock / 1e9
    ));
    r.table(
        &[
            "scheme",
            &format!("N = {mid}, one thread"),
            &format!("N = {mid}, {threads} threads"),
            &format!("N = {}, one thread", 400 * k_big),
            &format!("N = {}, {threads} threads", 400 * k_big),
            "flops / pair",
            "limit / core",
            "one thread / limit",
        ],
        &rates.rows,
    );
}

fn tube_section(r: &mut Report, tube: &TubeTimes) {
    let (sorted, all_pairs) = (&tube.sorted, &tube.all_pairs);
    r.push(&format!(
        "\n## All-pairs against the O(N) search\n\nThe whole SPH shock tube at N = {} \
         ({} steps to t = {}), `Problem::run`, wall seconds of the time loop:\n\n",
        tube_particles(MID_K),
        sorted.steps,
        tube.t_end
    ));
    r.table(
        &["search", "steps", "pair interactions", "wall", "speed-up"],
        &[
            vec![
                "all-pairs (the paper's)".into(),
                format!("{}", all_pairs.steps),
                format!("{}", all_pairs.pair_interactions),
                fmt_seconds(all_pairs.wall_seconds),
                "reference".into(),
            ],
            vec![
                "O(N) sorted band".into(),
                format!("{}", sorted.steps),
                format!("{}", sorted.pair_interactions),
                fmt_seconds(sorted.wall_seconds),
                format!("{:.0}", tube.speedup),
            ],
        ],
    );
}

fn slab_section(r: &mut Report, slab_rows: &[Vec<String>]) {
    let slab = crate::problems::tnt_slab::TntSlab::default();
    r.push(&format!(
        "\n## The TNT slab\n\nThe paper's slab (`TntSlab::default()`: N = {}, dt = {} ns \
         to {} us, programmed burn with the JWL products, h evolved by eq. 28), the time loop \
         of `Simulation::run_until`, median of {REPEATS}: small N, so the per-particle work of \
         each step (the burn's JWL pressure and sound speed with their exponentials, twice a \
         step, and the health check) weighs as much as the pairs.\n\n",
        slab.particles,
        // whole nanoseconds, then microseconds to three places: no representation digits
        crate::run::number::shortest((slab.dt * 1e9).round()),
        crate::run::number::shortest((slab.t_end * 1e9).round() / 1e3),
    ));
    r.table(
        &[
            "scheme",
            "N",
            "steps",
            "pair interactions",
            "wall",
            "per step",
            "pairs / s",
        ],
        slab_rows,
    );
}

fn memory_section(r: &mut Report, memory_rows: &[Vec<String>], k_big: usize) {
    r.push(&format!(
        "\n## Peak memory\n\n`VmHWM` of this process after two steps of the shock tube at \
         N = {} (measured first, so it is these runs' high-water mark):\n\n",
        400 * k_big
    ));
    r.table(
        &["scheme", "N", "pairs / step", "time / step", "VmHWM"],
        memory_rows,
    );
}

/// How the hot path is built.
fn notes() -> String {
    format!(
        "
## How the hot path is built (see `src/methods/pairs.rs`, `src/neighbors.rs`)

- The pairs are a *band* (`Neighbours`): particles ranked by position, every pair joins ranks
  `r` and `r + d`, `d` up to a width known per block of {BLOCK} ranks; the per-pair values of
  diagonal `d` live in a row of N slots of their own, at rank `r`. The O(N) search finds the
  widths and the pair count diagonal by diagonal.
- `W`, `dW/dx`, the support rule, the acoustic Riemann state and the viscosity's `Pi` are
  computed once per pair (branch-free, SIMD lanes along a diagonal). Each particle then sums
  its neighbours' terms in ascending rank, the ranks of a block side by side in SIMD lanes,
  and no particle's sum depends on another's: threads take blocks, with the same bits at any
  thread count. The loops are compiled twice, portable and AVX2 (chosen at run time, same
  bits).
- The paper's SPH with one smoothing length skips the per-pair arrays: a sweep evaluates each
  pair once and adds its terms to both particles in the gathers' order, the same bits
  (`src/methods/pair_once.rs`).
- A sum no rate reads is not formed (SPH's velocity divergence without continuity density, a
  switch or eq. 28; GSPM's interface work outside its interface-energy form), SPH's viscosity
  joins its stress term in the same sum, and the kernel takes no division where `h` is shared.
- No allocation inside the time loop (a counting-allocator test); structure of arrays
  throughout.

",
        BLOCK = crate::neighbors::BLOCK
    )
}

/// The bullets of "What limits it" that read the measured throughputs: the fraction of the
/// compute limit one thread reaches and the gain of the whole pool, at both sizes measured.
fn limits_text(rates: &RateTimes, threads: usize, k_big: usize) -> String {
    let list = |f: &dyn Fn(&[f64; 4], f64) -> f64, unit: &str| {
        rates
            .measured
            .iter()
            .map(|(name, m, limit)| format!("{name} {:.2}{unit}", f(m, *limit)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let (small, big) = (rates.small_n, 400 * k_big);
    format!(
        "
## What limits it

- The arithmetic itself: one thread reaches, as a fraction of the compute limit above, {} at
  N = {small} and {} at N = {big}, without FMA (results must stay bit-identical, and a fused
  multiply-add rounds once where the reference rounds twice) and with the divisions left in
  each pair's `PAIR_COST`, whose denominators are the pair's own (no reciprocal to share). The
  limits themselves are {} pairs per second per core.
- Threads: the whole pool ({threads} threads) over one thread gives {} at N = {small} and {} at
  N = {big}, the median of paired timings and their range (below N = {} loops stay serial:
  waking a thread costs more than the work).
",
        list(&|m, l| m[0] / l, ""),
        list(&|m, l| m[2] / l, ""),
        rates
            .measured
            .iter()
            .map(|(name, _, limit)| format!("{name} {limit:.2e}"))
            .collect::<Vec<_>>()
            .join(", "),
        list(&|m, _| m[1] / m[0], "x"),
        rates
            .gains
            .iter()
            .map(|(name, gain)| match gain {
                Some(g) => format!("{name} {:.2}x ({:.2} to {:.2})", g.median, g.low, g.high),
                None => format!("{name} not measured"),
            })
            .collect::<Vec<_>>()
            .join(", "),
        crate::parallel::PARALLEL_MIN_ITEMS,
    )
}

/// The remaining bullets of "What limits it": the band's empty slots, memory traffic, and
/// what the all-pairs comparison of the tube asks of the O(N) step (from the tube's runs and
/// SPH's compute limit).
fn limits_notes(tube: &TubeTimes, rates: &RateTimes) -> String {
    let n = tube.sorted.final_state.as_ref().map_or(0, |s| s.len()) as f64;
    let tested = tube.all_pairs.steps as f64 * n * (n - 1.0) / 2.0;
    let per_tested = tube.all_pairs.wall_seconds / tested;
    let speed_up = 100.0;
    let needed = tube.all_pairs.wall_seconds / speed_up / tube.sorted.pair_interactions as f64;
    let sph_limit = rates
        .measured
        .iter()
        .find(|(name, _, _)| *name == Scheme::Sph.name())
        .map_or(f64::NAN, |(_, _, limit)| 1.0 / limit);
    let side = if needed < sph_limit {
        "below"
    } else {
        "not below"
    };
    format!(
        "- Slots that are not pairs: a block of {block} ranks computes every diagonal up to its
  widest particle's reach.
- Memory traffic at large N: every per-pair array is written once and read by two sums, so
  beyond the caches a step costs more per pair (the slopes of the time per step above).
- The whole all-pairs run costs {:.2} ns per pair tested (each step tests every pair of the
  N particles); a {speed_up:.0}-fold speed-up over it at N = {n} would need the whole O(N) step
  (search, rates, leapfrog) at {:.2} ns per pair interaction, {side} SPH's own compute limit of
  {:.2} ns per pair per core.

The measurements before the band, and the commands that took them, are in
`docs/performance-history.md`.
",
        per_tested * 1e9,
        needed * 1e9,
        sph_limit * 1e9,
        block = crate::neighbors::BLOCK,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slope_of_a_power_law() {
        let pts: Vec<(f64, f64)> = [1e3, 1e4, 1e5].iter().map(|&n| (n, 3e-9 * n * n)).collect();
        assert!((log_log_slope(&pts) - 2.0).abs() < 1e-12);
    }

    #[test]
    fn compute_limit_is_the_slower_unit() {
        let peak = Peak {
            flops_per_second: 20.8e9,
            divisions_per_second: 1.3e9,
            lanes: 4,
        };
        // SPH: 85 flops at 20.8e9/s = 4.09 ns > 1 division at 1.3e9/s = 0.77 ns
        let l = compute_limit(Scheme::Sph, &peak);
        assert!((l - 20.8e9 / 85.0).abs() < 1.0);
        // GSPH: 220 flops = 10.6 ns < 16 divisions = 12.3 ns
        let l = compute_limit(Scheme::Gsph, &peak);
        assert!((l - 1.3e9 / 16.0).abs() < 1.0);
        assert!(peak_memory_bytes().is_some_and(|b| b > 0));
    }
}
