//! NumPy input: a `.npy` file (one array) or a `.npz` archive (a zip of `.npy` arrays, as
//! `numpy.savez` and `numpy.savez_compressed` write them), read with the `npyz` and `zip`
//! crates into the [`Table`] the text formats give, so that `--columns`, split states and
//! every check downstream apply unchanged.
//!
//! - **`.npz`**: each array is a column named as in the archive (`x`, `rho`, `p`, `e`, `m`,
//!   `h`, ...). Every array must be numeric (float, signed or unsigned integer) and 1-D, all
//!   of one length (the particles); 0-d arrays (scalars such as a time or a version) are
//!   skipped. A pickled object array (PySPH's own output keeps its particle arrays so, in
//!   `particles`) is refused with the way out: export the arrays with `numpy.savez`.
//! - **`.npy`**: a 1-D array is one column, a 2-D array of shape `(N, k)` is `k` columns (C or
//!   Fortran order); columns are numbered from 1 as whitespace columns are.
//! - **PySPH's names** ([`pysph_velocity`]): PySPH calls the x-velocity `u` (and `v` the
//!   y-velocity, zero in 1D), so in an `.npz` with an array `u`, gspm's velocity `v` is read
//!   from `u` unless `--columns` maps it.
//!
//! Values become cells as Rust writes them (`{:e}`, the shortest text that parses back to the
//! same number), so a value is read bit for bit. A row's "line" in messages is the particle's
//! 1-based position in the arrays. The archive's arrays are decompressed within the same byte
//! limit as the file ([`super::input_limit`]), so a small archive cannot unpack without bound.

use super::columns::{ColumnRef, Field};
use super::error::{AssessError, Location};
use super::read::{ColumnSel, Format, Row, Table};
use npyz::{DType, NpyFile, Order, TypeChar};
use std::io::Read;

/// Why an array cannot be a column: a message naming the file and the array.
fn array_error(file: &str, array: &str, why: impl std::fmt::Display) -> AssessError {
    AssessError::at(Location::file(file), format!("array '{array}': {why}"))
}

/// The values of one array as cells, its shape and its storage order.
struct ArrayCells {
    shape: Vec<u64>,
    order: Order,
    cells: Vec<String>,
}

/// Read a `.npy` array's values as cells; numeric dtypes only.
fn array_cells(file: &str, array: &str, bytes: &[u8]) -> Result<ArrayCells, AssessError> {
    let npy = NpyFile::new(bytes)
        .map_err(|e| array_error(file, array, format!("not a NumPy .npy array ({e})")))?;
    let (shape, order) = (npy.shape().to_vec(), npy.order());
    let dtype = npy.dtype();
    let refuse = |why: String| array_error(file, array, why);
    let DType::Plain(ts) = &dtype else {
        return Err(refuse(format!(
            "dtype {} is a structured type, not numbers",
            dtype.descr()
        )));
    };
    let read = |e: std::io::Error| refuse(format!("cannot be read ({e}): the file is damaged"));
    let cells: Vec<String> = match (ts.type_char(), ts.size_field()) {
        (TypeChar::Float, 8) => npy
            .into_vec::<f64>()
            .map_err(read)?
            .iter()
            .map(|&v| cell(v))
            .collect(),
        (TypeChar::Float, 4) => npy
            .into_vec::<f32>()
            .map_err(read)?
            .iter()
            .map(|&v| cell(f64::from(v)))
            .collect(),
        (TypeChar::Int, 1) => integers(npy.into_vec::<i8>().map_err(read)?),
        (TypeChar::Int, 2) => integers(npy.into_vec::<i16>().map_err(read)?),
        (TypeChar::Int, 4) => integers(npy.into_vec::<i32>().map_err(read)?),
        (TypeChar::Int, 8) => integers(npy.into_vec::<i64>().map_err(read)?),
        (TypeChar::Uint, 1) => integers(npy.into_vec::<u8>().map_err(read)?),
        (TypeChar::Uint, 2) => integers(npy.into_vec::<u16>().map_err(read)?),
        (TypeChar::Uint, 4) => integers(npy.into_vec::<u32>().map_err(read)?),
        (TypeChar::Uint, 8) => integers(npy.into_vec::<u64>().map_err(read)?),
        (TypeChar::Object, _) => {
            return Err(refuse(
                "holds pickled Python objects, which gspm does not read (PySPH's own .npz \
                 output keeps its particle arrays so, in 'particles'); export the arrays \
                 instead, e.g. numpy.savez('state.npz', x=pa.x, rho=pa.rho, p=pa.p, u=pa.u, \
                 e=pa.e, m=pa.m, h=pa.h) for a PySPH particle array pa"
                    .into(),
            ));
        }
        _ => {
            return Err(refuse(format!("dtype {ts} is not a float or integer type")));
        }
    };
    Ok(ArrayCells {
        shape,
        order,
        cells,
    })
}

/// A value as its cell: the shortest text that parses back to the same number.
pub(super) fn cell(v: f64) -> String {
    format!("{v:e}")
}

