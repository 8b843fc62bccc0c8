//! The work-precision study: what each scheme costs for a given accuracy.
//!
//! Per scene, every scheme variant runs over its resolutions; each run gives one point
//! (cost, L1(rho)) with the cost either in **pair interactions** (the pairs visited by all rate
//! evaluations: deterministic, machine-independent) or in **wall seconds** of the time loop
//! (machine- and load-dependent). Both come from the same run, so the lines compare fairly.
//! Runs are made one after another (never two of this study at once), and a run shorter than
//! `min_timing_seconds` is repeated (identically: the results are deterministic) up to
//! `max_repeats` times, keeping the smallest wall time, the usual estimate least disturbed by
//! other work on the machine.
//!
//! For an accuracy level `L`, a variant's cost is interpolated linearly in log-log between the
//! two successive resolutions whose errors bracket `L` (the first crossing from the coarse end);
//! a level already met at the coarsest resolution costs *at most* that run; a level never met is
//! *not reached* (no extrapolation).

use super::{StudyError, StudyResult};
use crate::integrator::TimeStep;
use crate::integrator::run::RunSpec;
use crate::material::Material;
use crate::measure::order::observed_order;
use crate::measure::stability::short;
use crate::methods::Method;
use crate::methods::MethodName;
use crate::neighbors::SearchMethod;
use crate::particles::Particles;
use crate::problems::Problem as _;
use crate::problems::riemann_tube::RiemannScene;
use crate::problems::tnt_slab::TntSlab;
use crate::problems::tnt_slab::reference::DetonationReference;
use crate::report::plot::{Chart, Series, SeriesStyle};
use crate::report::{Report, round6};
use crate::run::SceneName;
use serde::Deserialize;

/// The study of kind `work-precision`.
pub struct WorkPrecision;

impl super::Study for WorkPrecision {
    const KIND: &'static str = "work-precision";
    type Params = Params;

    fn validate(p: &Params) -> Result<(), StudyError> {
        super::need_two("refinement", p.refinement.len())?;
        check_params(p)?;
        p.step_divisors.validate()?;
        check_scene_accuracies(&p.scenes)?;
        for &scene in &p.scenes {
            scene_case(scene, 1)?;
            refused_variants(p, scene)?;
        }
        for name in &p.peers {
            crate::assess::peer::lookup(name)
                .map_err(|e| StudyError::parameter(format!("peers: {e}")))?;
        }
        Ok(())
    }

    fn run(p: &Params, _name: &str, _runs: &super::StudyRuns) -> Result<StudyResult, StudyError> {
        run(p)
    }
}

/// Parameters of the study.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    /// Scenes: `shock-tube`.
    pub scenes: Vec<SceneName>,
    /// Scheme variants (names as `gspm run` writes them).
    pub variants: Vec<MethodName>,
    /// Refinement factors `k` (shock tube: `N = 400 k`, `h` and `dt` scaled by `1/k`).
    pub refinement: Vec<usize>,
    /// Accuracy levels of L1(rho) for the cheapest-scheme table (descending).
    pub levels: Vec<f64>,
    /// Repeat a run until its repetitions add up to this many seconds ...
    pub min_timing_seconds: f64,
    /// ... but at most this many times.
    pub max_repeats: usize,
    /// Peer codes (`data/peers/`) whose L1(rho) joins the pair-interaction chart (error only).
    pub peers: Vec<String>,
    /// Variants that run at the scene's step divided by a factor (the same at every `k`).
    pub step_divisors: super::step_divisors::StepDivisors,
}

impl Default for Params {
    fn default() -> Self {
        Self {
            scenes: vec![SceneName::ShockTube],
            variants: crate::methods::registry::names(&["sph", "gspm"]),
            refinement: vec![1, 2, 4],
            levels: vec![1e-2, 5e-3],
            min_timing_seconds: 0.1,
            max_repeats: 3,
            peers: Vec::new(),
            step_divisors: Default::default(),
        }
    }
}

/// One run: its resolution, error and costs.
#[derive(Debug, Clone, PartialEq)]
pub struct WorkPoint {
    /// Refinement factor.
    pub k: usize,
    /// Particles.
    pub particles: usize,
    /// Steps.
    pub steps: usize,
    /// The scene's error ([`accuracy`]; `None` if the run broke down).
    pub error: Option<f64>,
    /// Pair interactions.
    pub pairs: u64,
    /// Smallest wall time over the repetitions.
    pub wall: f64,
    /// Repetitions made.
    pub repeats: usize,
    /// The breakdown, if the run failed.
    pub failure: Option<String>,
}

