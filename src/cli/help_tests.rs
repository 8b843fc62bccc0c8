//! Every `--help` reads as help: no rustdoc syntax (intra-doc links, module paths) leaks from
//! the doc comments clap turns into help, and the commands say what they print and write.

use super::Cli;
use clap::CommandFactory;

/// Rustdoc syntax that means nothing to a reader of `--help`.
const RUSTDOC: [&str; 5] = ["[`", "`]", "crate::", "super::", "self::"];

/// `(the command's path, its long help)` of `command` and of every subcommand beneath it.
fn every_help(path: &str, command: &mut clap::Command) -> Vec<(String, String)> {
    let mut out = vec![(path.to_string(), command.render_long_help().to_string())];
    for sub in command.get_subcommands_mut() {
        let path = format!("{path} {}", sub.get_name());
        out.extend(every_help(&path, sub));
    }
    out
}

/// The long help of `gspm` followed by `path` (such as `["exact", "riemann"]`).
fn help_of(path: &[&str]) -> String {
    let mut command = Cli::command();
    command.build();
    let found = path
        .iter()
        .try_fold(&mut command, |c, name| c.find_subcommand_mut(name));
    found
        .unwrap_or_else(|| panic!("no command gspm {}", path.join(" ")))
        .render_long_help()
        .to_string()
}

#[test]
fn no_help_shows_rustdoc_syntax() {
    let mut command = Cli::command();
    command.build();
    let helps = every_help("gspm", &mut command);
    // the walk reaches the nested commands (gspm exact riemann) and the help ones
    assert!(
        helps.iter().any(|(p, _)| p == "gspm exact riemann"),
        "{helps:?}"
    );
    let leaks: Vec<String> = helps
        .iter()
        .flat_map(|(path, help)| {
            help.lines()
                .filter(|l| RUSTDOC.iter().any(|r| l.contains(r)))
                .map(move |l| format!("{path} --help: {}", l.trim()))
        })
        .collect();
    assert!(
        leaks.is_empty(),
        "rustdoc syntax in help:\n{}",
        leaks.join("\n")
    );
}

#[test]
fn the_exact_commands_say_they_print_json() {
    for path in [["exact", "riemann"], ["exact", "detonation"]] {
        let help = help_of(&path);
        assert!(
            help.contains("JSON"),
            "gspm {} --help:\n{help}",
            path.join(" ")
        );
    }
}

#[test]
fn assess_help_states_its_rules_and_outputs() {
    let help = help_of(&["assess"]);
    for needle in [
        "Particle count:",
        "x, m, rho, v, p, e, h",
        "--columns",
        "Window:",
        "summary.json",
        "report.md",
        "chart",
        "exits 2",
    ] {
        assert!(
            help.contains(needle),
            "'{needle}' missing from gspm assess --help:\n{help}"
        );
    }
}

#[test]
fn verify_help_points_to_list() {
    let help = help_of(&["verify"]);
    assert!(help.contains("gspm verify --list"), "{help}");
}
