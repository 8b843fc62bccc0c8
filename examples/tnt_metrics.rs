//! Print every metric of the TNT-slab study (`verification/tnt-slab.toml`), the numbers its
//! gates and claims refer to: `cargo run --release --example tnt_metrics [quick]`.
use gspm::verify::{self, catalog};

fn main() {
    let quick = std::env::args().nth(1).as_deref() == Some("quick");
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("verification/tnt-slab.toml");
    let study = catalog::load_file(&file).expect("the study file loads");
    let study = verify::CatalogStudy::load(study).expect("the study's parameters are valid");
    let result = study.run_alone(quick).expect("the study runs");
    for (key, value) in &result.metrics {
        println!("{key} = {value:.6e}");
    }
}
