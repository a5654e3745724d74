//! The fixed index tables of a coupled system, made once from its connections: per FMU its inputs
//! and connected outputs with their value references, and per connection where its samples are kept.

use crate::connection::Connection;

/// An input of an instance as (position among the instance's inputs, connection, column in the
/// source's sample ring).
pub type InputSlot = (usize, usize, usize);

/// An instance's inputs that come from one source instance: the source and their slots.
pub type InputRun = (usize, Vec<InputSlot>);

/// Who feeds whom, by index.
#[derive(Clone, Debug, Default)]
pub struct Wiring {
    /// Per instance: the connections into it.
    pub inputs: Vec<Vec<usize>>,
    /// Per instance: the connections out of it (their order is the column order of its ring).
    pub outputs: Vec<Vec<usize>>,
    /// Per connection: its source instance, and its column in the source's sample ring.
    pub source: Vec<usize>,
    /// See `source`.
    pub column: Vec<usize>,
    /// Per instance: its inputs grouped by source instance.
    pub input_runs: Vec<Vec<InputRun>>,
    /// Per instance: value references of its connected inputs.
    pub input_vrs: Vec<Vec<u32>>,
    /// Per instance: the input value references twice in a row, with derivative orders 1 then 2.
    pub derivative_vrs: Vec<Vec<u32>>,
    /// See `derivative_vrs`.
    pub derivative_orders: Vec<Vec<i32>>,
    /// Per instance: value references of its connected outputs.
    pub output_vrs: Vec<Vec<u32>>,
}

impl Wiring {
    /// The tables for `n` instances joined by `connections`.
    pub fn new(n: usize, connections: &[Connection]) -> Self {
        let of = |pick: fn(&Connection) -> usize| -> Vec<Vec<usize>> {
            (0..n).map(|k| (0..connections.len()).filter(|&c| pick(&connections[c]) == k).collect()).collect()
        };
        let (inputs, outputs) = (of(|c| c.to.instance), of(|c| c.from.instance));
        let source: Vec<usize> = connections.iter().map(|c| c.from.instance).collect();
        let mut column = vec![0; connections.len()];
        for cs in &outputs {
            for (j, &c) in cs.iter().enumerate() {
                column[c] = j;
            }
        }
        let input_runs = inputs
            .iter()
            .map(|cs| {
                let mut runs: Vec<InputRun> = Vec::new();
                for (j, &c) in cs.iter().enumerate() {
                    match runs.iter_mut().find(|(s, _)| *s == source[c]) {
                        Some((_, slots)) => slots.push((j, c, column[c])),
                        None => runs.push((source[c], vec![(j, c, column[c])])),
                    }
                }
                runs
            })
            .collect();
        let input_vrs: Vec<Vec<u32>> =
            inputs.iter().map(|cs| cs.iter().map(|&c| connections[c].to.vr).collect()).collect();
        let derivative_vrs = input_vrs.iter().map(|v| v.repeat(2)).collect();
        let derivative_orders = input_vrs.iter().map(|v| [vec![1; v.len()], vec![2; v.len()]].concat()).collect();
        let output_vrs = outputs.iter().map(|cs| cs.iter().map(|&c| connections[c].from.vr).collect()).collect();
        Wiring { inputs, outputs, source, column, input_runs, input_vrs, derivative_vrs, derivative_orders, output_vrs }
    }
}
