//! Solving a crossing: DOP853 piecewise between the events where a contact enters or leaves the span,
//! sampled on a uniform output grid by the dense output.

use crate::crossing::Crossing;
use crate::dop853::{Dop853, OdeSystem, Statistics, Tolerances};
use crate::equations::{CrossingOde, StateLayout};
use crate::error::{SolveError, non_negative, positive};
use crate::solution::{BodyHistory, EnergyHistory, Solution};

/// The most output samples a solution may have.
pub const MAX_SAMPLES: f64 = 1e8;

/// What to compute: the output grid and the integrator's tolerances.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolveOptions {
    /// Output interval, s: samples at t_k = k · step, k = 0, 1, … while t_k ≤ end, and at `end` when it
    /// is not one of them (as the co-simulation's last row).
    pub step: f64,
    /// End time, s.
    pub end: f64,
    /// Integrator tolerances.
    pub tolerances: Tolerances,
}

impl SolveOptions {
    /// Output every `step` until `end` at the default tolerances (rtol 1e-10, atol 1e-14).
    pub fn new(step: f64, end: f64) -> Self {
        SolveOptions { step, end, tolerances: Tolerances::default() }
    }

    fn validate(&self) -> Result<(), SolveError> {
        positive("step", self.step)?;
        positive("end", self.end)?;
        positive("rtol", self.tolerances.rtol)?;
        non_negative("atol", self.tolerances.atol)?;
        let samples = self.end / self.step;
        if samples.is_nan() || samples > MAX_SAMPLES {
            return Err(crate::error::ParameterError::new(
                "step",
                format!("{samples:e} samples of {:e} s up to {:e} s is more than {MAX_SAMPLES:e}", self.step, self.end),
            )
            .into());
        }
        Ok(())
    }

    /// The sample times k · step ≤ end (computed by multiplication, so they do not drift), and `end`
    /// if it lies more than a millionth of a step past the last.
    pub fn sample_times(&self) -> Vec<f64> {
        let count = (self.end / self.step * (1.0 + 1e-12)).floor() as usize;
        let mut times: Vec<f64> = (0..=count).map(|k| k as f64 * self.step).collect();
        if self.end - count as f64 * self.step > 1e-6 * self.step {
            times.push(self.end);
        }
        times
    }
}

/// Solves the crossing from rest (beam unloaded, masses in static equilibrium) and samples it.
pub fn solve(crossing: &Crossing, options: &SolveOptions) -> Result<Solution, SolveError> {
    crossing.validate()?;
    options.validate()?;
    let times = options.sample_times();
    let t_final = *times.last().expect("at least the sample at t = 0");
    let layout = StateLayout::of(crossing);
    let mut recorder = Recorder::new(crossing, layout, times.len());
    let mut y = vec![0.0; layout.dimension()];
    let mut integrator = Dop853::new(options.tolerances, layout.dimension())
        .with_error_groups(error_groups(layout), error_weights(crossing, layout))
        .with_initial_step(0.1 / fastest_frequency(crossing));

    let mut bounds = vec![0.0];
    bounds.extend(crossing.event_times(t_final));
    bounds.push(t_final);
    let mut next = 0;
    for window in bounds.windows(2) {
        let (t0, t1) = (window[0], window[1]);
        let mut ode = CrossingOde::new(crossing, 0.5 * (t0 + t1));
        while next < times.len() && times[next] <= t0 {
            recorder.record(&mut ode, times[next], &y);
            next += 1;
        }
        // A sample at an event is the limit from before it, as the FMUs report it there.
        let inner_end = times[next..].partition_point(|&t| t <= t1);
        let inner = &times[next..next + inner_end];
        // A second copy of the interval's equations evaluates the outputs while the first is stepped.
        let mut probe = CrossingOde::new(crossing, 0.5 * (t0 + t1));
        integrator.integrate(&mut ode, t0, &mut y, t1, inner, |_, t, state| recorder.record(&mut probe, t, state))?;
        next += inner_end;
        if t1 == t_final {
            while next < times.len() {
                recorder.record(&mut ode, times[next], &y);
                next += 1;
            }
        }
    }
    Ok(recorder.finish(integrator.statistics()))
}

/// The largest natural circular frequency of the uncoupled beam modes and vehicles, rad/s.
fn fastest_frequency(crossing: &Crossing) -> f64 {
    let beam = crossing.beam.circular_frequency(crossing.beam.modes);
    crossing.riders().map(|r| r.fastest_circular_frequency()).fold(beam, f64::max)
}

/// Error groups: the modal coordinates and rates together (in the energy norm, see
/// [`error_weights`]), each mass's displacement and velocity together, and the energy accumulators.
fn error_groups(l: StateLayout) -> Vec<std::ops::Range<usize>> {
    vec![l.q()..l.q_rate() + l.modes, l.drive_work()..l.beam_loss() + 1]
}

