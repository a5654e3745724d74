//! The coupled system: FMU instances and the connections from outputs to inputs, with the samples of
//! each FMU's connected outputs for extrapolation, and the interface energy monitor.

use anyhow::Result;

use crate::import::Instance;
use crate::master::communication::Feedthrough;
use crate::master::extrapolation::{SampleRing, TaylorWeights};
use crate::master::wiring::Wiring;

/// One end of a connection.
#[derive(Clone, Debug, PartialEq)]
pub struct Port {
    /// Index of the instance.
    pub instance: usize,
    /// Value reference.
    pub vr: u32,
    /// `<instance>.<variable>`.
    pub name: String,
}

/// An output feeding an input.
#[derive(Clone, Debug)]
pub struct Connection {
    /// Source (an output).
    pub from: Port,
    /// Destination (an input).
    pub to: Port,
}

/// A power bond between the two sides of one wheel–rail contact, for the energy monitor: the force
/// (downward positive) and the rail velocity (upward positive), each an output on one side and an
/// input on the other.
#[derive(Clone, Copy, Debug)]
pub struct PowerBond {
    /// Connection carrying the force (vehicle output → bridge input).
    pub force: usize,
    /// Connection carrying the rail velocity (bridge output → vehicle input).
    pub velocity: usize,
}

/// Interface work of one contact, J.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct InterfaceWork {
    /// Work the force did on the bridge, as the bridge saw it (its force input, its velocity).
    pub bridge_side: f64,
    /// The same as the vehicle saw it (its force, its velocity input).
    pub vehicle_side: f64,
    /// Largest |difference| in one step.
    pub worst_step: f64,
}

/// FMU instances joined by connections.
pub struct CoSimulation {
    /// The instances.
    pub instances: Vec<Instance>,
    /// Their names in column headers (`vehicle`, `bridge`).
    pub names: Vec<String>,
    /// Input polynomial degree each instance accepts (0 if it cannot interpolate inputs).
    pub accepts_degree: Vec<usize>,
    /// The connections.
    pub connections: Vec<Connection>,
    /// Index tables from the connections.
    pub(super) wiring: Wiring,
    /// Per instance: samples of its connected outputs at communication points (connection c is
    /// column `wiring.column[c]` of ring `wiring.source[c]`).
    rings: Vec<SampleRing>,
    /// Per connection: the input polynomial (value, d1, d2) handed over for the current step.
    pub sent: Vec<[f64; 3]>,
    /// Power bonds for the energy monitor.
    pub bonds: Vec<PowerBond>,
    /// Work per bond.
    pub work: Vec<InterfaceWork>,
    /// Per connection: its source's output at the current communication point.
    pub(super) point: Vec<f64>,
    /// Per connection: the value its destination holds at the current communication point.
    pub(super) held: Vec<f64>,
    /// Per connection: whether its input reaches an output of its destination directly.
    pub(super) reaches: Vec<bool>,
    values: Vec<f64>,
    derivatives: Vec<f64>,
}

impl CoSimulation {
    /// Joins instances by connections.
    pub fn new(
        instances: Vec<Instance>,
        names: Vec<String>,
        accepts_degree: Vec<usize>,
        connections: Vec<Connection>,
        bonds: Vec<PowerBond>,
    ) -> Self {
        let n = instances.len();
        let wiring = Wiring::new(n, &connections);
        let work = vec![InterfaceWork::default(); bonds.len()];
        let rings = wiring.outputs.iter().map(|cs| SampleRing::new(cs.len())).collect();
        let sent = vec![[0.0; 3]; connections.len()];
        let (point, held, reaches) =
            (vec![0.0; connections.len()], vec![f64::NAN; connections.len()], vec![true; connections.len()]);
        CoSimulation {
            instances,
            names,
            accepts_degree,
            connections,
            wiring,
            rings,
            sent,
            bonds,
            work,
            point,
            held,
            reaches,
            values: vec![],
            derivatives: vec![],
        }
    }

    /// Tells the system which outputs of each instance depend directly on which inputs (without it,
    /// every output is taken to depend on every input).
    pub fn with_feedthrough(mut self, feedthrough: &[Feedthrough]) -> Self {
        for (c, conn) in self.connections.iter().enumerate() {
            self.reaches[c] = feedthrough[conn.to.instance].reaches_outputs(conn.to.vr);
        }
        self
    }

    /// Initialization at t0: both enter initialization mode, outputs are passed to inputs (vehicle
    /// first, then bridge, then vehicle again so that feedthrough settles), both exit, and the outputs
    /// at t0 start the histories.
    pub fn initialize(&mut self, t0: f64) -> Result<()> {
        for i in &mut self.instances {
            i.enter_initialization(t0)?;
        }
        let order: Vec<usize> = (0..self.instances.len()).chain(0..self.instances.len()).collect();
        for &k in &order {
            self.read_outputs(k, t0)?;
            for j in 0..self.instances.len() {
                self.set_inputs(j, t0, 0)?;
            }
        }
        for i in &mut self.instances {
            i.exit_initialization()?;
        }
        for k in 0..self.instances.len() {
            self.read_outputs(k, t0)?;
        }
        Ok(())
    }

