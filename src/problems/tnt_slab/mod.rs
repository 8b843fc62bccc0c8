//! The TNT slab of the paper's section 5.3: a 0.2 m slab of TNT detonated in its middle,
//! burnt by a programmed burn, with JWL products (eq. 27).
//!
//! **Layout.** `N` particles (1000 by default, the paper's) at the centres of equal cells on
//! `[-0.1, 0.1]` m, `dx = 0.2/N`, mass `rho0 dx` each (per unit area), all at rest at
//! `rho0 = 1630` kg/m^3 with `e = e0 = 4.29e6` J/kg: the chemical energy is in `e` from
//! `t = 0`, so internal plus kinetic energy must stay constant. Free ends (no boundary
//! particles, no air: nothing reaches the ends before the fronts, at about 14.43 us).
//!
//! **Programmed burn** ([`ProgrammedBurn`]): fronts leave the detonation point `x_d = 0` at
//! `t = 0` and run at `D = 6930` m/s; particle `i` burns with the linear ramp
//! `F_i = clamp((D t - |X_i - x_d|) / w + 1/2, 0, 1)` of its initial position `X_i`, and its
//! pressure is `F_i p_JWL(rho_i, e_i)`. The ramp is centred on the particle (half burnt when
//! the front passes its centre, so the burn neither leads nor lags `D t`), and its width is
//! `w = 1.5 dx` (= `h0`): the 1.5 cells of Wilkins' lighting-time burn as hydrocodes use it
//! (LS-DYNA's `F1 = 2 (t - t_l) D A / (3 V)`, in 1D `(t - t_l) D / (1.5 dx)`). A front takes
//! `w / D` (0.043 us at `N = 1000`, 43 steps) to cross a particle. The two particles next to
//! `x_d` start partly burnt (`F = 1/2 - dx/(2w) = 1/6`): that is the initiation.
//!
//! **Smoothing length** `h0 = 1.5 dx`, evolved by eq. (28) (`dh/dt = -(h/rho) drho/dt`, the
//! SPH continuity estimate, for every scheme).
//!
//! **Time step.** `dt = 1e-9 s` at `N = 1000` (the paper's) and `dt = 1e-9 (1000/N)` s in
//! general, so `dt / dx` and the Courant number `(c + |v|) dt / h` (about 0.03 at the C-J
//! state) are the same at every `N`; `t_end = 14.4` us (the fronts are then 0.2 mm short of the
//! ends), snapshots at 4 and 12 us.
//!
//! **Reference** ([`DetonationReference::with_front_speed`]): the C-J state of this JWL set on
//! its Hugoniot (`p_cj = 20.995` GPa, `rho_cj = 2227.7` kg/m^3, `D_cj = 6928.8` m/s), the Taylor
//! wave along the isentrope through it, and the plateau at rest, with the fronts placed at
//! `D t` (`D` is 1.2 m/s above `D_cj`, so a C-J sliver 0.017 mm wide at 14.4 us lies between
//! the Taylor wave's head and the front).

pub mod case;
pub mod exact_query;
pub mod measure;
pub mod reference;
pub mod region;
mod roots;

use crate::eos::{EosParameterError, Jwl};
use crate::material::{BetaBurn, BurnModel, BurnSoundSpeed, ProgrammedBurn};
use crate::methods::{Method, Scheme};
use crate::particles::Particles;
use crate::problems::tnt_slab::reference::{DetonationError, DetonationReference, chapman_jouguet};

/// The paper's particle count.
pub const PAPER_PARTICLES: usize = 1000;

/// The paper's step at [`PAPER_PARTICLES`] (s).
pub const PAPER_DT: f64 = 1e-9;

/// The burn ramp's width in cells: the 1.5 cells of Wilkins' lighting-time burn as hydrocodes
/// use it (`w = 1.5 dx`).
pub const WILKINS_BURN_CELLS: f64 = 1.5;

/// The initial smoothing length in cells, `h0 = 1.5 dx` (the paper's).
pub const H0_CELLS: f64 = 1.5;

/// The band behind each front kept out of the "behind the front" comparison, in `h0`: two
/// kernel supports, `4 h0`.
pub const FRONT_BAND_H0: f64 = 4.0;

/// The programmed burn's ramp ([`ProgrammedBurn`]) as the reports write it.
pub const BURN_RAMP: &str = "F_i = clamp((D t - |X_i - x_d|)/w + 1/2, 0, 1)";

