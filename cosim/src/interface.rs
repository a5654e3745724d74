//! The interface solved at a communication point: the algebraic loops through outputs with direct
//! feedthrough (a vehicle's wheel load depends on the rail acceleration under it, the bridge's rail
//! acceleration on the wheel loads) are closed by Newton's method on the coupling conditions u = y(u),
//! with the interface Jacobian ∂y/∂u from the simulators' directional derivatives (interface-Jacobian
//! coupling: Kübler & Schiehlen 2000, Sadjina et al. 2017). The samples the next step extrapolates
//! from are then consistent, so an explicit scheme no longer iterates the loop from step to step
//! (where a loop gain above 1 diverges: the added-mass effect of partitioned solvers).

use nalgebra::DMatrix;

use crate::system::System;
use crate::{Error, Result};

/// The connections in algebraic loops and what the Jacobian needs of each simulator.
#[derive(Clone, Debug, Default)]
pub struct AlgebraicLoop {
    /// Connections whose source output depends directly on a connected input of its simulator.
    pub connections: Vec<usize>,
    /// Per simulator: its outputs in the loop (position in `connections`, value reference).
    pub(crate) unknowns: Vec<Vec<(usize, u32)>>,
    /// Per simulator: its inputs in the loop (the same).
    pub(crate) knowns: Vec<Vec<(usize, u32)>>,
    /// Per simulator: its loop inputs in groups that no loop output depends on two of (so that one
    /// directional derivative with a seed of ones over a group gives all their columns: Curtis,
    /// Powell & Reid 1974), each with, per unknown, the known of the group it depends on.
    pub(crate) groups: Vec<Vec<SeedGroup>>,
    /// Per connection of the system: whether it is in the loop.
    pub(crate) member: Vec<bool>,
}

/// Knowns seeded together (their positions among a simulator's loop knowns) and, per unknown, the
/// known of the group it depends on.
pub(crate) type SeedGroup = (Vec<usize>, Vec<Option<usize>>);

impl AlgebraicLoop {
    /// Whether there is none.
    pub fn is_empty(&self) -> bool {
        self.connections.is_empty()
    }
}

impl System {
    /// The algebraic loop of the system, from the declared output dependencies.
    pub fn find_loop(&self) -> AlgebraicLoop {
        let n = self.len();
        let conns = self.connections();
        // A connection is in a loop if its source output depends on a connected input of the source.
        let depends = |c: usize| {
            let k = conns[c].from.instance;
            let deps = self.simulator(k).description().dependencies(conns[c].from.vr).clone();
            self.wiring.inputs[k].iter().any(|&i| deps.contains(conns[i].to.vr))
        };
        let mut members: Vec<usize> = (0..conns.len()).filter(|&c| depends(c)).collect();
        // A cycle: keep a connection while its source output depends on a member's input and its
        // input reaches a member's output; prune until nothing changes.
        let reaches = |out: usize, into: usize| {
            conns[out].from.instance == conns[into].to.instance
                && self
                    .simulator(conns[out].from.instance)
                    .description()
                    .dependencies(conns[out].from.vr)
                    .contains(conns[into].to.vr)
        };
        loop {
            let kept: Vec<usize> = members
                .iter()
                .copied()
                .filter(|&c| members.iter().any(|&i| reaches(c, i)) && members.iter().any(|&o| reaches(o, c)))
                .collect();
            if kept.len() == members.len() {
                break;
            }
            members = kept;
        }
        let mut unknowns = vec![vec![]; n];
        let mut knowns = vec![vec![]; n];
        for (i, &c) in members.iter().enumerate() {
            unknowns[conns[c].from.instance].push((i, conns[c].from.vr));
            knowns[conns[c].to.instance].push((i, conns[c].to.vr));
        }
        let groups = (0..n)
            .map(|k| {
                let d = self.simulator(k).description();
                let depends = |u: u32, kn: u32| d.dependencies(u).contains(kn);
                let mut groups: Vec<SeedGroup> = Vec::new();
                for (j, &(_, kv)) in knowns[k].iter().enumerate() {
                    let rows: Vec<bool> = unknowns[k].iter().map(|&(_, uv)| depends(uv, kv)).collect();
                    let fits =
                        groups.iter().position(|(_, owner)| owner.iter().zip(&rows).all(|(o, r)| o.is_none() || !r));
                    let g = fits.unwrap_or_else(|| {
                        groups.push((vec![], vec![None; unknowns[k].len()]));
                        groups.len() - 1
                    });
                    groups[g].0.push(j);
                    for (o, r) in groups[g].1.iter_mut().zip(&rows) {
                        if *r {
                            *o = Some(j);
                        }
                    }
                }
                groups
            })
            .collect();
        let mut member = vec![false; conns.len()];
        for &c in &members {
            member[c] = true;
        }
        AlgebraicLoop { connections: members, unknowns, knowns, groups, member }
    }