/// Weights: 1 for displacements, ω_n for the rate of mode n, so that q̇_n / ω_n is compared with q_n.
fn error_weights(crossing: &Crossing, l: StateLayout) -> Vec<f64> {
    let mut w = vec![1.0; l.dimension()];
    for n in 0..l.modes {
        w[l.q_rate() + n] = crossing.beam.circular_frequency(n + 1);
    }
    w
}

/// Turns states into the sampled outputs.
struct Recorder<'a> {
    crossing: &'a Crossing,
    layout: StateLayout,
    midspan_shape: Vec<f64>,
    quarter_shape: Vec<f64>,
    /// The mode shapes at each output point.
    point_shapes: Vec<Vec<f64>>,
    omegas: Vec<f64>,
    dydt: Vec<f64>,
    /// Body points (scratch).
    points: Vec<f64>,
    solution: Solution,
}

impl<'a> Recorder<'a> {
    fn new(crossing: &'a Crossing, layout: StateLayout, capacity: usize) -> Self {
        let beam = &crossing.beam;
        let shape = |x: f64| (1..=beam.modes).map(|n| beam.mode_shape(n, x)).collect();
        let bodies = crossing.vehicle_contacts().iter().map(|_| BodyHistory::with_capacity(capacity)).collect();
        Recorder {
            crossing,
            layout,
            midspan_shape: shape(0.5 * beam.length),
            quarter_shape: shape(0.25 * beam.length),
            point_shapes: crossing.points.iter().map(|&x| shape(x)).collect(),
            omegas: (1..=beam.modes).map(|n| beam.circular_frequency(n)).collect(),
            dydt: vec![0.0; layout.dimension()],
            points: Vec::new(),
            solution: Solution {
                time: Vec::with_capacity(capacity),
                midspan_u: Vec::with_capacity(capacity),
                quarter_u: Vec::with_capacity(capacity),
                midspan_a: Vec::with_capacity(capacity),
                points: crossing
                    .points
                    .iter()
                    .map(|_| [Vec::with_capacity(capacity), Vec::with_capacity(capacity)])
                    .collect(),
                bodies,
                energy: EnergyHistory::default(),
                statistics: Statistics::default(),
            },
        }
    }

    fn record(&mut self, ode: &mut CrossingOde<'_>, t: f64, y: &[f64]) {
        let l = self.layout;
        let c = self.crossing;
        ode.derivative(t, y, &mut self.dydt);
        let modal = |shape: &[f64], v: &[f64]| shape.iter().zip(v).map(|(s, q)| s * q).sum::<f64>();
        let s = &mut self.solution;
        s.time.push(t);
        s.midspan_u.push(modal(&self.midspan_shape, &y[l.q()..]));
        s.quarter_u.push(modal(&self.quarter_shape, &y[l.q()..]));
        s.midspan_a.push(modal(&self.midspan_shape, &self.dydt[l.q_rate()..]));
        for (point, shape) in s.points.iter_mut().zip(&self.point_shapes) {
            point[0].push(modal(shape, &y[l.q()..]));
            point[1].push(modal(shape, &self.dydt[l.q_rate()..]));
        }

        let beam = &c.beam;
        let beam_energy: f64 = (0..l.modes)
            .map(|n| {
                let w = self.omegas[n];
                0.5 * beam.modal_mass() * (y[l.q_rate() + n].powi(2) + (w * y[l.q() + n]).powi(2))
            })
            .sum();
        let vehicle_energy = ode.vehicle_energy(y);
        let dofs = l.u()..l.u() + l.dofs;
        let rates = l.u_rate()..l.u_rate() + l.dofs;
        for (column, range) in [(0, dofs), (1, rates.clone()), (2, rates)] {
            let values = if column == 2 { &self.dydt[range] } else { &y[range] };
            ode.body_points(values, &mut self.points);
            for (body, p) in s.bodies.iter_mut().zip(&self.points) {
                [&mut body.u, &mut body.v, &mut body.a][column].push(*p);
            }
        }
        for (r, body) in s.bodies.iter_mut().enumerate() {
            body.contact_force.push(-ode.contact_state(r).force_on_track);
        }
        let mut load_energy = 0.0;
        for load in &c.forces {
            let x = c.position(load.offset, t);
            load_energy += load.force * ode.rail_at(x, c.on_span(x), y).deflection;
        }
        let e = &mut s.energy;
        e.beam.push(beam_energy);
        e.vehicles.push(vehicle_energy);
        e.loads.push(load_energy);
        e.drive_work.push(y[l.drive_work()]);
        e.dissipated.push(y[l.vehicle_loss()] + y[l.beam_loss()]);
    }

    fn finish(mut self, statistics: Statistics) -> Solution {
        self.solution.statistics = statistics;
        self.solution
    }
}
