//! [`RunRequest`]: everything `gspm run` can set, spelled once. The command line (clap) and
//! the scene files (TOML, [`RunRequest::from_toml`]) fill the same struct; flags given on top
//! of a scene file override it ([`RunRequest::overlay`]). `None` means the scene's default.
//!
//! A scene file, every key optional (unknown keys are rejected with their line):
//!
//! ```toml
//! scene = "shock-tube"          # discontinuous-function, shock-tube, toro-1 ... toro-5, tnt-slab
//! variant = "gspm-muscl"        # any method name (`gspm variants`); [options] override it
//! scheme = "gspm"               # sph, cspm, gspm
//! particles = 400
//! t_end = 0.2
//! snapshots = [0.1]             # each time at most once (a repeat is refused)
//! neighbors = "sorted"          # or "all-pairs"
//! h = 0.015                     # particle scenes; h_ratio = h/dx for the function scene
//! dt = 0.005                    # or cfl = 0.3: the adaptive step C min h / (c + |v|) (not both)
//!
//! [options]                     # scheme options (default: the paper's form of the scheme)
//! viscosity = false
//! viscosity_sound_speed = "physical"   # or "book"
//! density = "continuity"        # summation, normalised, continuity
//! gspm_form = "paper"           # paper, interface-energy, conservative
//! reconstruction = "constant"   # or "linear"
//! riemann_solver = "exact"      # gsph: or "hllc"
//! gsph_volume = "point"         # gsph: or "linear" (Inutsuka's V_ij^2)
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
//! burn_model = "programmed"    # or "beta": programmed plus compression burn (Wilkins 1964)
//! beta_v0 = 6.135e-4           # beta burn: V0 and V_cj in m^3/kg (default 1/rho0, 1/rho_cj)
//! beta_v_cj = 4.489e-4
//! ```

use super::bounded_read::read_bounded_text;
use crate::material::{BurnModelName, BurnSoundSpeed};
use crate::methods::{
    ArtificialViscosity, DensityForm, GsphVolume, GspmForm, Method, Reconstruction, RiemannSolver,
    Scheme, ViscositySoundSpeed, parse_method,
};
use crate::neighbors::SearchMethod;
use clap::builder::{PossibleValuesParser, TypedValueParser};
use serde::{Deserialize, Deserializer, Serialize};
use std::path::Path;

/// The scenes `gspm run` knows; what each is and how it is built is
/// [`crate::problems::scene::kind`]'s table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum SceneName {
    /// Eq. (24) sampled by 40 particles (section 5.1).
    DiscontinuousFunction,
    /// The paper's uneven-layout shock tube (section 5.2).
    ShockTube,
    /// Toro's test 1 (Sod-like) on even particles.
    #[value(name = "toro-1")]
    #[serde(rename = "toro-1")]
    Toro1,
    /// Toro's test 2 (123 problem: two rarefactions, near vacuum).
    #[value(name = "toro-2")]
    #[serde(rename = "toro-2")]
    Toro2,
    /// Toro's test 3 (strong left rarefaction, strong shock).
    #[value(name = "toro-3")]
    #[serde(rename = "toro-3")]
    Toro3,
    /// Toro's test 4 (right-going strong shock from the right).
    #[value(name = "toro-4")]
    #[serde(rename = "toro-4")]
    Toro4,
    /// Toro's test 5 (collision of two shocks' products).
    #[value(name = "toro-5")]
    #[serde(rename = "toro-5")]
    Toro5,
    /// The paper's TNT slab detonation (section 5.3).
    TntSlab,
}

