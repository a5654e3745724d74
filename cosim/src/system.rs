//! The coupled system: N simulators and the connections from outputs to inputs, with the samples of
//! each simulator's connected outputs for extrapolation. Built in code with [`SystemBuilder`], which
//! checks the connections, or from an SSP archive ([`crate::ssp`]).

pub use crate::connection::{Connection, Discontinuity, Port};
use crate::extrapolation::{SampleRing, TaylorWeights};
use crate::feedthrough::Feedthrough;
use crate::simulator::Simulator;
use crate::wiring::Wiring;
use crate::{Error, Result};

/// Simulators joined by connections, ready to be stepped by a [`crate::scheme::CouplingScheme`].
pub struct System {
    pub(crate) simulators: Vec<Box<dyn Simulator>>,
    names: Vec<String>,
    accepts_degree: Vec<usize>,
    connections: Vec<Connection>,
    pub(crate) wiring: Wiring,
    /// Per simulator: samples of its connected outputs at communication points (connection c is
    /// column `wiring.column[c]` of ring `wiring.source[c]`).
    pub(crate) rings: Vec<SampleRing>,
    /// Per connection: the input polynomial (value, d1, d2) handed over for the current step.
    sent: Vec<[f64; 3]>,
    /// Per simulator: the time its input polynomials start at.
    sent_at: Vec<f64>,
    /// Per connection: its source's output at the current communication point.
    pub(crate) point: Vec<f64>,
    /// Per connection: the value its destination holds at the current communication point.
    pub(crate) held: Vec<f64>,
    /// Per connection: whether its input reaches an output of its destination directly.
    pub(crate) reaches: Vec<bool>,
    /// Per connection: whether its input reaches a connected output of its destination directly.
    pub(crate) reaches_connected: Vec<bool>,
    values: Vec<f64>,
    derivatives: Vec<f64>,
    /// Where connected signals jump or kink, by time.
    pub(crate) discontinuities: Vec<Discontinuity>,
    /// How many of them the run has passed.
    pub(crate) passed: usize,
}

/// Builds a [`System`]: add simulators, connect `<instance>.<variable>` names, build.
#[derive(Default)]
pub struct SystemBuilder {
    simulators: Vec<Box<dyn Simulator>>,
    connections: Vec<(String, String, Option<f64>)>,
}

impl SystemBuilder {
    /// An empty system.
    pub fn new() -> Self {
        SystemBuilder::default()
    }

    /// Adds a simulator; returns its index.
    pub fn add(&mut self, simulator: impl Simulator + 'static) -> usize {
        self.add_boxed(Box::new(simulator))
    }

    /// Adds a boxed simulator; returns its index.
    pub fn add_boxed(&mut self, simulator: Box<dyn Simulator>) -> usize {
        self.simulators.push(simulator);
        self.simulators.len() - 1
    }

    /// Connects output `from` to input `to`, both `<instance>.<variable>`.
    pub fn connect(&mut self, from: &str, to: &str) -> &mut Self {
        self.connections.push((from.to_string(), to.to_string(), None));
        self
    }

    /// Connects with a given scale for convergence measures.
    pub fn connect_scaled(&mut self, from: &str, to: &str, scale: f64) -> &mut Self {
        self.connections.push((from.to_string(), to.to_string(), Some(scale)));
        self
    }

