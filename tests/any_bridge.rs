//! Any bridge (issue 24): imported modes, frame files and output points, through `vbi` and the
//! FMUs. An export of the 2D arch's modes imported again gives the built-in passage; the shipped
//! frame files of both arches give the built-in frequencies; the continuous girder's lowest mode is
//! the single span's closed form; the VIRM-6 (1-DOF, 2-DOF, coach) on imported modes agrees with the
//! reference solution on its own interpolation of the same file; bad files are refused naming where.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn vbi(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_vbi")).args(args).current_dir(root()).output().unwrap()
}

fn ok(args: &[&str]) -> Output {
    let out = vbi(args);
    assert!(out.status.success(), "vbi {args:?}: {}", String::from_utf8_lossy(&out.stderr));
    out
}

/// A CSV's header and columns.
struct Table {
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Table {
    fn read(path: &Path) -> Table {
        let text = std::fs::read_to_string(path).unwrap();
        let mut lines = text.lines();
        let header = lines.next().unwrap().split(',').map(String::from).collect();
        Table { header, rows: lines.map(|l| l.split(',').map(|v| v.parse().unwrap_or(f64::NAN)).collect()).collect() }
    }

    fn column(&self, name: &str) -> Vec<f64> {
        let k = self.header.iter().position(|n| n == name).unwrap_or_else(|| panic!("no column {name}"));
        self.rows.iter().map(|r| r[k]).collect()
    }
}

/// The largest difference of two series over the larger peak.
fn relative(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let peak = a.iter().chain(b).fold(0.0f64, |m, v| m.max(v.abs()));
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max) / peak
}

fn run_csv(scenario: &Path, dir: &Path, name: &str) -> Table {
    let csv = dir.join(name);
    ok(&["run", scenario.to_str().unwrap(), "--quiet", "--out", csv.to_str().unwrap()]);
    Table::read(&csv)
}

fn reference_csv(scenario: &Path, dir: &Path, name: &str) -> Table {
    let csv = dir.join(name);
    ok(&["reference", scenario.to_str().unwrap(), "--quiet", "--out", csv.to_str().unwrap()]);
    Table::read(&csv)
}

/// The 2D arch's modes (all up to 30 Hz), exported and written beside a scenario for `train`.
fn imported_arch2d(dir: &Path, train: &str, points: &str) -> PathBuf {
    let modes = dir.join("arch2d-modes.json");
    if !modes.exists() {
        ok(&["modes", "scenarios/virm6-1dof-arch2d.toml", "--export", modes.to_str().unwrap()]);
    }
    let scenario = dir.join(format!("imported-{train}.toml"));
    let text = format!(
        "[bridge]\nmodel = \"modes\"\nmodes_file = \"arch2d-modes.json\"\npoints = [{points}]\n\n[train]\nspeed_kmh = 125.0\nmodel = \"{train}\"\npreset = \"virm6\"\n\n[run]\nstep = 0.001\nunsprung = \"vehicle\"\n"
    );
    std::fs::write(&scenario, text).unwrap();
    scenario
}

/// Exported and imported again, the 2D arch's modes give the built-in passage (the same cubics
/// between the same nodes: to rounding), and a point at midspan reads midspan.
#[test]
fn the_arch2d_modes_exported_and_imported_give_the_built_in_passage() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = imported_arch2d(dir.path(), "1dof", "77.21, 20.0");
    let imported = run_csv(&scenario, dir.path(), "imported.csv");
    let built_in = run_csv(&root().join("scenarios/virm6-1dof-arch2d.toml"), dir.path(), "built-in.csv");
    for column in
        ["bridge.midspan.u", "bridge.quarter.u", "bridge.midspan.a", "vehicle.body[1].a", "vehicle.body[12].a"]
    {
        let e = relative(&imported.column(column), &built_in.column(column));
        assert!(e < 1e-6, "{column}: {e:e} of the peak");
    }
    let e = relative(&imported.column("bridge.point[1].u"), &imported.column("bridge.midspan.u"));
    assert!(e < 1e-12, "point[1] at midspan: {e:e}");
    let e = relative(&imported.column("bridge.point[1].a"), &imported.column("bridge.midspan.a"));
    assert!(e < 1e-9, "point[1].a at midspan: {e:e}");
}

