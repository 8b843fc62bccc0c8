//! Scenes: initial particles, reference solutions and the paper's default parameters.

pub mod discontinuous;
pub mod disorder;
pub mod manufactured;
pub mod shock_tube;
pub mod tnt_slab;
