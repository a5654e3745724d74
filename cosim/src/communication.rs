//! The coupling conditions at a communication point, for what observers read. After a step the FMUs
//! that stepped on extrapolated inputs hold inputs that differ from their sources' new outputs, and so
//! do their outputs with direct feedthrough (ModelStructure/Outputs dependencies): a vehicle's wheel
//! load and body acceleration depend on the rail under it, a bridge's accelerations on the wheel
//! loads. Before observers look, the master sets each such FMU's inputs to its sources' values at the
//! point and reads its outputs again, passing changes on in sweeps until no input changes, so that
//! u = y(x, u) holds where results are recorded (cf. Arnold, Clauß & Schierz 2013). The histories
//! that the next step extrapolates from are left alone, and the next step sets every input again, so
//! the trajectory does not depend on what is recorded. An algebraic loop (an output that depends on
//! itself through the other FMUs) is swept n + 1 times, not solved: the implicit scheme solves it.

use crate::Result;
use crate::system::System;

/// Makes the inputs of `sim` consistent at its communication point (the newest samples) for the
/// observers: `settled(k)` says instance k already holds its sources' values there (the second FMU
/// of Gauss–Seidel, a converged implicit step). Returns the sweeps taken (0: nothing to do).
pub(crate) fn make_consistent(sim: &mut System, settled: impl Fn(usize) -> bool) -> Result<usize> {
    for c in 0..sim.connections().len() {
        sim.point[c] = sim.latest(c);
        sim.held[c] = if settled(sim.connections()[c].to.instance) { sim.point[c] } else { f64::NAN };
    }
    let n = sim.len();
    for sweep in 0..=n {
        let mut changed = false;
        for k in 0..n {
            // An input whose change reaches no output is left for the next step to set; a change
            // within rounding (4 ulp: two FMUs computing one position) is none.
            // Outputs that no other FMU reads are left to the observers, which read them after.
            let (mut set, mut read) = (false, false);
            for &c in &sim.wiring.inputs[k] {
                let (held, point) = (sim.held[c], sim.point[c]);
                let rounding = 4.0 * f64::EPSILON * held.abs().max(point.abs());
                if held.is_nan() || (held - point).abs() > rounding {
                    set |= sim.reaches[c];
                    read |= sim.reaches_connected[c];
                    sim.held[c] = sim.point[c];
                }
            }
            if set {
                sim.set_point_inputs(k)?;
            }
            if read {
                sim.read_point_outputs(k)?;
                changed = true;
            }
        }
        if !changed {
            return Ok(sweep);
        }
    }
    Ok(n + 1)
}
