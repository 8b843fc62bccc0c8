//! Time integration: the leapfrog of eq. (26) as Liu & Liu's code does it.
//!
//! The first step is a half kick then a drift,
//! `q(dt/2) = q(0) + dt/2 Dq(0)`, `x(dt) = x(0) + dt v(dt/2)` for `q` in `rho, v, e, h` (and
//! a viscosity switch's `alpha`).
//! Every later step predicts the fields to the full time level with the previous rates,
//! `q(t) ~ q(t - dt/2) + dt/2 Dq(t - dt)`, evaluates the rates `Dq(t)` there, and then
//! corrects: `q(t + dt/2) = q(t - dt/2) + dt Dq(t)`, `x(t + dt) = x(t) + dt v(t + dt/2)`.
//! `x` lives on whole steps, `rho, v, e, h, alpha` on half steps; [`Simulation::synchronized`] gives
//! the whole-step state (the same prediction). The default step is fixed; [`TimeStep::Cfl`]
//! chooses `dt = C min_i h_i / (c_i + |v_i|)` before each step.
//!
//! Nothing allocates inside the time loop once the pair list has reached its working size.

pub mod bounds;
pub mod crossings;
mod leapfrog;
pub mod outcome;
pub mod run;

use crate::failure::{FailureCause, SimulationFailure};
use crate::material::Material;
use crate::methods::{ParticleMethod, RateInputs, Rates, Workspace};
use crate::neighbors::{NeighborSearch, Neighbours, SearchMethod};
use crate::particles::Particles;
pub use bounds::PhysicalBounds;
pub use crossings::Crossings;
use leapfrog::{advance, kick_and_drift, predict, predict_keeping};

/// Prescribed parts of a run: boundary particles that carry an exact solution, and source
/// terms (manufactured solutions). The integrator calls [`Forcing::impose`] before every rate
/// evaluation and [`Forcing::add_sources`] after it.
pub trait Forcing: Sync {
    /// Overwrite the prescribed particles' `x`, `v`, `rho`, `e` with their values at `t`.
    fn impose(&self, t: f64, state: &mut Particles);
    /// Add source terms to the rates at `t`.
    fn add_sources(&self, t: f64, state: &Particles, rates: &mut Rates);
}

/// How the step size is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TimeStep {
    /// A fixed step (the paper's choice).
    Fixed(f64),
    /// A Courant-limited step `C min h / (c + |v|)`, never above `max`.
    Cfl {
        /// The Courant number `C`.
        number: f64,
        /// Upper bound on the step.
        max: f64,
    },
}

/// Totals at one whole time level.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budget {
    /// Time.
    pub time: f64,
    /// Total mass.
    pub mass: f64,
    /// Total momentum.
    pub momentum: f64,
    /// Total internal energy.
    pub internal: f64,
    /// Total kinetic energy.
    pub kinetic: f64,
}

impl Budget {
    /// The totals of `state` at `time`.
    ///
    /// One pass forms the four sums side by side, each in particle order from `-0.0` as
    /// [`Iterator::sum`] does, so each equals its [`Particles`] method (`total_mass`,
    /// `total_momentum`, `internal_energy`, `kinetic_energy`) bit for bit. Four separate passes
    /// would each wait on its own chain of additions; one pass overlaps the four chains (the
    /// budget is taken at every step of an energy-audited run).
    pub fn of(state: &Particles, time: f64) -> Self {
        let n = state.m.len();
        let (m, v, e) = (&state.m[..n], &state.v[..n], &state.e[..n]);
        let (mut mass, mut momentum, mut internal, mut kinetic) = (-0.0, -0.0, -0.0, -0.0);
        for i in 0..n {
            mass += m[i];
            momentum += m[i] * v[i];
            internal += m[i] * e[i];
            kinetic += 0.5 * m[i] * v[i] * v[i];
        }
        Self {
            time,
            mass,
            momentum,
            internal,
            kinetic,
        }
    }

    /// Internal plus kinetic energy.
    pub fn total_energy(&self) -> f64 {
        self.internal + self.kinetic
    }
}

/// A running simulation: state, scheme, neighbour search and the leapfrog's memory.
pub struct Simulation<'m> {
    state: Particles,
    material: &'m dyn Material,
    method: Box<dyn ParticleMethod + 'm>,
    time_step: TimeStep,
    search: NeighborSearch,
    neighbours: Neighbours,
    work: Workspace,
    rates: Rates,
    half_step: Particles,
    last_good: Particles,
    last_good_time: f64,
    time: f64,
    last_dt: f64,
    steps: usize,
    pair_interactions: u64,
    budgets: Vec<Budget>,
    record_budgets: bool,
    forcing: Option<&'m dyn Forcing>,
    crossings: Crossings,
    bounds: Option<PhysicalBounds>,
    initial_energy: f64,
}

