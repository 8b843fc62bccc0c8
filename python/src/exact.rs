//! `gspm.exact`: the exact Riemann solution (Toro, chapter 4) and the TNT slab's detonation
//! (issue 21), sampled at NumPy arrays of positions.

use crate::errors::{invalid, json_value};
use gspm::assess::GivenRiemann;
use gspm::eos::IdealGas;
use gspm::problems::riemann_tube::measure::quantity;
use gspm::problems::tnt_slab::TntSlab;
use gspm::problems::tnt_slab::exact_query;
use gspm::riemann::exact::solve;
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The exact solution of the Riemann problem `left | right` (`[rho, v, p]`, one ideal gas of
/// `gamma`, the jump at `x0`) at time `t > 0` at the positions `x`: a dict of the arrays `rho`,
/// `v`, `p`, `e` and `star`, the star state.
#[pyfunction]
#[pyo3(signature = (left, right, gamma, x0, t, x))]
pub fn riemann<'py>(
    py: Python<'py>,
    left: [f64; 3],
    right: [f64; 3],
    gamma: f64,
    x0: f64,
    t: f64,
    x: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let problem = GivenRiemann::new(left, right, gamma, x0).map_err(|e| invalid(py, e))?;
    if !(t.is_finite() && t > 0.0) {
        return Err(invalid(py, format!("--t {t}: a finite time > 0")));
    }
    let sol = solve(problem.left, problem.right).map_err(|e| invalid(py, e))?;
    let gas = IdealGas::new(gamma).map_err(|e| invalid(py, e))?;
    let x = x.as_slice()?;
    let samples: Vec<_> = x.iter().map(|&x| sol.sample_at(x, x0, t)).collect();
    let out = PyDict::new(py);
    for field in ["rho", "v", "p", "e"] {
        let values: Vec<f64> = samples.iter().map(|s| quantity(s, &gas, field)).collect();
        out.set_item(field, PyArray1::from_vec(py, values))?;
    }
    let star = PyDict::new(py);
    star.set_item("p_star", sol.p_star())?;
    star.set_item("u_star", sol.u_star())?;
    star.set_item("rho_star_left", sol.rho_star_left())?;
    star.set_item("rho_star_right", sol.rho_star_right())?;
    out.set_item("star", star)?;
    Ok(out)
}

/// The TNT slab's exact detonation at time `t` (s) at the positions `x` (m): the document
/// `gspm exact detonation` prints (C-J state, Taylor wave, plateau, fronts) as a dict, with
/// `rho`, `v`, `p`, `e` as arrays and `region` as a list of names.
#[pyfunction]
pub fn detonation<'py>(
    py: Python<'py>,
    x: PyReadonlyArray1<'py, f64>,
    t: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let slab = TntSlab::default();
    let x = x.as_slice()?;
    let doc = exact_query::detonation(&slab, x, t).map_err(|e| invalid(py, e))?;
    let out = json_value(py, &doc.to_string())?;
    let samples = &doc["samples"];
    let column = |key: &str| -> Vec<f64> {
        x.iter()
            .enumerate()
            .map(|(i, _)| samples[i][key].as_f64().unwrap_or(f64::NAN))
            .collect()
    };
    for (field, key) in [("rho", "rho"), ("v", "u"), ("p", "p"), ("e", "e")] {
        out.set_item(field, PyArray1::from_vec(py, column(key)))?;
    }
    let regions: Vec<String> = (0..x.len())
        .map(|i| samples[i]["region"].as_str().unwrap_or("").to_string())
        .collect();
    out.set_item("region", regions)?;
    out.del_item("samples")?;
    Ok(out)
}
