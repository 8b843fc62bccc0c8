//! # gspm
//!
//! A verification-first harness for particle methods on 1D shock and detonation problems:
//! traditional SPH, the corrective smoothed particle method (CSPM) and the Godunov-type CSPM
//! (GSPM) of Zhang & Zhang (2022), beside exact references and the measurements that judge them.
//!
//! Data flows one way, and no module imports one above it:
//!
//! 1. the numerical core: [`kernel`], [`particles`], [`neighbors`], [`parallel`], [`eos`],
//!    [`riemann`], [`material`], [`failure`];
//! 2. [`methods`]: the schemes, their options, names and registry, and the
//!    [`methods::ParticleMethod`] extension point;
//! 3. [`integrator`]: the leapfrog that advances a state with a method;
//! 4. [`measure`]: norms and observed orders, whatever the problem;
//! 5. [`run`]: what a run is asked ([`run::RunRequest`]) and what it hands back;
//! 6. [`problems`]: each scene with its particles, material, exact reference, measurements,
//!    validation and its case of `gspm run`;
//! 7. [`report`]: the report builder, markdown tables and SVG charts;
//! 8. [`evaluation`]: every verdict, order fit, ranking and classification, which the
//!    studies only call;
//! 9. [`assess`]: another program's particle state measured as a run's own is;
//! 10. [`verify`]: the catalog, its studies ([`verify::studies`]), gates and claims;
//! 11. [`performance`]: the hot path timed on this machine.
//!
//! The binary's command line (`src/cli/`, one file per subcommand) sits on top.
#![warn(missing_docs)]

pub mod assess;
pub mod eos;
pub mod evaluation;
pub mod failure;
pub mod integrator;
pub mod kernel;
pub mod lanes;
pub mod material;
pub mod measure;
pub mod methods;
pub mod neighbors;
pub mod parallel;
pub mod particles;
pub mod performance;
pub mod pipeline;
pub mod problems;
pub mod report;
pub mod riemann;
pub mod run;
pub mod verify;
