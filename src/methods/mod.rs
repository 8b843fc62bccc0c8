//! Particle methods: the paper's three schemes and their variants, and the extension point
//! for others. Each turns a state into rates `drho/dt`, `dv/dt`, `de/dt` (and `dh/dt` when
//! the smoothing length evolves, eq. 28).
//!
//! - [`Method`] is a built-in method: a [`Scheme`] and its options ([`options`]), with
//!   one canonical name that round-trips through `Display`/`FromStr` ([`grammar`]);
//! - [`registry`] lists the named variants the studies use, with descriptions and references;
//! - [`ParticleMethod`] is what the integrator runs: the built-in methods implement it, and so
//!   can a method of your own;
//! - `sph.rs`, `cspm.rs`, `gspm.rs`, `gsph.rs` hold each scheme's rates (with their counted
//!   [`PairCost`]), `viscosity.rs` Monaghan's viscosity, `pairs.rs` the pair engine they share,
//!   `operators.rs` the static estimates of a field and its derivative (eqs 1-2, 8-9);
//!   SPH's modern options each in a file: `switch.rs` (Morris & Monaghan's viscosity switch),
//!   `conductivity.rs` (Price's artificial conductivity), `grad_h.rs` (adaptive `h` with
//!   grad-h terms).
//!
//! A method never knows about problems or reports: it sees particles, their pairs, a
//! [`crate::material::Material`] for pressure and sound speed, and its options.

mod conduction;
mod conductivity;
mod cost;
mod cspm;
mod denominator;
mod evaluate;
mod grad_h;
pub mod grammar;
mod gsph;
mod gspm;
mod method;
pub mod operators;
pub mod options;
mod pair_once;
pub(crate) mod pairs;
pub mod registry;
mod sph;
mod step_rule;
mod switch;
mod tile;
mod viscosity;
mod workspace;

pub use crate::parallel::{set_wide_simd, wide_simd_enabled};
pub use conductivity::ArtificialConductivity;
pub use cost::PairCost;
pub use evaluate::{RateInputs, evaluate};
pub use grad_h::AdaptiveSmoothing;
pub use method::ParticleMethod;
pub use options::{
    DensityForm, GsphVolume, GspmForm, Method, Reconstruction, RiemannSolver, Scheme,
};
pub use registry::{MethodName, NamedMethod, REGISTRY, UnknownMethod, parse_method};
pub use step_rule::ADAPTIVE_H_COURANT;
pub use switch::ViscositySwitch;
pub use viscosity::{ArtificialViscosity, ViscositySoundSpeed};
pub use workspace::{Rates, Workspace};

pub(crate) use denominator::check_denominators;
pub(crate) use pairs::{
    BLOCK, Outputs4, diagonal_pieces, for_each_block, in_support, per_particle, runs, simd_fn,
};