impl<'m> Simulation<'m> {
    /// Start from `initial` (its `p` and `c` are refreshed from `material` at `t = 0`).
    pub fn new(
        mut initial: Particles,
        material: &'m dyn Material,
        method: impl ParticleMethod + 'm,
        time_step: TimeStep,
        search: SearchMethod,
    ) -> Self {
        material.update(0.0, &mut initial);
        method.initialise(&mut initial);
        material.update(0.0, &mut initial);
        let n = initial.len();
        Self {
            half_step: initial.clone(),
            last_good: initial.clone(),
            last_good_time: 0.0,
            state: initial,
            material,
            method: Box::new(method),
            time_step,
            search: NeighborSearch::new(search),
            neighbours: Neighbours::default(),
            work: Workspace::default(),
            rates: Rates {
                drho: vec![0.0; n],
                dv: vec![0.0; n],
                de: vec![0.0; n],
                dh: vec![0.0; n],
                dalpha: vec![0.0; n],
            },
            time: 0.0,
            last_dt: 0.0,
            steps: 0,
            pair_interactions: 0,
            budgets: Vec::new(),
            record_budgets: false,
            forcing: None,
            crossings: Crossings::default(),
            bounds: None,
            initial_energy: f64::NAN,
        }
    }

    /// Stop with a classified failure when a particle leaves `bounds` (the scene's physical
    /// bounds, [`bounds`]), checked after every step beside the health check; the energy
    /// drift is measured from the total energy of the state as it is now.
    pub fn with_bounds(mut self, bounds: Option<PhysicalBounds>) -> Self {
        self.bounds = bounds;
        self.initial_energy = Budget::of(&self.state, self.time).total_energy();
        self
    }

    /// Apply `forcing` (prescribed particles and sources) from now on.
    pub fn with_forcing(mut self, forcing: Option<&'m dyn Forcing>) -> Self {
        self.forcing = forcing;
        if let Some(f) = forcing {
            f.impose(self.time, &mut self.state);
            self.material.update(self.time, &mut self.state);
        }
        self
    }

    /// Record mass, momentum and energy at every whole time level (see [`Self::budgets`]).
    pub fn record_budgets(mut self, on: bool) -> Self {
        self.record_budgets = on;
        self
    }

    /// Make room for `steps` budget records, so recording them does not allocate in the loop.
    pub fn reserve_budgets(&mut self, steps: usize) {
        self.budgets.reserve(steps);
    }

    /// Simulated time of `x`.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Steps taken.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// The local swaps of particles counted so far (see [`crossings`]).
    pub fn crossings(&self) -> Crossings {
        self.crossings
    }

    /// Pairs visited by all rate evaluations so far.
    pub fn pair_interactions(&self) -> u64 {
        self.pair_interactions
    }

    /// The raw leapfrog state (`x` on whole steps, other fields on half steps).
    pub fn state(&self) -> &Particles {
        &self.state
    }

    /// Budgets recorded at each rate evaluation (whole time levels), if enabled.
    pub fn budgets(&self) -> &[Budget] {
        &self.budgets
    }

    fn dt(&self) -> f64 {
        match self.time_step {
            TimeStep::Fixed(dt) => dt,
            TimeStep::Cfl { number, max } => courant_step(&self.state, number, max),
        }
    }

