//! The README is true (issue 25): its quick start's scenario is the shipped file it names, its
//! commands run as written and make what they say, its tables (and those of docs/) render with
//! the same number of cells in every row, and it stays a guide of at most 250 lines.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn readme() -> String {
    std::fs::read_to_string(root().join("README.md")).unwrap()
}

/// The fenced blocks of `language` in `text`, in order.
fn blocks<'a>(text: &'a str, language: &str) -> Vec<&'a str> {
    let fence = format!("```{language}\n");
    text.split(&fence).skip(1).filter_map(|b| b.split("\n```").next()).collect()
}

#[test]
fn the_quick_start_scenario_is_the_shipped_one() {
    let readme = readme();
    let quick = readme.split("## Quick start").nth(1).unwrap();
    let shown = vbi_scenario::Scenario::parse(blocks(quick, "toml")[0], "README").unwrap();
    let shipped = vbi_scenario::Scenario::load(&root().join("scenarios/virm6-coach-arch2d.toml")).unwrap();
    assert_eq!(shown.bridge, shipped.bridge);
    assert_eq!(shown.train, shipped.train);
    assert_eq!(shown.run.step, shipped.run.step);
}

#[test]
fn the_quick_start_commands_run_as_written() {
    let readme = readme();
    let quick = readme.split("## Quick start").nth(1).unwrap();
    let dir = tempfile::tempdir().unwrap();
    std::os::unix::fs::symlink(root().join("scenarios"), dir.path().join("scenarios")).unwrap();
    let commands = blocks(quick, "sh")[0];
    for line in commands.lines() {
        let command = line.split('#').next().unwrap().trim();
        let words: Vec<&str> = command.split_whitespace().collect();
        assert_eq!(words[0], "vbi", "{line}");
        let out = Command::new(env!("CARGO_BIN_EXE_vbi")).args(&words[1..]).current_dir(dir.path()).output().unwrap();
        assert!(out.status.success(), "{command}: {}", String::from_utf8_lossy(&out.stderr));
    }
    for made in ["run.csv", "comfort/index.html", "speeds/sweep.csv", "speeds/sweep.svg", "ref.csv"] {
        assert!(dir.path().join(made).is_file(), "the quick start makes {made}");
    }
}

/// The cells of a table row: GitHub splits a row at every pipe that is not escaped, inside code
/// spans too.
fn cells(row: &str) -> usize {
    let (mut count, mut previous) = (0, ' ');
    for c in row.chars() {
        if c == '|' && previous != '\\' {
            count += 1;
        }
        previous = c;
    }
    count
}

#[test]
fn every_table_has_as_many_cells_in_each_row_as_in_its_header() {
    let mut pages = vec![root().join("README.md")];
    for entry in std::fs::read_dir(root().join("docs")).unwrap() {
        pages.push(entry.unwrap().path());
    }
    for page in &pages {
        let text = std::fs::read_to_string(page).unwrap();
        let mut header: Option<(usize, usize)> = None;
        for (k, line) in text.lines().enumerate() {
            match (line.starts_with('|'), header) {
                (true, None) => header = Some((k, cells(line))),
                (true, Some((at, n))) => {
                    assert_eq!(cells(line), n, "{}:{}: a row of the table at line {}", page.display(), k + 1, at + 1)
                }
                (false, Some(_))
                    if !line.trim().is_empty() && text.lines().nth(k + 1).is_some_and(|l| l.starts_with('|')) =>
                {
                    panic!("{}:{}: a line breaks the table", page.display(), k + 1)
                }
                (false, _) => header = None,
            }
        }
    }
}

#[test]
fn the_readme_is_a_guide_of_at_most_250_lines_and_its_links_exist() {
    let readme = readme();
    assert!(readme.lines().count() <= 250, "{} lines", readme.lines().count());
    assert!(readme.starts_with("# vbi"));
    let first = blocks(&readme, "sh")[0];
    assert!(first.contains("demo") && first.contains("scripts/test"), "the two commands come first: {first}");
    for word in readme.split('`').skip(1).step_by(2) {
        let path = Path::new(word);
        if (word.starts_with("docs/") || word.starts_with("scripts/")) && !word.contains(' ') {
            assert!(root().join(path).exists(), "the README names {word}, which is not there");
        }
    }
}
