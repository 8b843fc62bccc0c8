//! A particle state from its tables: every wanted field found (mapped by `--columns` or by
//! its header name), files of a split state joined by particle index, the particles put in
//! position order, and no two at the same `x`.

use super::columns::{ColumnRef, Field};
use super::error::{AssessError, Location};
use super::read::{ColumnSel, Table};
use std::collections::{BTreeMap, HashMap};

/// The columns read, in position order, with where each value came from.
#[derive(Debug, Clone, PartialEq)]
pub struct ReadState {
    /// Number of particles.
    pub len: usize,
    /// Each field's values, sorted by `x`.
    pub values: BTreeMap<Field, Vec<f64>>,
    /// Each field's source line per particle (same order).
    pub lines: BTreeMap<Field, Vec<usize>>,
    /// Each field's file and column, for messages and the summary's `source` block.
    pub origin: BTreeMap<Field, (String, String)>,
}

impl ReadState {
    /// The values of `field` (empty when it was not read).
    pub fn get(&self, field: Field) -> &[f64] {
        self.values.get(&field).map_or(&[], Vec::as_slice)
    }

    /// Where particle `i`'s value of `field` is, for messages.
    pub fn at(&self, field: Field, i: usize) -> Location {
        let (file, column) = &self.origin[&field];
        Location::cell(file, self.lines[&field][i], column.clone())
    }
}

/// Where a field is: table and 0-based column.
type Place = (usize, usize);

/// Read `required` and, where present, `optional` fields from `tables`.
pub fn read_state(
    tables: &[Table],
    mapping: &[(Field, ColumnRef)],
    required: &[Field],
    optional: &[Field],
) -> Result<ReadState, AssessError> {
    let mut places: BTreeMap<Field, Place> = BTreeMap::new();
    let wanted = required
        .iter()
        .map(|&f| (f, true))
        .chain(optional.iter().map(|&f| (f, false)));
    for (field, need) in wanted {
        if let Some(place) = locate(tables, mapping, field, need)? {
            places.insert(field, place);
        }
    }
    refuse_shared_columns(tables, &places)?;
    let rows = join(tables, mapping)?;
    let mut state = extract(tables, &places, &rows)?;
    sort_by_x(&mut state)?;
    Ok(state)
}

/// The table and column of `field`, from the mapping or a header; an error if it is
/// `required` and nowhere.
fn locate(
    tables: &[Table],
    mapping: &[(Field, ColumnRef)],
    field: Field,
    required: bool,
) -> Result<Option<Place>, AssessError> {
    if let Some((_, r)) = mapping.iter().find(|(f, _)| *f == field) {
        let t = match &r.file {
            Some(f) => table_named(tables, f)?,
            None if tables.len() == 1 || matches!(r.column, ColumnSel::Name(_)) => {
                by_header(tables, &r.column).unwrap_or(0)
            }
            None => {
                return Err(AssessError::option(
                    "--columns",
                    field.name(),
                    "the state is split over several files: give the column as FILE:COL",
                ));
            }
        };
        return Ok(Some((t, tables[t].column(&r.column, field.name())?)));
    }
    let by_name = ColumnSel::Name(field.name().into());
    match by_header(tables, &by_name) {
        Some(t) => Ok(Some((t, tables[t].column(&by_name, field.name())?))),
        None if required => Err(missing(&tables[0], field)),
        None => Ok(None),
    }
}

fn missing(t: &Table, field: Field) -> AssessError {
    let name = field.name();
    match &t.header {
        Some(h) => AssessError::at(
            Location::cell(&t.file, t.header_line(), name),
            format!(
                "missing column '{name}' (the header has {}); map one with --columns {name}=COL",
                h.join(",")
            ),
        ),
        None => AssessError::at(
            Location::cell(&t.file, t.rows[0].line, name),
            format!(
                "missing column '{name}': whitespace columns have no names, map it with --columns {name}=N"
            ),
        ),
    }
}

/// The first table whose header has the named column.
fn by_header(tables: &[Table], sel: &ColumnSel) -> Option<usize> {
    let ColumnSel::Name(name) = sel else {
        return None;
    };
    tables
        .iter()
        .position(|t| t.header.as_ref().is_some_and(|h| h.contains(name)))
}

