//! The `cellular` node's bad parameters through the real binary: exit 2,
//! the file, line and column, the node and key, and no output file.

mod common;

use common::proctex;
use predicates::prelude::*;

const HEAD: &str =
    "version = 1\nscale = 4.0\n[output]\nheight = \"n\"\n[nodes.n]\ntype = \"cellular\"\n";

fn refused(body: &str, want: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("c.toml");
    std::fs::write(&f, format!("{HEAD}{body}")).unwrap();
    let o = dir.path().join("c.png");
    let mut pred = predicate::str::contains("node `n` (cellular)").boxed();
    for w in want {
        pred = pred.and(predicate::str::contains(*w)).boxed();
    }
    proctex()
        .arg("bake")
        .arg(&f)
        .arg("-o")
        .arg(&o)
        .args(["--size", "16"])
        .assert()
        .code(2)
        .stderr(pred);
    assert!(!o.exists());
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        1,
        "no temporary left behind"
    );
}

#[test]
fn bad_cellular_parameters_exit_2_naming_node_and_key() {
    refused("jitter = 1.5\n", &["c.toml:7:10", "`jitter`", "[0, 1]"]);
    refused(
        "metric = \"minkowski\"\nminkowski_p = 0.0\n",
        &["c.toml:8:15", "`minkowski_p`", "[1, 16]"],
    );
    refused(
        "return = \"f2_minus_f\"\n",
        &["c.toml:7:10", "did you mean \"f2_minus_f1\"?"],
    );
    refused(
        "metric = \"manhattan\"\nreturn = \"edge\"\n",
        &["`metric`", "Euclidean"],
    );
    refused("return = \"lookup\"\n", &["`return`", "lookup"]);
}

#[test]
fn cellular_presets_bake_plain_and_tileable() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["cellular", "cellular-f2-f1", "cracks", "cobblestone"] {
        for tile in [false, true] {
            let o = dir.path().join(format!("{name}{tile}.png"));
            let mut c = proctex();
            c.args(["bake", name, "-o"]).arg(&o).args(["--size", "32"]);
            if tile {
                c.arg("--tileable");
            }
            c.assert().success();
            assert!(o.exists());
        }
    }
}
