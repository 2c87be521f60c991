//! `esc keys` and the key table of docs/simulation.md: generated from the core's key table, never edited by
//! hand (the README once lacked `control.quantisation` while every other table had it).

mod common;

use common::{esc, stdout};
use std::path::Path;

fn readme_block() -> String {
    let text =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/simulation.md")).unwrap();
    let start = text
        .find("<!-- scenario-keys -->\n")
        .expect("the key table markers of docs/simulation.md")
        + 23;
    let end = start + text[start..].find("<!-- /scenario-keys -->").unwrap();
    text[start..end].to_string()
}

#[test]
fn the_readmes_key_table_is_the_key_table() {
    let dir = tempfile::tempdir().unwrap();
    let out = esc(&["keys"], dir.path());
    assert!(out.status.success());
    assert_eq!(
        readme_block(),
        stdout(&out),
        "docs/simulation.md's key table differs from the core's; regenerate with `esc keys --readme docs/simulation.md`"
    );
}

#[test]
fn every_key_a_scenario_file_has_is_listed_once_with_its_default() {
    let dir = tempfile::tempdir().unwrap();
    let table = stdout(&esc(&["keys"], dir.path()));
    let file = stdout(&esc(&["scenario", "table1"], dir.path()));
    let mut section = "";
    let mut listed = 0;
    for line in file.lines().filter(|l| !l.starts_with('#') && !l.is_empty()) {
        if let Some(name) = line.strip_prefix('[') {
            section = name.trim_end_matches(']');
            continue;
        }
        let (key, value) = line.split_once(" = ").unwrap();
        let row = format!("| `{section}.{key}` |");
        let rows: Vec<&str> = table.lines().filter(|l| l.starts_with(&row)).collect();
        assert_eq!(rows.len(), 1, "{section}.{key}");
        assert!(
            rows[0].contains(&format!("| `{}` |", value.trim_matches('"'))),
            "{}",
            rows[0]
        );
        listed += 1;
    }
    // `sim.step` is absent from the file (automatic) and listed as `auto`.
    assert_eq!(listed + 1, table.lines().count() - 2);
    assert!(table.contains("| `sim.step` | real | s | `auto` |"));
}

#[test]
fn readme_rewrites_only_the_block() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("R.md");
    std::fs::write(
        &path,
        "a\n<!-- scenario-keys -->\nold\n<!-- /scenario-keys -->\nb\n",
    )
    .unwrap();
    assert!(esc(&["keys", "--readme", path.to_str().unwrap()], dir.path())
        .status
        .success());
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(
        text.starts_with("a\n<!-- scenario-keys -->\n| key |")
            && text.ends_with("<!-- /scenario-keys -->\nb\n")
    );
    std::fs::write(&path, "no markers\n").unwrap();
    let out = esc(&["keys", "--readme", path.to_str().unwrap()], dir.path());
    assert!(!out.status.success() && common::stderr(&out).contains("scenario-keys"));
}
