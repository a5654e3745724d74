//! `vbi sweep SCENARIO (--speeds | --primary-damping | --secondary-damping | --damping) A:B:STEP
//! --out DIR [--shard K/N]` and `vbi sweep merge DIR`: parameter studies on all cores, in shards for
//! many machines.

use std::path::Path;

use anyhow::{Context, Result, bail};
use plotters::style::{BLUE, RED};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use vbi::coupled::ScenarioFmus;
use vbi::sweep::{
    CaseResult, Parameter, Study, case_file, distribution, range, read_cases, resonance_speeds, seeds, shard, table,
    write_case, write_whole,
};
use vbi_scenario::Scenario;

/// The options of a study.
pub struct SweepArgs<'a> {
    /// The scenario file.
    pub scenario: &'a Path,
    /// What is varied and its range `A:B:STEP`.
    pub parameter: Parameter,
    /// The range.
    pub range: &'a str,
    /// Folder of the case files and the table.
    pub out: &'a Path,
    /// `K/N`, or every case.
    pub shard: Option<&'a str>,
    /// No progress bar.
    pub quiet: bool,
}

/// What every shard of one study writes first and checks: the same scenario, parameter and values.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct StudyFile {
    scenario: String,
    parameter: Parameter,
    values: Vec<f64>,
}

/// Runs the study's cases (of the shard), skipping those already written; without a shard, merges.
pub fn run(args: SweepArgs<'_>) -> Result<()> {
    let origin = args.scenario.display().to_string();
    let text = std::fs::read_to_string(args.scenario).with_context(|| format!("cannot read {origin}"))?;
    let scenario = Scenario::parse_in(&text, &origin, Scenario::folder_of(args.scenario))?;
    // The study's record configures the same scenario from any folder.
    let text = scenario.self_contained_text(&text);
    let values = if args.parameter == Parameter::Seed { seeds(args.range)? } else { range(args.range)? };
    let study = Study { scenario, parameter: args.parameter, values };
    study.check(&origin)?;
    let (k, n) = match args.shard {
        Some(s) => shard(s)?,
        None => (1, 1),
    };
    // The study writes case files, study.json, sweep.csv, sweep.svg and seeds.csv: no input inside.
    let inputs = Scenario::files_read_by(args.scenario);
    vbi::outputs::Outputs::new(&inputs.iter().map(|p| p.as_path()).collect::<Vec<_>>()).check_folder(
        "--out",
        args.out,
        &[],
    )?;
    std::fs::create_dir_all(args.out).with_context(|| format!("cannot create {}", args.out.display()))?;
    let record = StudyFile { scenario: text, parameter: study.parameter, values: study.values.clone() };
    let study_path = args.out.join("study.json");
    match std::fs::read_to_string(&study_path) {
        Ok(existing) => {
            let theirs: StudyFile = serde_json::from_str(&existing)
                .with_context(|| format!("{} is not a study's description", study_path.display()))?;
            if theirs != record {
                bail!(
                    "{} holds another study (its scenario, parameter or values differ): choose another --out",
                    args.out.display()
                );
            }
        }
        Err(_) => write_whole(&study_path, &serde_json::to_string_pretty(&record)?)?,
    }
    let fmus = ScenarioFmus::new(&study.scenario)?;
    let mine: Vec<usize> = (0..study.values.len()).filter(|i| i % n == k - 1).collect();
    let todo: Vec<usize> = mine.iter().copied().filter(|&i| !case_file(args.out, i).exists()).collect();
    let skipped = mine.len() - todo.len();
    let bar =
        if args.quiet { indicatif::ProgressBar::hidden() } else { indicatif::ProgressBar::new(todo.len() as u64) };
    bar.set_style(
        indicatif::ProgressStyle::with_template("{spinner} {wide_bar} {pos}/{len} cases {elapsed}").expect("template"),
    );
    let started = std::time::Instant::now();
    todo.par_iter().try_for_each(|&i| -> Result<()> {
        let result = study.run_case(&fmus, i).with_context(|| format!("{origin}: case {} of the study", i + 1))?;
        write_case(args.out, &result)?;
        bar.inc(1);
        Ok(())
    })?;
    bar.finish_and_clear();
    if !args.quiet {
        eprintln!(
            "{} cases run in {:.1} s on {} threads{}, into {}",
            todo.len(),
            started.elapsed().as_secs_f64(),
            rayon::current_num_threads(),
            if skipped > 0 { format!(" ({skipped} already written, skipped)") } else { String::new() },
            args.out.display()
        );
    }
    if args.shard.is_none() {
        merge(args.out, args.quiet)?;
    }
    Ok(())
}

