//! `gspm assess` on HDF5 files written by h5py (the HDF5 C library; the fixtures of
//! `tests/fixtures/hdf5/`, made by its `make_fixtures.py` from the `state.csv` beside them):
//! with the cargo feature `hdf5`, a file of root datasets (chunked, gzip-compressed) and one in
//! PySPH's layout are measured exactly as the same values in CSV are, and every bad HDF5 input
//! exits 2 naming the file and writes nothing; without the feature, an HDF5 file is refused
//! saying how to read it.

use std::path::{Path, PathBuf};

fn fixture(name: &str) -> String {
    let p: PathBuf = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/hdf5");
    p.join(name).display().to_string()
}

#[cfg(feature = "hdf5")]
mod with_the_feature {
    use super::fixture;
    use crate::assess_cli::refused;
    use crate::cli::{Scratch, gspm_in};
    use serde_json::Value;
    use std::fs;

    /// `gspm assess shock-tube --input INPUT --out OUT` in `s`; its summary.json.
    fn assess(s: &Scratch, input: &str, out: &str) -> Value {
        let args = ["assess", "shock-tube", "--input", input, "--out", out];
        let o = gspm_in(s.path(), &args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(0), "gspm {}: {err}", args.join(" "));
        serde_json::from_str(&fs::read_to_string(s.path().join(out).join("summary.json")).unwrap())
            .unwrap()
    }

    #[test]
    fn h5py_files_at_the_root_and_in_pysphs_layout_are_measured_as_their_csv() {
        let s = Scratch::new("hdf5");
        let want = assess(&s, &fixture("state.csv"), "csv");
        assert!(
            want["errors"]["rho"]["l1"]
                .as_f64()
                .is_some_and(|v| v > 0.0)
        );
        for (file, v_from) in [("root.h5", "(v)"), ("pysph.h5", "(u)")] {
            let got = assess(&s, &fixture(file), file);
            assert_eq!(got["errors"], want["errors"], "{file}");
            assert_eq!(got["energy"], want["energy"], "{file}");
            assert_eq!(got["source"]["files"][0]["format"], "hdf5");
            assert_eq!(got["source"]["files"][0]["rows"], 400);
            let v = got["source"]["columns"]["v"].as_str().unwrap();
            assert!(v.ends_with(v_from), "{file}: v read from {v}");
        }
    }

    #[test]
    fn every_bad_hdf5_input_exits_2_naming_the_file_and_writes_nothing() {
        let s = Scratch::new("hdf5-bad");
        let p = s.path();
        let cases: [(&str, &[&str]); 4] = [
            (
                "two_arrays.h5",
                &["two_arrays.h5", "2 particle arrays", "boundary, fluid"],
            ),
            ("two_d.h5", &["two_d.h5", "dataset 'rho'", "1-D"]),
            ("unequal.h5", &["unequal.h5", "unequal length"]),
            ("state.csv", &["state.csv", "not an HDF5 file"]),
        ];
        for (file, needles) in cases {
            let f = fixture(file);
            refused(
                p,
                &[
                    "assess",
                    "shock-tube",
                    "--input",
                    &f,
                    "--format",
                    "hdf5",
                    "--out",
                    "out",
                ],
                needles,
            );
        }
    }
}

#[cfg(not(feature = "hdf5"))]
#[test]
fn without_the_feature_an_hdf5_file_is_refused_saying_how_to_read_it() {
    use crate::cli::{Scratch, gspm_in};
    let s = Scratch::new("hdf5-off");
    let f = fixture("root.h5");
    let o = gspm_in(
        s.path(),
        &["assess", "shock-tube", "--input", &f, "--out", "out"],
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("root.h5") && err.contains("--features hdf5"),
        "{err}"
    );
    assert!(!s.path().join("out").exists());
}
