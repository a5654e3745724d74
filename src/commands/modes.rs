//! `vbi modes SCENARIO [--count K] [--max-frequency F] [--json] [--export FILE.json] [--vtk DIR]`.

use std::path::Path;

use anyhow::{Context, Result};
use vbi::mode_table::{ModeTable, check_max_frequency, frame_of, mode_table};
use vbi::outputs::{Outputs, write_whole};
use vbi::vtk::Mesh;
use vbi_scenario::{BridgeModel, Scenario};
use vbi_structure::fe::Model;

/// The subcommand's options.
pub struct ModesArgs<'a> {
    /// The scenario.
    pub scenario: &'a Path,
    /// `--count`.
    pub count: Option<usize>,
    /// `--max-frequency`, Hz.
    pub max_frequency: Option<f64>,
    /// `--json`.
    pub json: bool,
    /// `--export FILE.json`.
    pub export: Option<&'a Path>,
    /// `--vtk DIR`.
    pub vtk: Option<&'a Path>,
    /// `--frame FILE.toml`.
    pub frame: Option<&'a Path>,
    /// `--report DIR`.
    pub report: Option<&'a Path>,
}

/// The subcommand: the natural frequencies (Hz, ascending) with each mode's kind and effective
/// vertical mass (Γ² for mass-normalised modes, Chopra §13.2.5). The beam's f_n = (nπ/L)² √(EI/m) / 2π
/// (thesis eq. D.11) bend it vertically with effective mass 8 m L / (nπ)² for odd n and 0 for even
/// n; a finite-element bridge's come from its frame (the Bridge FMU's mesh): the lowest `count`, or
/// with `max_frequency` all up to it (refused if more than `count`); imported modes are the file's
/// the cut-off keeps (their mass distribution unknown: no kind or effective mass). `--export`
/// writes the modes the Bridge FMU keeps in the modes-file format, `--vtk` the mesh and its modes.
pub fn run(args: ModesArgs) -> Result<()> {
    let ModesArgs { scenario: path, count, max_frequency, json, export, vtk, frame, report } = args;
    // Without --count: the lowest 10, or with --max-frequency every mode up to it (at most the
    // model's degrees of freedom and the most modes a scenario keeps).
    let given = count;
    let count = count.unwrap_or(if max_frequency.is_some() { vbi_scenario::MAX_MODES } else { 10 });
    check_max_frequency(max_frequency)?;
    let mut scenario = Scenario::load(path)?;
    let outputs = Outputs::new(&Scenario::files_read_by(path).iter().map(|p| p.as_path()).collect::<Vec<_>>());
    if let Some(file) = export {
        outputs.check("--export", file)?;
    }
    if let Some(dir) = vtk {
        outputs.check_folder("--vtk", dir, &["modes.vtk"])?;
    }
    if let Some(file) = frame {
        outputs.check("--frame", file)?;
        return write_frame(&scenario, path, file);
    }
    if let Some(dir) = report {
        outputs.check_folder("--report", dir, &["index.html"])?;
        std::fs::create_dir_all(dir).with_context(|| dir.display().to_string())?;
        let page = dir.join("index.html");
        let html = format!(
            "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>vbi modes</title>\n<style>body{{font-family:sans-serif;max-width:800px;margin:auto}}</style></head><body>\n<h1>The modes of {}</h1>\n{}</body></html>\n",
            vbi::comfort_report::escaped(&path.display().to_string()),
            vbi::mode_shapes::section(&scenario)?
        );
        write_whole(&page, html.as_bytes())?;
        eprintln!("wrote {}", page.display());
        return Ok(());
    }
    if export.is_some() || vtk.is_some() {
        // The modes the Bridge FMU keeps, with --count or --max-frequency in place of the scenario's.
        if given.is_some() || max_frequency.is_some() {
            (scenario.bridge.modes, scenario.bridge.max_frequency) = (count, max_frequency);
            scenario.check(&path.display().to_string())?;
        }
        return write_modes(&scenario, path, export, vtk);
    }
    let ModeTable { frequencies, kinds, masses } = mode_table(&scenario, path, given, max_frequency)?;
    if json {
        println!(
            "{}",
            serde_json::json!({ "frequencies_hz": frequencies, "kinds": kinds, "effective_vertical_mass_kg": masses })
        );
    } else {
        println!("  n  frequency   kind          effective vertical mass");
        for (n, f) in frequencies.iter().enumerate() {
            let mass = masses[n].map_or("-".to_string(), |m| format!("{m:.4e} kg"));
            println!("{:>3}  {f:>8.4} Hz  {:<12}  {mass}", n + 1, kinds[n]);
        }
    }
    Ok(())
}

