//! A driver for profiling and paired timings of the one-core whole step of `gspm performance`
//! (`performance::one_core`: the tube's gases evenly spaced at h/dx = 8, the paper's method,
//! the sorted search): `step_profile N STEPS [sph|gspm]` takes two warm-up steps, then
//! `STEPS` timed steps (the SPH run at N = 6400 tangles after about 75), and prints the
//! pairs per step, the seconds per pair and a checksum of the state's bits (to compare
//! builds), e.g. `RAYON_NUM_THREADS=1 valgrind --tool=callgrind step_profile 6400 20`.
use gspm::methods::{Method, Scheme};
use gspm::neighbors::SearchMethod;
use gspm::performance::one_core::even_tube;
use gspm::problems::Problem;
use std::time::Instant;

/// The `k`-th argument as a count, `default` if absent; a bad one ends with exit code 2.
fn count(args: &[String], k: usize, default: usize) -> usize {
    args.get(k).map_or(default, |a| {
        a.parse().unwrap_or_else(|_| {
            eprintln!("step_profile: argument {k} {a:?} is not a count");
            std::process::exit(2)
        })
    })
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (n, steps) = (count(&args, 1, 6400), count(&args, 2, 50));
    let scheme = match args.get(3).map(String::as_str) {
        None | Some("sph") => Scheme::Sph,
        Some("gspm") => Scheme::Gspm,
        Some(other) => {
            eprintln!("step_profile: scheme {other:?} is neither sph nor gspm");
            std::process::exit(2)
        }
    };
    if n < 2 || steps == 0 {
        eprintln!("step_profile: {n} particles, {steps} steps: need at least 2 and 1");
        std::process::exit(2)
    }
    let scene = even_tube(n);
    let material = scene.material();
    let mut sim = scene.simulation(&material, Method::paper(scheme), SearchMethod::Sorted);
    let mut start = (Instant::now(), 0);
    let stepped = (0..steps + 2).try_for_each(|k| {
        if k == 2 {
            start = (Instant::now(), sim.pair_interactions());
        }
        sim.step(scene.dt)
    });
    if let Err(failure) = stepped {
        eprintln!("step_profile: the run failed: {failure:?}");
        std::process::exit(1)
    }
    let secs = start.0.elapsed().as_secs_f64();
    let pairs = sim.pair_interactions() - start.1;
    let s = sim.state();
    let mut chk = 0u64;
    for f in [&s.x, &s.v, &s.e, &s.rho, &s.p] {
        for v in f.iter() {
            chk = chk.rotate_left(5) ^ v.to_bits();
        }
    }
    println!(
        "n={n} steps={steps} pairs/step={} {:.3} ns/pair chk={chk:016x}",
        pairs / steps as u64,
        1e9 * secs / pairs as f64
    );
}
