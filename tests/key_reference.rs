//! docs/scenario-keys.md is the parser's (issue 25): for every table of a scenario, of the modes file
//! and of the frame file, the parser is asked for its keys (an unknown key makes it list the ones it
//! knows) and the page's section of that table must name each of them, and only them.

use std::collections::BTreeSet;
use std::path::Path;

const DEMO: &str = include_str!("../scenarios/demo.toml");

/// The keys the parser lists when `text` has the unknown key `zzz` in the table it reads first.
fn parser_keys(text: &str) -> BTreeSet<String> {
    let error = match vbi_scenario::Scenario::parse(text, "case") {
        Ok(_) => panic!("an unknown key was accepted:\n{text}"),
        Err(e) => e.to_string(),
    };
    let listed = error
        .split("unknown field `zzz`, expected ")
        .nth(1)
        .unwrap_or_else(|| panic!("not an unknown-field error: {error}"));
    let listed = listed.lines().next().unwrap().trim_start_matches("one of ");
    listed.split('`').skip(1).step_by(2).map(str::to_string).collect()
}

/// The first-column keys of the page's section whose heading is `heading`.
fn documented_keys(page: &str, heading: &str) -> BTreeSet<String> {
    let section = page
        .split("\n## ")
        .find(|s| s.lines().next() == Some(heading))
        .unwrap_or_else(|| panic!("docs/scenario-keys.md has no section `## {heading}`"));
    section
        .lines()
        .filter_map(|l| l.strip_prefix("| `"))
        .filter_map(|l| l.split_once('`').map(|(k, _)| k.to_string()))
        .collect()
}

#[test]
fn every_table_of_the_parser_is_documented_key_for_key() {
    let page = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/scenario-keys.md")).unwrap();
    let with = |table: &str| format!("{DEMO}\n{table}\nzzz = 1\n");
    // (the page's heading, a scenario whose first unknown key is in that table)
    let cases: Vec<(&str, String)> = vec![
        ("top level", format!("zzz = 1\n{DEMO}")),
        ("`[bridge]`", DEMO.replacen("[bridge]\n", "[bridge]\nzzz = 1\n", 1)),
        ("`[train]`", DEMO.replacen("[train]\n", "[train]\nzzz = 1\n", 1)),
        ("`[[train.vehicle]]`", DEMO.replacen("[[train.vehicle]]\n", "[[train.vehicle]]\nzzz = 1\n", 1)),
        ("`[[train.force]]`", with("[[train.force]]")),
        ("`[run]`", DEMO.replacen("[run]\n", "[run]\nzzz = 1\n", 1)),
        ("`[reference]`", with("[reference]")),
        ("`[track]`", with("[track]")),
        ("`[[track.harmonic]]`", with("[[track.harmonic]]")),
        ("`[[track.transition]]`", with("[[track.transition]]")),
        ("`[[track.wheel]]`", with("[[track.wheel]]")),
        ("modes file (`modes_file`, `[bridge.modes_data]`)", with("[bridge.modes_data]")),
        ("modes file: `modes[]`", with("[[bridge.modes_data.modes]]")),
        ("frame file (`frame_file`, `[bridge.frame_data]`)", with("[bridge.frame_data]")),
        ("frame file: `[[supports]]`", with("[[bridge.frame_data.supports]]")),
        ("frame file: `[[masses]]`", with("[[bridge.frame_data.masses]]")),
        ("frame file: `[sections.NAME]`", with("[bridge.frame_data.sections.deck]")),
        ("frame file: `[[members]]`", with("[[bridge.frame_data.members]]")),
    ];
    for (heading, text) in &cases {
        let (parser, page) = (parser_keys(text), documented_keys(&page, heading));
        let missing: Vec<_> = parser.difference(&page).collect();
        let unknown: Vec<_> = page.difference(&parser).collect();
        assert!(missing.is_empty(), "{heading}: the parser's keys {missing:?} are not documented");
        assert!(unknown.is_empty(), "{heading}: documented keys {unknown:?} are not the parser's");
        assert!(parser.len() >= 2, "{heading}: {parser:?}");
    }
    // Every section of the page is one of the tables asked about (no section left unchecked).
    for heading in page.split("\n## ").skip(1).filter_map(|s| s.lines().next()) {
        assert!(cases.iter().any(|(h, _)| *h == heading), "`## {heading}` is not checked against the parser");
    }
}
