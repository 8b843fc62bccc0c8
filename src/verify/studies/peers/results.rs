//! What the study finds, typed: per `N` the three states' errors, the book against the raw
//! state particle by particle, and the L1(rho) gap split over the waves; and the density
//! profiles of the first `N`. [`evaluate`] computes them from the levels, with no I/O; the
//! report (`render.rs`) only formats them.

use super::level::Level;
use super::{REGIONS, WAVE_BAND_H};
use crate::assess::peer::Peer;
use crate::particles::Particles;
use crate::problems::riemann_tube::measure::QUANTITIES;
use crate::riemann::wave_regions::{Region, WaveRegions};

/// What the study finds.
#[derive(Debug, Clone, PartialEq)]
pub struct Results {
    /// The peer.
    pub peer: Peer,
    /// Per `N`, in the order of `particles`.
    pub levels: Vec<LevelResults>,
    /// The density near the waves at the first `N` (`None` without one).
    pub profile: Option<Profile>,
    /// Per pair of consecutive levels, `(N, N')` and the gap's ratio `gap(N') / gap(N)`
    /// against the ratio of their steps `dt' / dt`: a density written a step early predicts a
    /// gap in proportion to `dt` (a ratio of 1/2 per doubling of N), and these say where it is.
    pub gap_per_dt: Vec<((usize, usize), f64)>,
}

/// How far the gap follows `dt`: per consecutive levels, `(gap' / gap) / (dt' / dt)` (1 when
/// the gap is in proportion to the step).
fn gap_per_dt(levels: &[LevelResults]) -> Vec<((usize, usize), f64)> {
    levels
        .windows(2)
        .map(|w| {
            (
                (w[0].n, w[1].n),
                (w[1].gap / w[0].gap) / (w[1].dt / w[0].dt),
            )
        })
        .collect()
}

/// What one `N` finds.
#[derive(Debug, Clone, PartialEq)]
pub struct LevelResults {
    /// The particle count.
    pub n: usize,
    /// L1 of each quantity (in the order of [`QUANTITIES`]) of each state (in the order of
    /// [`super::STATES`]: book, run, raw).
    pub l1: [[f64; QUANTITIES.len()]; 3],
    /// L1(rho) of the book over the run's.
    pub book_over_run: f64,
    /// L1(rho) of the raw state.
    pub raw_l1_rho: f64,
    /// The book against the raw state, relative.
    pub book_vs_raw: BookVsRaw,
    /// The book's largest particle-by-particle differences from the raw state in the window.
    pub book_differences: Differences,
    /// The run's, from the same raw state.
    pub run_differences: Differences,
    /// `L1_book(rho) - L1_run(rho)`, summed particle by particle.
    pub gap: f64,
    /// Each region's share of the gap (in the order of [`REGIONS`]).
    pub shares: [f64; 4],
    /// The share of the particles near the waves (all regions but the last).
    pub near_waves: f64,
    /// The scene's step.
    pub dt: f64,
}

/// The book against the raw state: L1(rho), the mass and the smoothing length, each
/// `|book - raw| / raw`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BookVsRaw {
    /// Of L1(rho).
    pub l1_rho_rel: f64,
    /// Of the (first particle's) mass.
    pub mass_rel: f64,
    /// Of the (first particle's) smoothing length.
    pub h_rel: f64,
}

impl BookVsRaw {
    /// The three, in the order of [`super::BOOK_VS_RAW`].
    pub fn values(&self) -> [f64; 3] {
        [self.l1_rho_rel, self.mass_rel, self.h_rel]
    }
}

/// Largest particle-by-particle differences of one state from another over the window
/// (particles paired in position order).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Differences {
    /// `|dx|`.
    pub dx: f64,
    /// `|drho| / rho`.
    pub drho_rel: f64,
    /// `|dv|`.
    pub dv: f64,
    /// `|dp| / p`.
    pub dp_rel: f64,
    /// `|de| / e`.
    pub de_rel: f64,
}

impl Differences {
    /// The five, in the order of [`super::DIFFERENCES`].
    pub fn values(&self) -> [f64; 5] {
        [self.dx, self.drho_rel, self.dv, self.dp_rel, self.de_rel]
    }
}

/// One curve of the profile chart.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Curve {
    /// Positions.
    pub x: Vec<f64>,
    /// Densities.
    pub rho: Vec<f64>,
}

/// The density near the waves at one `N`: the exact profile and each state's particles there.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// The particle count.
    pub n: usize,
    /// The exact density, sampled densely.
    pub exact: Curve,
    /// The book's, the run's and the raw state's particles (in the order of
    /// [`super::STATES`]).
    pub states: [Curve; 3],
}

/// The study's results from its levels.
pub(super) fn evaluate(peer: &Peer, levels: &[Level]) -> Results {
    let results: Vec<LevelResults> = levels.iter().map(|l| level_results(peer, l)).collect();
    Results {
        peer: *peer,
        gap_per_dt: gap_per_dt(&results),
        levels: results,
        profile: levels.first().map(|l| profile(peer, l)),
    }
}

