//! What the planners' tests, bench and example share: the shipped maps, read
//! straight from configs/ (the scenario crate depends on this one, so it
//! cannot be used here), and Table 1's planners at 100 px per paper unit.
#![allow(dead_code)] // each includer uses part of it

use std::path::Path;

use fieldtree_collision::{World2, WorldSpec2};
use fieldtree_planners::{Rrt, RrtApf, RrtApfParams, RrtParams};

/// The `[world]` of `configs/<name>.toml`.
pub fn config_world(name: &str) -> World2 {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../configs/{name}.toml"));
    let doc: toml::Table = std::fs::read_to_string(path).unwrap().parse().unwrap();
    let mut table = doc["world"].as_table().unwrap().clone();
    // `kind` is the scenario's world kind, not part of a 2-D world spec.
    table.remove("kind");
    let spec: WorldSpec2 = toml::Value::Table(table).try_into().unwrap();
    spec.build().unwrap()
}

/// RRT with Table 1 at 100 px per paper unit.
pub fn table1_rrt() -> Rrt {
    Rrt::new(RrtParams::table1(100.0)).unwrap()
}

/// RRT+APF with Table 1 at 100 px per paper unit and the shipped scenarios'
/// choices, with the planners crate's default passage guard.
pub fn table1_rrt_apf() -> RrtApf {
    RrtApf::new(RrtApfParams::table1(100.0)).unwrap()
}
