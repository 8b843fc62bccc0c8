//! The peers study: a peer code's output (`data/peers/<name>/`) assessed with `gspm assess`'s
//! measurements beside the harness's own run of the same scheme at every `N`, and the
//! difference between the two explained particle by particle.
//!
//! For Liu & Liu's Fortran SPH the harness's twin is `sph+book-c`. Three states are measured
//! with the same code ([`crate::problems::riemann_tube::case::measured`]) at each `N`:
//!
//! - **book**: the peer's files as written, assessed at the time of their positions;
//! - **run**: `sph+book-c` as `gspm run` measures it, its final state synchronised to one
//!   time level (`v`, `e` predicted forward half a step, the summation density recomputed at
//!   the final positions);
//! - **raw**: the same run's raw leapfrog state (`x` at `t`, `v` and `e` half a step behind,
//!   `rho` the summation at the previous positions): the levels the book's `output.f` writes
//!   after `time_integration.f`'s last step, where `x` has just been drifted and `rho` was
//!   summed, inside that step's `single_step`, at the positions before the drift.
//!
//! Book against raw measures how far the two programs' arithmetic differs; run against raw
//! what the output convention alone does. The L1(rho) gap between book and run is split
//! particle by particle ([`gap_shares`]) over the neighbourhoods of the exact waves.

use super::{StudyError, StudyResult, StudyRuns};
use crate::assess::assessed::Assessed;
use crate::assess::peer::{Peer, lookup};
use crate::assess::record;
use crate::integrator::run::run_keeping_raw;
use crate::measure::norms::ErrorNorms;
use crate::methods::Method;
use crate::neighbors::SearchMethod;
use crate::particles::Particles;
use crate::pipeline::{NoForcing, PlannedRun, RunOf};
use crate::problems::Problem;
use crate::problems::riemann_tube::case::measured;
use crate::problems::riemann_tube::measure::QUANTITIES;
use crate::problems::riemann_tube::{PAPER_PARTICLES, RiemannScene};
use crate::report::plot::{Chart, Series, SeriesStyle};
use crate::report::{Report, round6, sci};
use crate::riemann::exact::RiemannSolution;
use serde::Deserialize;
use std::collections::BTreeMap;

/// Half-width, in smoothing lengths, of the band around each exact wave that the gap is
/// attributed to.
const WAVE_BAND_H: f64 = 4.0;

/// The study of kind `peers`.
pub struct Peers;

inventory::submit! { super::Kind::of::<Peers>() }

impl super::Study for Peers {
    const KIND: &'static str = "peers";
    type Params = Params;

    fn validate(p: &Params) -> Result<(), StudyError> {
        let peer = lookup(&p.peer).map_err(StudyError::parameter)?;
        if let Some(n) = p.particles.iter().find(|n| !peer.particles.contains(n)) {
            return Err(StudyError::parameter(format!(
                "particles: {} has no output at N = {n} (it has {:?})",
                peer.name, peer.particles
            )));
        }
        peer.twin
            .parse::<Method>()
            .map(|_| ())
            .map_err(|e| StudyError::parameter(format!("{}'s twin: {e}", peer.name)))
    }

    fn plan(p: &Params, _name: &str) -> Result<Vec<PlannedRun>, StudyError> {
        let peer = lookup(&p.peer).map_err(StudyError::parameter)?;
        let mut out = Vec::new();
        for &n in &p.particles {
            out.push(planned(peer, n)?);
            out.push(
                peer.planned_state(n)
                    .map_err(|e| StudyError::parameter(e.to_string()))?,
            );
        }
        Ok(out)
    }

    fn metrics(p: &Params, _name: &str) -> super::MetricNames {
        let mut m = super::MetricNames::new();
        for &n in &p.particles {
            for state in &STATES[..2] {
                m.extend(QUANTITIES.map(|q| l1_key(n, state, q)));
            }
            m.add(level_key(n, BOOK_OVER_RUN));
            m.extend(BOOK_VS_RAW.map(|what| level_key(n, what)));
            for against in ["book", "run"] {
                m.extend(DIFFERENCES.map(|d| difference_key(n, against, d)));
            }
            m.add(level_key(n, GAP));
            m.extend(REGIONS.map(|region| share_key(n, region)));
        }
        m
    }

