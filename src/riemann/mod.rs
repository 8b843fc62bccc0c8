//! Riemann solvers: the acoustic interface solver GSPM uses between particle pairs (eqs 15-17)
//! and the exact solver used for reference solutions (Toro, chapter 4).

pub mod acoustic;
pub mod exact;
pub mod hllc;
pub mod wave_regions;