    /// Advance one step of at most `max_dt`.
    pub fn step(&mut self, max_dt: f64) -> Result<(), SimulationFailure> {
        let dt = self.dt().min(max_dt);
        let first = self.steps == 0;
        let continuity = self.method.integrates_density();
        if !first {
            // keep the half-step fields and predict them to the whole time level with the
            // last rates
            let half = 0.5 * self.last_dt;
            predict_keeping(
                &mut self.state,
                &mut self.half_step,
                &self.rates,
                half,
                continuity,
            );
            if let Some(f) = self.forcing {
                f.impose(self.time, &mut self.state);
            }
            // a summation density recomputes rho, and then p and c, inside the evaluation
            if continuity {
                self.material.update(self.time, &mut self.state);
            }
        }
        let rule = self.method.support_rule();
        let (x, h) = (&self.state.x, &self.state.h);
        self.search.band_with(x, h, rule, &mut self.neighbours);
        self.pair_interactions += self.neighbours.pair_count();
        self.method
            .evaluate(
                &mut self.state,
                RateInputs {
                    neighbours: &self.neighbours,
                    material: self.material,
                    t: self.time,
                    dt,
                },
                &mut self.work,
                &mut self.rates,
            )
            .map_err(|f| SimulationFailure {
                time: self.time,
                ..f
            })?;
        self.pair_interactions += self.work.take_extra_pair_visits();
        if let Some(f) = self.forcing {
            f.add_sources(self.time, &self.state, &mut self.rates);
        }
        if self.record_budgets {
            self.budgets.push(Budget::of(&self.state, self.time));
        }
        let s = &mut self.state;
        let r = &self.rates;
        if first {
            predict(s, r, 0.5 * dt, continuity);
            advance(&mut s.x, &s.v, dt);
        } else {
            // from t - dt_prev/2 to t + dt/2 (dt on a fixed step), then the drift
            let kick = 0.5 * (self.last_dt + dt);
            kick_and_drift(s, &self.half_step, r, kick, dt, continuity);
        }
        self.time += dt;
        self.last_dt = dt;
        self.steps += 1;
        self.material.update(self.time, &mut self.state);
        check_health(&self.state, self.time, &mut self.crossings)?;
        if let Some(b) = &self.bounds {
            b.check(&self.state, self.time, self.initial_energy)?;
        }
        // keep the last healthy state (a copy into a buffer of the same size: no allocation)
        self.last_good.copy_from(&self.state);
        self.last_good_time = self.time;
        Ok(())
    }

    /// The raw leapfrog state after the last step that passed the health check, and its time
    /// (the initial state before the first step).
    pub fn last_good(&self) -> (f64, &Particles) {
        (self.last_good_time, &self.last_good)
    }

    /// Run until `t_end` (the last step is shortened to land on it).
    pub fn run_until(&mut self, t_end: f64) -> Result<(), SimulationFailure> {
        self.run_until_with(t_end, |_| {})
    }

    /// [`Self::run_until`], calling `after_step(time)` after every step (progress reports).
    pub fn run_until_with(
        &mut self,
        t_end: f64,
        after_step: impl FnMut(f64),
    ) -> Result<(), SimulationFailure> {
        self.run_past_with(t_end, t_end, after_step)
    }

    /// Take whole steps, none past `t_end` (the last one shortened to land on it), until the
    /// time reaches `t` (to [`REACHED`] relative). With a fixed step a snapshot at `t` is
    /// then taken at the step boundary at or just after it, and the trajectory is the one a
    /// run without the snapshot takes. With the adaptive step ([`TimeStep::Cfl`]) the step
    /// that would pass `t` is shortened to land on it (it has no grid of its own to keep).
    pub fn run_past_with(
        &mut self,
        t: f64,
        t_end: f64,
        mut after_step: impl FnMut(f64),
    ) -> Result<(), SimulationFailure> {
        let stop = match self.time_step {
            TimeStep::Fixed(_) => t_end,
            TimeStep::Cfl { .. } => t.min(t_end),
        };
        while !reached(self.time, t) {
            self.step(stop - self.time)?;
            after_step(self.time);
            if run::progress::cancel_requested() {
                return Err(SimulationFailure {
                    cause: FailureCause::Interrupted,
                    time: self.time,
                    particle: 0,
                    x: 0.0,
                    value: 0.0,
                });
            }
        }
        Ok(())
    }

    /// The state at the whole time level `time()`: `x` as is, the half-step fields predicted
    /// forward by half a step with the last rates (the prediction the scheme itself uses), the
    /// summation density recomputed, and `p`, `c` refreshed.
    pub fn synchronized(&mut self) -> Particles {
        let mut out = self.state.clone();
        if self.steps == 0 {
            return out;
        }
        let continuity = self.method.integrates_density();
        predict(&mut out, &self.rates, 0.5 * self.last_dt, continuity);
        if let Some(f) = self.forcing {
            f.impose(self.time, &mut out);
        }
        self.material.update(self.time, &mut out);
        if !continuity {
            // one evaluation on a copy refreshes the summation density
            let rule = self.method.support_rule();
            self.search
                .band_with(&out.x, &out.h, rule, &mut self.neighbours);
            self.pair_interactions += self.neighbours.pair_count();
            let mut scratch = self.rates.clone();
            let _ = self.method.evaluate(
                &mut out,
                RateInputs {
                    neighbours: &self.neighbours,
                    material: self.material,
                    t: self.time,
                    dt: self.last_dt,
                },
                &mut self.work,
                &mut scratch,
            );
            self.pair_interactions += self.work.take_extra_pair_visits();
        }
        out
    }
}