    type Results = StudyResult;

    fn render(_: &Params, _: &str, results: &StudyResult) -> StudyResult {
        results.clone()
    }

    fn evaluate(
        p: &Params,
        _name: &str,
        runs: &super::StudyRuns,
    ) -> Result<StudyResult, StudyError> {
        run(p, runs)
    }
}

/// The metric `what` of the level `N = n`.
fn level_key(n: usize, what: &str) -> String {
    format!("n{n}.{what}")
}

/// The metric of L1(`q`) of one state at `N = n`.
fn l1_key(n: usize, state: &str, q: &str) -> String {
    level_key(n, &format!("{state}.l1.{q}"))
}

/// The metric of a largest particle-by-particle difference of a state from the raw state.
fn difference_key(n: usize, state: &str, difference: &str) -> String {
    level_key(n, &format!("{state}_vs_raw.{difference}"))
}

/// The metric of a region's share of the L1(rho) gap.
fn share_key(n: usize, region: &str) -> String {
    level_key(n, &format!("gap.share.{region}"))
}

/// L1(rho) of the book over the run's.
const BOOK_OVER_RUN: &str = "book_over_run.l1.rho";
/// The book against the raw state: L1(rho), the mass and the smoothing length, relative.
const BOOK_VS_RAW: [&str; 3] = [
    "book_vs_raw.l1_rho_rel",
    "book_vs_raw.mass_rel",
    "book_vs_raw.h_rel",
];
/// The L1(rho) gap between the book and the run.
const GAP: &str = "gap.l1_rho";

/// Parameters of the study.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    /// The peer (a folder of `data/peers/`).
    pub peer: String,
    /// The particle counts compared (the peer must have each).
    pub particles: Vec<usize>,
}

impl Default for Params {
    fn default() -> Self {
        Self {
            peer: "liu-book-fortran".into(),
            particles: vec![400, 800],
        }
    }
}

/// The three states of one `N` and their measurements.
struct Level {
    n: usize,
    scene: RiemannScene,
    exact: RiemannSolution,
    book: Particles,
    run: Particles,
    raw: Particles,
    errors: [BTreeMap<String, ErrorNorms>; 3],
}

/// The names of the three states, in the order of [`Level::errors`].
const STATES: [&str; 3] = ["book", "run", "raw"];

/// The harness's run of the peer's twin at `N = n`: `gspm run`'s run, keeping its raw end
/// state too.
fn planned(peer: &Peer, n: usize) -> Result<PlannedRun, StudyError> {
    let scene = RiemannScene::paper(n / PAPER_PARTICLES);
    let method: Method = peer
        .twin
        .parse()
        .map_err(|e| StudyError::parameter(format!("{e}")))?;
    let spec = scene.run_spec(method, &[], SearchMethod::Sorted);
    let of = RunOf {
        runner: "scene-keeping-raw",
        problem: scene.name,
        settings: format!("{scene:?}"),
    };
    Ok(PlannedRun::integrator(
        of,
        spec,
        move || (scene.material(), None::<NoForcing>),
        run_keeping_raw,
    ))
}

fn level(peer: &Peer, n: usize, runs: &StudyRuns) -> Result<Level, StudyError> {
    let state = runs.external_of(peer.scene.name(), peer.name, n)?;
    let Assessed::Particles(book) = record::state(&state) else {
        return Err(StudyError::parameter("the peer's state is not particles"));
    };
    let scene = RiemannScene::paper(n / PAPER_PARTICLES);
    let exact = scene.exact().map_err(|source| StudyError::Riemann {
        case: scene.name.into(),
        source,
    })?;
    let record = runs.record(&planned(peer, n)?)?;
    let (Some(run), Some((_, raw))) = (&record.final_state, &record.last_good) else {
        let cause = record.failure.as_ref().map_or("none", |f| f.cause.name());
        return Err(StudyError::parameter(format!(
            "{} broke down: {cause}",
            peer.twin
        )));
    };
    let (run, raw) = (run.clone(), raw.clone());
    let errors = [&book, &run, &raw].map(|s| measured(&scene, &exact, Some(s), peer.t).0);
    Ok(Level {
        n,
        scene,
        exact,
        book,
        run,
        raw,
        errors,
    })
}

