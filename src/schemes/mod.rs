//! The three particle schemes of the paper.

use serde::{Deserialize, Serialize};

/// A particle scheme: how field values and derivatives are estimated from neighbours.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Scheme {
    /// Traditional SPH (eqs 1-2; Liu & Liu's shock-tube formulation).
    Sph,
    /// Corrective smoothed particle method (eqs 8-13).
    Cspm,
    /// Godunov-type CSPM (eqs 15-23).
    Gspm,
}

impl Scheme {
    /// All schemes, in the paper's order.
    pub const ALL: [Scheme; 3] = [Scheme::Sph, Scheme::Cspm, Scheme::Gspm];

    /// The name used on the command line and in files.
    pub fn name(self) -> &'static str {
        match self {
            Scheme::Sph => "sph",
            Scheme::Cspm => "cspm",
            Scheme::Gspm => "gspm",
        }
    }
}

impl std::fmt::Display for Scheme {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}