/// The paper's detonation energy per initial volume as it prints it (GJ/m^3): `rho0 e0`.
pub const PAPER_E0_PER_VOLUME_GJ: f64 = 6.9927;

/// Fewest particles accepted: each half of the slab must hold at least 20. The front is spread
/// over about two kernel supports (`4 h0 = 6 dx`), the comparison region keeps one more such
/// band clear of it, and the plateau and the Taylor wave need particles of their own; with
/// fewer than 20 per half nothing but the smeared front would be left to compare.
pub const MIN_PARTICLES: usize = 40;

/// Most particles accepted (a run of `N` takes `14400 N / 1000` steps of `N` particles).
pub const MAX_PARTICLES: usize = 1_000_000;

/// The particle-count rule in words (for error messages).
pub fn particles_rule() -> String {
    format!(
        "an integer from {MIN_PARTICLES} to {MAX_PARTICLES}: each half of the slab needs at least \
         {} particles, since the front is smeared over two kernel supports (6 dx) and the \
         Taylor wave and the plateau need particles of their own",
        MIN_PARTICLES / 2
    )
}

/// Why a TNT slab cannot be set up.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TntSlabError {
    /// A JWL parameter is not finite and strictly positive.
    #[error("JWL {0}")]
    Jwl(#[from] EosParameterError),
    /// A scene parameter out of range.
    #[error("{name} = {value} is not allowed: {allowed}")]
    OutOfRange {
        /// The parameter.
        name: &'static str,
        /// What was given.
        value: f64,
        /// What is allowed.
        allowed: String,
    },
    /// The reference cannot be built (no C-J point, or `D` too slow).
    #[error("exact detonation reference: {0}")]
    Reference(#[from] DetonationError),
}

/// The TNT slab scene with its parameters (SI units).
#[derive(Debug, Clone, PartialEq)]
pub struct TntSlab {
    /// Products' equation of state (`rho0` is also the initial density).
    pub jwl: Jwl,
    /// Initial specific internal energy, the detonation energy (J/kg).
    pub e0: f64,
    /// Programmed-burn front speed `D` (m/s).
    pub detonation_speed: f64,
    /// Detonation point `x_d` (m), inside the slab.
    pub detonation_point: f64,
    /// The slab `[a, b]` (m).
    pub domain: (f64, f64),
    /// Number of particles.
    pub particles: usize,
    /// Initial smoothing length (m).
    pub h0: f64,
    /// Burn ramp width `w` (m).
    pub burn_width: f64,
    /// Sound speed of partly burnt particles (default: the frozen-`F` adiabatic one).
    pub burn_sound_speed: BurnSoundSpeed,
    /// The burn model (default: the programmed burn alone, the paper's form).
    pub burn_model: BurnModel,
    /// Time step (s).
    pub dt: f64,
    /// End time (s).
    pub t_end: f64,
}

impl Default for TntSlab {
    /// The paper's slab, `N = 1000`.
    fn default() -> Self {
        Self::with_particles(PAPER_PARTICLES)
    }
}

impl TntSlab {
    /// The paper's slab with `n` particles: `h0 = 1.5 dx`, `w = 1.5 dx`, `dt = 1e-9 (1000/n)`.
    /// Not validated (see [`TntSlab::validate`]).
    pub fn with_particles(n: usize) -> Self {
        let domain = (-0.1, 0.1);
        let dx = (domain.1 - domain.0) / n.max(1) as f64;
        Self {
            jwl: Jwl::tnt_llnl(),
            e0: Jwl::TNT_E0,
            detonation_speed: Jwl::TNT_DETONATION_SPEED,
            detonation_point: 0.0,
            domain,
            particles: n,
            h0: H0_CELLS * dx,
            burn_width: WILKINS_BURN_CELLS * dx,
            burn_sound_speed: BurnSoundSpeed::Frozen,
            burn_model: BurnModel::Programmed,
            dt: PAPER_DT * (PAPER_PARTICLES as f64 / n.max(1) as f64),
            t_end: 14.4e-6,
        }
    }

    /// Particle spacing.
    pub fn dx(&self) -> f64 {
        (self.domain.1 - self.domain.0) / self.particles as f64
    }

    /// Check every parameter; the exact reference is built to make sure a C-J point exists,
    /// and returned.
    pub fn validate(&self) -> Result<DetonationReference, TntSlabError> {
        let j = &self.jwl;
        Jwl::new(j.a, j.b, j.r1, j.r2, j.omega, j.rho0)?;
        let positive = |name: &'static str, value: f64| {
            if value.is_finite() && value > 0.0 {
                Ok(())
            } else {
                Err(TntSlabError::OutOfRange {
                    name,
                    value,
                    allowed: "a finite number > 0".into(),
                })
            }
        };
        positive("e0", self.e0)?;
        positive("detonation speed", self.detonation_speed)?;
        positive("h0", self.h0)?;
        positive("burn width", self.burn_width)?;
        positive("dt", self.dt)?;
        positive("t_end", self.t_end)?;
        if !(MIN_PARTICLES..=MAX_PARTICLES).contains(&self.particles) {
            return Err(TntSlabError::OutOfRange {
                name: "particles",
                value: self.particles as f64,
                allowed: particles_rule(),
            });
        }
        let (a, b) = self.domain;
        if !(self.detonation_point.is_finite()
            && self.detonation_point >= a
            && self.detonation_point <= b)
        {
            return Err(TntSlabError::OutOfRange {
                name: "detonation point",
                value: self.detonation_point,
                allowed: format!("a position inside the slab [{a}, {b}] m"),
            });
        }
        if self.dt > self.t_end {
            return Err(TntSlabError::OutOfRange {
                name: "dt",
                value: self.dt,
                allowed: format!("at most t_end = {}", self.t_end),
            });
        }
        if let BurnModel::Beta(beta) = self.burn_model {
            validate_beta(&beta)?;
        }
        let d_cj = chapman_jouguet(&self.jwl, self.e0)?.d;
        if self.detonation_speed < d_cj {
            return Err(TntSlabError::OutOfRange {
                name: "detonation speed",
                value: self.detonation_speed,
                allowed: format!(
                    "at least the C-J detonation speed D_cj = {d_cj} m/s of this JWL set and e0 \
                     (a programmed front slower than D_cj has no steady detonation behind it)"
                ),
            });
        }
        Ok(self.reference()?)
    }

    /// The compression burn that is complete at this JWL set's C-J density:
    /// `V0 = 1/rho0`, `V_cj = 1/rho_cj`.
    pub fn beta_at_cj(&self) -> Result<BetaBurn, DetonationError> {
        let cj = chapman_jouguet(&self.jwl, self.e0)?;
        Ok(BetaBurn {
            v0: 1.0 / self.jwl.rho0,
            v_cj: 1.0 / cj.rho,
        })
    }

    /// Initial particles: cell centres, at rest, `rho0`, `e0`, `h0` (`p`, `c` are filled by
    /// the material).
    pub fn particles(&self) -> Particles {
        let n = self.particles;
        let dx = self.dx();
        let mut s = Particles::zeros(n);
        for i in 0..n {
            s.x[i] = self.domain.0 + (i as f64 + 0.5) * dx;
            s.m[i] = self.jwl.rho0 * dx;
            s.rho[i] = self.jwl.rho0;
            s.e[i] = self.e0;
            s.h[i] = self.h0;
        }
        s
    }

    /// The programmed burn for [`TntSlab::particles`].
    pub fn material(&self) -> ProgrammedBurn {
        ProgrammedBurn {
            jwl: self.jwl,
            detonation_point: self.detonation_point,
            speed: self.detonation_speed,
            width: self.burn_width,
            initial_x: self.particles().x,
            sound_speed: self.burn_sound_speed,
            model: self.burn_model,
            memo: Default::default(),
        }
    }

    /// The exact reference centred on `x = 0` (sample it at `x - x_d`).
    pub fn reference(&self) -> Result<DetonationReference, DetonationError> {
        DetonationReference::with_front_speed(self.jwl, self.e0, self.detonation_speed)
    }

    /// The scheme in the paper's form with `h` evolved by eq. (28).
    pub fn options(scheme: Scheme) -> Method {
        with_h_update(Method::paper(scheme))
    }

    /// When the front reaches the left and right ends.
    pub fn arrival_at_ends(&self) -> (f64, f64) {
        let (a, b) = self.domain;
        (
            (self.detonation_point - a) / self.detonation_speed,
            (b - self.detonation_point) / self.detonation_speed,
        )
    }

    /// The scene's nominal smoothing length `h0 = 1.5 dx` ([`H0_CELLS`]), which fixes every
    /// measurement region. [`TntSlab::h0`] is the `h0` a run starts from (`--h` and
    /// `--h-ratio` change it, eq. 28 evolves it); it never enters a region, so a method cannot
    /// move its own error region (issue 27).
    pub fn nominal_h0(&self) -> f64 {
        H0_CELLS * self.dx()
    }

    /// Width of the band behind each front kept out of the "behind the front" comparison:
    /// two kernel supports, `4 h0` of the nominal [`TntSlab::nominal_h0`], over which the
    /// front is smeared.
    pub fn front_band(&self) -> f64 {
        FRONT_BAND_H0 * self.nominal_h0()
    }

    /// Whether a particle at `x` (current position) is free of the ends' influence at `t`
    /// ([`CLEAR_OF_ENDS`]):
    /// at least one support `2 h0` from each end, and, once the front has reached an end (at
    /// `t_e`), farther from it than `D (t - t_e) + 2 h0` (no signal behind the front is faster
    /// than `D`, so this contains the free end's rarefaction); `h0` the nominal one.
    pub fn clear_of_ends(&self, x: f64, t: f64) -> bool {
        self.clear_of_ends_for(self.nominal_h0(), x, t)
    }

    /// [`TntSlab::clear_of_ends`] with the supports of a given `h` (the region a state's own
    /// `h` would leave, reported beside the scene's, never measured over).
    pub fn clear_of_ends_for(&self, h: f64, x: f64, t: f64) -> bool {
        let (a, b) = self.domain;
        let (t_left, t_right) = self.arrival_at_ends();
        let reach = |t_e: f64| self.detonation_speed * (t - t_e).max(0.0) + 2.0 * h;
        x - a >= reach(t_left) && b - x >= reach(t_right)
    }

    /// The physical bounds of a run to [`TntSlab::t_end`] from the exact reference
    /// (docs/conventions.md, "Physically impossible states"): the programmed burn has no von
    /// Neumann spike, so the largest pressure and internal energy are the C-J state's; the
    /// largest speed is `u_cj` while the fronts have not reached the ends (the unreacted ends
    /// are at rest), and after that the escape speed of the C-J products into vacuum,
    /// [`TntSlab::escape_speed`]. Each is doubled ([`crate::integrator::bounds::BOUND_FACTOR`]).
    pub fn exact_bounds(
        &self,
        reference: &DetonationReference,
    ) -> crate::integrator::PhysicalBounds {
        let cj = reference.cj();
        let (left, right) = self.arrival_at_ends();
        let speed = if self.t_end <= left.min(right) {
            cj.u
        } else {
            escape_speed(reference)
        };
        crate::integrator::PhysicalBounds::from_exact(speed, cj.e, cj.p)
    }

    /// Where the detonation point falls in the particle grid, in cells from the nearest cell
    /// edge to its left, in `[0, 1)`: 0 for an even `N` on the paper's slab (the point lies
    /// between two particles), 0.5 for an odd one (a particle sits on it).
    pub fn grid_offset(&self) -> f64 {
        let cells = (self.detonation_point - self.domain.0) / self.dx();
        let offset = cells - cells.floor();
        if (1.0 - offset) < 1e-9 { 0.0 } else { offset }
    }

    /// Whether at `t` the fronts and everything they push ahead (the burn ramp, two kernel
    /// supports) are still farther than two front bands from both ends, so that nothing of the
    /// run has met an end: the runs of the scene's similarity (`2N` at `t/2` is `N` at `t`)
    /// are compared only then.
    pub fn front_far_from_ends(&self, t: f64) -> bool {
        let (a, b) = self.domain;
        let room = (b - self.detonation_point).min(self.detonation_point - a);
        self.detonation_speed * t + self.burn_width + 2.0 * self.front_band() <= room
    }

    /// The "behind the front" region at `t` ([`BEHIND_FRONT`]): burnt, at least
    /// [`TntSlab::front_band`] behind the front, and [clear of the ends](TntSlab::clear_of_ends).
    pub fn behind_front(&self, x: f64, t: f64) -> bool {
        self.behind_front_for(self.nominal_h0(), x, t)
    }

    /// [`TntSlab::behind_front`] with the bands of a given `h` in place of the nominal `h0`
    /// (the region a state's own `h` would leave, reported beside the scene's).
    pub fn behind_front_for(&self, h: f64, x: f64, t: f64) -> bool {
        (x - self.detonation_point).abs() <= self.detonation_speed * t - FRONT_BAND_H0 * h
            && self.clear_of_ends_for(h, x, t)
    }
}

