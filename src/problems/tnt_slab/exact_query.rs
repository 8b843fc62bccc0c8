//! The TNT slab's exact reference as a document (`gspm exact detonation` and the Python
//! package's `gspm.exact.detonation`): the C-J state of the JWL products (eq. 27) on their
//! Hugoniot, the Taylor wave along the isentrope through it, and the plateau at rest, with the
//! fronts at `x_d +- D t`, sampled at positions; the time and positions checked first.

use super::TntSlab;
use super::reference::DetonationReference;
use serde_json::{Value, json};

/// The document of `slab`'s exact state at every `xs` at `t` (SI units), or why not: the
/// slab's parameters, a time not after the detonation or past the fronts' arrival at the free
/// ends, or a position outside the slab.
pub fn detonation(slab: &TntSlab, xs: &[f64], t: f64) -> Result<Value, String> {
    let reference = slab.validate().map_err(|e| e.to_string())?;
    check_time(slab, t)?;
    for &x in xs {
        check_position(slab, x)?;
    }
    Ok(detonation_json(slab, &reference, xs, t))
}

/// The last time the reference holds: when the first front reaches a free end.
fn reference_holds_until(slab: &TntSlab) -> f64 {
    let (left, right) = slab.arrival_at_ends();
    left.min(right)
}

/// `t` must be after the detonation and before a front reaches an end.
fn check_time(slab: &TntSlab, t: f64) -> Result<(), String> {
    if t <= 0.0 {
        return Err(format!(
            "--t = {t} s must be > 0: the slab is detonated at t = 0"
        ));
    }
    let until = reference_holds_until(slab);
    if t > until {
        return Err(format!(
            "--t = {t} s is past t = {until:e} s, when the fronts reach the slab's free ends \
             (x = {} and {} m); from then on the ends' rarefactions enter and this reference \
             no longer holds",
            slab.domain.0, slab.domain.1
        ));
    }
    Ok(())
}

/// `x` must lie in the slab.
fn check_position(slab: &TntSlab, x: f64) -> Result<(), String> {
    let (a, b) = slab.domain;
    if !(a..=b).contains(&x) {
        return Err(format!("--x = {x} m lies outside the slab [{a}, {b}] m"));
    }
    Ok(())
}

/// The JSON document: the slab, the reference's states and speeds, and the samples.
fn detonation_json(slab: &TntSlab, reference: &DetonationReference, xs: &[f64], t: f64) -> Value {
    let cj = reference.cj();
    let (rho_p, p_p, c_p, e_p) = reference.plateau();
    let x_d = slab.detonation_point;
    let samples: Vec<Value> = xs
        .iter()
        .map(|&x| {
            let s = reference.sample(x - x_d, t);
            json!({
                "x": x,
                "region": reference.region(x - x_d, t).name(),
                "rho": s.rho,
                "u": s.u,
                "p": s.p,
                "e": s.e,
            })
        })
        .collect();
    json!({
        "problem": "tnt-slab",
        "units": "SI: x m, t s, rho kg/m^3, u m/s, p Pa, e J/kg (specific internal energy), c m/s",
        "slab": [slab.domain.0, slab.domain.1],
        "detonation_point": x_d,
        "t": t,
        "reference_holds_until": reference_holds_until(slab),
        "front_speed": reference.front_speed(),
        "fronts": [x_d - reference.front_position(t), x_d + reference.front_position(t)],
        "chapman_jouguet": {
            "d": cj.d, "rho": cj.rho, "u": cj.u, "p": cj.p, "e": cj.e, "c": cj.c,
        },
        "taylor_wave": {
            "head_speed": reference.fan_head_speed(),
            "tail_speed": reference.fan_tail_speed(),
        },
        "plateau": {
            "rho": rho_p, "u": 0.0, "p": p_p, "e": e_p, "c": c_p,
            "extent": [x_d - c_p * t, x_d + c_p * t],
        },
        "unreacted": {
            "rho": slab.jwl.rho0, "u": 0.0, "p": 0.0, "e": slab.e0,
        },
        "samples": samples,
    })
}
