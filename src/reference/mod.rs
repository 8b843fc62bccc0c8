//! Whole-field exact solutions the harness compares against.

pub mod detonation;
pub mod manufactured;