    /// The interface Jacobian J = ∂y/∂u over the loop's connections (row: a connection's source
    /// output, column: a connection's destination input), from the simulators' directional
    /// derivatives at their current state and inputs.
    pub fn loop_jacobian(&mut self, lp: &AlgebraicLoop) -> Result<DMatrix<f64>> {
        let m = lp.connections.len();
        let mut j = DMatrix::zeros(m, m);
        for k in 0..self.len() {
            let (unknowns, knowns) = (&lp.unknowns[k], &lp.knowns[k]);
            if unknowns.is_empty() || knowns.is_empty() {
                continue;
            }
            let vrs: Vec<u32> = unknowns.iter().map(|u| u.1).collect();
            let mut column = vec![0.0; vrs.len()];
            for (group, owner) in &lp.groups[k] {
                let seeded: Vec<u32> = group.iter().map(|&g| knowns[g].1).collect();
                self.simulator_mut(k).directional_derivative(&vrs, &seeded, &vec![1.0; seeded.len()], &mut column)?;
                for ((&(row, _), v), o) in unknowns.iter().zip(&column).zip(owner) {
                    if let Some(g) = o {
                        j[(row, knowns[*g].0)] = *v;
                    }
                }
            }
        }
        Ok(j)
    }

    /// The spectral radius of the interface Jacobian now: the gain of the algebraic loop. An explicit
    /// scheme that passes the loop's values from one step to the next multiplies their error by it.
    pub fn loop_gain(&mut self, lp: &AlgebraicLoop) -> Result<f64> {
        if lp.is_empty() {
            return Ok(0.0);
        }
        let j = self.loop_jacobian(lp)?;
        Ok(j.complex_eigenvalues().iter().map(|e| e.norm()).fold(0.0, nan_max))
    }

    /// Closes the interface at communication point t (the newest samples are at t): every input is
    /// set to its source's output there, and the algebraic loop is solved by Newton's method with the
    /// interface Jacobian until the loop's inputs hold their sources' outputs to `tolerance` (relative
    /// to each value's size, at least 1, in the units of the variables), or, where the last steps make
    /// no progress within a thousand times it, as closely as rounding lets them (outputs summed over
    /// hundreds of modes). The Jacobian is formed once
    /// per point (a chord method: exact in one step for outputs affine in the loop's inputs). The
    /// outputs read at the end replace the samples at t; inputs outside the loop that the loop's values
    /// moved are set again and the loop closed again. Returns the Newton steps taken.
    pub fn close_interface(&mut self, lp: &AlgebraicLoop, t: f64, tolerance: f64, max_steps: usize) -> Result<usize> {
        for c in 0..self.connections().len() {
            self.point[c] = self.latest(c);
        }
        for k in 0..self.len() {
            self.set_point_inputs(k)?;
            self.read_outputs(k, t)?;
        }
        let mut steps = self.solve_loop(lp, t, tolerance, max_steps)?;
        // An input outside the loop fed by an output that the loop's values moved: set it, read its
        // simulator again, and close the loop again (n times at most: a chain through n simulators).
        for _ in 0..self.len() {
            // (A change within rounding of the value is none: the outputs are recomputed from scratch.)
            let moved = |a: f64, b: f64| (a - b).is_nan() || (a - b).abs() > 4.0 * f64::EPSILON * a.abs().max(b.abs());
            let stale: Vec<usize> = (0..self.connections().len())
                .filter(|&c| !lp.member[c] && moved(self.latest(c), self.point[c]))
                .collect();
            if stale.is_empty() {
                break;
            }
            let mut fed: Vec<usize> = stale.iter().map(|&c| self.connections()[c].to.instance).collect();
            fed.sort_unstable();
            fed.dedup();
            for &c in &stale {
                self.point[c] = self.latest(c);
            }
            for k in fed {
                self.set_point_inputs(k)?;
                self.read_outputs(k, t)?;
            }
            steps += self.solve_loop(lp, t, tolerance, max_steps)?;
        }
        Ok(steps)
    }

