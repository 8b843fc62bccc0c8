//! A CSV state as `gspm run` writes it (`x,m,rho,v,p,e,h`, shortest round-trip numbers) read
//! back into NumPy arrays: the arrays hold exactly the values of the file.

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The columns of `csv` (a header line, then rows of numbers) as a dict of arrays.
pub fn csv_arrays<'py>(py: Python<'py>, csv: &str) -> PyResult<Bound<'py, PyDict>> {
    let mut lines = csv.lines().filter(|l| !l.trim().is_empty());
    let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    let mut columns: Vec<Vec<f64>> = vec![Vec::new(); header.len()];
    for line in lines {
        for (column, cell) in columns.iter_mut().zip(line.split(',')) {
            column.push(cell.trim().parse().unwrap_or(f64::NAN));
        }
    }
    let out = PyDict::new(py);
    for (name, values) in header.iter().zip(columns) {
        out.set_item(name.trim(), PyArray1::from_vec(py, values))?;
    }
    Ok(out)
}