impl SceneName {
    /// Name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            SceneName::DiscontinuousFunction => "discontinuous-function",
            SceneName::ShockTube => "shock-tube",
            SceneName::Toro1 => "toro-1",
            SceneName::Toro2 => "toro-2",
            SceneName::Toro3 => "toro-3",
            SceneName::Toro4 => "toro-4",
            SceneName::Toro5 => "toro-5",
            SceneName::TntSlab => "tnt-slab",
        }
    }

    /// Every scene's name, comma separated.
    pub fn names() -> String {
        <Self as clap::ValueEnum>::value_variants()
            .iter()
            .map(|s| s.name())
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// Bad input to a run: reported with exit code 2, before any work or output.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InputError {
    /// A value outside its allowed range.
    #[error("{name} = {value} is not allowed: {allowed}")]
    OutOfRange {
        /// The parameter.
        name: String,
        /// What was given.
        value: String,
        /// What is allowed.
        allowed: String,
    },
    /// An option that does not apply to this scene.
    #[error("{option} does not apply to scene {scene}")]
    NotApplicable {
        /// The option.
        option: String,
        /// The scene.
        scene: String,
    },
    /// A method that this scene cannot run.
    #[error("method {method} cannot run on scene {scene}: {reason}")]
    MethodNotApplicable {
        /// The method's name.
        method: String,
        /// The scene.
        scene: String,
        /// Why.
        reason: String,
    },
    /// No scene named by the flags or the scene file.
    #[error(
        "no scene: give one ({}) or a --config file that names it",
        SceneName::names()
    )]
    NoScene,
    /// A scene file that cannot be read or parsed (the message names line and key).
    #[error("scene file {path}: {message}")]
    SceneFile {
        /// The file.
        path: String,
        /// What is wrong.
        message: String,
    },
}

/// The largest scene file read (1 MiB): a scene is a few hundred bytes.
pub const MAX_SCENE_FILE_BYTES: u64 = 1 << 20;

/// The largest particle count a run accepts (about 100 bytes of state and pairs per particle).
pub const MAX_PARTICLES: i64 = 50_000_000;

/// An [`InputError::OutOfRange`].
///
/// A long number is shown in its shortest round-trip form (`1e300`, not 301 digits); integers
/// and ordinary numbers keep their text.
pub fn out_of_range(name: &str, value: impl std::fmt::Display, allowed: &str) -> InputError {
    let text = value.to_string();
    let value = match text.parse::<f64>() {
        Ok(v) if v.is_finite() && text.len() > super::number::CSV_PLAIN_MAX => {
            super::number::shortest(v)
        }
        _ => text,
    };
    InputError::OutOfRange {
        name: name.into(),
        value,
        allowed: allowed.into(),
    }
}

/// A finite number, or a message naming the text.
pub fn finite_number(text: &str) -> Result<f64, String> {
    let v: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("'{text}' is not a number"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("'{text}' is not finite"))
    }
}

/// A snapshot time with the text the user wrote (the file name `t_<text>.csv` uses it).
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    /// As written (a scene file's number as Rust prints it).
    pub text: String,
    /// The time.
    pub t: f64,
}

impl Snapshot {
    /// Read one snapshot time from the command line.
    pub fn parse(text: &str) -> Result<Self, String> {
        Ok(Self {
            t: finite_number(text)?,
            text: text.trim().to_string(),
        })
    }
}

impl<'de> Deserialize<'de> for Snapshot {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let t = f64::deserialize(d)?;
        Ok(Self {
            text: format!("{t}"),
            t,
        })
    }
}

fn method_name(text: &str) -> Result<Method, String> {
    parse_method(text).map_err(|e| e.to_string())
}

fn on_off() -> impl TypedValueParser<Value = bool> {
    PossibleValuesParser::new(["on", "off"]).map(|s| s == "on")
}