    /// Checks and joins: names unique, each connection from an output to an input of type Real of
    /// another simulator, each input fed once, scales positive.
    pub fn build(self) -> Result<System> {
        let sims = self.simulators;
        if sims.is_empty() {
            return Err(Error::Invalid("a system needs at least one simulator".into()));
        }
        let names: Vec<String> = sims.iter().map(|s| s.name().to_string()).collect();
        for (k, n) in names.iter().enumerate() {
            if names[..k].contains(n) {
                return Err(Error::Invalid(format!("two simulators are called `{n}`")));
            }
        }
        let port = |full: &str, causality: &str| -> Result<Port> {
            let (k, v) = lookup(&sims, full)?;
            if v.causality != causality || !v.is_real {
                return Err(Error::Invalid(format!(
                    "`{full}` is a {} {} variable; a connection goes from a Real output to a Real input",
                    v.causality,
                    if v.is_real { "Real" } else { "non-Real" }
                )));
            }
            Ok(Port { instance: k, vr: v.value_reference, name: full.to_string() })
        };
        let mut connections: Vec<Connection> = Vec::new();
        for (from, to, scale) in &self.connections {
            let (from, to) = (port(from, "output")?, port(to, "input")?);
            if from.instance == to.instance {
                return Err(Error::Invalid(format!(
                    "`{}` → `{}` joins a simulator to itself: its own output would be its input one step late, which no FMI 2.0 co-simulation of it means",
                    from.name, to.name
                )));
            }
            if let Some(other) = connections.iter().find(|c| c.to == to) {
                return Err(Error::Invalid(format!(
                    "`{}` is fed twice: from `{}` and `{}`",
                    to.name, other.from.name, from.name
                )));
            }
            if let Some(s) = scale.filter(|s| !(s.is_finite() && *s > 0.0)) {
                return Err(Error::Invalid(format!(
                    "connection `{}` → `{}`: scale {s} is not positive",
                    from.name, to.name
                )));
            }
            let scale = scale.or_else(|| {
                let nominal =
                    sims[to.instance].description().variables.iter().find(|v| v.value_reference == to.vr)?.nominal;
                nominal.filter(|n| n.is_finite() && *n > 0.0)
            });
            connections.push(Connection { from, to, scale });
        }
        let feedthrough: Vec<Feedthrough> = sims.iter().map(|s| Feedthrough::of(s.description())).collect();
        Ok(System::join(sims, connections, &feedthrough))
    }
}

/// The simulator and variable that `<instance>.<variable>` names.
fn lookup<'a>(sims: &'a [Box<dyn Simulator>], full: &str) -> Result<(usize, &'a crate::import::ScalarVariable)> {
    let (instance, variable) =
        full.split_once('.').ok_or_else(|| Error::Invalid(format!("`{full}` is not `<instance>.<variable>`")))?;
    let k = sims.iter().position(|s| s.name() == instance).ok_or_else(|| {
        let names: Vec<&str> = sims.iter().map(|s| s.name()).collect();
        Error::Invalid(format!("`{full}`: no simulator `{instance}` (have {})", names.join(", ")))
    })?;
    let v = sims[k]
        .description()
        .variable(variable)
        .map_err(|_| Error::Invalid(format!("`{full}`: {instance} has no variable `{variable}`")))?;
    Ok((k, v))
}

impl System {
    /// A builder.
    pub fn builder() -> SystemBuilder {
        SystemBuilder::new()
    }

    fn join(simulators: Vec<Box<dyn Simulator>>, connections: Vec<Connection>, feedthrough: &[Feedthrough]) -> Self {
        let n = simulators.len();
        let wiring = Wiring::new(n, &connections);
        let rings = wiring.outputs.iter().map(|cs| SampleRing::new(cs.len())).collect();
        let m = connections.len();
        let reaches = connections.iter().map(|c| feedthrough[c.to.instance].reaches_outputs(c.to.vr)).collect();
        let reaches_connected = connections
            .iter()
            .map(|c| {
                let outputs = connections.iter().filter(|o| o.from.instance == c.to.instance).map(|o| o.from.vr);
                feedthrough[c.to.instance].reaches_any(c.to.vr, outputs)
            })
            .collect();
        System {
            names: simulators.iter().map(|s| s.name().to_string()).collect(),
            accepts_degree: simulators.iter().map(|s| s.max_input_derivative_order()).collect(),
            simulators,
            connections,
            wiring,
            rings,
            sent: vec![[0.0; 3]; m],
            sent_at: vec![0.0; n],
            point: vec![0.0; m],
            held: vec![f64::NAN; m],
            reaches,
            reaches_connected,
            values: vec![],
            derivatives: vec![],
            discontinuities: vec![],
            passed: 0,
        }
    }