fn level_results(peer: &Peer, l: &Level) -> LevelResults {
    let l1 = l.errors.each_ref().map(|e| QUANTITIES.map(|q| e[q].l1));
    let book_over_run = l.errors[0]["rho"].l1 / l.errors[1]["rho"].l1;
    let window = l.scene.window(peer.t);
    let raw_l1_rho = l.errors[2]["rho"].l1;
    let book_l1 = l.errors[0]["rho"].l1;
    let rel = |x: f64, y: f64| (x - y).abs() / y;
    let book_vs_raw = BookVsRaw {
        l1_rho_rel: (book_l1 - raw_l1_rho).abs() / raw_l1_rho,
        mass_rel: rel(l.book.m[0], l.raw.m[0]),
        h_rel: rel(l.book.h[0], l.raw.h[0]),
    };
    let (shares, gap) = gap_shares(l, peer.t);
    LevelResults {
        n: l.n,
        l1,
        book_over_run,
        raw_l1_rho,
        book_vs_raw,
        book_differences: largest_differences(&l.book, &l.raw, window),
        run_differences: largest_differences(&l.run, &l.raw, window),
        gap,
        shares,
        near_waves: 1.0 - shares[3],
        dt: l.scene.dt,
    }
}

/// Largest particle-by-particle differences of `a` from `b` over the particles of `window`
/// (paired in position order).
fn largest_differences(a: &Particles, b: &Particles, window: (f64, f64)) -> Differences {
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
    let [dx, drho_rel, dv, dp_rel, de_rel] = out;
    Differences {
        dx,
        drho_rel,
        dv,
        dp_rel,
        de_rel,
    }
}

fn position_order(s: &Particles) -> Vec<usize> {
    let mut order: Vec<usize> = (0..s.len()).collect();
    order.sort_by(|&a, &b| s.x[a].total_cmp(&s.x[b]));
    order
}

/// Per region ([`REGIONS`]: particles within `4h` of each exact wave, the nearest, and the
/// rest), its share of `L1_book(rho) - L1_run(rho)`, and that gap: each particle's
/// contribution is its term of the book's L1 minus its term of the run's (particles paired in
/// position order).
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
    let regions = WaveRegions::new(&l.exact, l.scene.x0, t, WAVE_BAND_H * l.scene.h);
    let mut shares = [0.0; REGIONS.len()];
    for (k, &x) in xs.iter().enumerate() {
        let region = match regions.of(x) {
            Region::LeftWave => 0,
            Region::Contact => 1,
            Region::RightWave => 2,
            _ => 3,
        };
        shares[region] += tb[k] - tr[k];
    }
    let gap: f64 = shares.iter().sum();
    (shares.map(|s| s / gap), gap)
}

/// Density near the waves at the level's `N`: exact, book, run and raw.
fn profile(peer: &Peer, l: &Level) -> Profile {
    let window = l.scene.window(peer.t);
    let lo = l.scene.x0 + l.exact.left_wave().head() * peer.t - WAVE_BAND_H * l.scene.h;
    let hi = l.scene.x0 + l.exact.right_wave().head() * peer.t + WAVE_BAND_H * l.scene.h;
    let (lo, hi) = (lo.max(window.0), hi.min(window.1));
    let dense: Vec<f64> = (0..=800)
        .map(|k| lo + (hi - lo) * k as f64 / 800.0)
        .collect();
    let exact = Curve {
        rho: dense
            .iter()
            .map(|&x| l.exact.sample_at(x, l.scene.x0, peer.t).rho)
            .collect(),
        x: dense,
    };
    let near = |s: &Particles| {
        let keep: Vec<usize> = (0..s.len())
            .filter(|&i| s.x[i] >= lo && s.x[i] <= hi)
            .collect();
        Curve {
            x: keep.iter().map(|&i| s.x[i]).collect(),
            rho: keep.iter().map(|&i| s.rho[i]).collect(),
        }
    };
    Profile {
        n: l.n,
        exact,
        states: [near(&l.book), near(&l.run), near(&l.raw)],
    }
}

#[cfg(test)]
mod tests {
    use super::super::level::tests::alone;
    use super::*;
    use crate::assess::peer::lookup;

    #[test]
    fn a_levels_results_are_its_errors_and_the_gap_split_over_the_regions() {
        let peer = lookup("liu-book-fortran").unwrap();
        let l = alone(peer, 400);
        let r = evaluate(peer, std::slice::from_ref(&l));
        let [got] = &r.levels[..] else {
            panic!("one level")
        };
        assert_eq!(got.n, 400);
        assert_eq!(got.l1[0][0], l.errors[0]["rho"].l1);
        assert_eq!(got.l1[2][3], l.errors[2]["e"].l1);
        assert_eq!(got.book_over_run, got.l1[0][0] / got.l1[1][0]);
        assert_eq!(got.raw_l1_rho, got.l1[2][0]);
        let total: f64 = got.shares.iter().sum();
        assert!((total - 1.0).abs() < 1e-9, "{total}");
        assert_eq!(got.near_waves, 1.0 - got.shares[3]);
        // the book and the raw state hold the same levels: their differences are tiny, the
        // run's density (synchronised) differs from the raw one by more
        let (book, run) = (got.book_differences, got.run_differences);
        assert!(book.drho_rel < 1e-4, "{book:?}");
        assert!(run.drho_rel > book.drho_rel, "{run:?}");
        assert_eq!(book.values()[1], book.drho_rel);
        let profile = r.profile.expect("the first level's profile");
        assert_eq!(profile.n, 400);
        assert_eq!(profile.exact.x.len(), 801);
        assert!(profile.states.iter().all(|c| c.x.len() == c.rho.len()));
    }
}
