//! HDF5 input (`.h5`, `.hdf5`; cargo feature `hdf5`, off by default): a file's 1-D numeric
//! datasets read, with the pure-Rust `hdf5-pure` crate (no HDF5 C library), into the
//! [`Table`] the other formats give, each dataset a column named as in the file, so that
//! `--columns`, split states and every check downstream apply unchanged.
//!
//! - **Where the arrays are**: the root group's datasets, as `h5py`'s `f.create_dataset('x',
//!   data=x)` writes them; or, when the root holds none, PySPH's layout
//!   `particles/<array>/arrays/<property>` with exactly one particle array (several are
//!   refused, naming them: a state is one particle array).
//! - Every dataset must be numeric and 1-D, all of one length; 0-d datasets (a time, a
//!   count) are skipped; a 2-D one is refused. PySPH's `u` is the x-velocity, as in an `.npz`
//!   ([`super::numpy::pysph_velocity`]).
//! - Floats become cells as Rust writes them (`{:e}`, read back bit for bit), integers as
//!   integers. A dataset's values are counted against the same byte limit as the file before
//!   it is read ([`super::input_limit`]), so a small compressed file cannot unpack without
//!   bound.

use super::error::{AssessError, Location};
use super::numpy::columns_table;
use super::read::Table;
use hdf5_pure::{DType, File, Group};

/// The group of PySPH's particle arrays.
const PYSPH_PARTICLES: &str = "particles";

fn whole(file: &str, why: impl std::fmt::Display) -> AssessError {
    AssessError::at(Location::file(file), why.to_string())
}

fn dataset_error(file: &str, name: &str, why: impl std::fmt::Display) -> AssessError {
    AssessError::at(Location::file(file), format!("dataset '{name}': {why}"))
}

/// The group whose datasets are the state's columns, and its path for messages.
fn state_group(file: &str, h5: &File) -> Result<(Group, String), AssessError> {
    let root = h5.root();
    let damaged = |e: hdf5_pure::Error| whole(file, format!("cannot be read ({e})"));
    if !root.datasets().map_err(damaged)?.is_empty() {
        return Ok((root, "/".into()));
    }
    let Ok(particles) = root.group(PYSPH_PARTICLES) else {
        return Err(whole(
            file,
            "the file holds no datasets at its root and no PySPH 'particles' group",
        ));
    };
    let arrays = particles.groups().map_err(damaged)?;
    match arrays.as_slice() {
        [one] => {
            let path = format!("{PYSPH_PARTICLES}/{one}/arrays");
            let group = root.group(&path).map_err(|e| {
                whole(
                    file,
                    format!("PySPH's particle array '{one}' has no 'arrays' group ({e})"),
                )
            })?;
            Ok((group, path))
        }
        [] => Err(whole(file, "its 'particles' group holds no particle array")),
        many => Err(whole(
            file,
            format!(
                "its 'particles' group holds {} particle arrays ({}): a state is one of them; \
                 write the one to assess to its own file",
                many.len(),
                many.join(", ")
            ),
        )),
    }
}

/// One dataset's values as cells (`None` for a 0-d dataset), within `room` bytes of the
/// limit for `what`.
fn cells(
    file: &str,
    group: &Group,
    name: &str,
    (room, what): (u64, &str),
) -> Result<Option<(Vec<String>, u64)>, AssessError> {
    let refuse = |why: String| dataset_error(file, name, why);
    let read = |e: hdf5_pure::Error| refuse(format!("cannot be read ({e})"));
    let ds = group.dataset(name).map_err(read)?;
    let shape = ds.shape().map_err(read)?;
    let n = match shape[..] {
        [] => return Ok(None),
        [n] => n,
        _ => {
            return Err(refuse(format!(
                "shape {shape:?}: each dataset of an HDF5 state is 1-D, one value per particle"
            )));
        }
    };
    let bytes = n.saturating_mul(8);
    if bytes > room {
        return Err(refuse(format!(
            "its {n} values need {bytes} bytes, more than the {room} bytes left of those \
             allowed for {what}"
        )));
    }
    let cells = match ds.dtype().map_err(read)? {
        DType::F64 | DType::F32 => ds
            .read_f64()
            .map_err(read)?
            .iter()
            .map(|v| format!("{v:e}"))
            .collect(),
        DType::I8
        | DType::I16
        | DType::I32
        | DType::I64
        | DType::U8
        | DType::U16
        | DType::U32
        | DType::U64 => ds
            .read_i64()
            .map_err(read)?
            .iter()
            .map(i64::to_string)
            .collect(),
        other => {
            return Err(refuse(format!(
                "type {other:?} is not a float or integer type"
            )));
        }
    };
    Ok(Some((cells, bytes)))
}

/// The table of an HDF5 file (its 1-D datasets as named columns) and the bytes their values
/// take, at most `limit` of them (`what` names the limit in the message).
pub fn hdf5_table(
    file: &str,
    bytes: &[u8],
    limit: u64,
    what: &str,
) -> Result<(Table, u64), AssessError> {
    let h5 = File::from_bytes(bytes.to_vec())
        .map_err(|e| whole(file, format!("not an HDF5 file ({e})")))?;
    let (group, path) = state_group(file, &h5)?;
    let names = group
        .datasets()
        .map_err(|e| whole(file, format!("group {path} cannot be listed ({e})")))?;
    let mut used: u64 = 0;
    let mut columns = Vec::new();
    for name in names {
        let room = limit.saturating_sub(used);
        if let Some((values, size)) = cells(file, &group, &name, (room, what))? {
            used += size;
            columns.push((name, values));
        }
    }
    Ok((columns_table(file, columns)?, used))
}