    /// Newton's method on the loop from the values the inputs hold now (see
    /// [`System::close_interface`]).
    fn solve_loop(&mut self, lp: &AlgebraicLoop, t: f64, tolerance: f64, max_steps: usize) -> Result<usize> {
        if lp.is_empty() {
            return Ok(0);
        }
        let m = lp.connections.len();
        let mut factors: Option<Lu> = None;
        let mut history = Vec::with_capacity(max_steps + 1);
        for step in 1..=max_steps {
            let mut residual: Vec<f64> = lp.connections.iter().map(|&c| self.latest(c) - self.point[c]).collect();
            let size = |i: usize| self.point[lp.connections[i]].abs().max(1.0);
            history.push((0..m).map(|i| residual[i].abs() / size(i)).fold(0.0, nan_max));
            if let Some(i) = (0..m).find(|&i| !residual[i].is_finite()) {
                let c = lp.connections[i];
                return Err(Error::NonFinite {
                    output: self.connections()[c].from.name.clone(),
                    value: self.latest(c),
                });
            }
            if (0..m).all(|i| residual[i].abs() <= tolerance * size(i)) {
                return Ok(step - 1);
            }
            // The Jacobian depends on the states, not on the loop's values: once per point.
            if factors.is_none() {
                let mut a = -self.loop_jacobian(lp)?;
                for i in 0..m {
                    a[(i, i)] += 1.0;
                }
                factors = Some(Lu::new(a).ok_or_else(|| {
                    Error::Invalid(format!("the interface Jacobian is singular at t = {t} s (I − J has no inverse)"))
                })?);
            }
            factors.as_ref().expect("set above").solve(&mut residual);
            for (i, &c) in lp.connections.iter().enumerate() {
                self.point[c] += residual[i];
            }
            for k in 0..self.len() {
                if !lp.knowns[k].is_empty() {
                    self.set_point_inputs(k)?;
                }
            }
            for k in 0..self.len() {
                if !lp.unknowns[k].is_empty() {
                    self.read_outputs(k, t)?;
                }
            }
        }
        let worst = lp
            .connections
            .iter()
            .map(|&c| (self.latest(c) - self.point[c]).abs() / self.point[c].abs().max(1.0))
            .fold(0.0, nan_max);
        // Stalled at round-off (the outputs are sums over many modes): no progress over the last two
        // steps (not halved), every one of them within a thousand times the tolerance.
        let recent = [history.len().checked_sub(2).map(|k| history[k]), history.last().copied(), Some(worst)];
        let stalled = recent.iter().all(|r| r.is_some_and(|r| r <= 1e3 * tolerance))
            && recent[0].is_some_and(|first| worst > 0.5 * first);
        if worst <= tolerance || stalled {
            Ok(max_steps)
        } else {
            Err(Error::Invalid(format!(
                "the interface at t = {t} s did not close in {max_steps} Newton steps (relative residuals {})",
                history.iter().chain([&worst]).map(|r| format!("{r:.2e}")).collect::<Vec<_>>().join(", ")
            )))
        }
    }
}

/// The larger of two numbers, NaN if either is (so that a NaN is never passed over).
pub(crate) fn nan_max(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() { f64::NAN } else { a.max(b) }
}

/// LU factors with partial pivoting of a small dense matrix (the loop is a few dozen connections;
/// this is several times cheaper than a general-purpose factorization there).
struct Lu {
    a: DMatrix<f64>,
    pivots: Vec<usize>,
}

impl Lu {
    /// Factors `a`; None if a pivot is zero.
    fn new(mut a: DMatrix<f64>) -> Option<Self> {
        let n = a.nrows();
        let mut pivots = Vec::with_capacity(n);
        for k in 0..n {
            let p = (k..n).max_by(|&i, &j| a[(i, k)].abs().total_cmp(&a[(j, k)].abs()))?;
            if a[(p, k)] == 0.0 {
                return None;
            }
            a.swap_rows(k, p);
            pivots.push(p);
            for i in k + 1..n {
                let f = a[(i, k)] / a[(k, k)];
                if f != 0.0 {
                    a[(i, k)] = f;
                    for j in k + 1..n {
                        a[(i, j)] -= f * a[(k, j)];
                    }
                } else {
                    a[(i, k)] = 0.0;
                }
            }
        }
        Some(Lu { a, pivots })
    }

    /// Solves A x = b in place.
    fn solve(&self, b: &mut [f64]) {
        let n = b.len();
        for (k, &p) in self.pivots.iter().enumerate() {
            b.swap(k, p);
        }
        for i in 0..n {
            for j in 0..i {
                b[i] -= self.a[(i, j)] * b[j];
            }
        }
        for i in (0..n).rev() {
            for j in i + 1..n {
                b[i] -= self.a[(i, j)] * b[j];
            }
            b[i] /= self.a[(i, i)];
        }
    }
}