/// Evaluate the study from its runs.
pub fn run(p: &Params, runs: &StudyRuns) -> Result<StudyResult, StudyError> {
    let peer = lookup(&p.peer).map_err(StudyError::parameter)?;
    let levels: Vec<Level> = p
        .particles
        .iter()
        .map(|&n| level(peer, n, runs))
        .collect::<Result<_, _>>()?;
    let mut r = Report::starting_with(intro(peer));
    errors_section(&mut r, peer, &levels);
    convention_section(&mut r, peer, &levels);
    gap_section(&mut r, peer, &levels);
    if let Some(first) = levels.first() {
        profile_chart(&mut r, peer, first);
    }
    findings(&mut r, peer, &levels);
    Ok(r.finish())
}

fn intro(peer: &Peer) -> String {
    format!(
        "A peer code's own output, read from `data/peers/{name}/` (its README gives the \
         provenance) and measured by `gspm assess` exactly as `gspm run` measures the harness's \
         states, beside the harness's `{twin}`, which runs the same scheme. Reproduce a row: \
         `gspm assess {scene} --input data/peers/{name}/nN/{files} --columns {columns} --t {t}` \
         and `gspm run {scene} --variant {twin} --particles N`.\n\n\
         **Time levels.** The book's leapfrog (`time_integration.f`) ends its last step by \
         drifting `x` with the new half-step velocity; `output.f` then writes `x` at `t`, `v` \
         and `e` half a step earlier, and `rho` (and `p`) as the last `single_step` computed \
         them, a whole step earlier, at the positions before the drift. The peer's files are \
         assessed as written, at the time of their positions; the harness's run is measured \
         synchronised, every field at `t`. To separate the programs from the convention, the \
         harness's raw leapfrog state, which holds exactly the book's levels, is measured too \
         (`raw` below).\n\n",
        name = peer.name,
        twin = peer.twin,
        scene = peer.scene.name(),
        files = peer.files.join(","),
        columns = peer.columns,
        t = peer.t,
    )
}

/// The peer table: L1 of every quantity for the book and for the run, and their ratio.
fn errors_section(r: &mut Report, peer: &Peer, levels: &[Level]) {
    r.push(&format!(
        "## L1 in the window: `{}` beside `{}` as `gspm run` measures it\n\n",
        peer.name, peer.twin
    ));
    let mut rows = Vec::new();
    for l in levels {
        let mut row = vec![l.n.to_string()];
        for (state, errors) in STATES.iter().zip(&l.errors).take(2) {
            for q in QUANTITIES {
                let v = errors[q].l1;
                r.metric(l1_key(l.n, state, q), v);
                row.push(sci(v));
            }
        }
        let ratio = l.errors[0]["rho"].l1 / l.errors[1]["rho"].l1;
        r.metric(level_key(l.n, BOOK_OVER_RUN), ratio);
        row.push(format!("{ratio:.4}"));
        rows.push(row);
        r.golden(
            format!("n{}", l.n),
            serde_json::json!(
                STATES
                    .iter()
                    .zip(&l.errors)
                    .map(|(s, e)| (s.to_string(), QUANTITIES.map(|q| round6(e[q].l1)).to_vec()))
                    .collect::<BTreeMap<_, _>>()
            ),
        );
    }
    let mut header = vec!["N".to_string()];
    for who in [peer.name, peer.twin] {
        header.extend(QUANTITIES.map(|q| format!("{who} L1 {q}")));
    }
    header.push("L1(rho) book / run".into());
    r.table_owned(&header, &rows);
    r.push("\n");
}

/// Largest particle-by-particle differences of `a` from `b` over the particles of `window`
/// (paired in position order): `|dx|`, `|drho|/rho`, `|dv|`, `|dp|/p`, `|de|/e`.
fn largest_differences(a: &Particles, b: &Particles, window: (f64, f64)) -> [f64; 5] {
    let (oa, ob) = (position_order(a), position_order(b));
    let mut out = [0.0f64; 5];
    for (&i, &j) in oa.iter().zip(&ob) {
        if !(b.x[j] >= window.0 && b.x[j] <= window.1) {
            continue;
        }
        let rel = |x: f64, y: f64| (x - y).abs() / y.abs();
        let d = [
            (a.x[i] - b.x[j]).abs(),
            rel(a.rho[i], b.rho[j]),
            (a.v[i] - b.v[j]).abs(),
            rel(a.p[i], b.p[j]),
            rel(a.e[i], b.e[j]),
        ];
        for (o, d) in out.iter_mut().zip(d) {
            *o = o.max(d);
        }
    }
    out
}