    /// Declares where connected signals jump or kink (a wheel entering or leaving a span):
    /// [`crate::simulate`] puts a communication point at each, where the simulators report the
    /// values before the jump (the limit from the left), steps a millionth of a macro step past it
    /// with held inputs, and restarts the histories of the connections that jump there, so that no
    /// polynomial reaches back across the jump. A time that is not finite, or a connection that does
    /// not exist, is refused.
    pub fn set_discontinuities(&mut self, mut discontinuities: Vec<Discontinuity>) -> Result<()> {
        let m = self.connections.len();
        if let Some(d) = discontinuities.iter().find(|d| !d.time.is_finite() || d.connections.iter().any(|&c| c >= m)) {
            return Err(Error::Invalid(format!(
                "a discontinuity needs a finite time and connections among the {m}: {d:?}"
            )));
        }
        discontinuities.sort_by(|a, b| a.time.total_cmp(&b.time));
        self.discontinuities = discontinuities;
        self.passed = 0;
        Ok(())
    }

    /// The time of the first declared discontinuity not passed yet.
    pub fn next_discontinuity(&self) -> Option<f64> {
        self.discontinuities.get(self.passed).map(|d| d.time)
    }

    /// The number of simulators.
    pub fn len(&self) -> usize {
        self.simulators.len()
    }

    /// Whether it has no simulator (never, once built).
    pub fn is_empty(&self) -> bool {
        self.simulators.is_empty()
    }

    /// The simulators' names.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The index of the simulator called `name`.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// Simulator k.
    pub fn simulator(&self, k: usize) -> &dyn Simulator {
        self.simulators[k].as_ref()
    }

    /// Simulator k, to call.
    pub fn simulator_mut(&mut self, k: usize) -> &mut dyn Simulator {
        self.simulators[k].as_mut()
    }

    /// The input derivative order simulator k accepts.
    pub fn accepts_degree(&self, k: usize) -> usize {
        self.accepts_degree[k]
    }

    /// The connections.
    pub fn connections(&self) -> &[Connection] {
        &self.connections
    }

    /// The index of the connection into input `to` (`<instance>.<variable>`).
    pub fn connection_into(&self, to: &str) -> Option<usize> {
        self.connections.iter().position(|c| c.to.name == to)
    }

    /// A variable of a simulator as a port, from `<instance>.<variable>`.
    pub fn port(&self, full: &str) -> Result<Port> {
        let (k, v) = lookup(&self.simulators, full)?;
        Ok(Port { instance: k, vr: v.value_reference, name: full.to_string() })
    }