/// Everything `gspm run` can set (see the module docs for the scene-file form).
#[derive(Debug, Clone, PartialEq, Default, clap::Args, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunRequest {
    /// The scene (may come from --config instead).
    pub scene: Option<SceneName>,
    /// A method by name: any registered variant (`gspm variants`) or any name the grammar
    /// builds, e.g. gspm-conservative-muscl+summation; --scheme and the option flags override
    /// it.
    #[arg(long, value_parser = method_name)]
    pub variant: Option<Method>,
    /// The scheme [default: gspm].
    #[arg(long)]
    pub scheme: Option<Scheme>,
    /// Number of particles (shock tube: a multiple of 400; Toro tests: per unit length;
    /// tnt-slab: 40 to 1e6, dt = 1e-9 (1000/N) s).
    #[arg(long, allow_negative_numbers = true)]
    pub particles: Option<i64>,
    /// End time in seconds.
    #[arg(long, value_parser = finite_number, allow_negative_numbers = true)]
    pub t_end: Option<f64>,
    /// Snapshot times, comma separated; each writes DIR/t_<T>.csv with T as written. Each
    /// time at most once: a time given twice (also as 0.1 and 0.10) is refused.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true, value_parser = Snapshot::parse)]
    #[serde(default)]
    pub snapshots: Vec<Snapshot>,
    /// Pair search [default: sorted].
    #[arg(long)]
    pub neighbors: Option<SearchMethod>,
    /// h / dx (function scene; tnt-slab: h0 / dx).
    #[arg(long, value_parser = finite_number, allow_negative_numbers = true)]
    pub h_ratio: Option<f64>,
    /// Smoothing length override (particle scenes).
    #[arg(long, value_parser = finite_number, allow_negative_numbers = true)]
    pub h: Option<f64>,
    /// Time step override.
    #[arg(long, value_parser = finite_number, allow_negative_numbers = true)]
    pub dt: Option<f64>,
    /// An adaptive step instead of the fixed one: dt = C min_i h_i / (c_i + |v_i|) before
    /// each step, C in (0, 1] (Riemann scenes; not with --dt).
    #[arg(long, value_parser = finite_number, allow_negative_numbers = true, conflicts_with = "dt")]
    pub cfl: Option<f64>,
    /// Allow more than 1e8 steps (a larger t_end / dt is refused without it).
    #[arg(long)]
    pub max_steps: Option<u64>,
    /// Scheme options.
    #[command(flatten)]
    #[serde(default)]
    pub options: OptionsRequest,
    /// Gas and initial states (scene files only).
    #[command(flatten)]
    #[serde(default)]
    pub gas: GasRequest,
    /// TNT slab: JWL set, energy and burn.
    #[command(flatten)]
    #[serde(default)]
    pub detonation: DetonationRequest,
}

/// Scheme options; each overrides the variant's (or the scheme's paper form).
#[derive(Debug, Clone, PartialEq, Default, clap::Args, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OptionsRequest {
    /// Artificial viscosity (default: the scheme's paper form: on for SPH, off for CSPM/GSPM).
    #[arg(long, value_parser = on_off())]
    pub viscosity: Option<bool>,
    /// Sound speed in the viscosity (book = sqrt((gamma-1) e), Liu & Liu's code).
    #[arg(long)]
    pub viscosity_sound_speed: Option<ViscositySoundSpeed>,
    /// Density form (default: summation for SPH, continuity for CSPM/GSPM).
    #[arg(long)]
    pub density: Option<DensityForm>,
    /// GSPM variant.
    #[arg(long)]
    pub gspm_form: Option<GspmForm>,
    /// GSPM interface reconstruction (constant = the paper's, linear = limited MUSCL-type;
    /// for gsph, linear = Inutsuka's second-order states).
    #[arg(long)]
    pub reconstruction: Option<Reconstruction>,
    /// GSPH Riemann solver.
    #[arg(long)]
    pub riemann_solver: Option<RiemannSolver>,
    /// GSPH specific-volume interpolation (point = 1/rho^2, linear = Inutsuka's V_ij^2).
    #[arg(long)]
    pub gsph_volume: Option<GsphVolume>,
}

/// Gas and initial states of a Riemann scene (scene files only).
#[derive(Debug, Clone, PartialEq, Default, clap::Args, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GasRequest {
    /// Ratio of specific heats.
    #[arg(skip)]
    pub gamma: Option<f64>,
    /// Left state `[rho, v, p]`.
    #[arg(skip)]
    #[serde(default, deserialize_with = "three_values")]
    pub left: Option<[f64; 3]>,
    /// Right state `[rho, v, p]`.
    #[arg(skip)]
    #[serde(default, deserialize_with = "three_values")]
    pub right: Option<[f64; 3]>,
}

