//! The assessed state as the scene's measurements take it: particles (`x, m, rho, v, p, e,
//! h, c`) for the Riemann tubes and the TNT slab, samples (`x, f, df/dx`) for the function
//! scene.
//!
//! What a file may leave out: `h` (the scene's smoothing length is used, as the particles
//! of `gspm run` carry it), and `m`. Without masses the volume of each particle is its share
//! of the line, half the distance between its neighbours (the end particles' one-sided
//! spacing), and `m = rho V` is set so that `m / rho` is that volume; mass, momentum and
//! energy are then not reported. The sound speed, which no file carries, is the scene
//! material's at the particle's `rho, e` (the TNT slab's burn fraction follows the particle's
//! index, as in `gspm run`).

use super::columns::Field;
use super::scene::Target;
use super::state::ReadState;
use crate::eos::Eos;
use crate::particles::Particles;

/// The fields a problem needs and those it uses when given: samples for the function scene
/// (`function`), particles otherwise.
pub fn fields(function: bool) -> (&'static [Field], &'static [Field]) {
    if function {
        return (&[Field::X, Field::F, Field::Fx], &[]);
    }
    (
        &[Field::X, Field::Rho, Field::V, Field::P, Field::E],
        &[Field::M, Field::H],
    )
}

/// Function samples: positions, the estimate of `f` and of `df/dx`.
#[derive(Debug, Clone, PartialEq)]
pub struct Samples {
    /// Positions.
    pub x: Vec<f64>,
    /// Estimated `f`.
    pub f: Vec<f64>,
    /// Estimated `df/dx`.
    pub fx: Vec<f64>,
}

/// A state ready to measure.
#[derive(Debug, Clone, PartialEq)]
pub enum Assessed {
    /// Particles of a Riemann tube or the TNT slab.
    Particles(Particles),
    /// Samples of the function scene.
    Samples(Samples),
}

/// The state `read` holds, completed for `target` at `t`.
pub fn assessed(read: &ReadState, target: &Target, t: f64) -> Assessed {
    let Target::Function(_) = target else {
        return Assessed::Particles(particles(read, target, t));
    };
    Assessed::Samples(Samples {
        x: read.get(Field::X).to_vec(),
        f: read.get(Field::F).to_vec(),
        fx: read.get(Field::Fx).to_vec(),
    })
}

fn particles(read: &ReadState, target: &Target, t: f64) -> Particles {
    let mut s = Particles::zeros(read.len);
    s.x = read.get(Field::X).to_vec();
    s.rho = read.get(Field::Rho).to_vec();
    s.v = read.get(Field::V).to_vec();
    s.p = read.get(Field::P).to_vec();
    s.e = read.get(Field::E).to_vec();
    s.m = match read.values.get(&Field::M) {
        Some(m) => m.clone(),
        None => line_shares(&s.x)
            .iter()
            .zip(&s.rho)
            .map(|(v, rho)| v * rho)
            .collect(),
    };
    let h = match target {
        Target::Riemann(scene, _) => scene.h,
        Target::Tnt(scene, _) => scene.h0,
        Target::Function(_) => f64::NAN,
    };
    s.h = read
        .values
        .get(&Field::H)
        .cloned()
        .unwrap_or(vec![h; read.len]);
    s.c = match target {
        Target::Riemann(scene, _) => {
            let gas = scene.gas();
            (0..s.len())
                .map(|i| gas.sound_speed(s.rho[i], s.e[i]))
                .collect()
        }
        Target::Tnt(scene, _) => {
            let burn = scene.material();
            (0..s.len())
                .map(|i| {
                    burn.state(burn.burnt_fraction(i, t, s.rho[i]), s.rho[i], s.e[i])
                        .1
                })
                .collect()
        }
        Target::Function(_) => vec![0.0; read.len],
    };
    s
}

/// Each point's share of the line: half the distance between its neighbours, one-sided at
/// the ends (`x` sorted, at least two points).
pub fn line_shares(x: &[f64]) -> Vec<f64> {
    let n = x.len();
    if n < 2 {
        return vec![1.0; n];
    }
    (0..n)
        .map(|i| match i {
            0 => x[1] - x[0],
            _ if i == n - 1 => x[n - 1] - x[n - 2],
            _ => 0.5 * (x[i + 1] - x[i - 1]),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_shares_are_half_the_neighbour_distance() {
        assert_eq!(line_shares(&[0.0, 1.0, 3.0, 4.0]), [1.0, 1.5, 1.5, 1.0]);
    }
}
