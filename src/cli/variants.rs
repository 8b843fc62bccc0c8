//! `gspm variants [--scene S] [--json]`: the registry of named method variants.

use anyhow::Result;
use clap::Args;
use gspm::methods::REGISTRY;
use gspm::problems::refuses;
use gspm::run::SceneName;

#[derive(Args)]
pub(super) struct VariantsArgs {
    /// Only the variants this scene can run.
    #[arg(long)]
    scene: Option<SceneName>,
    /// JSON: an array of {name, scheme, options, description, reference, step} (step: the
    /// step rule a run takes when it sets neither --dt nor --cfl).
    #[arg(long)]
    json: bool,
}

pub(super) fn variants(args: VariantsArgs) -> Result<i32> {
    let listed: Vec<_> = REGISTRY
        .iter()
        .filter(|v| args.scene.is_none_or(|s| refuses(s, &v.method()).is_none()))
        .collect();
    if args.json {
        let rows: Vec<_> = listed
            .iter()
            .map(|v| {
                serde_json::json!({
                    "name": v.name,
                    "scheme": v.method().scheme,
                    "options": v.method(),
                    "description": v.description,
                    "reference": v.reference,
                    "step": v.method().default_step_text(),
                })
            })
            .collect();
        super::print_stdout(&(serde_json::to_string_pretty(&rows)? + "\n"))
    } else {
        let width = listed.iter().map(|v| v.name.len()).max().unwrap_or(0);
        let lines: String = listed
            .iter()
            .map(|v| {
                format!(
                    "{:width$}  {} ({}); step: {}\n",
                    v.name,
                    v.description,
                    v.reference,
                    v.method().default_step_text()
                )
            })
            .collect();
        super::print_stdout(&lines)
    }
}