/// A state `[rho, v, p]`: exactly three numbers, never a longer list cut to three.
fn three_values<'de, D: Deserializer<'de>>(d: D) -> Result<Option<[f64; 3]>, D::Error> {
    let values = Vec::<f64>::deserialize(d)?;
    <[f64; 3]>::try_from(values.as_slice())
        .map(Some)
        .map_err(|_| {
            serde::de::Error::custom(format!(
                "a state is three numbers [rho, v, p], not {}",
                values.len()
            ))
        })
}

impl GasRequest {
    /// Whether anything is set.
    pub fn any(&self) -> bool {
        *self != Self::default()
    }
}

/// The TNT-slab parameters; `None` means the paper's value.
#[derive(Debug, Clone, PartialEq, Default, clap::Args, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DetonationRequest {
    /// tnt-slab: JWL set A,B,R1,R2,OMEGA,RHO0 in SI units (default LLNL TNT).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true, value_parser = finite_number)]
    pub jwl: Option<Vec<f64>>,
    /// tnt-slab: detonation energy e0 in J/kg (default 4.29e6).
    #[arg(long, value_parser = finite_number, allow_negative_numbers = true)]
    pub e0: Option<f64>,
    /// tnt-slab: programmed-burn front speed D in m/s (default 6930).
    #[arg(long, value_parser = finite_number, allow_negative_numbers = true)]
    pub detonation_speed: Option<f64>,
    /// tnt-slab: detonation point in m, inside [-0.1, 0.1] (default 0).
    #[arg(long, value_parser = finite_number, allow_negative_numbers = true)]
    pub detonation_point: Option<f64>,
    /// tnt-slab: burn ramp width in particle spacings (default 1.5).
    #[arg(long, value_parser = finite_number, allow_negative_numbers = true)]
    pub burn_cells: Option<f64>,
    /// tnt-slab: sound speed of partly burnt particles (frozen = of F p_JWL, products = of p_JWL).
    #[arg(long)]
    pub burn_sound_speed: Option<BurnSoundSpeed>,
    /// tnt-slab: burn model (programmed = the paper's; beta = programmed plus compression burn).
    #[arg(long)]
    pub burn_model: Option<BurnModelName>,
    /// tnt-slab, beta burn: initial specific volume V0 in m^3/kg (default 1/rho0).
    #[arg(long, value_parser = finite_number, allow_negative_numbers = true)]
    pub beta_v0: Option<f64>,
    /// tnt-slab, beta burn: specific volume V_cj in m^3/kg at which the burn completes
    /// (default 1/rho_cj of the JWL set).
    #[arg(long, value_parser = finite_number, allow_negative_numbers = true)]
    pub beta_v_cj: Option<f64>,
}

impl DetonationRequest {
    /// Whether anything is set.
    pub fn any(&self) -> bool {
        *self != Self::default()
    }
}

/// Where in a scene file each snapshot time is written.
#[derive(Deserialize)]
struct SnapshotSpans {
    #[serde(default)]
    snapshots: Vec<toml::Spanned<f64>>,
}

/// `base` where `over` is `None`.
fn or<T>(over: Option<T>, base: Option<T>) -> Option<T> {
    over.or(base)
}

impl RunRequest {
    /// Parse scene-file text. A snapshot time keeps the text the file wrote it with, so its
    /// file `t_<text>.csv` is named as the same time given by `--snapshots` would be.
    pub fn from_toml(text: &str) -> Result<Self, String> {
        let mut req: Self = toml::from_str(text).map_err(|e| e.to_string())?;
        let spans: SnapshotSpans = toml::from_str(text).map_err(|e| e.to_string())?;
        for (snapshot, span) in req.snapshots.iter_mut().zip(spans.snapshots) {
            snapshot.text = text[span.span()].trim().to_string();
        }
        Ok(req)
    }

    /// Read and parse a scene file (a regular file of at most [`MAX_SCENE_FILE_BYTES`], read
    /// through [`read_bounded_text`]).
    pub fn load(path: &Path) -> Result<Self, InputError> {
        let shown = path.display().to_string();
        let text = read_bounded_text(path, MAX_SCENE_FILE_BYTES, "a scene file").map_err(|e| {
            InputError::SceneFile {
                path: shown.clone(),
                message: e.reason.to_string(),
            }
        })?;
        Self::from_toml(&text).map_err(|message| InputError::SceneFile {
            path: shown,
            message,
        })
    }