fn position_order(s: &Particles) -> Vec<usize> {
    let mut order: Vec<usize> = (0..s.len()).collect();
    order.sort_by(|&a, &b| s.x[a].total_cmp(&s.x[b]));
    order
}

const DIFFERENCES: [&str; 5] = ["dx", "drho_rel", "dv", "dp_rel", "de_rel"];

/// The book against the raw state (the same levels) and the run against the raw state (the
/// convention alone), particle by particle.
fn convention_section(r: &mut Report, peer: &Peer, levels: &[Level]) {
    r.push(&format!(
        "## Particle by particle: `{}` against `{}`'s raw leapfrog state (the same time levels)\n\n",
        peer.name, peer.twin
    ));
    let mut rows = Vec::new();
    for l in levels {
        let window = l.scene.window(peer.t);
        let book_raw = largest_differences(&l.book, &l.raw, window);
        let run_raw = largest_differences(&l.run, &l.raw, window);
        let raw_l1 = l.errors[2]["rho"].l1;
        let book_l1 = l.errors[0]["rho"].l1;
        let rel = (book_l1 - raw_l1).abs() / raw_l1;
        let [rel_key, mass_key, h_key] = BOOK_VS_RAW.map(|what| level_key(l.n, what));
        r.metric(rel_key, rel);
        let m_rel = (l.book.m[0] - l.raw.m[0]).abs() / l.raw.m[0];
        let h_rel = (l.book.h[0] - l.raw.h[0]).abs() / l.raw.h[0];
        r.metric(mass_key, m_rel);
        r.metric(h_key, h_rel);
        let mut row = vec![l.n.to_string(), sci(raw_l1), sci(rel)];
        for (k, name) in DIFFERENCES.iter().enumerate() {
            r.metric(difference_key(l.n, "book", name), book_raw[k]);
            r.metric(difference_key(l.n, "run", name), run_raw[k]);
            row.push(sci(book_raw[k]));
        }
        row.push(sci(m_rel));
        row.push(sci(h_rel));
        row.push(sci(run_raw[1]));
        rows.push(row);
    }
    r.table(
        &[
            "N",
            "raw L1 rho",
            "|book - raw| / raw, L1 rho",
            "max |dx|",
            "max |drho|/rho",
            "max |dv|",
            "max |dp|/p",
            "max |de|/e",
            "mass |dm|/m",
            "h |dh|/h",
            "run against raw: max |drho|/rho",
        ],
        &rows,
    );
    r.push(&format!(
        "\nParticles are paired in position order over the window. `dm` and `dh` compare the \
         book's written mass and smoothing length with the harness's (the book's source \
         writes both as single-precision literals). The last column is what \
         the output convention alone changes in `{}`'s own density.\n\n",
        peer.twin
    ));
}

/// The regions of the gap split: particles within `4h` of each exact wave (the nearest), and
/// the rest.
const REGIONS: [&str; 4] = ["rarefaction", "contact", "shock", "elsewhere"];

