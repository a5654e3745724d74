//! The verification report's interoperability (issue 12, item 5): our FMUs in fmpy's simulate_fmu,
//! each alone, against the same FMU driven by our master's FMI layer; the scenario's .ssp in fmpy's
//! simulate_ssp and in ecos (a C++ engine, `ecospy`), against the reference solution. The peers run
//! from the Python environment `scripts/test` makes (`.venv`, or `VBI_PYTHON`); where a tool is
//! missing its figures are left out and the section says why.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use crate::report::{Figure, Section, Tolerance, peak};
use crate::scenario_reference::reference_problem;
use anyhow::{Context, Result};
use serde_json::{Value, json};
use vbi_system::coupled::ScenarioFmus;

use super::rings::{ring, undamped};
use crate::shipped::scenario;

/// The single-FMU runs: 2 s in steps of 1 ms.
const RUN: (f64, f64) = (2.0, 1e-3);

/// What a peer said.
enum Answer {
    /// Its result.
    Given(Value),
    /// Not run, and why: no Python environment, or the tool is not installed.
    Skipped(String),
    /// It ran and failed (an FMI error in our FMUs among the causes): its figures fail.
    Failed(String),
}

/// A peer's answer to `request`.
fn ask(request: &Value) -> Answer {
    let root = crate::shipped::workspace();
    let root = root.as_path();
    let python = std::env::var("VBI_PYTHON").map(PathBuf::from).unwrap_or_else(|_| root.join(".venv/bin/python"));
    if !python.exists() {
        return Answer::Skipped(format!("no Python environment at {} (scripts/test makes it)", python.display()));
    }
    let run = Command::new(&python)
        .arg(root.join("scripts/interop_peers.py"))
        .arg(request.to_string())
        .env("LD_LIBRARY_PATH", root.join(".venv/lib"))
        .output();
    let out = match run {
        Ok(out) => out,
        Err(e) => return Answer::Skipped(format!("{} does not start: {e}", python.display())),
    };
    if !out.status.success() {
        let err = String::from_utf8_lossy(&out.stderr);
        return Answer::Failed(err.lines().last().unwrap_or("the peer failed").to_string());
    }
    match serde_json::from_slice::<Value>(&out.stdout) {
        Ok(answer) => match answer.get("skipped").and_then(Value::as_str) {
            Some(why) => Answer::Skipped(why.to_string()),
            None => Answer::Given(answer),
        },
        Err(e) => Answer::Failed(format!("its answer is not JSON: {e}")),
    }
}

/// One FMU alone, held inputs, in fmpy and in our FMI layer: the largest difference of each
/// output's history over its peak (NaN when fmpy failed, with why), or why fmpy was not run.
fn alone(
    fmus: &ScenarioFmus,
    which: usize,
    file: &Path,
    parameters: &[(&str, f64)],
    inputs: &[(&str, f64)],
    outputs: &[&str],
) -> Result<Result<(Vec<f64>, String), String>> {
    let names: Vec<String> = outputs.iter().map(|s| s.to_string()).collect();
    let fmu = fmus.fmu(which);
    let ours = ring(fmus, which, parameters, inputs, &names, RUN)?;
    let start: serde_json::Map<String, Value> =
        undamped(fmu, parameters).into_iter().map(|(n, v)| (n, json!(v))).collect();
    let request = json!({
        "tool": "simulate_fmu", "fmu": file, "stop": RUN.0, "step": RUN.1, "start": start,
        "inputs": inputs.iter().map(|(n, v)| (n.to_string(), json!(v))).collect::<serde_json::Map<_, _>>(),
        "outputs": outputs,
    });
    let answer = match ask(&request) {
        Answer::Given(a) => a,
        Answer::Skipped(why) => return Ok(Err(why)),
        Answer::Failed(why) => return Ok(Ok((vec![f64::NAN; outputs.len()], format!("fmpy failed: {why}")))),
    };
    let mut differences = Vec::new();
    for (name, mine) in outputs.iter().zip(&ours) {
        let theirs: Vec<f64> = answer["outputs"][name]
            .as_array()
            .map(|a| a.iter().filter_map(Value::as_f64).collect())
            .unwrap_or_default();
        if theirs.len() != mine.len() {
            return Ok(Ok((
                vec![f64::NAN; outputs.len()],
                format!("fmpy gave {} samples of {name}, ours {}", theirs.len(), mine.len()),
            )));
        }
        let worst = mine.iter().zip(&theirs).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        differences.push(worst / peak(mine));
    }
    Ok(Ok((differences, String::new())))
}