fn integers<T: ToString>(values: Vec<T>) -> Vec<String> {
    values.iter().map(ToString::to_string).collect()
}

/// The table of a `.npy` file: a 1-D array as one column, a 2-D one as its columns.
pub fn npy_table(file: &str, bytes: &[u8]) -> Result<Table, AssessError> {
    let name = std::path::Path::new(file)
        .file_name()
        .map_or_else(|| file.to_string(), |n| n.to_string_lossy().into_owned());
    let a = array_cells(file, &name, bytes)?;
    let (n, k) = match a.shape[..] {
        [n] => (n as usize, 1),
        [n, k] => (n as usize, k as usize),
        _ => {
            return Err(array_error(
                file,
                &name,
                format!(
                    "shape {:?}: a state is a 1-D array or a 2-D (particles, columns) one",
                    a.shape
                ),
            ));
        }
    };
    if n == 0 || k == 0 {
        return Err(array_error(file, &name, "no particle rows"));
    }
    let at = |i: usize, j: usize| match a.order {
        Order::C => i * k + j,
        Order::Fortran => j * n + i,
    };
    let rows = (0..n)
        .map(|i| Row {
            line: i + 1,
            cells: (0..k).map(|j| a.cells[at(i, j)].clone()).collect(),
        })
        .collect();
    Ok(Table {
        file: file.into(),
        header: None,
        header_at: 1,
        rows,
    })
}

/// The table of a `.npz` archive (its arrays as named columns) and the bytes its arrays
/// unpack to, at most `limit` of them (`what` names the limit in the message).
pub fn npz_table(
    file: &str,
    bytes: &[u8],
    limit: u64,
    what: &str,
) -> Result<(Table, u64), AssessError> {
    let whole = |why: String| AssessError::at(Location::file(file), why);
    let mut archive = zip::ZipArchive::new(std::io::Cursor::new(bytes))
        .map_err(|e| whole(format!("not a NumPy .npz archive (a zip file): {e}")))?;
    let mut unpacked: u64 = 0;
    let mut columns: Vec<(String, Vec<String>)> = Vec::new();
    for index in 0..archive.len() {
        let mut entry = archive.by_index(index).map_err(|e| {
            whole(format!(
                "member {} of the archive cannot be read: {e}",
                index + 1
            ))
        })?;
        let member = entry
            .name()
            .map_err(|e| {
                whole(format!(
                    "member {} of the archive has no readable name: {e}",
                    index + 1
                ))
            })?
            .into_owned();
        let name = member.strip_suffix(".npy").unwrap_or(&member).to_string();
        let room = limit.saturating_sub(unpacked);
        let mut data = Vec::new();
        (&mut entry)
            .take(room.saturating_add(1))
            .read_to_end(&mut data)
            .map_err(|e| {
                array_error(
                    file,
                    &name,
                    format!("cannot be unpacked ({e}): the archive is damaged"),
                )
            })?;
        unpacked += data.len() as u64;
        if unpacked > limit {
            return Err(whole(format!(
                "its arrays unpack to more than the {limit} bytes allowed for {what}"
            )));
        }
        let a = array_cells(file, &name, &data)?;
        match a.shape[..] {
            [] => continue,
            [_] => columns.push((name, a.cells)),
            _ => {
                return Err(array_error(
                    file,
                    &name,
                    format!(
                        "shape {:?}: each array of an .npz state is 1-D, one value per particle",
                        a.shape
                    ),
                ));
            }
        }
    }
    Ok((columns_table(file, columns)?, unpacked))
}

/// Named 1-D columns of one length as a table (an `.npz` archive's, an HDF5 file's, or arrays
/// in memory: [`super::arrays`]).
pub(super) fn columns_table(
    file: &str,
    columns: Vec<(String, Vec<String>)>,
) -> Result<Table, AssessError> {
    let Some((first, first_cells)) = columns.first() else {
        return Err(AssessError::at(
            Location::file(file),
            "the archive holds no 1-D arrays (no particle columns)",
        ));
    };
    let n = first_cells.len();
    if let Some((name, cells)) = columns.iter().find(|(_, c)| c.len() != n) {
        return Err(array_error(
            file,
            name,
            format!(
                "{} values where array '{first}' has {n}: the arrays are of unequal length",
                cells.len()
            ),
        ));
    }
    if n == 0 {
        return Err(array_error(
            file,
            first,
            "no particle rows (the arrays are empty)",
        ));
    }
    let header: Vec<String> = columns.iter().map(|(name, _)| name.clone()).collect();
    let rows = (0..n)
        .map(|i| Row {
            line: i + 1,
            cells: columns.iter().map(|(_, c)| c[i].clone()).collect(),
        })
        .collect();
    Ok(Table {
        file: file.into(),
        header: Some(header),
        header_at: 1,
        rows,
    })
}