/// Per region, its share of `L1_book(rho) - L1_run(rho)`: each particle's contribution is its
/// term of the book's L1 minus its term of the run's (particles paired in position order).
fn gap_shares(l: &Level, t: f64) -> ([f64; 4], f64) {
    let window = l.scene.window(t);
    let terms = |s: &Particles| -> Vec<f64> {
        let order = position_order(s);
        let inside = |i: usize| s.x[i] >= window.0 && s.x[i] <= window.1;
        let total: f64 = order
            .iter()
            .filter(|&&i| inside(i))
            .map(|&i| s.volume(i).abs())
            .sum();
        order
            .iter()
            .map(|&i| {
                if inside(i) {
                    let ex = l.exact.sample_at(s.x[i], l.scene.x0, t).rho;
                    (s.rho[i] - ex).abs() * s.volume(i).abs() / total
                } else {
                    0.0
                }
            })
            .collect()
    };
    let (tb, tr) = (terms(&l.book), terms(&l.run));
    let xs: Vec<f64> = position_order(&l.run).iter().map(|&i| l.run.x[i]).collect();
    let (x0, sol) = (l.scene.x0, &l.exact);
    let fan = (
        x0 + sol.left_wave().head() * t,
        x0 + sol.left_wave().tail() * t,
    );
    let contact = x0 + sol.u_star() * t;
    let shock = x0 + sol.right_wave().head() * t;
    let reach = WAVE_BAND_H * l.scene.h;
    let mut shares = [0.0; 4];
    for k in 0..xs.len() {
        let x = xs[k];
        let d = [
            if x < fan.0 {
                fan.0 - x
            } else if x > fan.1 {
                x - fan.1
            } else {
                0.0
            },
            (x - contact).abs(),
            (x - shock).abs(),
        ];
        let (nearest, dist) =
            d.iter().enumerate().fold(
                (0, f64::INFINITY),
                |b, (j, &v)| if v < b.1 { (j, v) } else { b },
            );
        let region = if dist <= reach { nearest } else { 3 };
        shares[region] += tb[k] - tr[k];
    }
    let gap: f64 = shares.iter().sum();
    (shares.map(|s| s / gap), gap)
}

fn gap_section(r: &mut Report, peer: &Peer, levels: &[Level]) {
    r.push(&format!(
        "## Where the L1(rho) gap between `{}` and `{}` comes from\n\n",
        peer.name, peer.twin
    ));
    let mut rows = Vec::new();
    for l in levels {
        let (shares, gap) = gap_shares(l, peer.t);
        r.metric(level_key(l.n, GAP), gap);
        let mut row = vec![l.n.to_string(), sci(gap)];
        for (name, s) in REGIONS.iter().zip(shares) {
            r.metric(share_key(l.n, name), s);
            row.push(format!("{:.1} %", 100.0 * s));
        }
        row.push(sci(l.scene.dt));
        rows.push(row);
    }
    r.table(
        &[
            "N",
            "L1 book - L1 run",
            "rarefaction",
            "contact",
            "shock",
            "elsewhere",
            "dt",
        ],
        &rows,
    );
    r.push(&format!(
        "\nEach particle's term `|rho - rho_exact| V / sum V` of the book's L1 minus its term of \
         the run's, summed over the particles within {WAVE_BAND_H} h of each exact wave (the \
         nearest one) and over the rest. A density written a step `dt` early is the profile \
         shifted back by each wave's speed times `dt`: the gap sits where the waves are.\n\n",
    ));
}

/// Density near the waves at the first `N`: exact, book, run and raw.
fn profile_chart(r: &mut Report, peer: &Peer, l: &Level) {
    let window = l.scene.window(peer.t);
    let lo = l.scene.x0 + l.exact.left_wave().head() * peer.t - WAVE_BAND_H * l.scene.h;
    let hi = l.scene.x0 + l.exact.right_wave().head() * peer.t + WAVE_BAND_H * l.scene.h;
    let (lo, hi) = (lo.max(window.0), hi.min(window.1));
    let dense: Vec<f64> = (0..=800)
        .map(|k| lo + (hi - lo) * k as f64 / 800.0)
        .collect();
    let mut series = vec![Series {
        label: "exact".into(),
        y: dense
            .iter()
            .map(|&x| l.exact.sample_at(x, l.scene.x0, peer.t).rho)
            .collect(),
        x: dense,
        style: SeriesStyle::Line,
    }];
    for (label, s, style) in [
        (peer.name.to_string(), &l.book, SeriesStyle::Points),
        (
            format!("{} (run)", peer.twin),
            &l.run,
            SeriesStyle::LineAndPoints,
        ),
        (
            format!("{} (raw levels)", peer.twin),
            &l.raw,
            SeriesStyle::Dashed,
        ),
    ] {
        let keep: Vec<usize> = (0..s.len())
            .filter(|&i| s.x[i] >= lo && s.x[i] <= hi)
            .collect();
        series.push(Series {
            label,
            x: keep.iter().map(|&i| s.x[i]).collect(),
            y: keep.iter().map(|&i| s.rho[i]).collect(),
            style,
        });
    }
    let chart = Chart {
        title: format!("Density at N = {}: {} beside {}", l.n, peer.name, peer.twin),
        x_label: "x (m)".into(),
        y_label: "rho (kg/m^3)".into(),
        series,
        ..Chart::default()
    };
    r.chart(&chart, "peers-rho.svg");
}

