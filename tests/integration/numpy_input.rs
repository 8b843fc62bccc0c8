//! `gspm assess` on NumPy files: `.npz` and `.npy` written by numpy itself (the fixtures of
//! `tests/fixtures/numpy/`, made by its `make_fixtures.py` from the `final.csv` beside them),
//! and an `.npz` written here from Rust (`zip` and `npyz`), each measured exactly as the same
//! values in CSV are; every bad NumPy input exits 2 naming the file and the array, and writes
//! nothing.

use crate::cli::{Scratch, gspm_in};
use npyz::WriterBuilder;
use serde_json::Value;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/numpy")
        .join(name)
}

/// `gspm assess shock-tube --input INPUT [extra] --out OUT` in `s`; its summary.json.
fn assess(s: &Scratch, input: &Path, extra: &[&str], out: &str) -> Value {
    let input = input.to_string_lossy();
    let mut args = vec!["assess", "shock-tube", "--input", &input, "--out", out];
    args.extend(extra);
    let o = gspm_in(s.path(), &args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "gspm {}: {err}", args.join(" "));
    let text = fs::read_to_string(s.path().join(out).join("summary.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

/// The CSV's `errors`, the reference every NumPy route must reproduce bit for bit.
fn csv_errors(s: &Scratch) -> Value {
    assess(s, &fixture("shock-tube-400.csv"), &[], "csv")["errors"].clone()
}

#[test]
fn an_npz_written_by_numpy_with_pysph_names_is_measured_as_its_csv() {
    let s = Scratch::new("npz-numpy");
    let want = csv_errors(&s);
    let got = assess(&s, &fixture("shock-tube-400.npz"), &[], "npz");
    assert_eq!(got["errors"], want);
    assert!(want.as_object().is_some_and(|e| e.contains_key("rho")));
    // PySPH's x-velocity is `u` (its `v`, zero in 1D, is the y-velocity)
    let columns = &got["source"]["columns"];
    let read_from = |field: &str| columns[field].as_str().unwrap().to_string();
    assert!(
        read_from("v").ends_with("shock-tube-400.npz column 4 (u)"),
        "{columns}"
    );
    assert!(
        read_from("rho").ends_with("shock-tube-400.npz column 2 (rho)"),
        "{columns}"
    );
    assert_eq!(got["source"]["files"][0]["format"], "npz");
    assert_eq!(got["source"]["files"][0]["rows"], 400);
}

#[test]
fn columns_override_the_pysph_names() {
    let s = Scratch::new("npz-columns");
    let want = csv_errors(&s);
    let got = assess(
        &s,
        &fixture("shock-tube-400.npz"),
        &["--columns", "v=v"],
        "npz",
    );
    // PySPH's y-velocity is zero: the velocity error is then the exact velocity's L1
    assert_ne!(got["errors"]["v"], want["v"]);
    assert_eq!(got["errors"]["rho"], want["rho"]);
    let v = got["source"]["columns"]["v"].as_str().unwrap();
    assert!(v.ends_with("shock-tube-400.npz column 5 (v)"), "{v}");
}

#[test]
fn a_2d_fortran_order_npy_written_by_numpy_is_measured_as_its_csv() {
    let s = Scratch::new("npy-numpy");
    let want = csv_errors(&s);
    let columns = ["--columns", "x=1,m=2,rho=3,v=4,p=5,e=6,h=7"];
    let got = assess(&s, &fixture("shock-tube-400.npy"), &columns, "npy");
    assert_eq!(got["errors"], want);
    assert_eq!(got["source"]["files"][0]["format"], "npy");
}

/// The CSV fixture's columns, by header name.
fn csv_columns() -> Vec<(String, Vec<f64>)> {
    let text = fs::read_to_string(fixture("shock-tube-400.csv")).unwrap();
    let mut lines = text.lines();
    let names: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let mut columns: Vec<(String, Vec<f64>)> = names.into_iter().map(|n| (n, vec![])).collect();
    for line in lines {
        for (cell, (_, values)) in line.split(',').zip(columns.iter_mut()) {
            values.push(cell.parse().unwrap());
        }
    }
    columns
}

/// An `.npz` of `columns` (float64 1-D arrays), stored or deflated.
fn write_npz(path: &Path, columns: &[(String, Vec<f64>)], deflated: bool) {
    let mut zip = zip::ZipWriter::new(fs::File::create(path).unwrap());
    let method = if deflated {
        zip::CompressionMethod::Deflated
    } else {
        zip::CompressionMethod::Stored
    };
    let options = zip::write::SimpleFileOptions::default().compression_method(method);
    for (name, values) in columns {
        let mut npy = std::io::Cursor::new(Vec::new());
        let mut writer = npyz::WriteOptions::new()
            .default_dtype()
            .writer(&mut npy)
            .begin_1d()
            .unwrap();
        writer.extend(values.iter().copied()).unwrap();
        writer.finish().unwrap();
        zip.start_file(format!("{name}.npy"), options).unwrap();
        zip.write_all(npy.get_ref()).unwrap();
    }
    zip.finish().unwrap();
}

#[test]
fn an_npz_written_from_rust_with_gspm_names_is_measured_as_its_csv() {
    let s = Scratch::new("npz-rust");
    let want = csv_errors(&s);
    for deflated in [false, true] {
        let path = s.path().join(format!("state-{deflated}.npz"));
        write_npz(&path, &csv_columns(), deflated);
        let got = assess(&s, &path, &[], &format!("rust-{deflated}"));
        assert_eq!(got["errors"], want, "deflated: {deflated}");
        assert!(
            got["source"]["columns"]["v"]
                .as_str()
                .unwrap()
                .ends_with("(v)")
        );
    }
    // --format chooses the reader whatever the extension
    let path = s.path().join("state.bin");
    write_npz(&path, &csv_columns(), true);
    let got = assess(&s, &path, &["--format", "npz"], "bin");
    assert_eq!(got["errors"], want);
}

/// `gspm assess shock-tube --input FILE` refused: exit 2, the file and every needle in the
/// message, no output folder.
fn refused(s: &Scratch, input: &Path, needles: &[&str]) {
    let input = input.to_string_lossy();
    let args = ["assess", "shock-tube", "--input", &input, "--out", "out"];
    let o = gspm_in(s.path(), &args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{input}: {err}");
    assert!(!err.contains("panicked"), "{err}");
    let file = Path::new(&*input).file_name().unwrap().to_string_lossy();
    for needle in std::iter::once(&*file).chain(needles.iter().copied()) {
        assert!(
            err.contains(needle),
            "{input}: stderr lacks {needle:?}: {err}"
        );
    }
    assert!(!s.path().join("out").exists(), "{input}: wrote out/");
}

#[test]
fn bad_numpy_files_are_refused_naming_the_file_and_array() {
    let s = Scratch::new("npz-bad");
    refused(
        &s,
        &fixture("unequal-lengths.npz"),
        &["array 'rho'", "9 values", "unequal length"],
    );
    refused(
        &s,
        &fixture("string-rho.npz"),
        &["array 'rho'", "dtype <U", "not a float or integer"],
    );
    refused(
        &s,
        &fixture("pickled.npz"),
        &["array 'particles'", "pickled", "numpy.savez"],
    );
    refused(
        &s,
        &fixture("no-rho.npz"),
        &["missing column 'rho'", "--columns rho="],
    );
    let whole = fs::read(fixture("shock-tube-400.npz")).unwrap();
    let cut = s.path().join("cut.npz");
    fs::write(&cut, &whole[..whole.len() / 2]).unwrap();
    refused(&s, &cut, &["not a NumPy .npz archive"]);
    let npy = fs::read(fixture("shock-tube-400.npy")).unwrap();
    let cut = s.path().join("cut.npy");
    fs::write(&cut, &npy[..npy.len() / 2]).unwrap();
    refused(&s, &cut, &["array 'cut.npy'", "damaged"]);
    let not_npy = s.path().join("text.npy");
    fs::write(&not_npy, "x,rho\n1,2\n").unwrap();
    refused(
        &s,
        &not_npy,
        &["array 'text.npy'", "not a NumPy .npy array"],
    );
    // a member whose bytes are damaged inside a valid archive (its stored .npy cut short)
    let mut columns = csv_columns();
    columns.truncate(2);
    let path = s.path().join("member.npz");
    write_npz(&path, &columns, false);
    let mut bytes = fs::read(&path).unwrap();
    let at = bytes.windows(6).position(|w| w == b"\x93NUMPY").unwrap();
    bytes[at + 1] = b'X';
    fs::write(&path, &bytes).unwrap();
    refused(&s, &path, &["array 'x'"]);
}