/// The frame files shipped for both arches are the built-in frames to the bit, and their modes'
/// frequencies the built-in ones to 1e-9 (the 2D arch up to 30 Hz, the 3D arch's lowest 30).
#[test]
fn the_shipped_frame_files_give_the_built_in_frequencies() {
    use vbi_structure::arch::{Arch, frame_of};
    use vbi_structure::fe::Model;
    for (arch, file, max_frequency, count) in
        [(Arch::Plane, "kuilenburg-arch2d.toml", Some(30.0), 2000), (Arch::Space, "kuilenburg-arch3d.toml", None, 30)]
    {
        let path = root().join("scenarios/frames").join(file);
        let read = vbi_scenario::bridge_files::FrameFile::read(&path).unwrap();
        let (model, track) = vbi_structure::frame_file::model_of(&read).unwrap();
        let (built_in, built_in_track) = frame_of(arch);
        assert_eq!(track, built_in_track, "{file}: the track");
        match (&model, &built_in) {
            (Model::Plane(a), Model::Plane(b)) => assert_eq!(a, b, "{file}"),
            (Model::Space(a), Model::Space(b)) => assert_eq!(a, b, "{file}"),
            _ => panic!("{file}: another kind of frame"),
        }
        let (f, g) = (model.modes(count, max_frequency).unwrap(), built_in.modes(count, max_frequency).unwrap());
        assert_eq!(f.omega.len(), g.omega.len(), "{file}: modes kept");
        assert!(f.omega.len() >= 30, "{file}: {} modes", f.omega.len());
        for (a, b) in f.omega.iter().zip(&g.omega) {
            assert!((a - b).abs() <= 1e-9 * b, "{file}: {a} vs {b} rad/s");
        }
    }
}

/// A scenario on the shipped 2D arch frame file runs as the built-in arch2d.
#[test]
fn a_frame_file_scenario_runs_as_the_built_in_arch() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(root().join("scenarios/virm6-1dof-arch2d.toml")).unwrap().replace(
        "model = \"arch2d\"",
        &format!(
            "model = \"frame\"\nframe_file = \"{}\"",
            root().join("scenarios/frames/kuilenburg-arch2d.toml").display()
        ),
    );
    let scenario = dir.path().join("frame.toml");
    std::fs::write(&scenario, text).unwrap();
    let frame = run_csv(&scenario, dir.path(), "frame.csv");
    let built_in = run_csv(&root().join("scenarios/virm6-1dof-arch2d.toml"), dir.path(), "built-in.csv");
    for column in ["bridge.midspan.u", "bridge.midspan.a", "vehicle.body[12].a"] {
        let e = relative(&frame.column(column), &built_in.column(column));
        assert!(e < 1e-9, "{column}: {e:e} of the peak");
    }
}

/// The continuous girder of three equal spans: its lowest mode is the single span's (the spans in
/// opposition, each simply supported), f₁ = (π/L)² √(EI/m) / 2π with L = 20 m (Euler–Bernoulli);
/// the shipped VIRM-6 scenarios on both example frames run, each point's deflection within its peak.
#[test]
fn the_continuous_girder_has_the_single_span_frequency() {
    let out = ok(&["modes", "scenarios/virm6-1dof-continuous-3span.toml", "--count", "3", "--json"]);
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let f1 = json["frequencies_hz"][0].as_f64().unwrap();
    let exact = (std::f64::consts::PI / 20.0).powi(2) * (3.6e10 * 0.55 / 12000.0f64).sqrt() / std::f64::consts::TAU;
    assert!((f1 - exact).abs() < 1e-6 * exact, "{f1} Hz vs {exact} Hz");
    let dir = tempfile::tempdir().unwrap();
    for (name, points) in [("continuous-3span", 3), ("viaduct-2span-pier", 2)] {
        let table = run_csv(&root().join(format!("scenarios/virm6-1dof-{name}.toml")), dir.path(), "run.csv");
        for k in 1..=points {
            let u = table.column(&format!("bridge.point[{k}].u"));
            let peak = u.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            // A 390 t train over spans of 20 to 30 m deflects them by millimetres.
            assert!(peak > 1e-4 && peak < 0.05, "{name}: point[{k}] peaks at {peak} m");
        }
    }
}

/// The VIRM-6 as 1-DOF, 2-DOF and full coaches on the imported 2D arch modes, at the default
/// coupling and 1 ms, against the reference solution on its own interpolation of the same modes file
/// (DOP853 at rtol 1e-10): the deflections (at midspan and at an output point, which both report)
/// to 1e-4 and the body accelerations to 3e-3 of their peaks (the co-simulation's O(h²) at 1 ms).
#[test]
fn the_virm6_on_imported_modes_agrees_with_the_reference() {
    let dir = tempfile::tempdir().unwrap();
    for train in ["1dof", "2dof", "coach"] {
        let scenario = imported_arch2d(dir.path(), train, "30.0");
        let cosim = run_csv(&scenario, dir.path(), &format!("{train}.csv"));
        let reference = reference_csv(&scenario, dir.path(), &format!("{train}-reference.csv"));
        for column in ["bridge.midspan.u", "bridge.point[1].u"] {
            let e = relative(&cosim.column(column), &reference.column(column));
            assert!(e < 1e-4, "{train}: {column} {e:e} of the peak");
        }
        for body in [1, 6, 12] {
            let column = format!("vehicle.body[{body}].a");
            let e = relative(&cosim.column(&column), &reference.column(&column));
            assert!(e < 3e-3, "{train}: {column} {e:e} of the peak");
        }
    }
}

