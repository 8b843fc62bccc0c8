//! One evaluation of the rates of each scheme (kernel, density, momentum, energy; SPH with
//! its viscosity), without the pair search.
//!
//! States: the paper's shock tube (`RiemannScene::paper(k)`, N = 400 k) at t = 0 with `p`, `c`
//! from the gas, and at N = 6400 also the developed flow at t = 0.1 (shock, contact and
//! rarefaction present, so the viscosity is active on the shock's pairs). Each scheme in its
//! paper form (`Method::paper`). Throughput is in pair interactions per second.
//!
//! `cargo bench --bench rates`.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use gspm::material::{GasMaterial, Material};
use gspm::methods::{Method, RateInputs, Rates, Scheme, Workspace, evaluate};
use gspm::neighbors::{NeighborSearch, Neighbours, SearchMethod};
use gspm::particles::Particles;
use gspm::problems::Problem;
use gspm::problems::riemann_tube::RiemannScene;
use std::hint::black_box;
use std::time::Duration;

fn initial(k: usize) -> (Particles, GasMaterial, f64) {
    let scene = RiemannScene::paper(k);
    let material = scene.material();
    let mut state = scene.particles();
    material.update(0.0, &mut state);
    (state, material, scene.dt)
}

fn developed(k: usize, t: f64) -> (Particles, GasMaterial, f64) {
    let mut scene = RiemannScene::paper(k);
    scene.t_end = t;
    let record = scene.run(Method::paper(Scheme::Gspm), &[], SearchMethod::Sorted);
    let material = scene.material();
    let mut state = record
        .final_state
        .expect("the GSPM shock tube runs to t = 0.1");
    material.update(t, &mut state);
    (state, material, scene.dt)
}

fn rates(c: &mut Criterion) {
    let mut group = c.benchmark_group("rates");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    let mut cases: Vec<(String, (Particles, GasMaterial, f64))> = [1, 16, 256, 2500]
        .iter()
        .map(|&k| (format!("t0/{}", 400 * k), initial(k)))
        .collect();
    cases.push(("t0.1/6400".into(), developed(16, 0.1)));
    for (label, (state, material, dt)) in &cases {
        let mut neighbours = Neighbours::default();
        NeighborSearch::new(SearchMethod::Sorted).band(&state.x, &state.h, &mut neighbours);
        group.throughput(Throughput::Elements(neighbours.pair_count()));
        for scheme in Scheme::all() {
            let options = Method::paper(scheme);
            let mut work = Workspace::default();
            let mut out = Rates::default();
            let mut s = state.clone();
            group.bench_function(BenchmarkId::new(scheme.name(), label), |b| {
                b.iter(|| {
                    // summation density rewrites rho (and p, c): restore rho so every call
                    // sees the same state (one copy of an array, small beside the pair work)
                    s.rho.copy_from_slice(&state.rho);
                    let inputs = RateInputs {
                        neighbours: &neighbours,
                        material,
                        t: 0.0,
                        dt: *dt,
                    };
                    let r = evaluate(&options, &mut s, inputs, &mut work, &mut out);
                    black_box((r.is_ok(), out.dv[0]))
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, rates);
criterion_main!(benches);
