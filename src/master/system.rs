//! The coupled system: FMU instances and the connections from outputs to inputs, with the sample
//! history of each connection for extrapolation, and the interface energy monitor.

use anyhow::Result;

use crate::import::Instance;
use crate::master::communication::Feedthrough;
use crate::master::extrapolation::History;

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
    /// Samples of the source at communication points.
    pub history: History,
    /// The input polynomial (value, d1, d2) handed over for the current step.
    pub sent: [f64; 3],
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
    /// Power bonds for the energy monitor.
    pub bonds: Vec<PowerBond>,
    /// Work per bond.
    pub work: Vec<InterfaceWork>,
    pub(super) inputs: Vec<Vec<usize>>,
    outputs: Vec<Vec<usize>>,
    /// Per connection: its source's output at the current communication point.
    pub(super) point: Vec<f64>,
    /// Per connection: the value its destination holds at the current communication point.
    pub(super) held: Vec<f64>,
    /// Per connection: whether its input reaches an output of its destination directly.
    pub(super) reaches: Vec<bool>,
    vrs: Vec<u32>,
    values: Vec<f64>,
    orders: Vec<i32>,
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
        let inputs =
            (0..n).map(|k| (0..connections.len()).filter(|&c| connections[c].to.instance == k).collect()).collect();
        let outputs =
            (0..n).map(|k| (0..connections.len()).filter(|&c| connections[c].from.instance == k).collect()).collect();
        let work = vec![InterfaceWork::default(); bonds.len()];
        let (point, held, reaches) =
            (vec![0.0; connections.len()], vec![f64::NAN; connections.len()], vec![true; connections.len()]);
        CoSimulation {
            instances,
            names,
            accepts_degree,
            connections,
            bonds,
            work,
            inputs,
            outputs,
            point,
            held,
            reaches,
            vrs: vec![],
            values: vec![],
            orders: vec![],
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
        let available =
            self.inputs[k].iter().map(|&c| self.connections[c].history.len().saturating_sub(1)).min().unwrap_or(0);
        let degree = degree.min(self.accepts_degree[k]).min(available);
        self.vrs.clear();
        self.values.clear();
        for &c in &self.inputs[k] {
            let conn = &mut self.connections[c];
            conn.sent = conn.history.taylor(t, degree);
            self.vrs.push(conn.to.vr);
            self.values.push(conn.sent[0]);
        }
        self.instances[k].set_real(&self.vrs, &self.values)?;
        if degree > 0 && !self.vrs.is_empty() {
            self.orders.clear();
            self.values.clear();
            let count = self.vrs.len();
            for order in 1..=degree {
                for (idx, &c) in self.inputs[k].iter().enumerate() {
                    self.orders.push(order as i32);
                    self.values.push(self.connections[c].sent[order]);
                    if order > 1 {
                        self.vrs.push(self.vrs[idx]);
                    }
                }
            }
            debug_assert_eq!(self.vrs.len(), count * degree);
            self.instances[k].set_input_derivatives(&self.vrs, &self.orders, &self.values)?;
        }
        Ok(())
    }

    /// Reads instance k's connected outputs and records them as samples at t.
    pub fn read_outputs(&mut self, k: usize, t: f64) -> Result<()> {
        self.get_connected_outputs(k)?;
        for (&c, &v) in self.outputs[k].iter().zip(&self.values) {
            self.connections[c].history.push(t, v);
        }
        Ok(())
    }

    /// Reads instance k's connected outputs into the communication-point values (not the histories).
    pub(super) fn read_point_outputs(&mut self, k: usize) -> Result<()> {
        self.get_connected_outputs(k)?;
        for (&c, &v) in self.outputs[k].iter().zip(&self.values) {
            self.point[c] = v;
        }
        Ok(())
    }

    /// Sets instance k's inputs to the communication-point values.
    pub(super) fn set_point_inputs(&mut self, k: usize) -> Result<()> {
        self.vrs.clear();
        self.values.clear();
        for &c in &self.inputs[k] {
            self.vrs.push(self.connections[c].to.vr);
            self.values.push(self.point[c]);
        }
        self.instances[k].set_real(&self.vrs, &self.values)
    }

    fn get_connected_outputs(&mut self, k: usize) -> Result<()> {
        self.vrs.clear();
        self.vrs.extend(self.outputs[k].iter().map(|&c| self.connections[c].from.vr));
        self.values.resize(self.vrs.len(), 0.0);
        self.instances[k].get_real(&self.vrs, &mut self.values)
    }

    /// Drops samples after t on every connection (before a repeated step).
    pub fn rollback_histories(&mut self, t: f64) {
        for c in &mut self.connections {
            c.history.truncate_after(t);
        }
    }

    /// Adds the interface work of the step [t, t_next] (trapezoidal rule): each side's power from its
    /// own output and the input polynomial it was handed.
    pub fn account_energy(&mut self, t: f64, t_next: f64) {
        let h = t_next - t;
        for (bond, work) in self.bonds.iter().zip(&mut self.work) {
            let (f, v) = (&self.connections[bond.force], &self.connections[bond.velocity]);
            let at = |p: [f64; 3], tau: f64| p[0] + p[1] * tau + 0.5 * p[2] * tau * tau;
            let (f0, f1) = (f.history.value_at(t), f.history.value_at(t_next));
            let (v0, v1) = (v.history.value_at(t), v.history.value_at(t_next));
            // Power into the bridge = force (down) × rail velocity (down) = −F v.
            let bridge = -0.5 * h * (at(f.sent, 0.0) * v0 + at(f.sent, h) * v1);
            let vehicle = -0.5 * h * (f0 * at(v.sent, 0.0) + f1 * at(v.sent, h));
            work.bridge_side += bridge;
            work.vehicle_side += vehicle;
            work.worst_step = work.worst_step.max((bridge - vehicle).abs());
        }
    }
}
