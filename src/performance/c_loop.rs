//! The C loop yardstick: `sph1d.c` (the project's plain scalar C SPH step, shipped with the
//! harness), built with `gcc` at run time and run beside gspm's own step.
//!
//! The source is embedded in the binary ([`SOURCE`]); its header names where it comes from and
//! carries the build command (the line starting with [`BUILD_PREFIX`]), so the command lives
//! in one place. [`CLoop::build`] writes the source into a temporary folder and compiles it
//! there; without `gcc` on `PATH`, on a CPU without AVX2 (the command targets x86-64-v3) or if
//! the build fails, it says why, and the targets that need it are "not measured".

use crate::run::bounded_read::read_bounded_text;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// `sph1d.c`, a verbatim copy of the shared yardstick below a header of provenance.
pub const SOURCE: &str = include_str!("sph1d.c");

/// The start of the header line that holds the build command (`gcc` and its arguments).
const BUILD_PREFIX: &str = "// build: ";

/// The name the source is written under in the temporary folder.
pub const SOURCE_NAME: &str = "sph1d.c";

/// What the loop prints right after its figure: `... 12.34 ns per pair (both passes) ...`.
const FIGURE_UNIT: &str = " ns per pair";

/// The most output read from `gcc` or from a run of the loop, bytes.
const OUTPUT_LIMIT: u64 = 1 << 16;

/// The C loop, built and ready to run; its folder is removed when it is dropped.
pub struct CLoop {
    folder: tempfile::TempDir,
    binary: PathBuf,
}

/// The build command of [`SOURCE`]'s header, as written there.
pub fn build_line() -> Option<&'static str> {
    SOURCE.lines().find_map(|l| l.strip_prefix(BUILD_PREFIX))
}

/// The build command of [`SOURCE`]'s header: the program and its arguments.
fn build_command() -> Option<Vec<&'static str>> {
    let words: Vec<&str> = build_line()?.split_whitespace().collect();
    (!words.is_empty()).then_some(words)
}

/// The file the build command writes (the argument after `-o`).
fn output_name(command: &[&'static str]) -> Option<&'static str> {
    let at = command.iter().position(|w| *w == "-o")?;
    command.get(at + 1).copied()
}

/// Whether this CPU runs the x86-64-v3 code the build command asks for.
fn cpu_has_avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Runs `program` with `args` in `folder`, its output and errors in files there; returns
/// whether it succeeded and its output and errors (each read up to [`OUTPUT_LIMIT`]).
fn run_in(
    folder: &Path,
    program: &Path,
    args: &[String],
) -> std::io::Result<(bool, String, String)> {
    let (out_path, err_path) = (folder.join("stdout.txt"), folder.join("stderr.txt"));
    let status = Command::new(program)
        .args(args)
        .current_dir(folder)
        .stdin(Stdio::null())
        .stdout(std::fs::File::create(&out_path)?)
        .stderr(std::fs::File::create(&err_path)?)
        .status()?;
    let read = |path: &Path| {
        read_bounded_text(path, OUTPUT_LIMIT, "the C loop's output").map_err(std::io::Error::other)
    };
    Ok((status.success(), read(&out_path)?, read(&err_path)?))
}

/// The figure `sph1d` prints: the number before [`FIGURE_UNIT`], nanoseconds per pair.
fn parse_ns_per_pair(output: &str) -> Option<f64> {
    let before = &output[..output.find(FIGURE_UNIT)?];
    let number = before.split_whitespace().last()?;
    number
        .parse()
        .ok()
        .filter(|ns: &f64| ns.is_finite() && *ns > 0.0)
}

impl CLoop {
    /// Builds the loop in a temporary folder, or says why it cannot be measured here.
    pub fn build() -> Result<Self, String> {
        let command = build_command().ok_or("sph1d.c carries no build line")?;
        let binary_name = output_name(&command).ok_or("the build line names no output")?;
        let compiler = command[0];
        if Command::new(compiler)
            .arg("--version")
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status()
            .is_err()
        {
            return Err(format!("{compiler} not found"));
        }
        if !cpu_has_avx2() {
            return Err("this CPU lacks AVX2, which the C loop's build targets".into());
        }
        let folder = tempfile::Builder::new()
            .prefix("gspm-c-loop-")
            .tempdir()
            .map_err(|e| format!("no temporary folder for the C loop: {e}"))?;
        std::fs::write(folder.path().join(SOURCE_NAME), SOURCE)
            .map_err(|e| format!("could not write {SOURCE_NAME}: {e}"))?;
        let args: Vec<String> = command[1..].iter().map(|w| w.to_string()).collect();
        match run_in(folder.path(), Path::new(compiler), &args) {
            Ok((true, _, _)) => Ok(Self {
                binary: folder.path().join(binary_name),
                folder,
            }),
            Ok((false, _, errors)) => Err(format!(
                "{compiler} failed on {SOURCE_NAME}: {}",
                errors.lines().next().unwrap_or("")
            )),
            Err(e) => Err(format!("{compiler} could not be run: {e}")),
        }
    }

    /// Nanoseconds per pair of `steps` steps at `n` particles and `h_over_dx` (the loop's own
    /// timing of its time loop), or why there is none.
    pub fn ns_per_pair(&self, n: usize, h_over_dx: f64, steps: usize) -> Result<f64, String> {
        let args = [n.to_string(), h_over_dx.to_string(), steps.to_string()];
        match run_in(self.folder.path(), &self.binary, &args) {
            Ok((true, output, _)) => parse_ns_per_pair(&output)
                .ok_or_else(|| format!("the C loop printed no figure: {output:?}")),
            Ok((false, _, errors)) => Err(format!("the C loop failed: {errors:?}")),
            Err(e) => Err(format!("the C loop could not be run: {e}")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_source_is_the_yardstick_with_its_build_line() {
        let command = build_command().expect("a build line");
        assert_eq!(command[0], "gcc");
        assert!(command.contains(&"-mno-fma") && command.contains(&"-O3"));
        assert_eq!(output_name(&command), Some("sph1d"));
        // the yardstick's own first line follows the header
        assert!(SOURCE.contains("\n// Minimal 1D SPH step (summation density"));
    }

    #[test]
    fn the_figure_is_read_from_the_loop_output() {
        let line = "n=6400 h/dx=8.0 steps=200 pairs/step=102264  12.34 ns per pair (both passes)  chk=1.0\n";
        assert_eq!(parse_ns_per_pair(line), Some(12.34));
        assert_eq!(parse_ns_per_pair("no figure"), None);
        assert_eq!(parse_ns_per_pair("x nan ns per pair"), None);
    }
}