/// Imported without slopes (the spline's), the 25 m beam's sines sampled at 101 stations give the
/// closed-form beam's passage: the spline's error is O(h⁴), 1e-6 of the shapes here.
#[test]
fn sampled_sines_without_slopes_give_the_beam() {
    let dir = tempfile::tempdir().unwrap();
    let beam = root().join("scenarios/thesis-e1-single-25m.toml");
    let modes = dir.path().join("beam.json");
    ok(&["modes", beam.to_str().unwrap(), "--export", modes.to_str().unwrap()]);
    let mut file: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&modes).unwrap()).unwrap();
    for mode in file["modes"].as_array_mut().unwrap() {
        mode.as_object_mut().unwrap().remove("slope");
    }
    std::fs::write(&modes, file.to_string()).unwrap();
    let text = std::fs::read_to_string(&beam).unwrap();
    let mut table: toml::Table = toml::from_str(&text).unwrap();
    let bridge = table["bridge"].as_table_mut().unwrap();
    for key in ["length", "EI", "E", "I", "mass_per_length", "model"] {
        bridge.remove(key);
    }
    bridge.insert("model".into(), "modes".into());
    bridge.insert("modes_file".into(), "beam.json".into());
    let scenario = dir.path().join("sampled.toml");
    std::fs::write(&scenario, toml::to_string(&table).unwrap()).unwrap();
    let sampled = reference_csv(&scenario, dir.path(), "sampled.csv");
    let closed = reference_csv(&beam, dir.path(), "closed.csv");
    for column in ["bridge.midspan.u", "vehicle.body[1].a"] {
        let e = relative(&sampled.column(column), &closed.column(column));
        assert!(e < 1e-4, "{column}: {e:e} of the peak");
    }
    let cosim = run_csv(&scenario, dir.path(), "cosim.csv");
    let e = relative(&cosim.column("bridge.midspan.u"), &sampled.column("bridge.midspan.u"));
    assert!(e < 1e-4, "the co-simulation on the spline: {e:e}");
}

