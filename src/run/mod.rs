//! The vocabulary of one `gspm run`: what is asked ([`request`]), what comes back
//! ([`output`], [`summary`]), how files are written ([`atomic`], [`owned_dir`]) and how input
//! files are read ([`bounded_read`], with a cap on their size). The problems
//! ([`crate::problems`]) turn a request into a run and its output.

pub mod atomic;
pub mod bounded_read;
pub mod checksum;
pub mod file_name;
pub mod number;
pub mod output;
pub mod owned_dir;
pub mod provenance;
pub mod request;
pub mod summary;

pub use output::CaseOutput;
pub use request::{InputError, RunRequest, SceneName};