/// The study, on App. E.1.3's scenario (the 25 m beam, one sprung mass).
pub fn section(tick: &dyn Fn()) -> Result<Section> {
    let started = Instant::now();
    let s = scenario("thesis-e1-single-25m.toml")?;
    let fmus = ScenarioFmus::new(&s)?;
    let mut figures = Vec::new();
    let mut skipped = Vec::new();
    let mut table = String::from("| tool | what | ours | theirs |\n|---|---|---|---|\n");
    let same = "the same FMU driven by our FMI layer with the same inputs, 2 s in steps of 1 ms";
    for (who, fmu, file, parameters, inputs, outputs) in [
        (
            "Bridge.fmu",
            1,
            &fmus.archives()?[1],
            vec![("speed", 0.0)],
            vec![("contact[1].x", 12.5), ("contact[1].force", 1e5)],
            vec!["midspan.u", "contact[1].u", "midspan.a"],
        ),
        (
            "Vehicle.fmu",
            0,
            &fmus.archives()?[0],
            vec![],
            vec![("contact[1].u", -1e-3)],
            vec!["body[1].u", "contact[1].force"],
        ),
    ] {
        match alone(&fmus, fmu, file, &parameters, &inputs, &outputs).with_context(|| format!("{who} in fmpy"))? {
            Ok((differences, failure)) => {
                for (name, d) in outputs.iter().zip(differences) {
                    let _ = writeln!(
                        table,
                        "| fmpy simulate_fmu | {who} alone: {name}, largest difference over the peak | | {d:.2e} |"
                    );
                    figures.push(
                        Figure::new(
                            format!("interop.fmpy.{}.{name}", who.trim_end_matches(".fmu").to_lowercase()),
                            format!("{who} alone in fmpy's simulate_fmu: {name}, largest difference over its peak"),
                            d,
                            0.0,
                            Tolerance::Absolute(1e-9),
                            "",
                            same,
                        )
                        .noting(&failure),
                    );
                }
            }
            Err(why) => skipped.push(format!("fmpy simulate_fmu ({who}): {why}")),
        }
        tick();
    }
    // The system: the reference solution, ours with the scenario's coupling, the peers on the .ssp.
    let (crossing, options) = reference_problem(&s).map_err(|e| anyhow::anyhow!("{e}"))?;
    let reference = peak(&vbi_reference::solve(&crossing, &options)?.midspan_u);
    let dir = tempfile::tempdir()?;
    let ssp = dir.path().join("e13.ssp");
    fmus.write_ssp(&ssp, s.end_time())?;
    let h = s.run.step;
    for (tool, id, watch, scheme) in [
        ("simulate_ssp", "fmpy-ssp", "bridge.midspan.u", "fmpy's simulate_ssp (Jacobi, held inputs)"),
        ("ecos", "ecos", "bridge::midspan.u", "ecos (ecospy; its fixed-step algorithm)"),
    ] {
        let request = json!({"tool": tool, "ssp": ssp, "stop": s.end_time(), "step": h, "watch": watch});
        let (theirs, failure) = match ask(&request) {
            Answer::Given(answer) => (answer["peak"].as_f64().unwrap_or(f64::NAN), String::new()),
            Answer::Failed(why) => (f64::NAN, format!("{tool} failed: {why}")),
            Answer::Skipped(why) => {
                skipped.push(format!("{tool}: {why}"));
                tick();
                continue;
            }
        };
        let _ = writeln!(
            table,
            "| {scheme} | the .ssp at {} ms: peak midspan m | {reference:.6e} (reference) | {theirs:.6e} |",
            h * 1e3
        );
        figures.push(
            Figure::new(
                format!("interop.{id}.midspan-peak"),
                format!("the scenario's .ssp in {scheme} at {} ms: peak midspan deflection", h * 1e3),
                theirs,
                reference,
                Tolerance::Relative(0.01),
                "m",
                "the reference solution (App. E.1.3, 10 modes)",
            )
            .noting(&failure),
        );
        tick();
    }
    let skipped_text = if skipped.is_empty() { String::new() } else { format!(" Skipped: {}.", skipped.join("; ")) };
    Ok(Section {
        title: "Interoperability: our FMUs and system in other tools".into(),
        text: format!(
            "App. E.1.3's scenario (one sprung mass on the 25 m beam). Each FMU alone in fmpy's simulate_fmu, its \
             inputs held from t = 0 and its dampers at 0, against the same FMU driven through our master's FMI \
             layer: the same numbers (1e-9 of the peak). The scenario's .ssp (`vbi run --ssp`) in fmpy's \
             simulate_ssp and in ecos, each with its own coupling algorithm (explicit, no interface Jacobian), \
             against the reference solution: within 1 %, their coupling's error at {} ms. An FMU made by \
             PythonFMU in our master is checked by the tests (tests/pythonfmu_interop.rs), not here: it needs \
             libpython preloaded into the master's process.{skipped_text}",
            h * 1e3
        ),
        figures,
        tables: vec![table],
        seconds: started.elapsed().as_secs_f64(),
        ..Default::default()
    })
}
