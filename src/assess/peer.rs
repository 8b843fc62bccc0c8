//! Peer codes' outputs kept in the repository as data (`data/peers/<name>/`, each with its
//! provenance README), and how to read them: which files, which columns, which scene, and
//! which of the harness's methods runs the same scheme.

use super::{AssessRequest, Format, Problem};
use crate::run::SceneName;
use std::path::{Path, PathBuf};

/// A peer code's outputs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peer {
    /// Its folder under `data/peers/`.
    pub name: &'static str,
    /// The scene its outputs are states of.
    pub scene: SceneName,
    /// The particle counts it was run at (one subfolder `n<N>` each).
    pub particles: &'static [usize],
    /// The time of its outputs.
    pub t: f64,
    /// The harness method that runs the same scheme.
    pub twin: &'static str,
    /// The files of one state, in each subfolder.
    pub files: &'static [&'static str],
    /// Their `--columns` mapping.
    pub columns: &'static str,
}

/// Liu & Liu's SPH Fortran code (the book's default shock tube), `f_xv.dat`, `f_state.dat`,
/// `f_other.dat` as its `output.f` writes them: index, x, v / index, mass, rho, p, e /
/// index, itype, h.
pub const LIU_BOOK_FORTRAN: Peer = Peer {
    name: "liu-book-fortran",
    scene: SceneName::ShockTube,
    particles: &[400, 800, 1600, 3200, 6400],
    t: 0.2,
    twin: "sph+book-c",
    files: &["f_xv.dat", "f_state.dat", "f_other.dat"],
    columns: "index=1,x=f_xv.dat:2,v=f_xv.dat:3,m=f_state.dat:2,rho=f_state.dat:3,\
              p=f_state.dat:4,e=f_state.dat:5,h=f_other.dat:3",
};

/// Every peer in the repository's data.
pub const PEERS: &[Peer] = &[LIU_BOOK_FORTRAN];

/// The peer of this name.
pub fn lookup(name: &str) -> Result<&'static Peer, String> {
    PEERS.iter().find(|p| p.name == name).ok_or_else(|| {
        let known: Vec<&str> = PEERS.iter().map(|p| p.name).collect();
        format!("unknown peer '{name}' (known: {})", known.join(", "))
    })
}

/// `data/peers`, from the working directory if it has one, else the crate's.
pub fn data_dir() -> PathBuf {
    let local = PathBuf::from("data/peers");
    if local.is_dir() {
        local
    } else {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("data/peers")
    }
}

impl Peer {
    /// The folder of its state at `n` particles.
    pub fn dir(&self, n: usize) -> PathBuf {
        data_dir().join(self.name).join(format!("n{n}"))
    }

    /// Its state at `n` particles as a record of the pipeline, under its own name: read and
    /// checked now, when a plan is made (its identity is its files' SHA-256,
    /// [`super::Loaded::planned`]); a study reads it back with
    /// [`crate::pipeline::StudyRuns::external_of`].
    pub fn planned_state(
        &self,
        n: usize,
    ) -> Result<crate::pipeline::PlannedRun, super::AssessError> {
        Ok(super::load(&self.request(n))?.planned(self.name))
    }

    /// The `gspm assess` request for its state at `n` particles.
    pub fn request(&self, n: usize) -> AssessRequest {
        AssessRequest {
            t: Some(self.t),
            columns: Some(self.columns.into()),
            format: Some(Format::Whitespace),
            label: Some(self.name.into()),
            ..AssessRequest::new(
                Problem::Scene(self.scene),
                self.files.iter().map(|f| self.dir(n).join(f)).collect(),
            )
        }
    }
}
