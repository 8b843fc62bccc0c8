//! Scene files for `gspm run --config FILE`: every parameter of a run in TOML. Flags given on
//! the command line override the file. Unknown keys are rejected with their line.
//!
//! ```toml
//! scene = "shock-tube"          # discontinuous-function, shock-tube, toro-1 ... toro-5
//! scheme = "gspm"               # sph, cspm, gspm
//! particles = 400
//! t_end = 0.2
//! snapshots = [0.1]
//! neighbors = "sorted"          # or "all-pairs"
//! h = 0.015                     # particle scenes; h_ratio = h/dx for the function scene
//! dt = 0.005
//!
//! [options]                     # scheme options (default: the paper's form of the scheme)
//! viscosity = false
//! viscosity_sound_speed = "physical"   # or "book"
//! density = "continuity"        # summation, normalised, continuity
//! gspm_form = "paper"           # paper, interface-energy, conservative
//! reconstruction = "constant"   # or "linear"
//!
//! [gas]                         # Riemann scenes: ideal gas and the two initial states
//! gamma = 1.4
//! left = [1.0, 0.0, 1.0]        # rho, v, p
//! right = [0.25, 0.0, 0.1795]
//!
//! [detonation]                  # tnt-slab: JWL set, energy and programmed burn
//! jwl = [3.712e11, 3.231e9, 4.15, 0.95, 0.30, 1630.0]   # A, B, R1, R2, omega, rho0
//! e0 = 4.29e6
//! detonation_speed = 6930.0
//! detonation_point = 0.0
//! burn_cells = 1.5
//! burn_sound_speed = "frozen"
//! ```

use super::cases::{CaseRequest, SceneName};
use super::tnt_case::DetonationRequest;
use crate::material::BurnSoundSpeed;
use crate::methods::{DensityForm, GspmForm, Reconstruction, Scheme, ViscositySoundSpeed};
use crate::neighbors::SearchMethod;
use serde::Deserialize;
use std::path::Path;

/// Scheme options of a scene file.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OptionsTable {
    /// Artificial viscosity on or off.
    pub viscosity: Option<bool>,
    /// Sound speed in the viscosity.
    pub viscosity_sound_speed: Option<ViscositySoundSpeed>,
    /// Density form.
    pub density: Option<DensityForm>,
    /// GSPM variant.
    pub gspm_form: Option<GspmForm>,
    /// GSPM reconstruction.
    pub reconstruction: Option<Reconstruction>,
}

/// Gas and initial states of a Riemann scene.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GasTable {
    /// Ratio of specific heats.
    pub gamma: Option<f64>,
    /// Left state `[rho, v, p]`.
    pub left: Option<[f64; 3]>,
    /// Right state `[rho, v, p]`.
    pub right: Option<[f64; 3]>,
}

/// TNT-slab parameters of a scene file.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DetonationTable {
    /// JWL set `[A, B, R1, R2, omega, rho0]` (SI).
    pub jwl: Option<Vec<f64>>,
    /// Detonation energy `e0` (J/kg).
    pub e0: Option<f64>,
    /// Programmed-burn front speed `D` (m/s).
    pub detonation_speed: Option<f64>,
    /// Detonation point (m).
    pub detonation_point: Option<f64>,
    /// Burn ramp width in particle spacings.
    pub burn_cells: Option<f64>,
    /// Sound speed of partly burnt particles.
    pub burn_sound_speed: Option<BurnSoundSpeed>,
}

/// A scene file.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    /// Scene.
    pub scene: Option<SceneName>,
    /// Scheme.
    pub scheme: Option<Scheme>,
    /// Particle count.
    pub particles: Option<i64>,
    /// End time.
    pub t_end: Option<f64>,
    /// Snapshot times.
    pub snapshots: Option<Vec<f64>>,
    /// Pair search.
    pub neighbors: Option<SearchMethod>,
    /// Smoothing length (particle scenes).
    pub h: Option<f64>,
    /// `h / dx` (function scene).
    pub h_ratio: Option<f64>,
    /// Time step.
    pub dt: Option<f64>,
    /// Scheme options.
    #[serde(default)]
    pub options: OptionsTable,
    /// Gas and states.
    #[serde(default)]
    pub gas: GasTable,
    /// TNT slab: JWL set, energy, burn.
    #[serde(default)]
    pub detonation: DetonationTable,
}

/// A scene file that cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    /// Missing or unreadable.
    #[error("scene file {path}: {source}")]
    Io {
        /// The path.
        path: String,
        /// The error.
        source: std::io::Error,
    },
    /// Not valid, or with unknown keys or wrong types (the message names line and key).
    #[error("scene file {path}: {message}")]
    Malformed {
        /// The path.
        path: String,
        /// The parser's message.
        message: String,
    },
}

impl SceneFile {
    /// Parse scene-file text.
    pub fn parse(text: &str) -> Result<Self, String> {
        toml::from_str(text).map_err(|e| e.to_string())
    }