fn findings(r: &mut Report, peer: &Peer, levels: &[Level]) {
    let m = |key: String| r.get_or_nan(&key);
    let per_level =
        |f: &dyn Fn(usize) -> String| levels.iter().map(|l| f(l.n)).collect::<Vec<_>>().join(", ");
    let ratios = per_level(&|n| {
        format!(
            "{:+.1} % at N = {n}",
            100.0 * (m(format!("n{n}.book_over_run.l1.rho")) - 1.0)
        )
    });
    let rel = per_level(&|n| sci(m(format!("n{n}.book_vs_raw.l1_rho_rel"))));
    let (drho, dv, de) = (
        per_level(&|n| sci(m(format!("n{n}.book_vs_raw.drho_rel")))),
        per_level(&|n| sci(m(format!("n{n}.book_vs_raw.dv")))),
        per_level(&|n| sci(m(format!("n{n}.book_vs_raw.de_rel")))),
    );
    let dp = per_level(&|n| sci(m(format!("n{n}.book_vs_raw.dp_rel"))));
    let waves = per_level(&|n| {
        format!(
            "{:.1} %",
            100.0 * (1.0 - m(format!("n{n}.gap.share.elsewhere")))
        )
    });
    r.push(&format!(
        "## Findings\n\n\
         - As written and measured at the time of its positions, `{name}`'s L1(rho) differs from \
           `{twin}`'s as `gspm run` measures it by {ratios}.\n\
         - On the same time levels (the harness's raw leapfrog state) the two programs agree: \
           L1(rho) differs by {rel} (relative), and particle by particle the largest differences \
           in the window are {drho} in rho (relative), {dv} in v and {de} in e (relative), for N in \
           the order above: the size of the book's single-precision constants (mass and h differ \
           by the amounts of the second table) carried through the run. Only p differs more \
           ({dp} relative): the book writes the pressure its last force evaluation used, from e \
           predicted to the density's level, while the harness's raw state refreshes p from the \
           half-step e.\n\
         - So what makes the numbers differ is the output convention, not the scheme: the \
           density written a step `dt` early is the profile displaced by the wave speeds times \
           `dt`, and the particles within {WAVE_BAND_H} h of the rarefaction, the contact and the shock carry \
           {waves} of the gap. Where the gap is small, the regions' shares have opposite signs \
           (the displacement adds error at one wave and removes it at another), so a share there \
           is not a fraction of a whole.\n\n",
        name = peer.name,
        twin = peer.twin,
    ));
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::{Plan, Runs};

    /// The level at `n`, its run and the peer's state planned and run on their own.
    fn alone(peer: &Peer, n: usize) -> Level {
        let declared = [planned(peer, n).unwrap(), peer.planned_state(n).unwrap()];
        let mut plan = Plan::new();
        plan.add("peers", &declared);
        let runs = Runs::execute(&plan);
        level(peer, n, &runs.for_study(&declared)).unwrap()
    }

    /// The harness's run as the study measures it is `gspm run`'s: the same errors.
    #[test]
    fn the_run_state_is_gspm_runs_final_state() {
        let peer = lookup("liu-book-fortran").unwrap();
        let l = alone(peer, 400);
        let record = l
            .scene
            .run(peer.twin.parse().unwrap(), &[], SearchMethod::Sorted);
        let state = record.final_state.unwrap();
        assert_eq!(state.rho, l.run.rho);
        assert_eq!(state.x, l.run.x);
        let (errors, _) = measured(&l.scene, &l.exact, Some(&state), peer.t);
        assert_eq!(errors, l.errors[1]);
    }

    #[test]
    fn assessing_the_peer_gives_the_studys_book_errors() {
        let peer = lookup("liu-book-fortran").unwrap();
        let l = alone(peer, 400);
        let a = crate::assess::assess(&peer.request(400)).unwrap();
        assert_eq!(a.summary.errors, l.errors[0]);
    }
}
