//! `gspm.variants()` and `gspm.scenes()`: the registry of named method variants (as
//! `gspm variants --json` lists them) and the scenes.

use crate::errors::invalid;
use gspm::methods::REGISTRY;
use gspm::problems::refuses;
use gspm::run::SceneName;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The registered variants (every one, or those `scene` can run): dicts of `name`, `scheme`,
/// `description` and `reference`.
#[pyfunction]
#[pyo3(signature = (scene=None))]
pub fn variants<'py>(py: Python<'py>, scene: Option<&str>) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let scene = match scene {
        Some(name) => Some(scene_named(py, name)?),
        None => None,
    };
    REGISTRY
        .iter()
        .filter(|v| scene.is_none_or(|s| refuses(s, &v.method()).is_none()))
        .map(|v| {
            let row = PyDict::new(py);
            row.set_item("name", v.name)?;
            row.set_item("scheme", v.method().scheme.to_string())?;
            row.set_item("description", v.description)?;
            row.set_item("reference", v.reference)?;
            Ok(row)
        })
        .collect()
}

/// The scenes' names.
#[pyfunction]
pub fn scenes() -> Vec<&'static str> {
    use clap::ValueEnum;
    SceneName::value_variants()
        .iter()
        .map(|s| s.name())
        .collect()
}

/// The scene `name`, or the command line's message with the list.
pub fn scene_named(py: Python<'_>, name: &str) -> PyResult<SceneName> {
    use clap::ValueEnum;
    SceneName::from_str(name, false).map_err(|_| {
        let names: Vec<&str> = scenes();
        invalid(
            py,
            format!("unknown scene '{name}' (scenes: {})", names.join(", ")),
        )
    })
}
