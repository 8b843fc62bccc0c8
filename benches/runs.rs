//! Whole runs: the paper's shock tube at N = 400 (40 steps) and N = 6400 (640 steps) to
//! t = 0.2 with the paper forms of SPH and GSPM and the O(N) search, as
//! `gspm run shock-tube` does them (CSV and summary writing excluded).
//!
//! And the TNT slab of section 5.3 (`TntSlab::default()`: N = 1000, dt = 1 ns, 14 400 steps
//! to t = 14.4 us, programmed burn, h evolved by eq. 28) with SPH and GSPM.
//!
//! `cargo bench --bench runs`.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use gspm::methods::{Method, Scheme};
use gspm::neighbors::SearchMethod;
use gspm::problems::Problem;
use gspm::problems::riemann_tube::RiemannScene;
use gspm::problems::tnt_slab::TntSlab;
use std::hint::black_box;
use std::time::Duration;

fn shock_tube(c: &mut Criterion) {
    let mut group = c.benchmark_group("shock-tube");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    for k in [1, 16] {
        let scene = RiemannScene::paper(k);
        for scheme in [Scheme::Sph, Scheme::Gspm] {
            let options = Method::paper(scheme);
            group.bench_function(BenchmarkId::new(scheme.name(), 400 * k), |b| {
                b.iter(|| {
                    let record = scene.run(options, &[], SearchMethod::Sorted);
                    black_box(record.steps)
                })
            });
        }
    }
    group.finish();
}

fn tnt_slab(c: &mut Criterion) {
    let mut group = c.benchmark_group("tnt-slab");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(10));
    let scene = TntSlab::default();
    let material = Problem::material(&scene);
    for scheme in [Scheme::Sph, Scheme::Gspm] {
        let options = TntSlab::options(scheme);
        group.bench_function(BenchmarkId::new(scheme.name(), scene.particles), |b| {
            b.iter(|| {
                let mut sim = scene.simulation(&material, options, SearchMethod::Sorted);
                let ok = sim.run_until(scene.t_end).is_ok();
                black_box((ok, sim.steps()))
            })
        });
    }
    group.finish();
}

criterion_group!(benches, shock_tube, tnt_slab);
criterion_main!(benches);