/// Relative tolerance within which a time counts as reached: the sum of `n` equal steps may
/// fall short of `n dt` by a few units of the last place.
pub const REACHED: f64 = 1e-12;

/// The Courant-limited step of `state`: `number min_i h_i / (c_i + |v_i|)`, never above `max`
/// ([`TimeStep::Cfl`]).
pub fn courant_step(state: &Particles, number: f64, max: f64) -> f64 {
    let limit = (0..state.len())
        .map(|i| state.h[i] / (state.c[i] + state.v[i].abs()))
        .fold(f64::INFINITY, f64::min);
    (number * limit).min(max)
}

/// Whether `time` has reached `t` (to [`REACHED`] relative).
pub fn reached(time: f64, t: f64) -> bool {
    time >= t * (1.0 - REACHED)
}

/// True when every value is finite, every density positive and every pressure non-negative
/// (the checks of [`check_health`] before the order), branch-free over all particles (the usual
/// case), so only a failing state pays for the detailed scan. Large states are checked in
/// parallel pieces (a conjunction: the answer is the same however they are cut).
fn healthy_values(s: &Particles) -> bool {
    crate::parallel::all(0..s.len(), &|range| healthy_piece(s, range))
}

crate::parallel::simd_fn! {
/// [`healthy_values`] on the particles `range` (compiled for AVX2 too: a conjunction, the same
/// answer on either path).
fn healthy_piece(s: &Particles, range: std::ops::Range<usize>) -> bool {
    let (x, v, rho) = (&s.x[range.clone()], &s.v[range.clone()], &s.rho[range.clone()]);
    let (e, p, h) = (&s.e[range.clone()], &s.p[range.clone()], &s.h[range]);
    let n = x.len();
    let (v, rho, e, p, h) = (&v[..n], &rho[..n], &e[..n], &p[..n], &h[..n]);
    let mut ok = true;
    for i in 0..n {
        let finite = x[i].is_finite()
            & v[i].is_finite()
            & rho[i].is_finite()
            & e[i].is_finite()
            & p[i].is_finite()
            & h[i].is_finite();
        ok &= finite & (rho[i] > 0.0) & (p[i] >= 0.0);
    }
    ok
}
}

/// Whether the particles are still indexed left to right (`x` finite), in parallel pieces for
/// large states (each piece tests its pairs `(i, i + 1)`, the last one reaching into the next).
fn ordered(x: &[f64]) -> bool {
    if x.len() < 2 {
        return true;
    }
    let pairs = x.len() - 1;
    crate::parallel::all(0..pairs, &|range| {
        x[range.start..range.end + 1]
            .windows(2)
            .fold(true, |sorted, w| sorted & (w[1] > w[0]))
    })
}

/// Classify the first sign of breakdown, if any, and count a local swap of particles in
/// `crossings` (the tangled-particle policy of [`crossings`]).
pub fn check_health(
    s: &Particles,
    time: f64,
    crossings: &mut Crossings,
) -> Result<(), SimulationFailure> {
    if !healthy_values(s)
        && let Some(failure) = first_bad_value(s, time)
    {
        return Err(failure);
    }
    if ordered(&s.x) {
        return Ok(());
    }
    let Some(scan) = crossings::scan(&s.x, &s.h) else {
        return Ok(());
    };
    if let Some((i, gap)) = scan.interpenetration {
        return Err(SimulationFailure {
            cause: FailureCause::TangledParticles,
            time,
            particle: i,
            x: s.x[i],
            value: gap,
        });
    }
    crossings.record(&scan, time);
    Ok(())
}

/// The first non-finite value, non-positive density or negative pressure, particle by
/// particle in that order of checks.
fn first_bad_value(s: &Particles, time: f64) -> Option<SimulationFailure> {
    let fail = |cause, i: usize, value| {
        Some(SimulationFailure {
            cause,
            time,
            particle: i,
            x: s.x[i],
            value,
        })
    };
    for i in 0..s.len() {
        for value in [s.x[i], s.v[i], s.rho[i], s.e[i], s.p[i], s.h[i]] {
            if !value.is_finite() {
                return fail(FailureCause::NonFinite, i, value);
            }
        }
        if s.rho[i] <= 0.0 {
            return fail(FailureCause::NegativeDensity, i, s.rho[i]);
        }
        if s.p[i] < 0.0 {
            return fail(FailureCause::NegativePressure, i, s.p[i]);
        }
    }
    None
}

#[cfg(test)]
mod health_tests {
    use super::*;

