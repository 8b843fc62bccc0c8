//! The hot path gives the same bits whatever runs it: one thread or two, AVX2 or the
//! portable build, the O(N) search or the paper's all-pairs test.

use gspm::methods::{GspmForm, Method, Reconstruction, Scheme, set_wide_simd};
use gspm::neighbors::SearchMethod;
use gspm::particles::Particles;
use gspm::problems::Problem;
use gspm::problems::riemann_tube::RiemannScene;

/// `steps` steps of the paper's shock tube refined `k` times, in a pool of `threads`.
fn run(
    k: usize,
    options: Method,
    steps: usize,
    threads: usize,
    search: SearchMethod,
) -> (Particles, String) {
    let scene = RiemannScene::paper(k);
    let material = scene.material();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("a thread pool");
    pool.install(|| {
        let mut sim = scene.simulation(&material, options, search);
        // the adaptive-h forms (SPH's grad-h, GSPH's Inutsuka form) resolve the left state
        // several times finer than the paper's h: an eighth of the paper's step keeps them stable
        let dt = if options.adaptive_h.is_some() {
            scene.dt / 8.0
        } else {
            scene.dt
        };
        for _ in 0..steps {
            if let Err(f) = sim.step(dt) {
                return (sim.state().clone(), format!("{f:?}"));
            }
        }
        (sim.synchronized(), String::new())
    })
}

fn bits((s, failure): &(Particles, String)) -> (Vec<u64>, String) {
    let values = s
        .fields()
        .iter()
        .flat_map(|f| f.iter().map(|v| v.to_bits()))
        .collect();
    (values, failure.clone())
}

fn variants() -> Vec<Method> {
    let mut out: Vec<Method> = Scheme::all().map(Method::paper).collect();
    let mut conservative = Method::paper(Scheme::Gspm);
    conservative.gspm_form = GspmForm::Conservative;
    conservative.reconstruction = Reconstruction::Linear;
    out.push(conservative);
    // SPH's modern dissipation and adaptive h, together and the first two without the third
    for name in ["sph+switch+ac", "sph+switch+ac+grad-h"] {
        out.push(name.parse().expect("a method name"));
    }
    // GSPH: its scalar per-pair solves and the second-order slopes
    out.push(
        "gsph-muscl-hllc-linear-volume"
            .parse()
            .expect("a registered name"),
    );
    // and with Inutsuka's adaptive h: the grad-h solve, re-searches and eq. (28)'s predictor
    out.push(
        "gsph-muscl-hllc-linear-volume+adaptive-h"
            .parse()
            .expect("a registered name"),
    );
    out
}

/// The runs above end without a failure: a failure at the same step on both sides would
/// compare equal without testing the rates.
#[test]
fn the_compared_runs_succeed() {
    let checked = |o: &Method| o.scheme == Scheme::Sph || o.adaptive_h.is_some();
    for options in variants().into_iter().filter(checked) {
        let (_, failure) = run(4, options, 10, 1, SearchMethod::Sorted);
        assert!(failure.is_empty(), "{options}: {failure}");
    }
}

#[test]
fn one_and_two_threads_give_identical_bits() {
    // N = 40 000: above the threshold where loops are split across threads
    for options in variants() {
        let steps = 6;
        let one = run(100, options, steps, 1, SearchMethod::Sorted);
        let two = run(100, options, steps, 2, SearchMethod::Sorted);
        assert!(
            bits(&one) == bits(&two),
            "{options:?}: one and two threads differ"
        );
    }
}

#[test]
fn the_avx2_and_portable_paths_give_identical_bits() {
    for options in variants() {
        set_wide_simd(true);
        let wide = run(4, options, 10, 1, SearchMethod::Sorted);
        set_wide_simd(false);
        let portable = run(4, options, 10, 1, SearchMethod::Sorted);
        set_wide_simd(true);
        assert!(
            bits(&wide) == bits(&portable),
            "{options:?}: the AVX2 and portable builds differ"
        );
    }
}

#[test]
fn both_searches_give_identical_bits() {
    for options in variants() {
        let sorted = run(2, options, 20, 2, SearchMethod::Sorted);
        let all = run(2, options, 20, 2, SearchMethod::AllPairs);
        assert!(bits(&sorted) == bits(&all), "{options:?}: searches differ");
    }
}