/// The cost of reaching an accuracy level.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LevelCost {
    /// Interpolated between two resolutions.
    Interpolated(f64),
    /// Already met by the coarsest resolution: at most this.
    AtMost(f64),
    /// Not met by any resolution.
    NotReached,
}

impl LevelCost {
    /// The cost as a number (`None` when not reached).
    pub fn value(self) -> Option<f64> {
        match self {
            LevelCost::Interpolated(c) | LevelCost::AtMost(c) => Some(c),
            LevelCost::NotReached => None,
        }
    }

    fn text(self, fmt: impl Fn(f64) -> String) -> String {
        match self {
            LevelCost::Interpolated(c) => fmt(c),
            LevelCost::AtMost(c) => format!("≤ {}", fmt(c)),
            LevelCost::NotReached => "not reached".into(),
        }
    }
}

/// The cost at which the error first falls to `level`, from points `(cost, error)` in order of
/// increasing resolution (see the module documentation). Points with a non-finite or
/// non-positive cost or error are skipped.
pub fn cost_at_level(points: &[(f64, f64)], level: f64) -> LevelCost {
    let pts: Vec<(f64, f64)> = points
        .iter()
        .copied()
        .filter(|(c, e)| c.is_finite() && *c > 0.0 && e.is_finite() && *e > 0.0)
        .collect();
    let Some(i) = pts.iter().position(|&(_, e)| e <= level) else {
        return LevelCost::NotReached;
    };
    if i == 0 {
        return LevelCost::AtMost(pts[0].0);
    }
    let ((c0, e0), (c1, e1)) = (pts[i - 1], pts[i]);
    let t = (level.ln() - e0.ln()) / (e1.ln() - e0.ln());
    LevelCost::Interpolated((c0.ln() + t * (c1.ln() - c0.ln())).exp())
}

/// A scene of the study at refinement `k`, with its measurement.
enum SceneCase {
    Riemann(RiemannScene),
    Tnt(Box<(TntSlab, DetonationReference)>),
}

/// The coarsest TNT slab of the study: refinement `k` runs `N = TNT_BASE_PARTICLES k`.
pub const TNT_BASE_PARTICLES: usize = 250;

/// The error by which a scene's runs are judged.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Accuracy {
    /// The error's symbol in tables and titles.
    pub symbol: &'static str,
    /// Its metric and golden key.
    pub key: &'static str,
    /// Its chart axis: where it is measured and its unit.
    pub axis: &'static str,
}

/// Shock tube and Toro's tests: L1(rho) in the scene's window.
const L1_RHO: Accuracy = Accuracy {
    symbol: "L1(rho)",
    key: "l1_rho",
    axis: "L1(rho) in the window (kg/m^3)",
};

/// The TNT slab: L1(p) behind the fronts at t_end, over the C-J pressure (the TNT study's
/// measure, `src/problems/tnt_slab/measure.rs`).
const L1_P_OVER_CJ: Accuracy = Accuracy {
    symbol: "L1(p)/p_cj",
    key: "l1_p_over_cj",
    axis: "L1(p) behind the front at t_end, over p_cj (dimensionless)",
};

/// The accuracy measure of scene `name`.
pub fn accuracy(name: SceneName) -> Accuracy {
    match name {
        SceneName::TntSlab => L1_P_OVER_CJ,
        _ => L1_RHO,
    }
}

/// The scene `name` at refinement `k` (the shock tube, `N = 400 k`, and the TNT slab,
/// `N = 250 k`; another scene is one more arm that builds it and its error against its exact
/// reference).
fn scene_case(name: SceneName, k: usize) -> Result<SceneCase, StudyError> {
    match name {
        SceneName::ShockTube => Ok(SceneCase::Riemann(RiemannScene::paper(k))),
        SceneName::TntSlab => {
            let scene = TntSlab::with_particles(TNT_BASE_PARTICLES * k);
            let reference = scene
                .validate()
                .map_err(|e| StudyError::parameter(format!("tnt-slab at k = {k}: {e}")))?;
            Ok(SceneCase::Tnt(Box::new((scene, reference))))
        }
        other => Err(StudyError::parameter(format!(
            "scene '{}' is not in this study (known: shock-tube, tnt-slab)",
            other.name()
        ))),
    }
}

