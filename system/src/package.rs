//! Packaging the FMUs: `vbi fmu` writes Vehicle.fmu and Bridge.fmu for a scenario.
//!
//! The master does not link the model crates: it loads each FMU's shared library and asks it, through
//! its `vbi_fmu_describe` symbol, for the modelDescription.xml and documentation of the configuration,
//! so that what the archive declares is what its binary does.

use std::ffi::{CStr, CString, c_char};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, Result, bail};

/// The two FMUs: modelIdentifier and the stem of the cargo library that implements it.
pub const FMUS: [(&str, &str, &str); 2] =
    [("Vehicle", "vehicle", "vbi-vehicle-fmu"), ("Bridge", "bridge", "vbi-bridge-fmu")];

pub use vbi_cosim::import::platform;

fn library_file(stem: &str) -> String {
    format!("{}{stem}{}", std::env::consts::DLL_PREFIX, std::env::consts::DLL_SUFFIX)
}

/// The FMU shared libraries: in `$VBI_FMU_LIB_DIR` if set; otherwise, when run from the source tree,
/// built now (`cargo build` of the two FMU crates in the profile of this binary) and taken from
/// beside the executable; otherwise beside the executable, or in `../lib/vbi` of its folder (an
/// install by `scripts/install` or a release archive: `bin/vbi`, `lib/vbi/`).
pub fn fmu_libraries() -> Result<Vec<(String, PathBuf)>> {
    let dir = if let Some(dir) = std::env::var_os("VBI_FMU_LIB_DIR") {
        PathBuf::from(dir)
    } else {
        let exe = std::env::current_exe().context("cannot find the vbi executable")?;
        let dir = exe.parent().context("the executable has no folder")?.to_path_buf();
        let dir = if dir.ends_with("deps") || dir.ends_with("examples") {
            dir.parent().unwrap_or(&dir).to_path_buf()
        } else {
            dir
        };
        build_in_source_tree(&dir)?;
        let installed = dir.parent().map(|prefix| prefix.join("lib").join("vbi"));
        match installed {
            Some(lib) if !dir.join(library_file(FMUS[0].1)).is_file() && lib.is_dir() => lib,
            _ => dir,
        }
    };
    FMUS.iter()
        .map(|(id, stem, _)| {
            let path = dir.join(library_file(stem));
            if path.is_file() {
                Ok((id.to_string(), path))
            } else {
                bail!("the {id} FMU library {} was not found: install vbi with `scripts/install` (bin/vbi beside lib/vbi/), build the library with `cargo build -p vbi-{stem}-fmu`, or set VBI_FMU_LIB_DIR", path.display())
            }
        })
        .collect()
}

/// The folder of the shipped scenarios in an install (`share/vbi/scenarios` beside the executable's
/// `bin/`), if there is one.
pub fn shipped_scenarios() -> Option<PathBuf> {
    let exe = std::env::current_exe().ok()?;
    let dir = exe.parent()?.parent()?.join("share").join("vbi").join("scenarios");
    dir.is_dir().then_some(dir)
}

/// The newest modification time of the FMU libraries' sources (what their build depends on).
fn newest_source(workspace: &Path) -> Option<std::time::SystemTime> {
    fn walk(dir: &Path, newest: &mut Option<std::time::SystemTime>) {
        let Ok(entries) = std::fs::read_dir(dir) else { return };
        for entry in entries.flatten() {
            let path = entry.path();
            if path.is_dir() {
                if path.file_name().is_some_and(|n| n != "target" && n != "tests") {
                    walk(&path, newest);
                }
            } else if path.extension().is_some_and(|e| e == "rs" || e == "toml") {
                let modified = entry.metadata().and_then(|m| m.modified()).ok();
                *newest = (*newest).max(modified);
            }
        }
    }
    let mut newest = ["Cargo.lock", "Cargo.toml"]
        .iter()
        .filter_map(|f| std::fs::metadata(workspace.join(f)).and_then(|m| m.modified()).ok())
        .max();
    // The FMU crates and the workspace crates they depend on (cargo metadata would say; these are
    // fixed by the workspace's Cargo.toml files).
    for dir in ["fmu", "structure", "scenario", "reference"] {
        walk(&workspace.join(dir), &mut newest);
    }
    newest
}

