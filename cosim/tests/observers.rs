//! Observers on in-process doubles: the energy monitor against a known interface work, and the
//! recorder's CSV against the values it read.

mod common;

use nalgebra::DMatrix;
use vbi_cosim::observer::{Column, EnergyMonitor, PowerBond, Recorder};
use vbi_cosim::scheme::Jacobi;
use vbi_cosim::{LinearSimulator, System, simulate};

const F: f64 = 250.0;
const A: f64 = 0.8;

/// `push` holds a constant force F; `pushed` moves at v = A t. Each takes the other's output as an
/// input it does not use.
fn pushing() -> System {
    let push = LinearSimulator::new(
        "push",
        [DMatrix::zeros(1, 1), DMatrix::zeros(1, 1), DMatrix::identity(1, 1), DMatrix::zeros(1, 1)],
        &[F],
        &["v"],
        &["force"],
    )
    .unwrap();
    let pushed = LinearSimulator::new(
        "pushed",
        [
            DMatrix::from_row_slice(2, 2, &[0.0, A, 0.0, 0.0]),
            DMatrix::zeros(2, 1),
            DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
            DMatrix::zeros(1, 1),
        ],
        &[0.0, 1.0],
        &["force"],
        &["v"],
    )
    .unwrap();
    let mut b = System::builder();
    b.add(push);
    b.add(pushed);
    b.connect("push.force", "pushed.force").connect("pushed.v", "push.v");
    b.build().unwrap()
}

/// W = ∫ F A t dt = F A T²/2, exactly what the pushed side sees (constant force, its own linear
/// velocity, trapezoids exact). The pushing side sees the velocity it is handed: held at v(0) = 0 over
/// the first step (one sample: no slope yet), then extrapolated exactly, so it misses F A h²/2.
#[test]
fn the_energy_monitor_measures_known_interface_work() {
    let (h, steps) = (0.01, 200);
    let t = steps as f64 * h;
    let mut sim = pushing();
    let mut energy = EnergyMonitor::new(&sim, vec![PowerBond { force: 0, velocity: 1, sign: 1.0 }]).unwrap();
    simulate(&mut sim, &mut Jacobi { degree: 1 }, h, t, &mut [&mut energy], |_, _| {}).unwrap();
    let w = energy.work()[0];
    let exact = F * A * t * t / 2.0;
    assert!((w.at_force_input - exact).abs() < 1e-12 * exact, "{} vs {exact}", w.at_force_input);
    let missed = F * A * h * h / 2.0;
    assert!((w.at_force_output - (exact - missed)).abs() < 1e-12 * exact, "{}", w.at_force_output);
    assert!((energy.residual().0 - missed).abs() < 1e-9 * missed && energy.residual().1 == w.at_force_input);
    assert!((w.worst_step - missed).abs() < 1e-9 * missed);
}

#[test]
fn a_bond_must_name_connections() {
    let sim = pushing();
    assert!(EnergyMonitor::new(&sim, vec![PowerBond { force: 0, velocity: 7, sign: 1.0 }]).is_err());
}

/// The CSV holds a header and one line per recorded step; every value reads back to the same f64.
#[test]
fn the_recorder_streams_exact_values_every_kth_step() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("out.csv");
    for every in [1, 3] {
        let mut sim = common::two_oscillators();
        let columns = vec![Column::of(&sim, "a.x").unwrap(), Column::of(&sim, "b.x").unwrap()];
        let mut memory = Recorder::in_memory(columns.clone(), every);
        let mut csv = Recorder::to_csv(columns, every, Box::new(std::fs::File::create(&path).unwrap())).unwrap();
        simulate(&mut sim, &mut Jacobi { degree: 2 }, 0.001, 0.999, &mut [&mut memory, &mut csv], |_, _| {}).unwrap();
        csv.finish().unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("time,a.x,b.x"));
        let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
        assert_eq!(rows.len(), 999 / every + 1);
        assert_eq!(rows.len(), memory.len());
        for (row, kept) in rows.iter().zip(memory.rows()) {
            assert_eq!(row.as_slice(), kept, "bit for bit");
        }
        let peak = memory.peaks().next().unwrap().1;
        assert_eq!(peak.value, 0.1, "a.x starts at its peak");
    }
}

/// A writer that fails makes the recorder's error, not a silent loss.
#[test]
fn a_failing_output_is_an_error() {
    struct Full;
    impl std::io::Write for Full {
        fn write(&mut self, _: &[u8]) -> std::io::Result<usize> {
            Err(std::io::Error::other("disk full"))
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }
    let mut sim = common::two_oscillators();
    let mut csv = Recorder::to_csv(vec![Column::of(&sim, "a.x").unwrap()], 1, Box::new(Full)).unwrap();
    let outcome = simulate(&mut sim, &mut Jacobi { degree: 0 }, 0.001, 2.0, &mut [&mut csv], |_, _| {});
    let e = outcome.err().map(|e| e.to_string()).or_else(|| csv.finish().err().map(|e| e.to_string()));
    assert!(e.is_some_and(|e| e.contains("disk full")));
}