    /// The simulators that feed simulator k.
    pub fn sources_of(&self, k: usize) -> impl Iterator<Item = usize> + '_ {
        self.wiring.inputs[k].iter().map(|&c| self.wiring.source[c])
    }

    /// The time of the newest samples (the communication point the system is at).
    pub fn start_time(&self) -> f64 {
        self.rings.iter().find(|r| !r.is_empty()).map_or(0.0, |r| r.newest_time())
    }

    /// Initialization at t0: all enter initialization mode (told the stop time), outputs are passed
    /// to inputs in n sweeps over the n simulators so that a chain of feedthrough settles (a loop is
    /// not solved: the interface-Jacobian scheme closes it after), all exit, and the outputs at t0
    /// start the histories.
    pub fn initialize(&mut self, t0: f64, stop: Option<f64>) -> Result<()> {
        self.passed = self.discontinuities.partition_point(|d| d.time <= t0);
        for s in &mut self.simulators {
            s.enter_initialization(t0, stop)?;
        }
        let n = self.simulators.len();
        for k in (0..n).cycle().take(n * n.max(2)) {
            self.read_outputs(k, t0)?;
            for j in 0..n {
                self.set_inputs(j, t0, 0)?;
            }
        }
        for s in &mut self.simulators {
            s.exit_initialization()?;
        }
        for k in 0..n {
            self.read_outputs(k, t0)?;
        }
        Ok(())
    }

    /// Sets simulator k's inputs at time t from the histories: the value and, up to the degree asked,
    /// accepted and supported by the samples there are, the derivatives of the polynomial through the
    /// newest samples. (A derivative the master does not have is not sent: at the first step a
    /// simulator is left to its own assumption instead of being told "0".)
    pub fn set_inputs(&mut self, k: usize, t: f64, degree: usize) -> Result<()> {
        let degree = match degree.min(self.accepts_degree[k]) {
            0 => 0,
            d => self.wiring.input_runs[k]
                .iter()
                .map(|(s, _)| self.rings[*s].len().saturating_sub(1))
                .fold(d, usize::min),
        };
        let m = self.wiring.inputs[k].len();
        self.sent_at[k] = t;
        if m == 0 {
            return Ok(());
        }
        self.values.resize(m, 0.0);
        self.derivatives.resize(2 * m, 0.0);
        let (first, second) = self.derivatives.split_at_mut(m);
        for (s, slots) in &self.wiring.input_runs[k] {
            let (ring, out) = (&self.rings[*s], [&mut self.values[..], &mut first[..], &mut second[..]]);
            ring.taylor_into(&ring.weights(t, degree), slots, &mut self.sent, out);
        }
        self.simulators[k].set_real(&self.wiring.input_vrs[k], &self.values)?;
        let count = m * degree;
        if count > 0 {
            self.simulators[k].set_input_derivatives(
                &self.wiring.derivative_vrs[k][..count],
                &self.wiring.derivative_orders[k][..count],
                &self.derivatives[..count],
            )?;
        }
        Ok(())
    }

    /// Reads simulator k's connected outputs and records them as samples at t.
    pub fn read_outputs(&mut self, k: usize, t: f64) -> Result<()> {
        if self.wiring.output_vrs[k].is_empty() {
            return Ok(());
        }
        let row = self.rings[k].row_at(t);
        self.simulators[k].get_real(&self.wiring.output_vrs[k], row)
    }

    /// fmi2DoStep of simulator k.
    pub fn do_step(&mut self, k: usize, t: f64, h: f64) -> Result<()> {
        self.simulators[k].do_step(t, h)
    }

    /// The newest sample of connection c's source.
    pub fn latest(&self, c: usize) -> f64 {
        self.rings[self.wiring.source[c]].latest(self.wiring.column[c])
    }

    /// The input polynomial (value, first and second derivative at the step's start) handed over on
    /// connection c for the current step.
    pub fn sent(&self, c: usize) -> [f64; 3] {
        self.sent[c]
    }

    /// The time the polynomial of [`System::sent`] on connection c starts at (the start of the last
    /// step, or of the last part of a step split at a discontinuity).
    pub fn sent_at(&self, c: usize) -> f64 {
        self.sent_at[self.connections[c].to.instance]
    }

    /// Connection c's source output at the two ends of the step [t0, t1] (the newest samples at or
    /// before each).
    pub fn step_ends(&self, c: usize, t0: f64, t1: f64) -> (f64, f64) {
        self.rings[self.wiring.source[c]].step_ends(self.wiring.column[c], t0, t1)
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

    /// Reads simulator k's connected outputs into the communication-point values (not the histories).
    pub(crate) fn read_point_outputs(&mut self, k: usize) -> Result<()> {
        self.values.resize(self.wiring.output_vrs[k].len(), 0.0);
        self.simulators[k].get_real(&self.wiring.output_vrs[k], &mut self.values)?;
        for (&c, &v) in self.wiring.outputs[k].iter().zip(&self.values) {
            self.point[c] = v;
        }
        Ok(())
    }

    /// Sets simulator k's inputs to the communication-point values.
    pub(crate) fn set_point_inputs(&mut self, k: usize) -> Result<()> {
        self.values.clear();
        self.values.extend(self.wiring.inputs[k].iter().map(|&c| self.point[c]));
        self.simulators[k].set_real(&self.wiring.input_vrs[k], &self.values)
    }

    /// Drops samples after t on every connection (before a repeated step).
    pub fn rollback_histories(&mut self, t: f64) {
        for ring in &mut self.rings {
            ring.truncate_after(t);
        }
    }
}