impl SceneCase {
    /// The run of `options` at the scene's step over `divisor`, without snapshots or energy
    /// budgets (they would add to the timed work).
    fn spec(&self, options: Method, divisor: f64) -> RunSpec {
        use crate::problems::Problem as _;
        let (initial, options, dt, t_end, bounds) = match self {
            SceneCase::Riemann(s) => (s.particles(), options, s.dt, s.t_end, s.bounds()),
            SceneCase::Tnt(c) => (
                TntSlab::particles(&c.0),
                c.0.method(options),
                c.0.dt,
                c.0.t_end,
                c.0.bounds(),
            ),
        };
        RunSpec {
            initial,
            options,
            time_step: TimeStep::Fixed(dt / divisor),
            t_end,
            snapshots: vec![],
            search: SearchMethod::Sorted,
            record_budgets: false,
            bounds,
        }
    }

    fn material(&self) -> Box<dyn Material> {
        match self {
            SceneCase::Riemann(s) => Box::new(s.material()),
            SceneCase::Tnt(c) => Box::new(TntSlab::material(&c.0)),
        }
    }

    fn particle_count(&self) -> usize {
        match self {
            SceneCase::Riemann(s) => s.particle_count(),
            SceneCase::Tnt(c) => c.0.particles,
        }
    }

    /// The scene's error of the final `state` (see [`accuracy`]); `None` if not finite.
    fn error(&self, state: &Particles) -> Option<f64> {
        let value = match self {
            SceneCase::Riemann(scene) => {
                let sol = scene.exact().ok()?;
                scene
                    .measure_final(state, &sol)
                    .errors
                    .get("rho")
                    .map(|e| e.l1)
            }
            SceneCase::Tnt(c) => {
                let (scene, reference) = (&c.0, &c.1);
                crate::problems::tnt_slab::measure::measure(scene, reference, state, scene.t_end)
                    .errors
                    .get("p")
                    .map(|e| e.l1 / reference.cj().p)
            }
        };
        value.filter(|v| v.is_finite())
    }
}

fn run_point(
    case: &SceneCase,
    options: Method,
    k: usize,
    p: &Params,
) -> Result<WorkPoint, StudyError> {
    let spec = case.spec(options, p.step_divisors.of(&options));
    let material = case.material();
    let record = crate::integrator::run::run(&spec, material.as_ref());
    let mut wall = record.wall_seconds;
    let mut spent = wall;
    let mut repeats = 1;
    while spent < p.min_timing_seconds && repeats < p.max_repeats {
        let again = crate::integrator::run::run(&spec, material.as_ref());
        if again.pair_interactions != record.pair_interactions || again.steps != record.steps {
            return Err(StudyError::NotRepeatable(
                "a repeated run differed: runs must be deterministic",
            ));
        }
        wall = wall.min(again.wall_seconds);
        spent += again.wall_seconds;
        repeats += 1;
    }
    Ok(WorkPoint {
        k,
        particles: case.particle_count(),
        steps: record.steps,
        error: record.final_state.as_ref().and_then(|s| case.error(s)),
        pairs: record.pair_interactions,
        wall,
        repeats,
        failure: record.failure.map(|f| {
            crate::measure::stability::Breakdown {
                cause: f.cause.name(),
                time: Some(f.time),
            }
            .describe()
        }),
    })
}

/// A listed variant the scene refuses is a parameter error (it would break at run time).
fn refused_variants(p: &Params, scene: SceneName) -> Result<(), StudyError> {
    match p
        .variants
        .iter()
        .find_map(|v| crate::problems::refuses(scene, &v.method()).map(|why| (v, why)))
    {
        Some((v, why)) => Err(StudyError::parameter(format!(
            "variant '{v}' cannot run on {}: {why}",
            scene.name()
        ))),
        None => Ok(()),
    }
}

/// What the study's scenes are and how each is refined and measured.
fn scenes_text(scenes: &[SceneName]) -> String {
    let parts: Vec<String> = scenes
        .iter()
        .map(|s| match s {
            SceneName::TntSlab => {
                use crate::problems::tnt_slab::{PAPER_DT, PAPER_PARTICLES};
                let base = TntSlab::with_particles(TNT_BASE_PARTICLES);
                format!(
                    "the TNT slab (N = {TNT_BASE_PARTICLES} k, h0 = {} dx, dt = {PAPER_DT:e} \
                     ({PAPER_PARTICLES}/N) s, the TNT study's base setting; error: {})",
                    round6(base.h0 / base.dx()),
                    L1_P_OVER_CJ.axis
                )
            }
            _ => format!(
                "the paper's shock tube (N = {} k, h and dt scaled by 1/k)",
                crate::problems::riemann_tube::PAPER_PARTICLES
            ),
        })
        .collect();
    format!(
        "Scenes: {}. Another scene is one more arm of `scene_case` in \
         `src/verify/studies/work_precision.rs`.\n\n",
        parts.join("; ")
    )
}