/// PySPH's name of the x-velocity: in the first `.npz` or HDF5 table with an array `u`, gspm's `v`
/// is read from `u`, unless `mapping` (`--columns`) places `v` itself.
pub fn pysph_velocity(
    mut mapping: Vec<(Field, ColumnRef)>,
    tables: &[Table],
    formats: &[Format],
) -> Vec<(Field, ColumnRef)> {
    if mapping.iter().any(|(f, _)| *f == Field::V) {
        return mapping;
    }
    let has_u = |t: &Table| {
        t.header
            .as_ref()
            .is_some_and(|h| h.iter().any(|c| c == "u"))
    };
    if let Some((t, _)) = tables
        .iter()
        .zip(formats)
        .find(|(t, f)| matches!(f, Format::Npz | Format::Hdf5) && has_u(t))
    {
        mapping.push((
            Field::V,
            ColumnRef {
                file: Some(t.file.clone()),
                column: ColumnSel::Name("u".into()),
            },
        ));
    }
    mapping
}

#[cfg(test)]
mod tests {
    use super::*;
    use npyz::WriterBuilder;
    use std::io::Write;

    fn npy_of(values: &[f64], shape: &[u64]) -> Vec<u8> {
        let mut bytes = std::io::Cursor::new(Vec::new());
        let mut w = npyz::WriteOptions::new()
            .default_dtype()
            .shape(shape)
            .writer(&mut bytes)
            .begin_nd()
            .unwrap();
        w.extend(values.iter().copied()).unwrap();
        w.finish().unwrap();
        bytes.into_inner()
    }

    fn npz_of(arrays: &[(&str, Vec<u8>)], method: zip::CompressionMethod) -> Vec<u8> {
        let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
        let options = zip::write::SimpleFileOptions::default().compression_method(method);
        for (name, bytes) in arrays {
            zip.start_file(format!("{name}.npy"), options).unwrap();
            zip.write_all(bytes).unwrap();
        }
        zip.finish().unwrap().into_inner()
    }

    #[test]
    fn cells_parse_back_to_the_same_bits() {
        let values = [
            0.1,
            -1.1931247992616638,
            2.0995e10,
            1e-300,
            5e-324,
            f64::MAX,
            -0.0,
        ];
        let table = npy_table("a.npy", &npy_of(&values, &[values.len() as u64])).unwrap();
        let back = table.numbers(0).unwrap();
        for (v, b) in values.iter().zip(&back) {
            assert_eq!(v.to_bits(), b.to_bits(), "{v}");
        }
    }

    #[test]
    fn scalars_are_skipped_and_columns_keep_the_archive_order() {
        let npz = npz_of(
            &[
                ("x", npy_of(&[1.0, 2.0], &[2])),
                ("t", npy_of(&[0.2], &[])),
                ("rho", npy_of(&[3.0, 4.0], &[2])),
            ],
            zip::CompressionMethod::Stored,
        );
        let (table, unpacked) = npz_table("s.npz", &npz, 1 << 20, "test").unwrap();
        assert_eq!(
            table.header.as_deref(),
            Some(&["x".to_string(), "rho".into()][..])
        );
        assert_eq!(table.numbers(1).unwrap(), [3.0, 4.0]);
        assert!(unpacked > 0);
    }

    #[test]
    fn an_archive_that_unpacks_past_the_limit_is_refused() {
        let zeros = vec![0.0; 100_000];
        let npz = npz_of(
            &[("x", npy_of(&zeros, &[100_000]))],
            zip::CompressionMethod::Deflated,
        );
        assert!(npz.len() < 10_000, "{} bytes", npz.len());
        let e = npz_table("bomb.npz", &npz, 100_000, "the test's input").unwrap_err();
        let e = e.to_string();
        assert!(
            e.contains("bomb.npz") && e.contains("more than the 100000 bytes"),
            "{e}"
        );
    }

    #[test]
    fn a_2d_array_in_an_archive_is_refused_naming_it() {
        let npz = npz_of(
            &[("xy", npy_of(&[1.0, 2.0, 3.0, 4.0], &[2, 2]))],
            zip::CompressionMethod::Stored,
        );
        let e = npz_table("s.npz", &npz, 1 << 20, "test")
            .unwrap_err()
            .to_string();
        assert!(e.contains("array 'xy'") && e.contains("[2, 2]"), "{e}");
    }

    #[test]
    fn pysph_velocity_gives_way_to_the_mapping() {
        let npz = npz_of(
            &[("x", npy_of(&[1.0], &[1])), ("u", npy_of(&[2.0], &[1]))],
            zip::CompressionMethod::Stored,
        );
        let (table, _) = npz_table("s.npz", &npz, 1 << 20, "test").unwrap();
        let tables = [table];
        let mapped = pysph_velocity(Vec::new(), &tables, &[Format::Npz]);
        assert_eq!(mapped.len(), 1);
        assert_eq!(mapped[0].1.column, ColumnSel::Name("u".into()));
        assert!(pysph_velocity(Vec::new(), &tables, &[Format::Csv]).is_empty());
        let own = vec![(
            Field::V,
            ColumnRef {
                file: None,
                column: ColumnSel::Number(1),
            },
        )];
        assert_eq!(pysph_velocity(own.clone(), &tables, &[Format::Npz]), own);
    }
}
