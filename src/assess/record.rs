//! An assessed state as a record of the pipeline ([`crate::pipeline::PlannedRun::external`]):
//! its identity is its source files' names, formats and SHA-256 checksums, the columns read
//! and the time; its record is the state, exactly. `assess` measures the state it reads back
//! from the pipeline, so that a plan can hold several external states beside the built-in
//! methods' runs and judge them all with one evaluation.

use super::assessed::{Assessed, Samples};
use crate::particles::Particles;
use crate::pipeline::ExternalState;

/// The columns of a particle state, in the order of [`Particles`]' fields.
const PARTICLE_COLUMNS: [&str; 9] = ["x", "v", "m", "rho", "e", "p", "c", "h", "alpha"];

/// `state` as named columns.
pub fn columns(state: &Assessed) -> ExternalState {
    let named = |pairs: Vec<(&str, &Vec<f64>)>| ExternalState {
        columns: pairs
            .into_iter()
            .map(|(k, v)| (k.to_string(), v.clone()))
            .collect(),
    };
    match state {
        Assessed::Particles(p) => named(PARTICLE_COLUMNS.into_iter().zip(fields(p)).collect()),
        Assessed::Samples(s) => named(vec![("x", &s.x), ("f", &s.f), ("fx", &s.fx)]),
    }
}

/// The state of its named columns ([`columns`]'s inverse): samples if it has `f`, else
/// particles.
pub fn state(columns: &ExternalState) -> Assessed {
    let get = |name: &str| columns.column(name).to_vec();
    if columns.columns.contains_key("f") {
        return Assessed::Samples(Samples {
            x: get("x"),
            f: get("f"),
            fx: get("fx"),
        });
    }
    let [x, v, m, rho, e, p, c, h, alpha] = PARTICLE_COLUMNS.map(get);
    Assessed::Particles(Particles {
        x,
        v,
        m,
        rho,
        e,
        p,
        c,
        h,
        alpha,
    })
}

fn fields(p: &Particles) -> [&Vec<f64>; 9] {
    [&p.x, &p.v, &p.m, &p.rho, &p.e, &p.p, &p.c, &p.h, &p.alpha]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_state_survives_its_columns_bit_for_bit() {
        let mut p = Particles::zeros(3);
        p.x = vec![0.0, 0.5, 1.0];
        p.rho = vec![1.0, f64::NAN, 0.125];
        p.alpha[1] = -0.0;
        let back = state(&columns(&Assessed::Particles(p.clone())));
        let Assessed::Particles(q) = back else {
            panic!("particles came back as samples")
        };
        assert_eq!(format!("{q:?}"), format!("{p:?}"));
        let s = Samples {
            x: vec![0.0, 1.0],
            f: vec![2.0, 3.0],
            fx: vec![1.0, 1.0],
        };
        assert_eq!(
            state(&columns(&Assessed::Samples(s.clone()))),
            Assessed::Samples(s)
        );
    }
}
