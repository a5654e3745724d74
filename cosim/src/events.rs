//! Stepping across the discontinuities a system declares (a wheel entering or leaving a span):
//! the algorithm's part of the events, on the system's histories. At each one the simulators report
//! the limit from the left, step a millionth of a macro step past it with held inputs, and the
//! histories of the connections that jump restart there.

use crate::Result;
use crate::extrapolation::SampleRing;
use crate::system::System;

/// At the communication point t, passes every discontinuity not passed yet that lies before
/// t + `snap` (one within a thousandth of a step of a point is taken to be at it: a shorter step
/// would make the divided differences of the samples noise): steps with held inputs to `past`
/// beyond the latest of them and restarts the histories of the connections that jump there.
/// Returns the time reached (t if there was none).
pub(crate) fn pass_discontinuities(sim: &mut System, t: f64, snap: f64, past: f64) -> Result<f64> {
    let first = sim.passed;
    while sim.discontinuities.get(sim.passed).is_some_and(|d| d.time <= t + snap) {
        sim.passed += 1;
    }
    let near = &sim.discontinuities[first..sim.passed];
    let Some(latest) = near.iter().map(|d| d.time).reduce(f64::max) else {
        return Ok(t);
    };
    let mut jumping: Vec<usize> = near.iter().flat_map(|d| d.connections.iter().copied()).collect();
    if near.iter().any(|d| d.connections.is_empty()) {
        jumping.clear();
    }
    jumping.sort_unstable();
    jumping.dedup();
    let to = latest.max(t) + past;
    step_held(sim, t, to - t)?;
    restart_histories(sim, to, &jumping)?;
    Ok(to)
}

/// Steps every simulator from t by h with its inputs held at the newest samples (Jacobi of
/// degree 0), and samples the outputs at t + h in place of those at t: the short step past a
/// discontinuity.
fn step_held(sim: &mut System, t: f64, h: f64) -> Result<()> {
    let n = sim.simulators.len();
    for k in 0..n {
        sim.set_inputs(k, t, 0)?;
    }
    for k in 0..n {
        sim.do_step(k, t, h)?;
    }
    for k in 0..n {
        if !sim.wiring.output_vrs[k].is_empty() {
            let row = sim.rings[k].newest_row_moved_to(t + h);
            sim.simulators[k].get_real(&sim.wiring.output_vrs[k], row)?;
        }
    }
    Ok(())
}

/// Restarts histories at a discontinuity at t (the communication point the system is at): the
/// inputs are set to their sources' outputs and the outputs read again, in n sweeps over the n
/// simulators so that feedthrough settles; then the polynomials of the `jumping` connections (of
/// all, if empty) reach back no further than this consistent row.
fn restart_histories(sim: &mut System, t: f64, jumping: &[usize]) -> Result<()> {
    let n = sim.simulators.len();
    for _ in 0..n {
        for k in 0..n {
            sim.set_inputs(k, t, 0)?;
            sim.read_outputs(k, t)?;
        }
    }
    if jumping.is_empty() {
        sim.rings.iter_mut().for_each(SampleRing::keep_newest);
    }
    for &c in jumping {
        sim.rings[sim.wiring.source[c]].restart_columns(&[sim.wiring.column[c]]);
    }
    Ok(())
}
