//! Measurements that do not depend on the problem: error norms over particles, observed
//! orders of convergence with their confidence intervals, and the classes of a run (ok,
//! oscillatory, broke down), which [`crate::evaluation::classification`] assigns.

pub mod coverage;
pub mod norms;
pub mod order;
pub mod stability;
