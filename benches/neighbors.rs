//! Pair search: the paper's all-pairs test against the O(N) sort-and-sweep.
//!
//! Layout: the paper's uneven shock tube (`RiemannScene::paper(k)`, N = 400 k), so the
//! benchmarks search the same particles the shock-tube tests and studies use; N = 100 is the
//! even Sod tube of `RiemannScene::toro(1, ..)`. The all-pairs search is measured only up to
//! N = 25 600 (3.3e8 pair tests per call, about 0.2 s): beyond that one call takes seconds.
//!
//! Both shapes are measured: the explicit pair list (`find`, for the static operators) and
//! the band the schemes read (`band`, what a time step does).
//!
//! `cargo bench --bench neighbors`; throughput is in pairs found per second.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use gspm::neighbors::{NeighborSearch, Neighbours, PairList, SearchMethod};
use gspm::particles::Particles;
use gspm::problems::riemann_tube::RiemannScene;
use std::hint::black_box;
use std::time::Duration;

/// The benchmark layouts: N = 1e2 (even Sod tube) and the paper's tube at N = 400 k.
fn layouts() -> Vec<Particles> {
    let mut out = vec![RiemannScene::toro(1, 50).expect("toro 1").particles()];
    for k in [1, 4, 16, 64, 256, 1024, 2500] {
        out.push(RiemannScene::paper(k).particles());
    }
    out
}

fn search(c: &mut Criterion) {
    let mut group = c.benchmark_group("neighbors");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    for state in layouts() {
        let n = state.len();
        let mut pairs = PairList::default();
        for method in [SearchMethod::Sorted, SearchMethod::AllPairs] {
            if method == SearchMethod::AllPairs && n > 30_000 {
                continue;
            }
            let mut search = NeighborSearch::new(method);
            let mut band = Neighbours::default();
            search.band(&state.x, &state.h, &mut band);
            group.throughput(Throughput::Elements(band.pair_count()));
            let name = match method {
                SearchMethod::Sorted => "sorted",
                SearchMethod::AllPairs => "all-pairs",
            };
            group.bench_function(BenchmarkId::new(format!("{name}/band"), n), |b| {
                b.iter(|| {
                    search.band(black_box(&state.x), black_box(&state.h), &mut band);
                    black_box(band.pair_count())
                })
            });
            if method == SearchMethod::Sorted || n <= 6400 {
                group.bench_function(BenchmarkId::new(format!("{name}/list"), n), |b| {
                    b.iter(|| {
                        search.find(black_box(&state.x), black_box(&state.h), &mut pairs);
                        black_box(pairs.len())
                    })
                });
            }
        }
    }
    group.finish();
}

criterion_group!(benches, search);
criterion_main!(benches);