/// Joins the case files of `dir` into `dir/sweep.csv` and the plot `dir/sweep.svg`; prints the case
/// of the largest peak body acceleration and the resonance speeds in the range.
pub fn merge(dir: &Path, quiet: bool) -> Result<()> {
    let study_path = dir.join("study.json");
    let study: StudyFile = serde_json::from_str(
        &std::fs::read_to_string(&study_path).with_context(|| format!("cannot read {}", study_path.display()))?,
    )
    .with_context(|| format!("{} is not a study's description", study_path.display()))?;
    let cases = read_cases(dir, &study.values)?;
    let csv = dir.join("sweep.csv");
    std::fs::write(&csv, table(&cases)).with_context(|| format!("cannot write {}", csv.display()))?;
    let scenario = Scenario::parse(&study.scenario, &study_path.display().to_string())?;
    let marks = resonances(&scenario, &cases);
    let svg = dir.join("sweep.svg");
    std::fs::write(&svg, plot(&cases, &marks)?).with_context(|| format!("cannot write {}", svg.display()))?;
    if cases[0].parameter == Parameter::Seed {
        let path = dir.join("seeds.csv");
        let text = distribution(&cases);
        std::fs::write(&path, &text).with_context(|| format!("cannot write {}", path.display()))?;
        if !quiet {
            println!("over {} seeds, per body point (m/s²):", cases.len());
            print!("{text}");
            println!("wrote {}", path.display());
        }
    }
    if !quiet {
        let worst = cases.iter().max_by(|a, b| a.peak.total_cmp(&b.peak)).expect("a study has cases");
        println!(
            "{} cases of {}: largest peak body acceleration {:.4} m/s² at {} (Wb RMS {:.4} m/s²), governed by {} ({})",
            cases.len(),
            cases[0].parameter.label(),
            worst.peak,
            worst.value,
            worst.wb_rms,
            worst.governing,
            vbi_comfort::scales::eurocode_level(worst.peak)
        );
        for (v, what) in &marks {
            println!("  resonance speed {v:.1} km/h: {what}");
        }
        println!("wrote {} and {}", csv.display(), svg.display());
    }
    Ok(())
}

/// The resonance speeds v = f d / i of a speed study (the beam's first three frequencies; the
/// distances between consecutive contacts and the repeat of a coach) within its range.
fn resonances(scenario: &Scenario, cases: &[CaseResult]) -> Vec<(f64, String)> {
    if cases[0].parameter != Parameter::SpeedKmh {
        return vec![];
    }
    let Ok((crossing, _)) = vbi_verification::scenario_reference::reference_problem(scenario) else {
        return vec![];
    };
    let frequencies: Vec<f64> = (1..=3.min(crossing.beam.modes)).map(|n| crossing.beam.natural_frequency(n)).collect();
    let offsets = scenario.contact_offsets();
    let mut distances: Vec<(f64, String)> = vec![];
    let mut add = |d: f64, what: &str| {
        let d = (d * 1e6).round() / 1e6;
        if d > 0.0 && !distances.iter().any(|(e, _)| *e == d) {
            distances.push((d, what.to_string()));
        }
    };
    for w in offsets.windows(2) {
        add(w[1] - w[0], "contact spacing");
    }
    // A coach's first contact and the next coach's: two bogies on, of one or two contacts each.
    let per_coach = 2 * scenario.axles_per_bogie();
    if offsets.len() > per_coach {
        add(offsets[per_coach] - offsets[0], "coach length");
    }
    let (low, high) = (cases[0].value, cases[cases.len() - 1].value);
    resonance_speeds(&frequencies, &distances, low, high)
}

fn plot(cases: &[CaseResult], marks: &[(f64, String)]) -> Result<String> {
    let peak: Vec<(f64, f64)> = cases.iter().map(|c| (c.value, c.peak)).collect();
    let wb: Vec<(f64, f64)> = cases.iter().map(|c| (c.value, c.wb_rms)).collect();
    let at: Vec<f64> = marks.iter().map(|(v, _)| *v).collect();
    vbi::comfort_report::line_plot(
        "largest peak body acceleration and Wb RMS (dashed: resonance speeds v = f d / i)",
        cases[0].parameter.label(),
        "m/s²",
        &[("peak body acceleration", peak, RED), ("Wb RMS (ISO 2631-4)", wb, BLUE)],
        &at,
    )
}
