//! What the study finds, typed: each section's results ([`Sections`]) and the reading's
//! judgements over them ([`Reading`]), computed by `evaluate` and only formatted by `render`.

use super::reading::Reading;
use super::sections::Sections;

/// The study's results: every section's, in the order the report shows them, and the
/// reading's judgements over them.
#[derive(Debug, Clone)]
pub struct Results {
    /// The sections.
    pub(super) sections: Sections,
    /// What the reading concludes from them.
    pub(super) reading: Reading,
}
