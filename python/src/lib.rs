//! The `gspm` Python package's native module, `gspm._gspm`: thin bindings of the `gspm`
//! library. Arrays cross as NumPy `float64` arrays; every figure is the library's, computed by
//! the same calls the command line makes, so the numbers are the CLI's bit for bit. The
//! Python layer (`python/gspm/`) checks and converts the arguments and shapes the results.

mod assess;
mod errors;
mod exact;
mod interrupt;
mod registry;
mod run;
mod tables;

use pyo3::prelude::*;

/// The native module.
#[pymodule]
fn _gspm(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(exact::riemann, m)?)?;
    m.add_function(wrap_pyfunction!(exact::detonation, m)?)?;
    m.add_function(wrap_pyfunction!(assess::assess, m)?)?;
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    m.add_function(wrap_pyfunction!(registry::variants, m)?)?;
    m.add_function(wrap_pyfunction!(registry::scenes, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
