//! A fault-injection point for the tests of the commit protocol: with
//! `GSPM_TEST_ABORT_AT_STEP=K` in the environment, the process aborts (as SIGKILL would end
//! it: no destructor, no clean-up) at the K-th file-system change of its commits, counted
//! from 1. Without the variable a point costs one load of a cached value.

use std::sync::OnceLock;
use std::sync::atomic::{AtomicU64, Ordering};

/// The environment variable that names the step to abort at.
pub const VARIABLE: &str = "GSPM_TEST_ABORT_AT_STEP";

static STEPS: AtomicU64 = AtomicU64::new(0);

fn abort_at() -> Option<u64> {
    static AT: OnceLock<Option<u64>> = OnceLock::new();
    *AT.get_or_init(|| std::env::var(VARIABLE).ok()?.parse().ok())
}

/// One file-system change of a commit is done.
pub fn point() {
    if let Some(at) = abort_at()
        && STEPS.fetch_add(1, Ordering::Relaxed) + 1 == at
    {
        std::process::abort();
    }
}