/// Bad modes and frame files are refused, naming the key, the mode, the station or the member.
#[test]
fn bad_modes_and_frame_files_are_refused_naming_where() {
    let dir = tempfile::tempdir().unwrap();
    let good = r#"{"length": 10, "stations": [0, 2.5, 5, 7.5, 10], "modes": [{"frequency_hz": 3, "shape": [0, 0.007, 0.01, 0.007, 0]}, {"frequency_hz": 12, "shape": [0, 0.01, 0, -0.01, 0]}]}"#;
    let cases = [
        (good.replace("[0, 2.5, 5, 7.5, 10]", "[0, 2.5, 2.5, 7.5, 10]"), "stations[2]"),
        (good.replace("[0, 2.5, 5, 7.5, 10]", "[0, 2.5, 5, 7.5, 9]"), "stations[4]"),
        (good.replace("[0, 0.01, 0, -0.01, 0]", "[0, 0.01, 0, 0]"), "modes[1].shape"),
        (good.replace("\"frequency_hz\": 12", "\"frequency_hz\": 2"), "modes[1].frequency_hz"),
        (good.replace("\"frequency_hz\": 3", "\"frequency_hz\": -3"), "modes[0].frequency_hz"),
        (good.replace("\"frequency_hz\": 3,", "\"frequency_hz\": 3, \"damping_ratio\": 2,"), "modes[0].damping_ratio"),
        (good.replace("\"length\": 10", "\"length\": 10, \"mass\": 1"), "unknown field `mass`"),
        (good.replace("0.007, 0.01", "0.007, 1e999"), "number out of range"),
    ];
    let scenario = |body: &str| -> String {
        format!("[bridge]\n{body}\n\n[train]\nspeed = 20.0\n[[train.force]]\nforce = 1e5\n\n[run]\nstep = 0.001\n")
    };
    let refused = |text: String, file: &str, contents: &str, want: &str| {
        std::fs::write(dir.path().join(file), contents).unwrap();
        let path = dir.path().join("s.toml");
        std::fs::write(&path, text).unwrap();
        let out = vbi(&["run", path.to_str().unwrap(), "--quiet", "--out", dir.path().join("o.csv").to_str().unwrap()]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && stderr.contains(want), "want {want:?}, got: {stderr}");
        assert!(!dir.path().join("o.csv").exists(), "no output after a refusal");
    };
    let modes = scenario("model = \"modes\"\nmodes_file = \"m.json\"");
    for (contents, want) in &cases {
        refused(modes.clone(), "m.json", contents, want);
    }
    refused(scenario("model = \"modes\"\nmodes_file = \"missing.json\""), "m.json", good, "missing.json");
    refused(scenario("model = \"modes\"\nmodes_file = \"m.json\"\npoints = [11.0]"), "m.json", good, "bridge.points");
    refused(
        scenario("model = \"beam\"\nlength = 10.0\nEI = 1e9\nmass_per_length = 1e3\nmodes_file = \"m.json\""),
        "m.json",
        good,
        "belongs to model = \"modes\"",
    );
    let frame = "kind = \"plane\"\nnodes = [[0.0, 0.0], [5.0, 0.0], [10.0, 0.0]]\ntrack = [0, 1, 2]\nsupports = [{ node = 0, fixed = [\"u\", \"v\"] }, { node = 2, fixed = [\"v\"] }]\n[sections.g]\nE = 2.1e11\nA = 0.1\nI = 0.01\nmass_per_length = 1000.0\n[[members]]\nsection = \"g\"\nchain = [0, 1, 2]\n";
    let frames = [
        (frame.replace("chain = [0, 1, 2]", "chain = [0, 1, 7]"), "members[0].chain[2]"),
        (frame.replace("section = \"g\"", "section = \"h\""), "members[0].section"),
        (frame.replace("I = 0.01", "I = -0.01"), "sections.g.I"),
        (frame.replace("track = [0, 1, 2]", "track = [0, 2, 1]"), "track[1]: no member that bends joins nodes 0 and 2"),
        (frame.replace("track = [0, 1, 2]", "track = [1, 0, 2]"), "track[1]: node 0 at x = 0 is not beyond node 1"),
        (frame.replace("fixed = [\"v\"]", "fixed = [\"w\"]"), "supports[1].fixed"),
        (frame.replace("[5.0, 0.0]", "[5.0]"), "nodes[1]"),
        (frame.replace("mass_per_length = 1000.0", ""), "sections.g.mass_per_length"),
        (
            frame.replace(
                "supports = [{ node = 0, fixed = [\"u\", \"v\"] }, { node = 2, fixed = [\"v\"] }]",
                "supports = [{ node = 2, fixed = [\"v\"] }]",
            ),
            "mechanism",
        ),
    ];
    let framed = scenario("model = \"frame\"\nframe_file = \"f.toml\"");
    for (contents, want) in &frames {
        refused(framed.clone(), "f.toml", contents, want);
    }
}

/// `--vtk` writes the 2D arch's mesh (its 208 nodes and members as lines) with a vector field per
/// kept mode, and `--export` refuses to overwrite the scenario it reads.
#[test]
fn the_mode_shapes_go_out_for_paraview_and_no_input_is_overwritten() {
    let dir = tempfile::tempdir().unwrap();
    ok(&["modes", "scenarios/virm6-1dof-arch2d.toml", "--vtk", dir.path().to_str().unwrap()]);
    let text = std::fs::read_to_string(dir.path().join("modes.vtk")).unwrap();
    assert!(text.starts_with("# vtk DataFile Version 3.0\n"));
    assert!(text.contains("POINTS 208 double\n") && text.contains("POINT_DATA 208\n"), "{}", &text[..200]);
    assert_eq!(text.matches("VECTORS mode_").count(), 44, "a field per mode up to 30 Hz");
    let scenario = dir.path().join("s.toml");
    std::fs::copy(root().join("scenarios/virm6-1dof-arch2d.toml"), &scenario).unwrap();
    let before = std::fs::read(&scenario).unwrap();
    let out = vbi(&["modes", scenario.to_str().unwrap(), "--export", scenario.to_str().unwrap()]);
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains("is an input"));
    assert_eq!(std::fs::read(&scenario).unwrap(), before);
}

