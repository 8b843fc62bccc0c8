//! Problems as units: each scene with its initial particles, material, default step and end
//! time, exact reference, measurements and validation, under one stem.
//!
//! - [`discontinuous_function`]: eq. (24) sampled by particles (section 5.1), static;
//! - [`riemann_tube`]: the paper's uneven shock tube (section 5.2) and Toro's tests 1-5, with
//!   the exact Riemann solution and the shock measurements;
//! - [`tnt_slab`]: the TNT slab (section 5.3), JWL with a programmed burn, the exact C-J +
//!   Taylor-wave reference and the detonation measurements;
//! - [`manufactured`]: manufactured smooth solutions with their source terms;
//! - [`disorder`]: seeded jitter of any layout.
//!
//! [`scene`] is the table of the scenes by name: what each is and how it is built.
//! [`prepare`] validates a [`crate::run::RunRequest`] into a [`Prepared`] case of one of them.

mod case;
pub mod discontinuous_function;
pub mod disorder;
pub mod manufactured;
mod problem;
pub mod resources;
pub mod riemann_tube;
pub mod scene;
pub mod tnt_slab;

pub use case::{Case, Prepared, prepare};
pub use problem::Problem;
pub use scene::refuses;