/// The escape speed of the C-J products released into vacuum at a free end, along the `C+`
/// invariant: `u_cj + integral_0^rho_cj c/rho drho` on the isentrope through C-J. The
/// integral is taken to `V = 1000 V0` (the reference's `u(rho)`), where both exponentials of
/// eq. (27) are gone and the products are an ideal gas of `gamma = 1 + omega`, whose rest of
/// the integral is `2 c / omega` in closed form.
pub fn escape_speed(reference: &DetonationReference) -> f64 {
    let cj = reference.cj();
    let rho = reference.jwl().rho0 / 1000.0;
    let integral = cj.u - reference.isentrope_velocity(rho);
    cj.u + integral + 2.0 * reference.isentrope_sound_speed(rho) / reference.jwl().omega
}

/// [`TntSlab::behind_front`] in words, as summaries name the region.
pub const BEHIND_FRONT: &str = "behind the front (|x - x_d| <= D t - 4 h0, h0 = 1.5 dx the scene's nominal smoothing length) and clear of the free ends";
/// [`TntSlab::clear_of_ends`] in words, as summaries name the region.
pub const CLEAR_OF_ENDS: &str = "at least 2 h0 from each end (h0 = 1.5 dx the scene's nominal smoothing length; after the front reaches an end, also farther than D (t - t_e) + 2 h0 from it)";

