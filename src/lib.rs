//! # gspm
//!
//! A verification-first harness for particle methods on 1D shock and detonation problems:
//! traditional SPH, the corrective smoothed particle method (CSPM) and the Godunov-type CSPM
//! (GSPM) of Zhang & Zhang (2022), beside exact references and the measurements that judge them.
//!
//! Data flows one way: [`scenes`] build particles, [`methods`] turn a state into rates (using
//! [`neighbors`], [`kernel`], [`eos`], [`riemann`]), the integrator advances them, and the
//! [`harness`] compares snapshots with [`reference`] solutions and writes reports.
#![warn(missing_docs)]

pub mod eos;
pub mod failure;
pub mod harness;
pub mod integrator;
pub mod kernel;
pub mod material;
pub mod methods;
pub mod neighbors;
pub mod parallel;
pub mod particles;
pub mod reference;
pub mod riemann;
pub mod scenes;
