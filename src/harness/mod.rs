//! The verification harness: norms, observed orders, gates, charts and reports.

pub mod norms;