/// When this binary sits in the source tree's target folder, (re)builds the FMU libraries beside it,
/// unless both are newer than every source they are built from (then cargo is not even started).
fn build_in_source_tree(exe_dir: &Path) -> Result<()> {
    let workspace = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap_or(Path::new("."));
    let target = exe_dir.parent().map(Path::to_path_buf);
    if !workspace.join("Cargo.toml").is_file() || target.as_deref().and_then(Path::parent) != Some(workspace) {
        return Ok(());
    }
    // A stamp written after each successful build: cargo leaves libraries that were up to date
    // untouched, so their own times may be older than an unrelated source's.
    let stamp = exe_dir.join(".vbi-fmu-build-stamp");
    let modified = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
    let built = FMUS.iter().map(|(_, stem, _)| modified(&exe_dir.join(library_file(stem)))).min().flatten();
    let built = built.map(|b| modified(&stamp).map_or(b, |s| s.max(b)));
    if let (Some(built), Some(source)) = (built, newest_source(workspace)) {
        if built > source {
            return Ok(());
        }
    }
    let profile = exe_dir.file_name().and_then(|p| p.to_str()).unwrap_or("debug");
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut command = Command::new(cargo);
    command.current_dir(workspace).args([
        "build",
        "--quiet",
        "--profile",
        if profile == "debug" { "dev" } else { profile },
    ]);
    for (_, _, package) in FMUS {
        command.args(["-p", package]);
    }
    let status = command.status().context("cannot run cargo to build the FMU libraries")?;
    if !status.success() {
        bail!("building the FMU libraries failed ({status})");
    }
    let _ = std::fs::write(&stamp, b"");
    Ok(())
}

/// The modelDescription.xml and documentation of a configuration, from the library itself.
pub fn describe(library: &Path, config: &str) -> Result<(String, String)> {
    // SAFETY: our own FMU library; the symbol has the signature export_fmi2! gives it.
    unsafe {
        let lib = libloading::Library::new(library).with_context(|| format!("cannot load {}", library.display()))?;
        let describe: libloading::Symbol<unsafe extern "C" fn(*const c_char) -> *mut c_char> =
            lib.get(b"vbi_fmu_describe").with_context(|| format!("{} has no vbi_fmu_describe", library.display()))?;
        let free: libloading::Symbol<unsafe extern "C" fn(*mut c_char)> = lib.get(b"vbi_fmu_free_string")?;
        let config = CString::new(config).context("the configuration contains a NUL byte")?;
        let raw = describe(config.as_ptr());
        let answer = CStr::from_ptr(raw).to_string_lossy().into_owned();
        free(raw);
        if let Some(e) = answer.strip_prefix("error: ") {
            bail!("{e}");
        }
        let (xml, html) = answer.split_once('\u{1e}').context("unexpected answer from vbi_fmu_describe")?;
        Ok((xml.to_string(), html.to_string()))
    }
}

/// The modelDescription.xml and documentation of `library` for `config`, checked to be the
/// `identifier` model.
fn contents(identifier: &str, library: &Path, config: &str) -> Result<(String, String)> {
    let (xml, html) = describe(library, config).with_context(|| format!("describing the {identifier} FMU"))?;
    let declared = vbi_cosim::ModelDescription::parse(&xml, &library.display().to_string())?.model_identifier;
    if declared != identifier {
        bail!(
            "{} is the `{declared}` model, not `{identifier}`: the FMU libraries are swapped or misnamed; rebuild them with `cargo build --workspace` or fix VBI_FMU_LIB_DIR",
            library.display()
        );
    }
    Ok((xml, html))
}

fn binary_entry(identifier: &str) -> String {
    format!("binaries/{}/{identifier}{}", platform(), std::env::consts::DLL_SUFFIX)
}

