//! The generated sources the benchmark compiles (`benches/generated/*.rs`) are what the generator writes
//! today: this test fails when they are stale. Regenerate with `FLEXROBOT_BLESS=1 cargo test -p
//! flexrobot-symbolic --test bench_sources`.

mod common;

use common::*;
use symbolic::{Lang, SymbolicRobot, robot_module};

#[test]
fn benchmark_sources_are_up_to_date() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("benches/generated");
    let bless = std::env::var_os("FLEXROBOT_BLESS").is_some();
    for stem in ["paper_rig_roll15", "elbow_roll_arm"] {
        let sym = SymbolicRobot::new(&model(&robot(stem)));
        let source = robot_module(&sym, Lang::Rust, stem).source;
        let path = dir.join(format!("{stem}.rs"));
        if bless {
            std::fs::write(&path, &source).unwrap();
        }
        let stored = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            stored == source,
            "{} is stale: regenerate with FLEXROBOT_BLESS=1 cargo test -p flexrobot-symbolic --test bench_sources",
            path.display()
        );
    }
}