/// A speed study's table carries each bridge point's peak deflection and acceleration (the deck's
/// DAF and its EN 1990 A2 acceleration at any point), each the peak of `vbi run` at that speed.
#[test]
fn a_speed_study_tables_every_bridge_point() {
    let dir = tempfile::tempdir().unwrap();
    let study = dir.path().join("study");
    let scenario = "scenarios/virm6-1dof-continuous-3span.toml";
    ok(&["sweep", scenario, "--speeds", "100:140:40", "--out", study.to_str().unwrap(), "--quiet"]);
    let table = Table::read(&study.join("sweep.csv"));
    let text =
        std::fs::read_to_string(root().join(scenario)).unwrap().replace("speed_kmh = 125.0", "speed_kmh = 140.0");
    let at_140 = dir.path().join("at-140.toml");
    std::fs::write(&at_140, text.replace("frames/", &format!("{}/", root().join("scenarios/frames").display())))
        .unwrap();
    let run = run_csv(&at_140, dir.path(), "run.csv");
    let peak = |v: Vec<f64>| v.into_iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for k in 1..=3 {
        for (what, column) in [("u", format!("bridge.point[{k}].u_peak")), ("a", format!("bridge.point[{k}].a_peak"))] {
            let (tabled, ran) = (table.column(&column)[1], peak(run.column(&format!("bridge.point[{k}].{what}"))));
            assert!((tabled - ran).abs() <= 1e-12 * ran, "{column}: {tabled} in the table, {ran} from vbi run");
        }
    }
}

/// `--report` draws the kept modes along the track as SVG, each named with the frequency
/// `vbi modes` gives, on every kind of bridge.
#[test]
fn the_report_draws_the_track_modes() {
    let dir = tempfile::tempdir().unwrap();
    for scenario in ["virm6-1dof-arch2d.toml", "thesis-e1-single-25m.toml", "virm6-1dof-viaduct-2span-pier.toml"] {
        let path = format!("scenarios/{scenario}");
        let report = dir.path().join(scenario);
        ok(&["modes", &path, "--report", report.to_str().unwrap()]);
        let html = std::fs::read_to_string(report.join("index.html")).unwrap();
        let json: serde_json::Value = serde_json::from_slice(&ok(&["modes", &path, "--json"]).stdout).unwrap();
        let first = json["frequencies_hz"][0].as_f64().unwrap();
        assert!(
            html.contains("<svg") && html.contains(&format!("mode 1, {first:.3} Hz")),
            "{scenario}: {}",
            &html[..400]
        );
    }
}

/// The other roads give the built-in passages too: the VIRM-6 on its axles (coach-axles, which the
/// reference does not cover) over the imported 2D arch modes, and HHT-α on the 2D arch's frame file.
#[test]
fn coach_axles_on_imported_modes_and_hht_on_a_frame_file_give_the_built_in_passages() {
    let dir = tempfile::tempdir().unwrap();
    let imported = imported_arch2d(dir.path(), "coach-axles", "77.21");
    let built_in_text = std::fs::read_to_string(root().join("scenarios/virm6-1dof-arch2d.toml"))
        .unwrap()
        .replace("model = \"1dof\"", "model = \"coach-axles\"");
    let built_in = dir.path().join("axles-built-in.toml");
    std::fs::write(&built_in, &built_in_text).unwrap();
    let (a, b) = (run_csv(&imported, dir.path(), "axles.csv"), run_csv(&built_in, dir.path(), "axles-b.csv"));
    for column in ["bridge.midspan.u", "vehicle.body[1].a", "vehicle.body[24].a"] {
        let e = relative(&a.column(column), &b.column(column));
        assert!(e < 1e-6, "coach-axles {column}: {e:e} of the peak");
    }
    let frame = root().join("scenarios/frames/kuilenburg-arch2d.toml");
    let hht = |model: &str| {
        format!(
            "[bridge]\n{model}\nintegrator = \"hht\"\n\n[train]\nspeed_kmh = 125.0\nmodel = \"1dof\"\npreset = \"virm6\"\n\n[run]\nstep = 0.002\nend = 3.0\n"
        )
    };
    let (f, g) = (dir.path().join("hht-frame.toml"), dir.path().join("hht-built-in.toml"));
    std::fs::write(&f, hht(&format!("model = \"frame\"\nframe_file = \"{}\"", frame.display()))).unwrap();
    std::fs::write(&g, hht("model = \"arch2d\"")).unwrap();
    let (a, b) = (run_csv(&f, dir.path(), "hht-f.csv"), run_csv(&g, dir.path(), "hht-g.csv"));
    for column in ["bridge.midspan.u", "bridge.midspan.a", "vehicle.body[1].a"] {
        let e = relative(&a.column(column), &b.column(column));
        assert!(e < 1e-9, "HHT {column}: {e:e} of the peak");
    }
}
