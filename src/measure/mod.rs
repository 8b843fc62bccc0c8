//! Measurements that do not depend on the problem: error norms over particles and observed
//! orders of convergence with their confidence intervals.

pub mod norms;
pub mod order;
