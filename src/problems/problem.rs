//! What every time-dependent problem gives a simulation: its initial particles, material,
//! default step and end time, and which methods it can run.

use crate::integrator::run::{RunRecord, RunSpec, run};
use crate::integrator::{PhysicalBounds, Simulation, TimeStep};
use crate::material::Material;
use crate::methods::{Method, ParticleMethod, ViscositySoundSpeed};
use crate::neighbors::SearchMethod;
use crate::particles::Particles;

/// A time-dependent problem: a scene with everything a run of it needs.
///
/// The static function scene ([`super::discontinuous_function`]) has no time loop and is not a
/// `Problem`; the Riemann tubes and the TNT slab are.
pub trait Problem: Sync {
    /// How the scene turns `(rho, e)` into `p` and `c`.
    type Material: Material;

    /// The scene's name on the command line and in `summary.json`.
    fn scene_name(&self) -> &'static str;

    /// The initial particles.
    fn particles(&self) -> Particles;

    /// The material.
    fn material(&self) -> Self::Material;

    /// The default (fixed) step.
    fn dt(&self) -> f64;

    /// How the step is chosen: the fixed [`Self::dt`] unless the problem was set up with an
    /// adaptive one.
    fn time_step(&self) -> TimeStep {
        TimeStep::Fixed(self.dt())
    }

    /// The end time.
    fn t_end(&self) -> f64;

    /// The method as this problem runs it (the TNT slab evolves `h` by eq. 28; others leave
    /// it as given).
    fn method(&self, method: Method) -> Method {
        method
    }

    /// The physical bounds of the exact solution that a run must stay within
    /// ([`PhysicalBounds`]); `None` when the problem states none.
    fn bounds(&self) -> Option<PhysicalBounds> {
        None
    }

    /// Why this problem cannot run `method`, if it cannot.
    fn refuses(&self, method: &Method) -> Option<String> {
        let _ = method;
        None
    }

    /// A simulation of this problem with `method` at its step ([`Self::time_step`]).
    fn simulation<'m>(
        &self,
        material: &'m Self::Material,
        method: impl ParticleMethod + 'm,
        search: SearchMethod,
    ) -> Simulation<'m> {
        Simulation::new(self.particles(), material, method, self.time_step(), search)
            .with_bounds(self.bounds())
    }

    /// Run `method` (as [`Self::method`] adapts it) to the end time at its step
    /// ([`Self::time_step`]), taking `snapshots` (ascending, in `(0, t_end]`) and recording
    /// the budget every step.
    fn run(&self, method: Method, snapshots: &[f64], search: SearchMethod) -> RunRecord {
        run(&self.run_spec(method, snapshots, search), &self.material())
    }

    /// The spec [`Self::run`] runs.
    fn run_spec(&self, method: Method, snapshots: &[f64], search: SearchMethod) -> RunSpec {
        RunSpec {
            time_step: self.time_step(),
            bounds: self.bounds(),
            ..RunSpec::fixed_step(
                self.particles(),
                self.method(method),
                self.dt(),
                self.t_end(),
                snapshots,
                search,
            )
        }
    }
}

/// The reason a material without an ideal-gas energy relation refuses the book's viscosity
/// sound speed `sqrt((gamma - 1) e)`.
pub(crate) fn refuse_book_sound_speed(method: &Method, scene: &str) -> Option<String> {
    method
        .viscosity
        .is_some_and(|v| v.sound_speed == ViscositySoundSpeed::Book)
        .then(|| {
            format!(
                "'+book-c' (the book's viscosity sound speed sqrt((gamma - 1) e)) is for ideal \
                 gases only, and {scene} is not one"
            )
        })
}