/// Writes `<out_dir>/<identifier>.fmu` for the configuration text (a scenario: its values are the
/// parameters' start values), returning its path.
pub fn package(identifier: &str, library: &Path, config: &str, out_dir: &Path) -> Result<PathBuf> {
    let (xml, html) = contents(identifier, library, config)?;
    let binary = std::fs::read(library).with_context(|| format!("cannot read {}", library.display()))?;
    std::fs::create_dir_all(out_dir).with_context(|| format!("cannot create {}", out_dir.display()))?;
    let path = out_dir.join(format!("{identifier}.fmu"));
    let file = std::fs::File::create(&path).with_context(|| format!("cannot create {}", path.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default());
    // The library is stored, not deflated: packaging and unpacking it is then a copy (a debug build's
    // 100 MB took a second to deflate).
    let stored = options.compression_method(zip::CompressionMethod::Stored);
    let entries: [(String, &[u8]); 4] = [
        ("modelDescription.xml".into(), xml.as_bytes()),
        (binary_entry(identifier), &binary),
        (format!("resources/{}", "config.toml"), config.as_bytes()),
        ("documentation/index.html".into(), html.as_bytes()),
    ];
    for (name, data) in entries {
        zip.start_file(name.as_str(), if name.starts_with("binaries/") { stored } else { options })?;
        zip.write_all(data)?;
    }
    zip.finish()?;
    Ok(path)
}

/// An FMU prepared for a configuration and kept in the cache, unpacked and ready to load.
#[derive(Clone, Debug)]
pub struct Prepared {
    /// The unpacked folder (modelDescription.xml, binaries/, resources/, documentation/); its binary
    /// is a link to the cache's one copy of the library.
    pub dir: PathBuf,
    /// That copy of the library.
    pub library: PathBuf,
}

/// The cache of prepared FMUs: `$VBI_CACHE_DIR`, else `$XDG_CACHE_HOME/vbi/fmus`, else
/// `~/.cache/vbi/fmus`, else a folder in the temporary directory.
pub fn cache_dir() -> PathBuf {
    let dir = match std::env::var_os("VBI_CACHE_DIR") {
        Some(d) => PathBuf::from(d),
        None => std::env::var_os("XDG_CACHE_HOME")
            .map(PathBuf::from)
            .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cache")))
            .unwrap_or_else(std::env::temp_dir)
            .join("vbi")
            .join("fmus"),
    };
    // The FMUs' resource locations are file: URIs, which must be absolute.
    std::path::absolute(&dir).unwrap_or(dir)
}

/// Changes whenever what the cache holds changes, so that older entries are not used.
const PACKAGE_FORMAT: &str = "vbi-fmu-package-3";

/// The most bytes the cache's library copies may take before the least recently used are removed
/// (`$VBI_CACHE_MAX_MB`, default 1024 MB); an entry of a removed library is made again when used.
fn cache_limit() -> u64 {
    std::env::var("VBI_CACHE_MAX_MB").ok().and_then(|v| v.parse::<u64>().ok()).unwrap_or(1024) << 20
}

/// The most folders (entries, one per FMU structure, and library copies) the cache keeps before the
/// least recently used are removed.
const MAX_ENTRIES: usize = 2048;

/// SHA-256 of length-prefixed parts, 96 bits of it in hex.
fn key_of(parts: &[&[u8]]) -> String {
    use sha2::{Digest, Sha256};
    let mut h = Sha256::new();
    for part in parts {
        h.update((part.len() as u64).to_le_bytes());
        h.update(part);
    }
    h.finalize().iter().take(12).map(|b| format!("{b:02x}")).collect()
}

/// The key of a library build: vbi's version, the format, the identifier, and the library's path,
/// size and modification time.
fn library_key(identifier: &str, library: &Path) -> Result<String> {
    let meta = std::fs::metadata(library).with_context(|| format!("cannot read {}", library.display()))?;
    let modified = meta.modified().ok().and_then(|m| m.duration_since(std::time::UNIX_EPOCH).ok()).unwrap_or_default();
    let path = library.display().to_string();
    Ok(key_of(&[
        env!("CARGO_PKG_VERSION").as_bytes(),
        PACKAGE_FORMAT.as_bytes(),
        identifier.as_bytes(),
        path.as_bytes(),
        &meta.len().to_le_bytes(),
        &modified.as_nanos().to_le_bytes(),
    ]))
}

/// Marks a cache folder as used now (the pruning removes the least recently used first).
fn touch(dir: &Path) {
    if let Ok(f) = std::fs::File::open(dir) {
        let _ = f.set_modified(std::time::SystemTime::now());
    }
}

/// Puts `dir` (filled in a private folder by `fill`) into place as `entry` in one rename, so that
/// concurrent runs never see half of it. An entry that is there but not `complete` (a cleaner
/// removed part of it, its library was pruned) is moved aside whole and made again.
fn put_in_place(
    root: &Path,
    entry: &Path,
    complete: impl Fn() -> bool,
    complete_at: impl Fn(&Path) -> bool,
    fill: impl FnOnce(&Path) -> Result<()>,
) -> Result<()> {
    if complete() {
        touch(entry);
        return Ok(());
    }
    let name = entry.file_name().and_then(|n| n.to_str()).unwrap_or("entry").to_string();
    if entry.exists() {
        let aside = root.join(format!(".{name}-stale-{}", std::process::id()));
        if std::fs::rename(entry, &aside).is_ok() {
            // Another run may have put a complete entry in place in between: then it goes back.
            let back = || std::fs::rename(&aside, entry).is_ok();
            if !(complete_at(&aside) && back()) {
                let _ = std::fs::remove_dir_all(&aside);
            }
        }
    }
    std::fs::create_dir_all(root).with_context(|| format!("cannot create the FMU cache {}", root.display()))?;
    let scratch = tempfile::Builder::new()
        .prefix(&format!(".{name}-"))
        .tempdir_in(root)
        .with_context(|| format!("cannot write in the FMU cache {}", root.display()))?;
    fill(scratch.path())?;
    let scratch = scratch.keep();
    if std::fs::rename(&scratch, entry).is_err() {
        // Another run put the same entry in place first; ours is not needed.
        let _ = std::fs::remove_dir_all(&scratch);
        if !complete() {
            bail!("cannot put {} into the FMU cache {}", name, root.display());
        }
    }
    Ok(())
}

/// The name of a cache folder's manifest: the SHA-256 of each file it holds, written when the folder
/// is made and checked whenever it is opened, so that a damaged file (overwritten, truncated) is made
/// again, not loaded.
const MANIFEST: &str = "SHA256SUMS";

/// SHA-256 of a file, in hex.
fn file_hash(path: &Path) -> Option<String> {
    use sha2::{Digest, Sha256};
    let mut file = std::fs::File::open(path).ok()?;
    let mut h = Sha256::new();
    std::io::copy(&mut file, &mut h).ok()?;
    Some(h.finalize().iter().map(|b| format!("{b:02x}")).collect())
}

/// Writes the manifest of `files` in `dir`.
fn write_manifest(dir: &Path, files: &[&str]) -> Result<()> {
    let mut text = String::new();
    for f in files {
        let hash = file_hash(&dir.join(f)).with_context(|| format!("cannot read {}", dir.join(f).display()))?;
        text += &format!("{hash}  {f}\n");
    }
    std::fs::write(dir.join(MANIFEST), text).with_context(|| format!("cannot write the manifest in {}", dir.display()))
}

/// Whether every file of `dir`'s manifest is there with its hash (following a link to the library).
fn manifest_holds(dir: &Path) -> bool {
    let Ok(text) = std::fs::read_to_string(dir.join(MANIFEST)) else { return false };
    let mut any = false;
    for line in text.lines() {
        let Some((hash, file)) = line.split_once("  ") else { return false };
        if file_hash(&dir.join(file)).as_deref() != Some(hash) {
            return false;
        }
        any = true;
    }
    any
}

/// The cache's one copy of `library` (made now if missing or damaged): `<cache>/lib-<key>/<identifier>.so`.
fn library_copy(root: &Path, identifier: &str, library: &Path) -> Result<PathBuf> {
    let file = format!("{identifier}{}", std::env::consts::DLL_SUFFIX);
    let entry = root.join(format!("lib-{}", library_key(identifier, library)?));
    let copy = entry.join(&file);
    let size = std::fs::metadata(library).map(|m| m.len()).ok();
    let complete_at =
        |dir: &Path| std::fs::metadata(dir.join(&file)).ok().map(|m| m.len()) == size && manifest_holds(dir);
    put_in_place(
        root,
        &entry,
        || complete_at(&entry),
        complete_at,
        |dir| {
            std::fs::copy(library, dir.join(&file)).with_context(|| format!("cannot copy {}", library.display()))?;
            write_manifest(dir, &[&file])
        },
    )?;
    Ok(copy)
}

/// The FMU `identifier` built from `library` for `config` (its structure: one entry serves every
/// scenario of that structure), from the cache, or written into it now: modelDescription.xml,
/// resources/config.toml and the documentation, the binary a link to the cache's copy of the library.
pub fn prepared(identifier: &str, library: &Path, config: &str) -> Result<Prepared> {
    let root = cache_dir();
    let copy = library_copy(&root, identifier, library)?;
    let copy_name = copy.display().to_string();
    let key = key_of(&[PACKAGE_FORMAT.as_bytes(), identifier.as_bytes(), copy_name.as_bytes(), config.as_bytes()]);
    let entry = root.join(format!("{identifier}-{key}"));
    let complete_at = |dir: &Path| {
        dir.join("modelDescription.xml").is_file()
            && dir.join("resources/config.toml").is_file()
            && dir.join(binary_entry(identifier)).is_file()
            && manifest_holds(dir)
    };
    put_in_place(
        &root,
        &entry,
        || complete_at(&entry),
        complete_at,
        |dir| {
            let (xml, html) = contents(identifier, &copy, config)?;
            let write = |name: &str, data: &[u8]| -> Result<()> {
                let path = dir.join(name);
                std::fs::create_dir_all(path.parent().unwrap_or(dir))?;
                std::fs::write(&path, data).with_context(|| format!("cannot write {}", path.display()))
            };
            write("modelDescription.xml", xml.as_bytes())?;
            write("resources/config.toml", config.as_bytes())?;
            write("documentation/index.html", html.as_bytes())?;
            let link = dir.join(binary_entry(identifier));
            std::fs::create_dir_all(link.parent().unwrap_or(dir))?;
            link_library(&copy, &link)?;
            // The binary is the library copy's, checked there.
            write_manifest(dir, &["modelDescription.xml", "resources/config.toml", "documentation/index.html"])
        },
    )?;
    Ok(Prepared { dir: entry, library: copy })
}

#[cfg(unix)]
fn link_library(copy: &Path, link: &Path) -> Result<()> {
    std::os::unix::fs::symlink(copy, link).with_context(|| format!("cannot link {}", link.display()))
}

#[cfg(not(unix))]
fn link_library(copy: &Path, link: &Path) -> Result<()> {
    std::fs::copy(copy, link).map(|_| ()).with_context(|| format!("cannot copy {}", link.display()))
}

/// What the cache holds: (entries, library copies, bytes).
pub fn cache_usage(root: &Path) -> (usize, usize, u64) {
    let (mut entries, mut libraries, mut bytes) = (0, 0, 0);
    for (path, _, size) in cache_folders(root) {
        if path.file_name().and_then(|n| n.to_str()).is_some_and(|n| n.starts_with("lib-")) {
            libraries += 1;
        } else {
            entries += 1;
        }
        bytes += size;
    }
    (entries, libraries, bytes)
}

/// The cache's folders, with when each was last used and the bytes of its files (links not followed).
fn cache_folders(root: &Path) -> Vec<(PathBuf, std::time::SystemTime, u64)> {
    fn size(path: &Path) -> u64 {
        let Ok(meta) = std::fs::symlink_metadata(path) else { return 0 };
        if meta.is_dir() {
            std::fs::read_dir(path).map(|d| d.flatten().map(|e| size(&e.path())).sum()).unwrap_or(0)
        } else {
            meta.len()
        }
    }
    let Ok(dir) = std::fs::read_dir(root) else { return vec![] };
    dir.flatten()
        .filter(|e| e.file_name().to_str().is_some_and(|n| !n.starts_with('.')))
        .filter(|e| e.file_type().is_ok_and(|t| t.is_dir()))
        .map(|e| {
            let used = e.metadata().and_then(|m| m.modified()).unwrap_or(std::time::UNIX_EPOCH);
            (e.path(), used, size(&e.path()))
        })
        .collect()
}

/// Removes the cache's least recently used folders past [`cache_limit`] bytes or [`MAX_ENTRIES`]
/// folders, never one of the FMUs `keep` (their entries and library copies): called once a run has
/// prepared all it opens.
pub fn prune(keep: &[&Prepared]) {
    let kept: Vec<&Path> = keep.iter().flat_map(|p| [p.dir.as_path(), p.library.parent().unwrap_or(&p.dir)]).collect();
    prune_folders(&cache_dir(), &kept);
}

fn prune_folders(root: &Path, keep: &[&Path]) {
    let mut folders = cache_folders(root);
    folders.sort_by_key(|(_, used, _)| std::cmp::Reverse(*used));
    let (mut bytes, mut count) = (0u64, 0usize);
    let limit = cache_limit();
    for (path, _, size) in folders {
        bytes += size;
        count += 1;
        if (bytes > limit || count > MAX_ENTRIES) && !keep.contains(&path.as_path()) {
            let _ = std::fs::remove_dir_all(&path);
            bytes -= size;
            count -= 1;
        }
    }
}

/// Empties the cache (`vbi cache clean`): every entry and library copy; returns what it removed.
pub fn clean_cache(root: &Path) -> Result<(usize, usize, u64)> {
    let usage = cache_usage(root);
    let Ok(dir) = std::fs::read_dir(root) else { return Ok((0, 0, 0)) };
    for entry in dir.flatten() {
        let path = entry.path();
        let removed = if entry.file_type().is_ok_and(|t| t.is_dir()) {
            std::fs::remove_dir_all(&path)
        } else {
            std::fs::remove_file(&path)
        };
        removed.with_context(|| format!("cannot remove {}", path.display()))?;
    }
    Ok(usage)
}