/// `--frame`: a finite-element bridge as a frame file, its sections named after the built-in
/// arches' members where they are theirs.
fn write_frame(scenario: &Scenario, path: &Path, file: &Path) -> Result<()> {
    let (model, track) = frame_of(scenario)?;
    let known: Vec<(&str, [f64; 7])> = match scenario.bridge.model {
        BridgeModel::Arch2d => {
            let (arch, girder, hanger) = vbi_structure::frame::arch2d::sections();
            let v = |s| vbi_structure::frame_file::plane_values(&s);
            vec![("arch", v(arch)), ("girder", v(girder)), ("hanger", v(hanger))]
        }
        BridgeModel::Arch3d => {
            let s = vbi_structure::space::arch3d::sections();
            let v = |s| vbi_structure::frame_file::space_values(&s);
            vec![
                ("arch", v(s.arch)),
                ("main-girder", v(s.main_girder)),
                ("hanger", v(s.hanger)),
                ("longitudinal-girder", v(s.longitudinal_girder)),
                ("end-girder", v(s.end_girder)),
                ("girder-a", v(s.girder_a)),
                ("transverse-girder", v(s.transverse_girder)),
                ("portal", v(s.portal)),
                ("arch-bracing", v(s.arch_bracing)),
                ("bottom-bracing", v(s.bottom_bracing)),
            ]
        }
        _ => vec![],
    };
    let name = |_: usize, values: &[f64; 7]| {
        known.iter().find(|(_, v)| v.map(f64::to_bits) == values.map(f64::to_bits)).map(|(n, _)| n.to_string())
    };
    let description = match scenario.bridge.model {
        BridgeModel::Arch2d => "The 2D model of the Kuilenburgse spoorbrug (Komen 2016, App. M), as vbi's Bridge FMU meshes it: girder elements of 1.103 m, 3 elements per arch segment and per hanger".to_string(),
        BridgeModel::Arch3d => "The 3D model of the Kuilenburgse spoorbrug (Komen 2016, App. N), as vbi's Bridge FMU meshes it: longitudinal girders in 1.103 m elements, other members in elements of at most 3 m; the track on the longitudinal girder at z = 7.15 m".to_string(),
        _ => format!("the frame of {}", path.display()),
    };
    let frame = vbi_structure::frame_file::frame_file_of(&model, &track, description, name);
    let text = if file.extension().is_some_and(|e| e.eq_ignore_ascii_case("json")) {
        serde_json::to_string(&frame)?
    } else {
        frame.to_toml().map_err(anyhow::Error::msg)?
    };
    write_whole(file, text.as_bytes())?;
    eprintln!("{} nodes, {} member groups written to {}", frame.nodes.len(), frame.members.len(), file.display());
    Ok(())
}

/// Stations a beam's modes are exported at: 16 a half-wave of the highest mode, at least 100.
fn beam_elements(modes: usize) -> usize {
    (16 * modes).max(100)
}

