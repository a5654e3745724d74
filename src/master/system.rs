//! The coupled system: FMU instances and the connections from outputs to inputs, with the sample
//! history of each connection for extrapolation, and the interface energy monitor.

use anyhow::Result;

use crate::import::Instance;
use crate::master::communication::Feedthrough;
use crate::master::extrapolation::{History, TaylorWeights};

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
    /// Per connection: samples of the source at communication points.
    pub histories: Vec<History>,
    /// Per connection: the input polynomial (value, d1, d2) handed over for the current step.
    pub sent: Vec<[f64; 3]>,
    /// Power bonds for the energy monitor.
    pub bonds: Vec<PowerBond>,
    /// Work per bond.
    pub work: Vec<InterfaceWork>,
    pub(super) inputs: Vec<Vec<usize>>,
    outputs: Vec<Vec<usize>>,
    /// Per instance: value references of its connected inputs, of the same for derivative orders 1
    /// and 2 in a row (with the orders), and of its connected outputs.
    input_vrs: Vec<Vec<u32>>,
    derivative_vrs: Vec<Vec<u32>>,
    derivative_orders: Vec<Vec<i32>>,
    output_vrs: Vec<Vec<u32>>,
    /// Per connection: its source's output at the current communication point.
    pub(super) point: Vec<f64>,
    /// Per connection: the value its destination holds at the current communication point.
    pub(super) held: Vec<f64>,
    /// Per connection: whether its input reaches an output of its destination directly.
    pub(super) reaches: Vec<bool>,
    values: Vec<f64>,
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
        let inputs: Vec<Vec<usize>> =
            (0..n).map(|k| (0..connections.len()).filter(|&c| connections[c].to.instance == k).collect()).collect();
        let outputs: Vec<Vec<usize>> =
            (0..n).map(|k| (0..connections.len()).filter(|&c| connections[c].from.instance == k).collect()).collect();
        let input_vrs: Vec<Vec<u32>> =
            inputs.iter().map(|cs| cs.iter().map(|&c| connections[c].to.vr).collect()).collect();
        let derivative_vrs = input_vrs.iter().map(|v| v.repeat(2)).collect();
        let derivative_orders = input_vrs.iter().map(|v| [vec![1; v.len()], vec![2; v.len()]].concat()).collect();
        let output_vrs = outputs.iter().map(|cs| cs.iter().map(|&c| connections[c].from.vr).collect()).collect();
        let work = vec![InterfaceWork::default(); bonds.len()];
        let (histories, sent) = (vec![History::default(); connections.len()], vec![[0.0; 3]; connections.len()]);
        let (point, held, reaches) =
            (vec![0.0; connections.len()], vec![f64::NAN; connections.len()], vec![true; connections.len()]);
        CoSimulation {
            instances,
            names,
            accepts_degree,
            connections,
            histories,
            sent,
            bonds,
            work,
            inputs,
            outputs,
            input_vrs,
            derivative_vrs,
            derivative_orders,
            output_vrs,
            point,
            held,
            reaches,
            values: vec![],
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
            d => self.inputs[k].iter().map(|&c| self.histories[c].len().saturating_sub(1)).fold(d, usize::min),
        };
        self.values.clear();
        let weights = match self.inputs[k].first() {
            Some(&c) if degree > 0 => self.histories[c].weights(t, degree),
            _ => TaylorWeights::default(),
        };
        for &c in &self.inputs[k] {
            let (history, sent) = (&self.histories[c], &mut self.sent[c]);
            // Element by element: a whole-array copy through the stack stalls store forwarding.
            if degree == 0 {
                (sent[0], sent[1], sent[2]) = (history.latest(), 0.0, 0.0);
            } else {
                let [v, d1, d2] = history.taylor_with(&weights, t, degree);
                (sent[0], sent[1], sent[2]) = (v, d1, d2);
            }
            self.values.push(sent[0]);
        }
        self.instances[k].set_real(&self.input_vrs[k], &self.values)?;
        let count = self.inputs[k].len() * degree;
        if count > 0 {
            self.values.clear();
            for order in 1..=degree {
                self.values.extend(self.inputs[k].iter().map(|&c| self.sent[c][order]));
            }
            self.instances[k].set_input_derivatives(
                &self.derivative_vrs[k][..count],
                &self.derivative_orders[k][..count],
                &self.values,
            )?;
        }
        Ok(())
    }

    /// Reads instance k's connected outputs and records them as samples at t.
    pub fn read_outputs(&mut self, k: usize, t: f64) -> Result<()> {
        self.get_connected_outputs(k)?;
        for (&c, &v) in self.outputs[k].iter().zip(&self.values) {
            self.histories[c].push(t, v);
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
        self.values.clear();
        self.values.extend(self.inputs[k].iter().map(|&c| self.point[c]));
        self.instances[k].set_real(&self.input_vrs[k], &self.values)
    }

    fn get_connected_outputs(&mut self, k: usize) -> Result<()> {
        self.values.resize(self.output_vrs[k].len(), 0.0);
        self.instances[k].get_real(&self.output_vrs[k], &mut self.values)
    }

    /// Drops samples after t on every connection (before a repeated step).
    pub fn rollback_histories(&mut self, t: f64) {
        for history in &mut self.histories {
            history.truncate_after(t);
        }
    }

    /// Adds the interface work of the step [t, t_next] (trapezoidal rule): each side's power from its
    /// own output and the input polynomial it was handed.
    pub fn account_energy(&mut self, t: f64, t_next: f64) {
        let h = t_next - t;
        for (bond, work) in self.bonds.iter().zip(&mut self.work) {
            let (f_sent, v_sent) = (self.sent[bond.force], self.sent[bond.velocity]);
            let end = |p: [f64; 3]| p[0] + p[1] * h + 0.5 * p[2] * h * h;
            let (f0, f1) = self.histories[bond.force].step_ends(t, t_next);
            let (v0, v1) = self.histories[bond.velocity].step_ends(t, t_next);
            // Power into the bridge = force (down) × rail velocity (down) = −F v.
            let bridge = -0.5 * h * (f_sent[0] * v0 + end(f_sent) * v1);
            let vehicle = -0.5 * h * (f0 * v_sent[0] + f1 * end(v_sent));
            work.bridge_side += bridge;
            work.vehicle_side += vehicle;
            work.worst_step = work.worst_step.max((bridge - vehicle).abs());
        }
    }
}