/// The scenes of one study must share their error measure, since `levels` is one list.
fn check_scene_accuracies(scenes: &[SceneName]) -> Result<(), StudyError> {
    let Some(first) = scenes.first() else {
        return Ok(());
    };
    match scenes.iter().find(|s| accuracy(**s) != accuracy(*first)) {
        Some(other) => Err(StudyError::parameter(format!(
            "scenes '{}' ({}) and '{}' ({}) are judged by different errors, so one list of \
             levels cannot serve both: make them two studies",
            first.name(),
            accuracy(*first).symbol,
            other.name(),
            accuracy(*other).symbol
        ))),
        None => Ok(()),
    }
}

/// Each peer's line for the pair-interaction chart: its L1(rho) (assessed from its output,
/// `src/assess/`) at every refinement it has, placed at the pair interactions of its harness
/// twin's run at that `N`, since the peer's own cost is not measured here.
fn peer_lines(p: &Params, scene: SceneName) -> Result<Vec<Series>, StudyError> {
    let mut out = Vec::new();
    for name in &p.peers {
        let peer = crate::assess::peer::lookup(name).map_err(StudyError::parameter)?;
        let twin: Method = peer
            .twin
            .parse()
            .map_err(|e| StudyError::parameter(format!("{e}")))?;
        let (mut x, mut y) = (Vec::new(), Vec::new());
        let ks = p
            .refinement
            .iter()
            .filter(|&&k| peer.particles.contains(&(400 * k)));
        for &k in ks.filter(|_| peer.scene == scene) {
            let book = crate::assess::assess(&peer.request(400 * k))
                .map_err(|e| StudyError::parameter(e.to_string()))?;
            let once = Params {
                min_timing_seconds: 0.0,
                ..p.clone()
            };
            x.push(run_point(&scene_case(scene, k)?, twin, k, &once)?.pairs as f64);
            y.push(book.summary.errors["rho"].l1);
        }
        if !x.is_empty() {
            out.push(Series {
                label: format!("{name} (error only, at {}'s pairs)", peer.twin),
                x,
                y,
                style: SeriesStyle::Dashed,
            });
        }
    }
    Ok(out)
}

/// A level as a metric key: `1e-2`, `5e-3`, `2.5e-3`.
pub fn level_key(level: f64) -> String {
    let exp = level.log10().floor() as i32;
    let mant = level / 10f64.powi(exp);
    let mant = (mant * 1000.0).round() / 1000.0;
    if (mant - mant.round()).abs() < 1e-9 {
        format!("{}e{exp}", mant.round() as i64)
    } else {
        format!("{mant}e{exp}")
    }
}

fn check_params(p: &Params) -> Result<(), StudyError> {
    if p.scenes.is_empty() || p.variants.is_empty() {
        return Err(StudyError::parameter(
            "scenes and variants must not be empty",
        ));
    }
    if p.refinement.is_empty()
        || p.refinement.contains(&0)
        || p.refinement.windows(2).any(|w| w[1] <= w[0])
    {
        return Err(StudyError::parameter(
            "refinement must be ascending positive integers",
        ));
    }
    if p.levels.is_empty()
        || p.levels.iter().any(|l| !(l.is_finite() && *l > 0.0))
        || p.levels.windows(2).any(|w| w[1] >= w[0])
    {
        return Err(StudyError::parameter(
            "levels must be descending positive numbers",
        ));
    }
    if !(p.min_timing_seconds.is_finite() && p.min_timing_seconds >= 0.0) || p.max_repeats == 0 {
        return Err(StudyError::parameter(
            "min_timing_seconds must be finite and non-negative, and max_repeats positive",
        ));
    }
    Ok(())
}

fn pairs_text(c: f64) -> String {
    format!("{:.3e}", c)
}

fn seconds_text(c: f64) -> String {
    format!("{} s", short(c))
}