    /// Sets instance k's inputs at time t from the histories: the value and, up to the degree asked,
    /// accepted and supported by the samples there are, the derivatives of the polynomial through the
    /// newest samples. (A derivative the master does not have is not sent: at the first step an FMU
    /// is left to its own assumption instead of being told "0".)
    pub fn set_inputs(&mut self, k: usize, t: f64, degree: usize) -> Result<()> {
        let degree = match degree.min(self.accepts_degree[k]) {
            0 => 0,
            d => self.wiring.input_runs[k]
                .iter()
                .map(|(s, _)| self.rings[*s].len().saturating_sub(1))
                .fold(d, usize::min),
        };
        let m = self.wiring.inputs[k].len();
        self.values.resize(m, 0.0);
        self.derivatives.resize(2 * m, 0.0);
        let (first, second) = self.derivatives.split_at_mut(m);
        for (s, slots) in &self.wiring.input_runs[k] {
            let (ring, out) = (&self.rings[*s], [&mut self.values[..], &mut first[..], &mut second[..]]);
            ring.taylor_into(&ring.weights(t, degree), slots, &mut self.sent, out);
        }
        self.instances[k].set_real(&self.wiring.input_vrs[k], &self.values)?;
        let count = m * degree;
        if count > 0 {
            self.instances[k].set_input_derivatives(
                &self.wiring.derivative_vrs[k][..count],
                &self.wiring.derivative_orders[k][..count],
                &self.derivatives[..count],
            )?;
        }
        Ok(())
    }

    /// Reads instance k's connected outputs and records them as samples at t.
    pub fn read_outputs(&mut self, k: usize, t: f64) -> Result<()> {
        let row = self.rings[k].row_at(t);
        self.instances[k].get_real(&self.wiring.output_vrs[k], row)
    }

    /// The newest sample of connection c's source.
    pub fn latest(&self, c: usize) -> f64 {
        self.rings[self.wiring.source[c]].latest(self.wiring.column[c])
    }

    /// Every connection's source extrapolated from t to t + h with the polynomial of `degree`.
    pub fn extrapolate(&self, t: f64, h: f64, degree: usize, out: &mut Vec<f64>) {
        let weights: Vec<TaylorWeights> = self.rings.iter().map(|r| r.weights(t, degree)).collect();
        out.clear();
        out.extend(self.wiring.source.iter().zip(&self.wiring.column).map(|(&s, &column)| {
            let [v, d1, d2] = self.rings[s].taylor(&weights[s], column);
            v + d1 * h + 0.5 * d2 * h * h
        }));
    }

    /// Records one sample per connection at t (a guess of the interface, for the implicit scheme).
    pub fn record(&mut self, t: f64, values: &[f64]) {
        for (k, ring) in self.rings.iter_mut().enumerate().filter(|(k, _)| !self.wiring.outputs[*k].is_empty()) {
            let row = ring.row_at(t);
            for (&c, v) in self.wiring.outputs[k].iter().zip(row.iter_mut()) {
                *v = values[c];
            }
        }
    }

    /// Reads instance k's connected outputs into the communication-point values (not the histories).
    pub(super) fn read_point_outputs(&mut self, k: usize) -> Result<()> {
        self.values.resize(self.wiring.output_vrs[k].len(), 0.0);
        self.instances[k].get_real(&self.wiring.output_vrs[k], &mut self.values)?;
        for (&c, &v) in self.wiring.outputs[k].iter().zip(&self.values) {
            self.point[c] = v;
        }
        Ok(())
    }

    /// Sets instance k's inputs to the communication-point values.
    pub(super) fn set_point_inputs(&mut self, k: usize) -> Result<()> {
        self.values.clear();
        self.values.extend(self.wiring.inputs[k].iter().map(|&c| self.point[c]));
        self.instances[k].set_real(&self.wiring.input_vrs[k], &self.values)
    }

    /// Drops samples after t on every connection (before a repeated step).
    pub fn rollback_histories(&mut self, t: f64) {
        for ring in &mut self.rings {
            ring.truncate_after(t);
        }
    }

    /// Adds the interface work of the step [t, t_next] (trapezoidal rule): each side's power from its
    /// own output and the input polynomial it was handed.
    pub fn account_energy(&mut self, t: f64, t_next: f64) {
        let h = t_next - t;
        for (bond, work) in self.bonds.iter().zip(&mut self.work) {
            let (f, v) = (bond.force, bond.velocity);
            let (f_sent, v_sent) = (&self.sent[f], &self.sent[v]);
            let (f0, f1) = self.rings[self.wiring.source[f]].step_ends(self.wiring.column[f], t, t_next);
            let (v0, v1) = self.rings[self.wiring.source[v]].step_ends(self.wiring.column[v], t, t_next);
            let f_end = f_sent[0] + f_sent[1] * h + 0.5 * f_sent[2] * h * h;
            let v_end = v_sent[0] + v_sent[1] * h + 0.5 * v_sent[2] * h * h;
            // Power into the bridge = force (down) × rail velocity (down) = −F v.
            let bridge = -0.5 * h * (f_sent[0] * v0 + f_end * v1);
            let vehicle = -0.5 * h * (f0 * v_sent[0] + f1 * v_end);
            work.bridge_side += bridge;
            work.vehicle_side += vehicle;
            work.worst_step = work.worst_step.max((bridge - vehicle).abs());
        }
    }
}
