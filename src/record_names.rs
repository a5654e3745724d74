//! Names for records read from several files: each file's stem, or as many of its last path
//! components as set it apart from the others (`bridge/trip_1`, `full/trip_1`).

use std::path::{Component, Path};

/// One name per path, in order: the file's stem where it is the only file of that stem, else the
/// fewest trailing components (the last without its extension) that tell it from the others, and
/// the file name with its extension where only that does. Paths given twice keep one name, so that
/// the caller can refuse them.
pub fn distinct(paths: &[&Path]) -> Vec<String> {
    let mut parts: Vec<Vec<String>> = paths.iter().map(|p| components(p)).collect();
    // Which file each is: its canonical path where it exists (`a/r.csv` and `./a/../a/r.csv` are
    // one file), else the path as given.
    let whole: Vec<String> = paths
        .iter()
        .map(|p| std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf()).display().to_string())
        .collect();
    let full: Vec<Vec<String>> = paths.iter().map(|p| with_extension(p, &components(p))).collect();
    let mut depth = vec![1usize; paths.len()];
    loop {
        let names: Vec<String> = parts.iter().zip(&depth).map(|(p, &d)| joined(p, d)).collect();
        let mut grew = false;
        for i in 0..names.len() {
            let clashes = (0..names.len()).any(|j| j != i && names[j] == names[i] && whole[j] != whole[i]);
            if !clashes {
                continue;
            }
            if depth[i] < parts[i].len() {
                depth[i] += 1;
                grew = true;
            } else if parts[i] != full[i] {
                parts[i] = full[i].clone();
                depth[i] = 1;
                grew = true;
            }
        }
        if !grew {
            // Different files whose given paths end alike (`/a/r.csv`, `a/r.csv`): the paths as given.
            let clashing = |i: usize| (0..names.len()).any(|j| j != i && names[j] == names[i] && whole[j] != whole[i]);
            return (0..names.len())
                .map(|i| if clashing(i) { paths[i].display().to_string() } else { names[i].clone() })
                .collect();
        }
    }
}

/// The components with the last one's extension put back.
fn with_extension(path: &Path, parts: &[String]) -> Vec<String> {
    let mut parts = parts.to_vec();
    if let (Some(last), Some(name)) = (parts.last_mut(), path.file_name()) {
        *last = name.to_string_lossy().into_owned();
    }
    parts
}

/// The path's components, the last one without its extension.
fn components(path: &Path) -> Vec<String> {
    let mut parts: Vec<String> = path
        .components()
        .filter_map(|c| match c {
            Component::Normal(s) => Some(s.to_string_lossy().into_owned()),
            Component::ParentDir => Some("..".into()),
            _ => None,
        })
        .collect();
    if let (Some(last), Some(stem)) = (parts.last_mut(), path.file_stem()) {
        *last = stem.to_string_lossy().into_owned();
    }
    parts
}

/// The last `depth` components joined by `/`.
fn joined(parts: &[String], depth: usize) -> String {
    parts[parts.len().saturating_sub(depth)..].join("/")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(paths: &[&str]) -> Vec<String> {
        let paths: Vec<&Path> = paths.iter().map(Path::new).collect();
        distinct(&paths)
    }

    #[test]
    fn stems_where_they_differ() {
        assert_eq!(names(&["a/run.csv", "b/other.csv"]), ["run", "other"]);
    }

    #[test]
    fn folders_where_stems_clash() {
        assert_eq!(
            names(&["m/bridge/trip_1.txt", "m/full/trip_1.txt", "m/full/trip_2.txt"]),
            ["bridge/trip_1", "full/trip_1", "trip_2"]
        );
        assert_eq!(names(&["x/trip_2_alt/full.txt", "x/trip_4_alt/full.txt"]), ["trip_2_alt/full", "trip_4_alt/full"]);
        assert_eq!(names(&["a/b/c/r.csv", "d/b/c/r.csv"]), ["a/b/c/r", "d/b/c/r"]);
    }

    #[test]
    fn the_same_file_twice_keeps_one_name() {
        assert_eq!(names(&["a/r.csv", "a/r.csv"]), ["r", "r"]);
        // One existing file named two ways.
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir(dir.path().join("a")).unwrap();
        let file = dir.path().join("a/r.csv");
        std::fs::write(&file, "").unwrap();
        let other = dir.path().join("a/../a/r.csv");
        assert_eq!(distinct(&[&file, &other]), ["r", "r"]);
    }

    #[test]
    fn different_files_whose_paths_end_alike_are_named_by_their_paths() {
        assert_eq!(names(&["/x/a/r.csv", "x/a/r.csv"]), ["/x/a/r.csv", "x/a/r.csv"]);
    }

    #[test]
    fn an_extension_where_only_it_sets_apart() {
        assert_eq!(names(&["r.csv", "r.txt", "q.csv"]), ["r.csv", "r.txt", "q"]);
        assert_eq!(names(&["a/r.csv", "a/r.txt"]), ["r.csv", "r.txt"]);
    }
}