/// Run the study.
pub fn run(p: &Params) -> Result<StudyResult, StudyError> {
    let variants: Vec<(String, Method)> = p
        .variants
        .iter()
        .map(|v| (v.to_string(), v.method()))
        .collect();
    let mut r = Report::starting_with(
        "What each scheme costs for a given accuracy. Every variant runs over the resolutions; \
         each run gives its scene's error (below) and two costs from **the same run**: the pair \
         interactions (pairs visited by all rate evaluations; deterministic, the machine-independent \
         measure of work) and the wall seconds of the time loop (this machine, its load at the \
         time: not in golden snapshots or gates). Runs are made one after another; a run shorter \
         than ",
    );
    r.push(&format!(
        "{} s is repeated identically up to {} times and the smallest wall time kept. \
         For an accuracy level, a variant's cost is interpolated linearly in log-log between the two \
         resolutions whose errors first bracket it; `≤` means the coarsest run already meets it, \
         `not reached` that no run does (no extrapolation).\n\n",
        short(p.min_timing_seconds),
        p.max_repeats
    ));
    r.push(&scenes_text(&p.scenes));
    for &scene in &p.scenes {
        let names: Vec<String> = variants.iter().map(|v| v.0.clone()).collect();
        r.push(
            &super::coverage::Coverage::of(&names, |m| crate::problems::refuses(scene, m))
                .markdown(
                    &format!(
                        "the {} runs (the cheapest-scheme tables rank these only)",
                        scene.name()
                    ),
                    "verification/work-precision.toml",
                    "variants",
                ),
        );
        let lines = run_lines(p, &variants, scene)?;
        let peers = peer_lines(p, scene)?;
        scene_section(&mut r, p, scene, &lines, &peers);
    }
    Ok(r.finish())
}

/// Per variant, its points over the resolutions.
type Lines = Vec<(String, Vec<WorkPoint>)>;

/// Every variant over the resolutions of a scene.
fn run_lines(
    p: &Params,
    variants: &[(String, Method)],
    scene_name: SceneName,
) -> Result<Lines, StudyError> {
    let cases: Vec<(usize, SceneCase)> = p
        .refinement
        .iter()
        .map(|&k| scene_case(scene_name, k).map(|c| (k, c)))
        .collect::<Result<_, _>>()?;
    // one after another, so that the runs of this study never compete with each other, and
    // resolution by resolution across the variants, so that a change of the machine's load
    // during the study affects every line alike
    let mut lines: Lines = variants
        .iter()
        .map(|(v, _)| (v.clone(), Vec::new()))
        .collect();
    for (k, case) in &cases {
        for ((_, options), (_, pts)) in variants.iter().zip(lines.iter_mut()) {
            pts.push(run_point(case, *options, *k, p)?);
        }
    }
    Ok(lines)
}

/// A scene's section: its charts, the cheapest-scheme tables and every run.
fn scene_section(r: &mut Report, p: &Params, scene: SceneName, lines: &Lines, peers: &[Series]) {
    let (scene_name, acc) = (scene.name(), accuracy(scene));
    r.push(&format!("## {scene_name}\n\n"));
    let mut rows = Vec::new();
    let mut failed = 0usize;
    let mut gscene = serde_json::Map::new();
    for (v, pts) in lines {
        let gv = pts
            .iter()
            .map(|pt| {
                failed += usize::from(pt.error.is_none());
                rows.push(run_row(v, pt));
                run_point_metrics(r, scene_name, acc, v, pt)
            })
            .collect();
        let ns: Vec<f64> = pts.iter().map(|pt| pt.particles as f64).collect();
        let pairs: Vec<f64> = pts.iter().map(|pt| pt.pairs as f64).collect();
        if let Ok(fit) = observed_order(&ns, &pairs) {
            r.metric(format!("{scene_name}.{v}.pairs_slope"), fit.slope);
        }
        gscene.insert(v.clone(), serde_json::Value::Array(gv));
    }
    r.metric(format!("{scene_name}.failed_runs"), failed as f64);
    for (v, pts) in lines {
        if pts.iter().all(|pt| pt.error.is_none()) {
            r.push(&format!(
                "`{v}` broke down at every resolution ({}), so it has no line and reaches no level.\n\n",
                pts.first()
                    .and_then(|pt| pt.failure.clone())
                    .unwrap_or_else(|| "failed".into())
            ));
        }
    }
    cost_charts(r, scene_name, acc, lines, peers);
    let mut gcheap = serde_json::Map::new();
    cheapest_table(r, p, (scene_name, acc), lines, Cost::Pairs, &mut gcheap);
    cheapest_table(r, p, (scene_name, acc), lines, Cost::Wall, &mut gcheap);
    r.push("### Every run\n\n");
    r.table(
        &[
            "variant",
            "N",
            "steps",
            acc.symbol,
            "pair interactions",
            "wall s (min)",
            "ns per pair",
            "repeats",
        ],
        &rows,
    );
    r.push(&format!(
        "\nReproduce a run: `gspm run {scene_name} --variant V --particles N --out DIR` \
         (its summary.json has wall_seconds and pair_interactions).\n\n"
    ));
    r.golden(
        scene_name,
        serde_json::json!({"runs": gscene, "cheapest_by_pairs": gcheap}),
    );
}

