//! The time loop does not allocate: a counting allocator around the system one, in a test
//! binary of its own (so no other test's allocations are counted).
//!
//! Once the pair band and the workspace have their working size (one step), further steps
//! of the shock tube must not allocate at all, on any thread: below the parallel threshold
//! (N = 6400) and above it (N = 40 000, two threads), for SPH and GSPM.

use gspm::methods::{DensityForm, GspmForm, Method, Reconstruction, Scheme};
use gspm::neighbors::SearchMethod;
use gspm::problems::Problem;
use gspm::problems::riemann_tube::RiemannScene;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicU64, Ordering};

struct Counting;

static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

thread_local! {
    /// Whether this thread's allocations are counted: the test's thread and the threads of
    /// its pool (the test harness's own threads are not).
    static COUNTED: Cell<bool> = const { Cell::new(false) };
}

fn count() {
    if COUNTED.with(|c| c.get()) {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
    }
}

// SAFETY: forwards to the system allocator, only counting.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn steps_do_not_allocate() {
    COUNTED.with(|c| c.set(true));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    // once the workers are up (their own start-up allocations are not the time loop's)
    pool.broadcast(|_| COUNTED.with(|c| c.set(true)));
    // (CSPM breaks down at the contact within a few steps of this tube, with or without
    // viscosity; its gathers are those GSPM's linear reconstruction uses)
    let mut variants = vec![Method::paper(Scheme::Sph), Method::paper(Scheme::Gspm)];
    let mut conservative = Method::paper(Scheme::Gspm);
    conservative.gspm_form = GspmForm::Conservative;
    conservative.reconstruction = Reconstruction::Linear;
    conservative.density = DensityForm::Summation;
    variants.push(conservative);
    for k in [16, 100] {
        let scene = RiemannScene::paper(k);
        let material = scene.material();
        for &options in &variants {
            pool.install(|| {
                let mut sim = scene.simulation(&material, options, SearchMethod::Sorted);
                // warm-up: the first step sizes everything; the second takes the leapfrog's
                // general path
                sim.step(scene.dt).unwrap();
                sim.step(scene.dt).unwrap();
                let before = ALLOCATIONS.load(Ordering::Relaxed);
                let steps = 5;
                for _ in 0..steps {
                    sim.step(scene.dt)
                        .unwrap_or_else(|f| panic!("{options:?}: {f:?}"));
                }
                let during = ALLOCATIONS.load(Ordering::Relaxed) - before;
                assert_eq!(
                    during,
                    0,
                    "N = {}, {options:?}: {during} allocations in {steps} steps",
                    scene.particles().len()
                );
            });
        }
    }
}
