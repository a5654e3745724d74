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
/// beside the executable; otherwise beside the executable.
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
        dir
    };
    FMUS.iter()
        .map(|(id, stem, _)| {
            let path = dir.join(library_file(stem));
            if path.is_file() {
                Ok((id.to_string(), path))
            } else {
                bail!("the {id} FMU library {} was not found; build it with `cargo build -p vbi-{stem}-fmu` or set VBI_FMU_LIB_DIR", path.display())
            }
        })
        .collect()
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
    for dir in ["fmu", "scenario", "reference"] {
        walk(&workspace.join(dir), &mut newest);
    }
    newest
}

/// When this binary sits in the source tree's target folder, (re)builds the FMU libraries beside it,
/// unless both are newer than every source they are built from (then cargo is not even started).
fn build_in_source_tree(exe_dir: &Path) -> Result<()> {
    let workspace = Path::new(env!("CARGO_MANIFEST_DIR"));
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

/// Writes `<out_dir>/<identifier>.fmu` for the scenario text, returning its path.
pub fn package(identifier: &str, library: &Path, scenario: &str, out_dir: &Path) -> Result<PathBuf> {
    let (xml, html) = describe(library, scenario).with_context(|| format!("describing the {identifier} FMU"))?;
    let declared = vbi_cosim::ModelDescription::parse(&xml, &library.display().to_string())?.model_identifier;
    if declared != identifier {
        bail!(
            "{} is the `{declared}` model, not `{identifier}`: the FMU libraries are swapped or misnamed; rebuild them with `cargo build --workspace` or fix VBI_FMU_LIB_DIR",
            library.display()
        );
    }
    let binary = std::fs::read(library).with_context(|| format!("cannot read {}", library.display()))?;
    std::fs::create_dir_all(out_dir).with_context(|| format!("cannot create {}", out_dir.display()))?;
    let path = out_dir.join(format!("{identifier}.fmu"));
    let file = std::fs::File::create(&path).with_context(|| format!("cannot create {}", path.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default());
    // The library is stored, not deflated: packaging and unpacking it is then a copy (a debug build's
    // 100 MB took a second to deflate for every configuration; a study makes many).
    let stored = options.compression_method(zip::CompressionMethod::Stored);
    let entries: [(String, &[u8]); 4] = [
        ("modelDescription.xml".into(), xml.as_bytes()),
        (format!("binaries/{}/{identifier}{}", platform(), std::env::consts::DLL_SUFFIX), &binary),
        (format!("resources/{}", "config.toml"), scenario.as_bytes()),
        ("documentation/index.html".into(), html.as_bytes()),
    ];
    for (name, data) in entries {
        zip.start_file(name.as_str(), if name.starts_with("binaries/") { stored } else { options })?;
        zip.write_all(data)?;
    }
    zip.finish()?;
    Ok(path)
}

/// An FMU prepared for a configuration and kept in the cache: unpacked, ready to load, beside its
/// archive.
#[derive(Clone, Debug)]
pub struct Prepared {
    /// The unpacked folder (modelDescription.xml, binaries/, resources/, documentation/).
    pub dir: PathBuf,
    /// The .fmu archive of the same content.
    pub archive: PathBuf,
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

/// Changes whenever what `package` writes changes, so that older cache entries are not used.
const PACKAGE_FORMAT: &str = "vbi-fmu-package-2";

/// The key of a prepared FMU: SHA-256 of vbi's version, the packaging format, the identifier, the
/// library's path, size and modification time, and the configuration text (96 bits of it kept).
fn cache_key(identifier: &str, library: &Path, config: &str) -> Result<String> {
    use sha2::{Digest, Sha256};
    let meta = std::fs::metadata(library).with_context(|| format!("cannot read {}", library.display()))?;
    let modified = meta.modified().ok().and_then(|m| m.duration_since(std::time::UNIX_EPOCH).ok()).unwrap_or_default();
    let mut h = Sha256::new();
    for part in [env!("CARGO_PKG_VERSION"), PACKAGE_FORMAT, identifier, &library.display().to_string(), config] {
        h.update((part.len() as u64).to_le_bytes());
        h.update(part.as_bytes());
    }
    h.update(meta.len().to_le_bytes());
    h.update(modified.as_nanos().to_le_bytes());
    Ok(h.finalize().iter().take(12).map(|b| format!("{b:02x}")).collect())
}

/// The FMU `identifier` built from `library` for `config`, from the cache, or packaged and unpacked
/// into it now. A new entry is made in a private folder and renamed into place, so that concurrent
/// runs never see half an entry.
pub fn prepared(identifier: &str, library: &Path, config: &str) -> Result<Prepared> {
    let root = cache_dir();
    let name = format!("{identifier}-{}", cache_key(identifier, library, config)?);
    let entry = root.join(&name);
    let ready = Prepared { dir: entry.join("unpacked"), archive: entry.join(format!("{identifier}.fmu")) };
    let binary =
        ready.dir.join("binaries").join(platform()).join(format!("{identifier}{}", std::env::consts::DLL_SUFFIX));
    let complete = || ready.archive.is_file() && ready.dir.join("modelDescription.xml").is_file() && binary.is_file();
    if complete() {
        return Ok(ready);
    }
    if entry.exists() && !complete() {
        // Half gone (a cleaner removed part of it): moved aside whole (one rename, so that a run
        // that has just put a complete entry in place is never left without it) and made again.
        let aside = root.join(format!(".{name}-stale-{}", std::process::id()));
        if std::fs::rename(&entry, &aside).is_ok() {
            let archive = aside.join(format!("{identifier}.fmu"));
            // Another run completed it in between: put it back.
            if !(archive.is_file() && std::fs::rename(&aside, &entry).is_ok()) {
                let _ = std::fs::remove_dir_all(&aside);
            }
        }
    }
    std::fs::create_dir_all(&root).with_context(|| format!("cannot create the FMU cache {}", root.display()))?;
    let scratch = tempfile::Builder::new()
        .prefix(&format!(".{name}-"))
        .tempdir_in(&root)
        .with_context(|| format!("cannot write in the FMU cache {}", root.display()))?;
    let archive = package(identifier, library, config, scratch.path())?;
    let unpacked = scratch.path().join("unpacked");
    vbi_cosim::import::unpack(&archive, &unpacked)?;
    let scratch = scratch.keep();
    if std::fs::rename(&scratch, &entry).is_err() {
        // Another run put the same entry in place first; ours is not needed.
        let _ = std::fs::remove_dir_all(&scratch);
        if !ready.archive.is_file() {
            bail!("cannot put {} into the FMU cache {}", identifier, root.display());
        }
    }
    Ok(ready)
}