/// A run's metrics; returns its golden value.
fn run_point_metrics(
    r: &mut Report,
    scene_name: &str,
    acc: Accuracy,
    v: &str,
    pt: &WorkPoint,
) -> serde_json::Value {
    let prefix = format!("{scene_name}.{v}.k{}", pt.k);
    r.metric(format!("{prefix}.pairs"), pt.pairs as f64);
    r.metric(format!("{prefix}.wall_seconds"), pt.wall);
    if let Some(l1) = pt.error {
        r.metric(format!("{prefix}.{}", acc.key), l1);
    }
    let mut point = serde_json::json!({
        "k": pt.k,
        "steps": pt.steps,
        "pairs": pt.pairs,
        "failure": pt.failure,
    });
    point[acc.key] = serde_json::json!(pt.error.map(round6));
    point
}

fn run_row(v: &str, pt: &WorkPoint) -> Vec<String> {
    vec![
        format!("`{v}`"),
        pt.particles.to_string(),
        pt.steps.to_string(),
        match (&pt.error, &pt.failure) {
            (Some(l1), _) => format!("{l1:.4e}"),
            (None, Some(f)) => format!("failed ({f})"),
            (None, None) => "failed".into(),
        },
        pt.pairs.to_string(),
        format!("{:.4}", pt.wall),
        if pt.pairs > 0 {
            format!("{:.1}", 1e9 * pt.wall / pt.pairs as f64)
        } else {
            "failed".into()
        },
        pt.repeats.to_string(),
    ]
}

/// The two costs of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Cost {
    Pairs,
    Wall,
}

impl Cost {
    fn of(self, pt: &WorkPoint) -> f64 {
        match self {
            Cost::Pairs => pt.pairs as f64,
            Cost::Wall => pt.wall,
        }
    }
}

/// The scene's error against each cost, one line per scheme.
fn cost_charts(r: &mut Report, scene_name: &str, acc: Accuracy, lines: &Lines, peers: &[Series]) {
    for (cost, file_suffix, x_label, title) in [
        (
            Cost::Pairs,
            "pairs",
            "pair interactions (count)",
            "pair interactions",
        ),
        (
            Cost::Wall,
            "wall",
            "wall time on this machine (s)",
            "wall time",
        ),
    ] {
        let mut series: Vec<Series> = lines
            .iter()
            .map(|(v, pts)| {
                let ok: Vec<&WorkPoint> = pts.iter().filter(|pt| pt.error.is_some()).collect();
                Series {
                    label: v.clone(),
                    x: ok.iter().map(|pt| cost.of(pt)).collect(),
                    y: ok.iter().filter_map(|pt| pt.error).collect(),
                    style: SeriesStyle::LineAndPoints,
                }
            })
            .collect();
        if cost == Cost::Pairs {
            series.extend(peers.iter().cloned());
        }
        let chart = Chart {
            title: format!(
                "{scene_name}: {} against {title}, one line per scheme",
                acc.symbol
            ),
            x_label: x_label.into(),
            y_label: acc.axis.into(),
            log_x: true,
            log_y: true,
            series,
            ..Chart::default()
        };
        let file = format!("work-precision-{scene_name}-{file_suffix}.svg");
        r.chart_with(
            &chart,
            &file,
            &format!(
                "![{scene_name}: {} against {title}]({file})\n\n",
                acc.symbol
            ),
        );
    }
}