/// A table by file name (last path component) or 1-based position.
fn table_named(tables: &[Table], name: &str) -> Result<usize, AssessError> {
    let base = |f: &str| {
        std::path::Path::new(f)
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
    };
    if let Some(t) = tables
        .iter()
        .position(|t| t.file == name || base(&t.file).as_deref() == Some(name))
    {
        return Ok(t);
    }
    match name.parse::<usize>() {
        Ok(k) if (1..=tables.len()).contains(&k) => Ok(k - 1),
        _ => Err(AssessError::option(
            "--columns",
            name,
            format!(
                "names no input file (inputs: {})",
                tables
                    .iter()
                    .map(|t| t.file.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        )),
    }
}

/// Two fields read from one column is a mapping mistake.
fn refuse_shared_columns(
    tables: &[Table],
    places: &BTreeMap<Field, Place>,
) -> Result<(), AssessError> {
    for (a, pa) in places {
        if let Some((b, _)) = places.iter().find(|(b, pb)| *b > a && *pb == pa) {
            let t = &tables[pa.0];
            return Err(AssessError::at(
                Location::cell(&t.file, t.header_line(), t.label(pa.1)),
                format!(
                    "duplicate column mapping: '{}' and '{}' both read this column",
                    a.name(),
                    b.name()
                ),
            ));
        }
    }
    Ok(())
}

/// For each particle (in the first file's order), its row in every table: the same row for a
/// single file; for a split state, the rows of equal particle index.
fn join(tables: &[Table], mapping: &[(Field, ColumnRef)]) -> Result<Vec<Vec<usize>>, AssessError> {
    let n = tables[0].rows.len();
    if tables.len() == 1 {
        return Ok(vec![(0..n).collect()]);
    }
    let mut rows = Vec::with_capacity(tables.len());
    let first = indices(&tables[0], mapping)?;
    for t in tables {
        if t.rows.len() != n {
            return Err(AssessError::at(
                Location::line(&t.file, t.rows.last().map_or(1, |r| r.line)),
                format!(
                    "{} particle rows where {} has {n}: the files of a split state must agree on the particle count",
                    t.rows.len(),
                    tables[0].file
                ),
            ));
        }
        let own = indices(t, mapping)?;
        let row_of: HashMap<i64, usize> = own.iter().enumerate().map(|(r, &k)| (k, r)).collect();
        let mut order = Vec::with_capacity(n);
        for (r, k) in first.iter().enumerate() {
            let Some(&row) = row_of.get(k) else {
                let f = &tables[0];
                return Err(AssessError::at(
                    Location::line(&f.file, f.rows[r].line),
                    format!("particle index {k} is not in {}", t.file),
                ));
            };
            order.push(row);
        }
        rows.push(order);
    }
    Ok(rows)
}

/// The particle indices of a table: integers, each once.
fn indices(t: &Table, mapping: &[(Field, ColumnRef)]) -> Result<Vec<i64>, AssessError> {
    let sel = match mapping.iter().find(|(f, _)| *f == Field::Index) {
        Some((_, r)) => r.column.clone(),
        None => ColumnSel::Name("index".into()),
    };
    let col = t.column(&sel, "index").map_err(|_| {
        AssessError::at(
            Location::file(&t.file),
            "a state split over several files needs the particle index in each: --columns index=COL",
        )
    })?;
    let values = t.numbers(col)?;
    let mut seen: HashMap<i64, usize> = HashMap::new();
    let mut out = Vec::with_capacity(values.len());
    for (r, v) in values.into_iter().enumerate() {
        let at = Location::cell(&t.file, t.rows[r].line, t.label(col));
        if v.fract() != 0.0 || v.abs() > 1e15 {
            return Err(AssessError::at(
                at,
                format!("particle index {v} is not an integer"),
            ));
        }
        let k = v as i64;
        if let Some(&prev) = seen.get(&k) {
            return Err(AssessError::at(
                at,
                format!("particle index {k} repeats line {}", t.rows[prev].line),
            ));
        }
        seen.insert(k, r);
        out.push(k);
    }
    Ok(out)
}

fn extract(
    tables: &[Table],
    places: &BTreeMap<Field, Place>,
    rows: &[Vec<usize>],
) -> Result<ReadState, AssessError> {
    let n = tables[0].rows.len();
    let mut state = ReadState {
        len: n,
        values: BTreeMap::new(),
        lines: BTreeMap::new(),
        origin: BTreeMap::new(),
    };
    for (&field, &(t, col)) in places {
        let table = &tables[t];
        let numbers = table.numbers(col)?;
        let order = &rows[if rows.len() == 1 { 0 } else { t }];
        state
            .values
            .insert(field, order.iter().map(|&r| numbers[r]).collect());
        state
            .lines
            .insert(field, order.iter().map(|&r| table.rows[r].line).collect());
        state
            .origin
            .insert(field, (table.file.clone(), table.label(col)));
    }
    Ok(state)
}

/// Put the particles in position order (stable); two particles at one `x` are refused.
fn sort_by_x(state: &mut ReadState) -> Result<(), AssessError> {
    let x = state.get(Field::X).to_vec();
    let mut order: Vec<usize> = (0..state.len).collect();
    order.sort_by(|&a, &b| x[a].total_cmp(&x[b]));
    if let Some(w) = order.windows(2).find(|w| x[w[0]] == x[w[1]]) {
        let (first, second) = (w[0].min(w[1]), w[0].max(w[1]));
        return Err(AssessError::at(
            state.at(Field::X, second),
            format!(
                "x = {} repeats line {}: particles must have distinct positions to be sorted",
                x[second],
                state.lines[&Field::X][first]
            ),
        ));
    }
    for v in state.values.values_mut() {
        *v = order.iter().map(|&i| v[i]).collect();
    }
    for l in state.lines.values_mut() {
        *l = order.iter().map(|&i| l[i]).collect();
    }
    Ok(())
}