/// `--export` and `--vtk`: the modes the Bridge FMU keeps.
fn write_modes(scenario: &Scenario, path: &Path, export: Option<&Path>, vtk: Option<&Path>) -> Result<()> {
    let bridge = vbi_bridge_model::BridgeFmu::modal_bridge(scenario).map_err(anyhow::Error::msg)?;
    let track = bridge.as_track_modes(beam_elements(bridge.modes())).map_err(anyhow::Error::msg)?;
    if let Some(file) = export {
        let description = format!(
            "the modes of {} as vbi's Bridge FMU keeps them ({} bridge, {} modes)",
            path.display(),
            format!("{:?}", scenario.bridge.model).to_lowercase(),
            track.modes()
        );
        let damping = |n: usize| Some(bridge.damping(n + 1)).filter(|z| *z > 0.0);
        let modes = vbi_structure::imported::modes_file_of(&track, description, damping);
        write_whole(file, modes.to_json().as_bytes())?;
        eprintln!(
            "{} modes, {:.4} to {:.4} Hz, written to {}",
            modes.modes.len(),
            modes.modes[0].frequency_hz,
            modes.modes[modes.modes.len() - 1].frequency_hz,
            file.display()
        );
    }
    if let Some(dir) = vtk {
        let frequencies: Vec<f64> = (0..track.modes()).map(|n| track.omega(n) / std::f64::consts::TAU).collect();
        let mesh = match scenario.bridge.model {
            BridgeModel::Beam | BridgeModel::Modes => {
                let points: Vec<[f64; 3]> = track.stations().iter().map(|&x| [x, 0.0, 0.0]).collect();
                let lines = (1..points.len()).map(|k| [k - 1, k]).collect();
                let modes = frequencies
                    .iter()
                    .enumerate()
                    .map(|(n, &f)| (f, (0..points.len()).map(|k| [0.0, track.nodal(k, n)[0], 0.0]).collect()))
                    .collect();
                Mesh { points, lines, modes }
            }
            _ => frame_mesh(scenario, &track)?,
        };
        std::fs::create_dir_all(dir).with_context(|| dir.display().to_string())?;
        let file = dir.join("modes.vtk");
        write_whole(&file, mesh.to_vtk(&format!("vbi modes of {}", path.display())).as_bytes())?;
        eprintln!(
            "{} points, {} lines, {} modes written to {}",
            mesh.points.len(),
            mesh.lines.len(),
            mesh.modes.len(),
            file.display()
        );
    }
    Ok(())
}

/// A frame's nodes and members with the kept modes' translations at every node (the kept modes
/// are those of the frame's eigensolution whose frequencies the track's keep).
fn frame_mesh(scenario: &Scenario, track: &vbi_structure::track::TrackModes) -> Result<Mesh> {
    let (frame, _) = frame_of(scenario)?;
    let b = &scenario.bridge;
    let (count, max_frequency) = b.cut_off();
    let all = frame.modes(count.min(frame.dofs()), max_frequency).map_err(anyhow::Error::msg)?;
    let (points, lines, per_node, translations): (Vec<[f64; 3]>, Vec<[usize; 2]>, usize, usize) = match &frame {
        Model::Plane(f) => {
            (f.nodes.iter().map(|p| [p[0], p[1], 0.0]).collect(), f.members.iter().map(|m| m.nodes).collect(), 3, 2)
        }
        Model::Space(f) => (f.nodes.clone(), f.members.iter().map(|m| m.nodes).collect(), 6, 3),
    };
    let mut modes = Vec::new();
    let mut from = 0;
    for n in 0..track.modes() {
        let omega = track.omega(n);
        // The frame's mode of this frequency (the track keeps a subset, in order; a repeated
        // frequency's next mode after the last one taken).
        let Some(col) = all.omega[from..].iter().position(|w| (w - omega).abs() <= 1e-12 * omega).map(|c| c + from)
        else {
            continue;
        };
        from = col + 1;
        let shape = (0..points.len())
            .map(|k| std::array::from_fn(|d| if d < translations { all.shapes[(per_node * k + d, col)] } else { 0.0 }))
            .collect();
        modes.push((omega / std::f64::consts::TAU, shape));
    }
    Ok(Mesh { points, lines, modes })
}