/// The cheapest scheme per accuracy level by `cost`, with its metrics (and, by pairs, its
/// golden ranking in `gcheap`).
fn cheapest_table(
    r: &mut Report,
    p: &Params,
    (scene_name, acc): (&str, Accuracy),
    lines: &Lines,
    cost: Cost,
    gcheap: &mut serde_json::Map<String, serde_json::Value>,
) {
    r.push(&format!(
        "### Cheapest scheme for a given {}, by {}\n\n",
        acc.symbol,
        match cost {
            Cost::Pairs => "pair interactions",
            Cost::Wall => "wall time (this machine)",
        }
    ));
    let mut header: Vec<String> = vec![format!("{} level", acc.symbol)];
    header.extend(lines.iter().map(|(v, _)| format!("`{v}`")));
    header.push("cheapest".into());
    header.push("next cheapest costs".into());
    let trows: Vec<Vec<String>> = p
        .levels
        .iter()
        .map(|&level| level_row(r, scene_name, lines, cost, level, gcheap))
        .collect();
    r.table_owned(&header, &trows);
    r.push("\n");
}

/// One accuracy level: each variant's cost, the cheapest and the factor to the next.
fn level_row(
    r: &mut Report,
    scene_name: &str,
    lines: &Lines,
    cost: Cost,
    level: f64,
    gcheap: &mut serde_json::Map<String, serde_json::Value>,
) -> Vec<String> {
    let costs: Vec<(String, LevelCost)> = lines
        .iter()
        .map(|(v, pts)| {
            let xy: Vec<(f64, f64)> = pts
                .iter()
                .filter_map(|pt| pt.error.map(|e| (cost.of(pt), e)))
                .collect();
            (v.clone(), cost_at_level(&xy, level))
        })
        .collect();
    let key = level_key(level);
    let metric = match cost {
        Cost::Pairs => "pairs_at",
        Cost::Wall => "wall_at",
    };
    for (v, c) in &costs {
        if let Some(value) = c.value() {
            r.metric(format!("{scene_name}.{v}.{metric}.{key}"), value);
        }
    }
    if cost == Cost::Pairs
        && let Some(sph) = costs
            .iter()
            .find(|(v, _)| v == "sph")
            .and_then(|(_, c)| c.value())
    {
        for (v, c) in costs.iter().filter(|(v, _)| v != "sph") {
            if let Some(value) = c.value() {
                r.metric(
                    format!("{scene_name}.{v}_over_sph.pairs_at.{key}"),
                    value / sph,
                );
            }
        }
    }
    let mut ranked: Vec<(&String, f64)> = costs
        .iter()
        .filter_map(|(v, c)| c.value().map(|x| (v, x)))
        .collect();
    ranked.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(b.0)));
    let (cheapest, factor) = match ranked.as_slice() {
        [] => ("none reaches it".to_string(), String::new()),
        [(v, _)] => (format!("`{v}` (only one)"), String::new()),
        [(v, a), (w, b), ..] => (format!("`{v}`"), format!("{:.2}× (`{w}`)", b / a)),
    };
    if cost == Cost::Pairs {
        gcheap.insert(
            key.clone(),
            serde_json::json!({
                "ranking": ranked.iter().map(|(v, _)| v.to_string()).collect::<Vec<_>>(),
                "pairs": ranked.iter().map(|(_, c)| round6(*c)).collect::<Vec<_>>(),
            }),
        );
    }
    let text_of: &dyn Fn(f64) -> String = match cost {
        Cost::Pairs => &pairs_text,
        Cost::Wall => &seconds_text,
    };
    let mut row = vec![format!("{level:.1e}")];
    row.extend(costs.iter().map(|(_, c)| c.text(text_of)));
    row.push(cheapest);
    row.push(factor);
    row
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cost_is_interpolated_in_log_log_between_the_bracketing_runs() {
        // error halves when the cost quadruples: e = c^(-1/2)
        let pts = [(1.0, 1.0), (4.0, 0.5), (16.0, 0.25)];
        match cost_at_level(&pts, 0.5f64.powf(1.5)) {
            LevelCost::Interpolated(c) => assert!((c - 8.0).abs() < 1e-12, "{c}"),
            other => panic!("{other:?}"),
        }
        // exactly on a run
        assert_eq!(
            cost_at_level(&pts, 0.25)
                .value()
                .map(|c| (c - 16.0).abs() < 1e-12),
            Some(true)
        );
    }

    #[test]
    fn levels_met_at_once_or_never_are_labelled() {
        let pts = [(1.0, 1.0), (4.0, 0.5)];
        assert_eq!(cost_at_level(&pts, 2.0), LevelCost::AtMost(1.0));
        assert_eq!(cost_at_level(&pts, 0.1), LevelCost::NotReached);
        assert_eq!(cost_at_level(&[], 0.1), LevelCost::NotReached);
        assert_eq!(LevelCost::NotReached.text(pairs_text), "not reached");
        assert_eq!(LevelCost::AtMost(1.0).text(seconds_text), "≤ 1 s");
    }

    #[test]
    fn the_first_crossing_counts_and_bad_points_are_skipped() {
        // non-monotone: the error dips below the level, rises, and falls again
        let pts = [
            (1.0, 1.0),
            (2.0, f64::NAN),
            (4.0, 0.25),
            (8.0, 0.6),
            (16.0, 0.1),
        ];
        match cost_at_level(&pts, 0.5) {
            LevelCost::Interpolated(c) => assert!((c - 2.0).abs() < 1e-12, "{c}"),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn level_keys_are_short() {
        assert_eq!(level_key(1e-2), "1e-2");
        assert_eq!(level_key(5e-3), "5e-3");
        assert_eq!(level_key(2.5e-3), "2.5e-3");
        assert_eq!(level_key(0.03), "3e-2");
    }

    #[test]
    fn scenes_without_an_arm_are_refused_at_load() {
        let Err(StudyError::Parameter(e)) = scene_case(SceneName::Toro1, 1) else {
            panic!("the study measures the shock tube and the TNT slab only")
        };
        assert!(
            e.contains("toro-1") && e.contains("not in this study"),
            "{e}"
        );
        assert!(toml::from_str::<Params>("scenes = [\"nope\"]").is_err());
        let p = Params {
            scenes: vec![SceneName::Toro1],
            ..Params::default()
        };
        assert!(<WorkPrecision as super::super::Study>::validate(&p).is_err());
    }

    #[test]
    fn the_tnt_slab_is_refined_from_its_base_and_judged_by_l1_p() {
        let Ok(SceneCase::Tnt(c)) = scene_case(SceneName::TntSlab, 4) else {
            panic!("the TNT slab is a scene of the study")
        };
        let (scene, reference) = *c;
        assert_eq!(scene.particles, 4 * TNT_BASE_PARTICLES);
        assert_eq!(accuracy(SceneName::TntSlab).key, "l1_p_over_cj");
        assert_eq!(accuracy(SceneName::ShockTube).key, "l1_rho");
        // the exact state has no error; a state 1 % high in p behind the front has about 1 %
        // of the mean p there, which lies between the plateau and p_cj
        let case = SceneCase::Tnt(Box::new((scene.clone(), reference.clone())));
        let mut state = TntSlab::particles(&scene);
        let t = scene.t_end;
        for i in 0..state.len() {
            let x = state.x[i] - scene.detonation_point;
            let exact = reference.sample(x, t);
            (state.rho[i], state.v[i], state.p[i], state.e[i]) =
                (exact.rho, exact.u, exact.p, exact.e);
        }
        let exact = case.error(&state).expect("finite");
        assert!(exact < 1e-12, "{exact}");
        state.p.iter_mut().for_each(|p| *p *= 1.01);
        let off = case.error(&state).expect("finite");
        let (_, p_plateau, _, _) = reference.plateau();
        let p_cj = reference.cj().p;
        assert!(
            off > 0.01 * p_plateau / p_cj && off < 0.01,
            "{off} outside [{}, 0.01]",
            0.01 * p_plateau / p_cj
        );
    }

    #[test]
    fn a_study_refuses_mixed_errors_and_variants_its_scene_refuses() {
        let mixed = Params {
            scenes: vec![SceneName::ShockTube, SceneName::TntSlab],
            ..Params::default()
        };
        let Err(StudyError::Parameter(e)) =
            <WorkPrecision as super::super::Study>::validate(&mixed)
        else {
            panic!("two error measures under one list of levels")
        };
        assert!(e.contains("different errors"), "{e}");
        let gsph = Params {
            scenes: vec![SceneName::TntSlab],
            variants: crate::methods::registry::names(&["sph", "gsph"]),
            ..Params::default()
        };
        let Err(StudyError::Parameter(e)) = <WorkPrecision as super::super::Study>::validate(&gsph)
        else {
            panic!("gsph cannot run on the JWL slab")
        };
        assert!(e.contains("'gsph'") && e.contains("tnt-slab"), "{e}");
    }
}
