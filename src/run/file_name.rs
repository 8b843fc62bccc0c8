//! The one rule for a name that becomes a path in an output folder: a manifest's entry, a
//! study's report, a chart, a snapshot. A plain file name, so that whatever a file or a
//! catalog says, the path it names lies inside the folder.

/// The longest name accepted, in bytes (the limit of most file systems).
pub const MAX_NAME_BYTES: usize = 255;

/// Why `name` is not a plain file name ending in one of `kinds` (such as `".csv"`), or
/// `Ok(())` if it is one.
///
/// Plain means: not empty, at most [`MAX_NAME_BYTES`] bytes, no path separator (`/` or `\`),
/// not a dot file (which also rules out `.` and `..`), and no control character. A plain name
/// cannot be absolute, cannot climb out of its folder and cannot hide beside the commands'
/// own dot files (manifests, lock, staging).
pub fn check_plain_file_name(name: &str, kinds: &[&str]) -> Result<(), String> {
    if name.is_empty() {
        return Err("it is empty".into());
    }
    if name.len() > MAX_NAME_BYTES {
        return Err(format!("it is longer than {MAX_NAME_BYTES} bytes"));
    }
    if name.contains(['/', '\\']) {
        return Err("it holds a path separator".into());
    }
    if name.starts_with('.') {
        return Err("it starts with a dot (a hidden file, `.` or `..`)".into());
    }
    if name.chars().any(char::is_control) {
        return Err("it holds a control character".into());
    }
    if !kinds.is_empty() && !kinds.iter().any(|k| name.ends_with(k)) {
        return Err(format!("it does not end in {}", kinds.join(", ")));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const KINDS: &[&str] = &[".csv", ".json"];

    #[test]
    fn plain_names_of_the_kinds_pass() {
        for name in ["final.csv", "t_1e-6.csv", "summary.json", "a b.csv"] {
            assert_eq!(check_plain_file_name(name, KINDS), Ok(()), "{name}");
        }
    }

    #[test]
    fn every_name_that_leaves_the_folder_or_hides_is_refused() {
        let cases = [
            ("", "empty"),
            ("../victim.csv", "separator"),
            ("/etc/passwd.csv", "separator"),
            ("a\\b.csv", "separator"),
            ("..", "dot"),
            (".", "dot"),
            (".gspm-run.manifest.json", "dot"),
            ("a\nb.csv", "control"),
            ("a\0b.csv", "control"),
            ("victim.txt", "does not end in .csv, .json"),
        ];
        for (name, why) in cases {
            let err = check_plain_file_name(name, KINDS).unwrap_err();
            assert!(err.contains(why), "{name:?}: {err}");
        }
        let long = format!("{}.csv", "a".repeat(MAX_NAME_BYTES));
        assert!(
            check_plain_file_name(&long, KINDS)
                .unwrap_err()
                .contains("longer")
        );
        let longest = format!("{}.csv", "a".repeat(MAX_NAME_BYTES - 4));
        assert_eq!(check_plain_file_name(&longest, KINDS), Ok(()));
    }

    #[test]
    fn no_kinds_accepts_any_plain_name() {
        assert_eq!(check_plain_file_name("notes.txt", &[]), Ok(()));
        assert!(check_plain_file_name("../notes.txt", &[]).is_err());
    }
}
