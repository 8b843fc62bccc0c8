//! The verification harness: runs, norms, observed orders, gates, charts and reports.

pub mod cases;
pub mod catalog;
pub mod class_grid;
pub mod performance;
pub mod plot;
pub mod report;
pub mod stability;
pub mod studies;
pub mod tnt_case;
pub mod verify;
