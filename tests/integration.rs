//! Integration tests: one binary, modules beneath.
// A crate root resolves `mod x;` next to itself (tests/x.rs), hence the explicit path.
#[path = "integration/assess_any.rs"]
mod assess_any;
#[path = "integration/assess_cli.rs"]
mod assess_cli;
#[path = "integration/assess_rank_store.rs"]
mod assess_rank_store;
#[path = "integration/assess_regions.rs"]
mod assess_regions;
#[path = "integration/bounded_inputs.rs"]
mod bounded_inputs;
#[path = "integration/catalog.rs"]
mod catalog;
#[path = "integration/cfl_cli.rs"]
mod cfl_cli;
#[path = "integration/cli.rs"]
mod cli;
#[path = "integration/confinement.rs"]
mod confinement;
#[path = "integration/determinism.rs"]
mod determinism;
#[path = "integration/exact_detonation_cli.rs"]
mod exact_detonation_cli;
#[path = "integration/hdf5_input.rs"]
mod hdf5_input;
#[path = "integration/layers.rs"]
mod layers;
#[path = "integration/markdown_tables.rs"]
mod markdown_tables;
#[path = "integration/numpy_input.rs"]
mod numpy_input;
#[path = "integration/pipeline_cli.rs"]
mod pipeline_cli;
#[path = "integration/run_hygiene.rs"]
mod run_hygiene;
#[path = "integration/scene_files.rs"]
mod scene_files;
#[path = "integration/summary_schema.rs"]
mod summary_schema;
#[path = "integration/tnt_input.rs"]
mod tnt_input;
#[path = "integration/toy_method.rs"]
mod toy_method;
#[path = "integration/typed_numbers.rs"]
mod typed_numbers;
#[path = "integration/variants_at_defaults.rs"]
mod variants_at_defaults;
#[path = "integration/variants_cli.rs"]
mod variants_cli;
#[path = "integration/verify_cli.rs"]
mod verify_cli;
