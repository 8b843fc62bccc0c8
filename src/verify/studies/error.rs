//! What can stop a study: a parameter it cannot use (found when the catalog loads), an exact
//! reference that refuses a case the study needs, or a run that does not repeat.

use crate::problems::tnt_slab::reference::DetonationError;
use crate::riemann::exact::RiemannError;

/// Why a study could not produce its result.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// A parameter the study cannot use; the message names the key.
    #[error("{0}")]
    Parameter(String),
    /// The exact Riemann solver refused a case the study needs.
    #[error("{case}: {source}")]
    Riemann {
        /// The case (a problem or a printed test).
        case: String,
        /// The solver's reason.
        #[source]
        source: RiemannError,
    },
    /// The exact detonation reference cannot be built for the study's scene.
    #[error(transparent)]
    Detonation(#[from] DetonationError),
    /// A run the study read is not one it declared, or it panicked.
    #[error(transparent)]
    Run(#[from] crate::pipeline::UndeclaredRun),
    /// The metrics the study wrote are not the ones it declares (a defect of the study).
    #[error("the study's metrics and its declaration disagree (a defect of the study): {0}")]
    Metrics(String),
    /// A run that must repeat bit for bit did not.
    #[error("{0}")]
    NotRepeatable(&'static str),
}

impl StudyError {
    /// A [`StudyError::Parameter`].
    pub fn parameter(message: impl Into<String>) -> Self {
        Self::Parameter(message.into())
    }
}