    /// This request with every value that `over` sets replaced by `over`'s (flags on top of a
    /// scene file).
    pub fn overlay(self, over: RunRequest) -> RunRequest {
        let (o, d) = (over.options, over.detonation);
        let (so, sd) = (self.options, self.detonation);
        RunRequest {
            scene: or(over.scene, self.scene),
            variant: or(over.variant, self.variant),
            scheme: or(over.scheme, self.scheme),
            particles: or(over.particles, self.particles),
            t_end: or(over.t_end, self.t_end),
            snapshots: if over.snapshots.is_empty() {
                self.snapshots
            } else {
                over.snapshots
            },
            neighbors: or(over.neighbors, self.neighbors),
            h_ratio: or(over.h_ratio, self.h_ratio),
            h: or(over.h, self.h),
            // a step given on top of a scene file replaces its step, of either kind
            dt: if over.cfl.is_some() {
                None
            } else {
                or(over.dt, self.dt)
            },
            cfl: if over.dt.is_some() {
                None
            } else {
                or(over.cfl, self.cfl)
            },
            max_steps: or(over.max_steps, self.max_steps),
            options: OptionsRequest {
                viscosity: or(o.viscosity, so.viscosity),
                viscosity_sound_speed: or(o.viscosity_sound_speed, so.viscosity_sound_speed),
                density: or(o.density, so.density),
                gspm_form: or(o.gspm_form, so.gspm_form),
                reconstruction: or(o.reconstruction, so.reconstruction),
                riemann_solver: or(o.riemann_solver, so.riemann_solver),
                gsph_volume: or(o.gsph_volume, so.gsph_volume),
            },
            gas: GasRequest {
                gamma: or(over.gas.gamma, self.gas.gamma),
                left: or(over.gas.left, self.gas.left),
                right: or(over.gas.right, self.gas.right),
            },
            detonation: DetonationRequest {
                jwl: or(d.jwl, sd.jwl),
                e0: or(d.e0, sd.e0),
                detonation_speed: or(d.detonation_speed, sd.detonation_speed),
                detonation_point: or(d.detonation_point, sd.detonation_point),
                burn_cells: or(d.burn_cells, sd.burn_cells),
                burn_sound_speed: or(d.burn_sound_speed, sd.burn_sound_speed),
                burn_model: or(d.burn_model, sd.burn_model),
                beta_v0: or(d.beta_v0, sd.beta_v0),
                beta_v_cj: or(d.beta_v_cj, sd.beta_v_cj),
            },
        }
    }

    /// The method: the variant (default: the scheme's paper form, GSPM by default), then
    /// `--scheme` (which starts again from that scheme's paper form) and each option flag.
    pub fn method(&self) -> Method {
        let mut method = match (self.variant, self.scheme) {
            (Some(v), None) => v,
            (Some(v), Some(s)) if v.scheme == s => v,
            (_, scheme) => Method::paper(scheme.unwrap_or(Scheme::Gspm)),
        };
        let o = &self.options;
        if let Some(on) = o.viscosity {
            method.viscosity = on.then(ArtificialViscosity::default);
        }
        if let (Some(sound), Some(v)) = (o.viscosity_sound_speed, method.viscosity.as_mut()) {
            v.sound_speed = sound;
        }
        if let Some(d) = o.density {
            method.density = d;
        }
        if let Some(f) = o.gspm_form {
            method.gspm_form = f;
        }
        if let Some(r) = o.reconstruction {
            method.reconstruction = r;
        }
        if let Some(r) = o.riemann_solver {
            method.riemann = r;
        }
        if let Some(v) = o.gsph_volume {
            method.volume = v;
        }
        method
    }

    /// The snapshot times, ascending and without repeats.
    pub fn snapshot_times(&self) -> Vec<f64> {
        let mut times: Vec<f64> = self.snapshots.iter().map(|s| s.t).collect();
        times.sort_by(f64::total_cmp);
        times.dedup();
        times
    }
}