    /// The parallel order test finds an inversion wherever it is, a piece boundary included,
    /// and the parallel value test finds a bad value anywhere.
    #[test]
    fn large_states_are_checked_everywhere() {
        let n = 4 * crate::parallel::PARALLEL_MIN_ITEMS + 3;
        let x: Vec<f64> = (0..n).map(|k| k as f64).collect();
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        assert!(pool.install(|| ordered(&x)));
        assert!(ordered(&[]) && ordered(&[1.0]));
        let grain = crate::parallel::GRAIN;
        for at in [0, grain - 1, grain, n / 2, n - 2] {
            let mut swapped = x.clone();
            swapped.swap(at, at + 1);
            assert!(!pool.install(|| ordered(&swapped)), "swap at {at}");
        }
        let mut s = Particles::zeros(n);
        s.x = x;
        s.rho = vec![1.0; n];
        assert!(pool.install(|| healthy_values(&s)));
        for at in [0, grain, n - 1] {
            let mut bad = s.clone();
            bad.p[at] = -1.0;
            assert!(!pool.install(|| healthy_values(&bad)), "p < 0 at {at}");
        }
    }

    /// Four healthy particles at `x`, `h = 1`.
    fn state(x: [f64; 4]) -> Particles {
        let mut s = Particles::zeros(4);
        s.x = x.to_vec();
        s.rho = vec![1.0; 4];
        s.p = vec![1.0; 4];
        s.h = vec![1.0; 4];
        s
    }

    #[test]
    fn a_local_swap_is_counted_and_the_run_goes_on() {
        let mut c = Crossings::default();
        assert_eq!(
            check_health(&state([0.0, 1.0, 2.0, 3.0]), 0.1, &mut c),
            Ok(())
        );
        assert_eq!(c, Crossings::default());
        assert_eq!(
            check_health(&state([0.0, 1.1, 0.9, 3.0]), 0.2, &mut c),
            Ok(())
        );
        assert_eq!((c.steps, c.max_inverted_pairs), (1, 1));
        assert!((c.max_depth_over_h - 0.2).abs() < 1e-12);
        assert_eq!(c.first.map(|f| (f.time, f.particle)), Some((0.2, 1)));
    }

    #[test]
    fn passing_two_particles_is_a_tangled_breakdown_at_the_first_offender() {
        let mut c = Crossings::default();
        let f = check_health(&state([0.0, 2.5, 2.0, 2.4]), 0.3, &mut c).unwrap_err();
        assert_eq!(f.cause, FailureCause::TangledParticles);
        assert_eq!((f.time, f.particle, f.x), (0.3, 1, 2.5));
        // particle 3, two places right of 1, lies left of it by 0.1
        assert!((f.value - (2.4 - 2.5)).abs() < 1e-15);
        // a bad value is reported before the order
        let mut s = state([0.0, 2.5, 2.0, 2.4]);
        s.rho[3] = -1.0;
        let f = check_health(&s, 0.3, &mut c).unwrap_err();
        assert_eq!((f.cause, f.particle), (FailureCause::NegativeDensity, 3));
    }
}

#[cfg(test)]
mod budget_tests {
    use super::*;

    /// The one-pass budget equals the four sums of [`Particles`] bit for bit, including a
    /// state whose momentum sums to `-0.0` and one with a non-finite value.
    #[test]
    fn the_one_pass_budget_is_the_four_sums() {
        let n = 37;
        let wavy = |k: usize, a: f64| (a * k as f64).sin() * 10f64.powi((k % 7) as i32 - 3);
        let mut states = vec![Particles {
            m: (0..n).map(|k| 1.0 + wavy(k, 0.3).abs()).collect(),
            v: (0..n).map(|k| wavy(k, 1.7)).collect(),
            e: (0..n).map(|k| 2.5 + wavy(k, 0.9)).collect(),
            ..Particles::default()
        }];
        states.push(Particles {
            m: vec![1.0; 2],
            v: vec![-0.0; 2],
            e: vec![-0.0; 2],
            ..Particles::default()
        });
        let mut bad = states[0].clone();
        bad.v[5] = f64::NAN;
        states.push(bad);
        for s in &states {
            let b = Budget::of(s, 0.5);
            let bits = |x: f64| x.to_bits();
            assert_eq!(bits(b.mass), bits(s.total_mass()));
            assert_eq!(bits(b.momentum), bits(s.total_momentum()));
            assert_eq!(bits(b.internal), bits(s.internal_energy()));
            assert_eq!(bits(b.kinetic), bits(s.kinetic_energy()));
            assert_eq!(b.time, 0.5);
        }
    }
}