    /// Read and parse a scene file.
    pub fn load(path: &Path) -> Result<Self, ConfigError> {
        let shown = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Io {
            path: shown.clone(),
            source,
        })?;
        Self::parse(&text).map_err(|message| ConfigError::Malformed {
            path: shown,
            message,
        })
    }

    /// The run this file describes.
    pub fn to_request(&self) -> CaseRequest {
        CaseRequest {
            scene: self.scene,
            scheme: self.scheme,
            particles: self.particles,
            t_end: self.t_end,
            snapshots: self
                .snapshots
                .iter()
                .flatten()
                .map(|t| (format!("{t}"), *t))
                .collect(),
            neighbors: self.neighbors.unwrap_or_default(),
            h_ratio: self.h_ratio,
            h: self.h,
            dt: self.dt,
            viscosity: self.options.viscosity,
            viscosity_sound_speed: self.options.viscosity_sound_speed,
            density: self.options.density,
            gspm_form: self.options.gspm_form,
            reconstruction: self.options.reconstruction,
            gamma: self.gas.gamma,
            left: self.gas.left,
            right: self.gas.right,
            detonation: DetonationRequest {
                jwl: self.detonation.jwl.clone(),
                e0: self.detonation.e0,
                detonation_speed: self.detonation.detonation_speed,
                detonation_point: self.detonation.detonation_point,
                burn_cells: self.detonation.burn_cells,
                burn_sound_speed: self.detonation.burn_sound_speed,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::harness::cases::prepare;
    use proptest::prelude::*;

    #[test]
    fn unknown_keys_name_their_line() {
        let err =
            SceneFile::parse("scene = \"shock-tube\"\n\n[options]\nviscosty = true\n").unwrap_err();
        assert!(err.contains("line 4") && err.contains("viscosty"), "{err}");
        let err = SceneFile::parse("scene = \"shock-tub\"\n").unwrap_err();
        assert!(err.contains("shock-tub"), "{err}");
    }

    #[test]
    fn a_full_file_parses() {
        let f = SceneFile::parse(
            "scene = \"shock-tube\"\nscheme = \"sph\"\nparticles = 800\nt_end = 0.1\nsnapshots = [0.05]\n\
             neighbors = \"all-pairs\"\nh = 0.01\ndt = 0.001\n[options]\nviscosity = true\n\
             viscosity_sound_speed = \"book\"\ndensity = \"summation\"\ngspm_form = \"conservative\"\n\
             reconstruction = \"linear\"\n[gas]\ngamma = 1.6\nleft = [1.0, 0.0, 1.0]\nright = [0.5, 0.0, 0.2]\n",
        )
        .unwrap();
        let req = f.to_request();
        assert_eq!(req.particles, Some(800));
        assert_eq!(req.snapshots, vec![("0.05".to_string(), 0.05)]);
        assert!(prepare(&req).is_ok());
    }

    fn fragment() -> impl Strategy<Value = String> {
        let key = prop::sample::select(vec![
            "scene",
            "scheme",
            "particles",
            "t_end",
            "snapshots",
            "neighbors",
            "h",
            "h_ratio",
            "dt",
            "bogus",
        ]);
        let value = prop_oneof![
            any::<i64>().prop_map(|v| v.to_string()),
            any::<f64>().prop_map(|v| format!("{v:e}")),
            prop::sample::select(vec![
                "\"shock-tube\"",
                "\"discontinuous-function\"",
                "\"toro-3\"",
                "\"sph\"",
                "\"gspm\"",
                "nan",
                "inf",
                "-inf",
                "[0.1, 0.2]",
                "[]",
                "[-1.0]",
                "\"\"",
                "true",
                "{ a = 1 }",
            ])
            .prop_map(str::to_string),
        ];
        (key, value).prop_map(|(k, v)| format!("{k} = {v}\n"))
    }

    fn table_fragment() -> impl Strategy<Value = String> {
        let table = prop::sample::select(vec!["[options]\n", "[gas]\n", "[nothing]\n"]);
        let key = prop::sample::select(vec![
            "viscosity",
            "density",
            "gamma",
            "left",
            "right",
            "gspm_form",
            "x",
        ]);
        let value = prop::sample::select(vec![
            "true",
            "\"summation\"",
            "1.0",
            "0.5",
            "-2",
            "nan",
            "[1.0, 0.0, 1.0]",
            "[0.0, 0.0, -1.0]",
            "[1e308, 1e308, 1e308]",
            "\"linear\"",
            "[1.0]",
        ]);
        (table, key, value).prop_map(|(t, k, v)| format!("{t}{k} = {v}\n"))
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(2000))]

        /// Random scene files never panic the parser or the validation.
        #[test]
        fn random_scene_files_never_panic(
            top in prop::collection::vec(fragment(), 0..8),
            tables in prop::collection::vec(table_fragment(), 0..3),
            garbage in "[ -~]{0,40}",
        ) {
            let text = format!("{}{}{}", top.concat(), tables.concat(), garbage);
            if let Ok(file) = SceneFile::parse(&text) {
                let _ = prepare(&file.to_request());
            }
        }

        /// Random numeric settings never panic the validation.
        #[test]
        fn random_numbers_never_panic(
            particles in any::<i64>(), t_end in any::<f64>(), h in any::<f64>(), dt in any::<f64>(),
            gamma in any::<f64>(), rho in any::<f64>(), p in any::<f64>(), scene in 0usize..7,
        ) {
            let scenes = [SceneName::DiscontinuousFunction, SceneName::ShockTube, SceneName::Toro1, SceneName::Toro2, SceneName::Toro3, SceneName::Toro4, SceneName::Toro5];
            let req = CaseRequest {
                scene: Some(scenes[scene]),
                particles: Some(particles),
                t_end: Some(t_end),
                h: Some(h),
                dt: Some(dt),
                gamma: Some(gamma),
                left: Some([rho, 0.0, p]),
                ..CaseRequest::default()
            };
            let _ = prepare(&req);
        }
    }
}