/// The beta burn's volumes: finite, positive, and `V_cj < V0` (the burn completes under
/// compression).
fn validate_beta(beta: &BetaBurn) -> Result<(), TntSlabError> {
    for (name, value) in [("beta V0", beta.v0), ("beta V_cj", beta.v_cj)] {
        if !(value.is_finite() && value > 0.0) {
            return Err(TntSlabError::OutOfRange {
                name,
                value,
                allowed: "a finite specific volume > 0 (m^3/kg)".into(),
            });
        }
    }
    if beta.v_cj >= beta.v0 {
        return Err(TntSlabError::OutOfRange {
            name: "beta V_cj",
            value: beta.v_cj,
            allowed: format!(
                "less than V0 = {} m^3/kg: the compression burn completes when the explosive is \
                 compressed to V_cj",
                beta.v0
            ),
        });
    }
    Ok(())
}

/// `method` with `h` evolved by eq. (28), as the slab runs every method.
fn with_h_update(method: Method) -> Method {
    Method {
        evolve_smoothing_length: true,
        ..method
    }
}

impl crate::problems::Problem for TntSlab {
    type Material = ProgrammedBurn;

    fn scene_name(&self) -> &'static str {
        "tnt-slab"
    }

    fn particles(&self) -> Particles {
        TntSlab::particles(self)
    }

    fn material(&self) -> ProgrammedBurn {
        TntSlab::material(self)
    }

    fn dt(&self) -> f64 {
        self.dt
    }

    fn t_end(&self) -> f64 {
        self.t_end
    }

    fn method(&self, method: Method) -> Method {
        with_h_update(method)
    }

    fn bounds(&self) -> Option<crate::integrator::PhysicalBounds> {
        self.reference().ok().map(|r| self.exact_bounds(&r))
    }

    fn refuses(&self, method: &Method) -> Option<String> {
        crate::problems::problem::refuse_book_sound_speed(method, "the JWL slab").or_else(|| {
            (method.scheme == crate::methods::Scheme::Gsph).then(|| {
                "gsph's Riemann solvers are for ideal gases (a gamma on each side), and the \
                 JWL slab with its programmed burn is not one"
                    .to_string()
            })
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::{Material, burn_fraction};

    #[test]
    fn the_grid_offset_and_the_ends_of_the_similarity() {
        assert_eq!(TntSlab::with_particles(1000).grid_offset(), 0.0);
        assert_eq!(TntSlab::with_particles(2000).grid_offset(), 0.0);
        assert!((TntSlab::with_particles(125).grid_offset() - 0.5).abs() < 1e-12);
        let s = TntSlab::with_particles(250);
        assert!(s.front_far_from_ends(0.0));
        // D t + w + 2 (4 h0) = 0.1 m: 0.1 - 0.0008 * (1.5 + 12) = 0.0892 m of front travel
        let t_last = (0.1 - s.burn_width - 2.0 * s.front_band()) / s.detonation_speed;
        assert!(s.front_far_from_ends(0.999 * t_last));
        assert!(!s.front_far_from_ends(1.001 * t_last));
        assert!(!s.front_far_from_ends(s.arrival_at_ends().0));
    }

    /// The slab's bounds: twice `u_cj`, `e_cj` and `p_cj` (20.995 GPa) before the fronts
    /// reach the ends; past them twice the escape speed. For a gamma-law gas of `gamma = 3`
    /// the escape speed is `u_cj + 2 c_cj / 2 = D`; the JWL products expand further
    /// (`gamma` falls to `1 + omega = 1.3` at low density), so it lies above `D`.
    #[test]
    fn the_slabs_bounds_are_the_cj_state_and_the_escape_speed() {
        let scene = TntSlab::default();
        let r = scene.reference().unwrap();
        let cj = r.cj();
        let b = scene.exact_bounds(&r);
        assert_eq!(
            (b.max_speed, b.max_e, b.max_p),
            (2.0 * cj.u, 2.0 * cj.e, 2.0 * cj.p)
        );
        assert!((cj.p - 20.995e9).abs() < 0.01e9);
        let late = TntSlab {
            t_end: 20e-6,
            ..TntSlab::default()
        };
        let escape = escape_speed(&r);
        assert_eq!(late.exact_bounds(&r).max_speed, 2.0 * escape);
        assert!(escape > cj.d && escape < 3.0 * cj.d, "{escape}");
    }

    #[test]
    fn layout_mass_and_initial_state() {
        let scene = TntSlab::default();
        let s = scene.particles();
        assert_eq!(s.len(), 1000);
        let dx = scene.dx();
        assert!((dx - 2e-4).abs() < 1e-18);
        assert!((s.x[0] + 0.1 - 0.5 * dx).abs() < 1e-15);
        assert!((s.x[999] - 0.1 + 0.5 * dx).abs() < 1e-15);
        assert!(s.x.windows(2).all(|w| ((w[1] - w[0]) - dx).abs() < 1e-15));
        // symmetric about the detonation point, no particle on it for even N
        for i in 0..500 {
            assert!((s.x[i] + s.x[999 - i]).abs() < 1e-15);
        }
        assert!((s.total_mass() - 1630.0 * 0.2).abs() < 1e-9);
        assert!(s.v.iter().all(|&v| v == 0.0));
        assert!(s.e.iter().all(|&e| e == Jwl::TNT_E0));
        assert!(s.h.iter().all(|&h| (h - 3e-4).abs() < 1e-18));
        // total energy per initial volume is rho0 e0 = 6.9927 GJ/m^3 (the paper's "6.9927")
        assert!((s.internal_energy() / 0.2 - 6.9927e9).abs() < 1.0);
        assert_eq!(scene.dt, 1e-9);
        assert_eq!(TntSlab::with_particles(4000).dt, 2.5e-10);
        scene.validate().unwrap();
    }

    #[test]
    fn burn_fraction_rises_monotonically_from_zero_to_one() {
        let w = 3e-4;
        let d = 0.01;
        let mut last = 0.0;
        for k in 0..=1000 {
            let front = d - w + 2.0 * w * k as f64 / 1000.0;
            let f = burn_fraction(front, d, w);
            assert!((0.0..=1.0).contains(&f));
            assert!(f >= last, "F fell from {last} to {f}");
            last = f;
        }
        assert_eq!(burn_fraction(d - 0.5 * w, d, w), 0.0);
        assert_eq!(burn_fraction(d, d, w), 0.5);
        assert_eq!(burn_fraction(d + 0.5 * w, d, w), 1.0);
        assert_eq!(burn_fraction(0.0, d, w), 0.0);
        assert_eq!(burn_fraction(1.0, d, w), 1.0);
    }

    #[test]
    fn beta_burn_is_the_compression_ratio_and_never_lowers_the_programmed_fraction() {
        let beta = BetaBurn {
            v0: 1.0 / 1600.0,
            v_cj: 1.0 / 2000.0,
        };
        // by hand: (1 - V/V0)/(1 - V_cj/V0) with V0/V = rho/1600: at rho = 1800,
        // (1 - 1600/1800)/(1 - 1600/2000) = (1/9)/(1/5) = 5/9
        assert!((beta.fraction(1800.0) - 5.0 / 9.0).abs() < 1e-14);
        assert_eq!(beta.fraction(1600.0), 0.0);
        assert_eq!(beta.fraction(1500.0), 0.0);
        assert_eq!(beta.fraction(2000.0), 1.0);
        assert_eq!(beta.fraction(2500.0), 1.0);
        let model = BurnModel::Beta(beta);
        assert!((model.fraction(0.2, 1800.0) - 5.0 / 9.0).abs() < 1e-14);
        assert_eq!(model.fraction(0.9, 1800.0), 0.9);
        assert_eq!(model.fraction(1.0, 1400.0), 1.0);
        assert_eq!(BurnModel::Programmed.fraction(0.2, 1800.0), 0.2);
        // a material with the beta burn loads a compressed particle ahead of the front
        let scene = TntSlab {
            burn_model: BurnModel::Beta(TntSlab::default().beta_at_cj().unwrap()),
            ..TntSlab::default()
        };
        let burn = scene.material();
        let mut s = scene.particles();
        s.rho[0] = 1900.0;
        burn.update(1e-6, &mut s);
        let f = (1.0 - 1630.0 / 1900.0) / (1.0 - 1630.0 * beta_v_cj(&scene));
        let expected = f * crate::eos::Eos::pressure(&scene.jwl, 1900.0, s.e[0]);
        assert!(
            (s.p[0] - expected).abs() < 1e-9 * expected,
            "{} vs {expected}",
            s.p[0]
        );
        assert_eq!(s.p[1], 0.0);
    }

    fn beta_v_cj(scene: &TntSlab) -> f64 {
        match scene.burn_model {
            BurnModel::Beta(b) => b.v_cj,
            BurnModel::Programmed => f64::NAN,
        }
    }

    #[test]
    fn front_arrives_at_each_particle_at_its_distance_over_d() {
        let scene = TntSlab::default();
        let burn = scene.material();
        let mut s = scene.particles();
        let d = scene.detonation_speed;
        for &i in &[0usize, 100, 499, 500, 750, 999] {
            let arrival = scene.particles().x[i].abs() / d;
            let half = 0.5 * scene.burn_width / d;
            if arrival > half {
                assert_eq!(burn.fraction(i, arrival - half - 1e-12), 0.0, "i = {i}");
            }
            assert!((burn.fraction(i, arrival) - 0.5).abs() < 1e-9, "i = {i}");
            assert_eq!(burn.fraction(i, arrival + half + 1e-12), 1.0, "i = {i}");
        }
        // At 4 us every particle inside |x| < D t - w/2 is burnt, every one beyond D t + w/2 is not.
        let t = 4e-6;
        burn.update(t, &mut s);
        for i in 0..s.len() {
            let r = s.x[i].abs();
            if r < d * t - scene.burn_width {
                assert!(s.p[i] > 8e9 && s.c[i] > 4000.0, "i = {i}: p = {}", s.p[i]);
            }
            if r > d * t + scene.burn_width {
                assert_eq!((s.p[i], s.c[i]), (0.0, 0.0), "i = {i}");
            }
        }
        // Before the burn started only the two centre particles carry pressure (F = 1/6).
        burn.update(0.0, &mut s);
        let loaded: Vec<usize> = (0..s.len()).filter(|&i| s.p[i] > 0.0).collect();
        assert_eq!(loaded, vec![499, 500]);
        assert!((burn.fraction(499, 0.0) - 1.0 / 6.0).abs() < 1e-12);
    }

    #[test]
    fn burnt_sound_speed_is_the_frozen_adiabatic_one() {
        let scene = TntSlab::default();
        let burn = scene.material();
        let jwl = scene.jwl;
        for f in [0.1, 0.5, 0.9, 1.0] {
            for (rho, e) in [(1630.0, 4.29e6), (2200.0, 6e6), (1500.0, 3e6)] {
                let (p, c) = burn.state(f, rho, e);
                // finite differences of F p along de = (F p / rho^2) drho
                let h = 1e-5 * rho;
                let p_at = |r: f64| {
                    let e_r = e + p / (rho * rho) * (r - rho);
                    f * crate::eos::Eos::pressure(&jwl, r, e_r)
                };
                let fd = (p_at(rho + h) - p_at(rho - h)) / (2.0 * h);
                assert!((c * c - fd).abs() < 1e-6 * fd, "F = {f}: {} vs {fd}", c * c);
                assert!((p - f * crate::eos::Eos::pressure(&jwl, rho, e)).abs() < 1e-6);
            }
        }
        assert_eq!(burn.state(0.0, 1630.0, 4.29e6), (0.0, 0.0));
        let (p1, c1) = burn.state(1.0, 1630.0, 4.29e6);
        assert_eq!(p1, crate::eos::Eos::pressure(&jwl, 1630.0, 4.29e6));
        assert_eq!(c1, crate::eos::Eos::sound_speed(&jwl, 1630.0, 4.29e6));
    }

    #[test]
    fn validation_rejects_bad_parameters() {
        let ok = TntSlab::default();
        ok.validate().unwrap();
        let bad_jwl = TntSlab {
            jwl: Jwl {
                a: f64::NAN,
                ..Jwl::tnt_llnl()
            },
            ..ok.clone()
        };
        assert!(matches!(bad_jwl.validate(), Err(TntSlabError::Jwl(e)) if e.name == "A"));
        let neg_omega = TntSlab {
            jwl: Jwl {
                omega: -0.3,
                ..Jwl::tnt_llnl()
            },
            ..ok.clone()
        };
        assert!(matches!(neg_omega.validate(), Err(TntSlabError::Jwl(e)) if e.name == "omega"));
        for n in [0, 1, 10, 39] {
            let few = TntSlab::with_particles(n);
            assert!(
                matches!(
                    few.validate(),
                    Err(TntSlabError::OutOfRange {
                        name: "particles",
                        ..
                    })
                ),
                "n = {n}"
            );
        }
        TntSlab::with_particles(40).validate().unwrap();
        for x in [-0.1001, 0.2, f64::NAN, f64::INFINITY] {
            let outside = TntSlab {
                detonation_point: x,
                ..ok.clone()
            };
            assert!(matches!(
                outside.validate(),
                Err(TntSlabError::OutOfRange {
                    name: "detonation point",
                    ..
                })
            ));
        }
        let end = TntSlab {
            detonation_point: 0.1,
            ..ok.clone()
        };
        end.validate().unwrap();
        // D_cj of this set is 6928.8 m/s: 6930 is accepted, anything below D_cj is not
        for d in [100.0, 6000.0, 6928.0] {
            let slow = TntSlab {
                detonation_speed: d,
                ..ok.clone()
            };
            assert!(
                matches!(slow.validate(), Err(TntSlabError::OutOfRange { name: "detonation speed", value, .. }) if value == d),
                "D = {d}"
            );
        }
        let beta = ok.beta_at_cj().unwrap();
        assert!((beta.v0 * 1630.0 - 1.0).abs() < 1e-12);
        assert!(
            (1.0 / beta.v_cj - 2227.7).abs() < 0.1,
            "{}",
            1.0 / beta.v_cj
        );
        let with_beta = |v0: f64, v_cj: f64| TntSlab {
            burn_model: BurnModel::Beta(BetaBurn { v0, v_cj }),
            ..ok.clone()
        };
        with_beta(beta.v0, beta.v_cj).validate().unwrap();
        for (v0, v_cj, name) in [
            (0.0, beta.v_cj, "beta V0"),
            (-1.0, beta.v_cj, "beta V0"),
            (f64::NAN, beta.v_cj, "beta V0"),
            (beta.v0, 0.0, "beta V_cj"),
            (beta.v0, beta.v0, "beta V_cj"),
            (beta.v0, 2.0 * beta.v0, "beta V_cj"),
        ] {
            assert!(
                matches!(with_beta(v0, v_cj).validate(), Err(TntSlabError::OutOfRange { name: n, .. }) if n == name),
                "V0 = {v0}, V_cj = {v_cj}"
            );
        }
        let no_energy = TntSlab { e0: 0.0, ..ok };
        assert!(no_energy.validate().is_err());
    }

    #[test]
    fn comparison_regions() {
        let scene = TntSlab::default();
        let t = 12e-6;
        let front = scene.detonation_speed * t;
        assert!(scene.behind_front(0.0, t));
        assert!(scene.behind_front(front - scene.front_band(), t));
        assert!(!scene.behind_front(front - 0.9 * scene.front_band(), t));
        assert!(scene.clear_of_ends(0.0999 - 2.0 * scene.h0, t));
        assert!(!scene.clear_of_ends(0.0999, t));
        // after the front reached the right end, its rarefaction region is excluded
        let late = 20e-6;
        let t_e = scene.arrival_at_ends().1;
        assert!(!scene.clear_of_ends(0.1 - scene.detonation_speed * (late - t_e), late));
        assert!(scene.clear_of_ends(-0.0, late));
    }
}
