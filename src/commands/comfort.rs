//! `vbi comfort RESULTS… [--column NAME] [--json] [--report DIR]`: comfort measures per acceleration
//! column of results CSVs or measurements, side by side.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use vbi::accelerations::{Record, read};
use vbi_comfort::Assessment;

/// The subcommand.
pub fn run(paths: &[PathBuf], columns: &[String], quiet: bool, json: bool, report: Option<&Path>) -> Result<()> {
    if let Some(dir) = report {
        let inputs: Vec<&Path> = paths.iter().map(PathBuf::as_path).collect();
        vbi::outputs::Outputs::new(&inputs).check_folder("--report", dir, &["index.html"])?;
    }
    let mut records: Vec<(Record, Assessment)> = vec![];
    // What is not an acceleration is not rated: the time, and the displacements, velocities, positions,
    // forces, pitch and energy of vbi's FMUs.
    const NOT_ACCELERATIONS: [&str; 6] = [".u", ".v", ".x", ".force", ".pitch", "energy"];
    if let Some(c) = columns.iter().find(|c| *c == "time" || NOT_ACCELERATIONS.iter().any(|s| c.ends_with(s))) {
        bail!("--column {c} is not an acceleration (those end in `.a`): comfort rates accelerations, m/s²");
    }
    let inputs: Vec<&Path> = paths.iter().map(PathBuf::as_path).collect();
    let names = vbi::record_names::distinct(&inputs);
    for (path, name) in paths.iter().zip(&names) {
        for mut record in read(path, columns)? {
            // A bare moving force has no body: its body column is zero throughout, and rating it would
            // say "very good" of nothing.
            if columns.is_empty() && record.values.iter().all(|v| *v == 0.0) {
                if !quiet {
                    eprintln!(
                        "note: {}: `{}` is zero throughout (a bare force has no body): left out",
                        path.display(),
                        record.name
                    );
                }
                continue;
            }
            if paths.len() > 1 {
                // A measurement's one record is named by its file's stem: the distinct name replaces it.
                let stem = path.file_stem().map(|s| s.to_string_lossy());
                record.name = if stem.as_deref() == Some(record.name.as_str()) {
                    name.clone()
                } else {
                    format!("{name}: {}", record.name)
                };
            }
            let verdict = record.assess().with_context(|| path.display().to_string())?;
            if record.resampled && !quiet {
                eprintln!(
                    "note: {}: `{}` was sampled unevenly; resampled every {:.4} ms",
                    path.display(),
                    record.name,
                    record.dt * 1e3
                );
            }
            records.push((record, verdict));
        }
    }
    if records.is_empty() {
        bail!("nothing to rate: every body column is zero throughout (a train of bare forces has no bodies)");
    }
    let mut seen = std::collections::HashSet::new();
    if let Some((r, _)) = records.iter().find(|(r, _)| !seen.insert(r.name.as_str())) {
        bail!("two records are called `{}` (the same file or column twice?): name each once", r.name);
    }
    if json {
        let by_name: BTreeMap<&str, &Assessment> = records.iter().map(|(r, a)| (r.name.as_str(), a)).collect();
        println!("{}", serde_json::to_string_pretty(&by_name)?);
    } else {
        print!("{}", table(&records));
    }
    if let Some(dir) = report {
        let sources: Vec<PathBuf> = paths.to_vec();
        let mut bridge = Vec::new();
        for (path, name) in paths.iter().zip(&names) {
            bridge.push((name.clone(), vbi::bridge_response::bridge_peaks(path)?));
        }
        let page = vbi::comfort_report::write(dir, &sources, &records, &bridge, None)?;
        if !quiet {
            println!("wrote {}", page.display());
        }
    }
    Ok(())
}

/// The table printed for a person: one row per column, SI units.
fn table(records: &[(Record, Assessment)]) -> String {
    let width = records.iter().map(|(r, _)| r.name.len()).max().unwrap_or(6).max(6);
    let mut s = format!(
        "{:width$}  {:>7} {:>7} {:>7} {:>7} {:>7} {:>7} {:>6} {:>7} {:>5}  {}\n",
        "column",
        "peak",
        "rms",
        "Wb rms",
        "Wk rms",
        "VDV",
        "MTVV",
        "crest",
        "a_ZP95",
        "N_MV",
        "EN 1990 A2 / ISO 2631-1 / EN 12299"
    );
    for (r, a) in records {
        s += &format!(
            "{:width$}  {:>7.4} {:>7.4} {:>7.4} {:>7.4} {:>7.4} {:>7.4} {:>6.2} {:>7.4} {:>5.2}  {} / {} / {}\n",
            r.name,
            a.peak,
            a.rms,
            a.wb_rms,
            a.wk_rms,
            a.vdv,
            a.mtvv,
            a.crest_factor,
            a.en12299_p95,
            a.en12299_n_mv,
            a.eurocode_level,
            a.iso2631_perception,
            a.en12299_comfort
        );
    }
    s + "m/s² (VDV m/s^1.75); Wb of ISO 2631-4; a_ZP95 and N_MV,z = 6 a_ZP95 of EN 12299 (Wb provisional)\n"
}
