//! Observers record; they are not part of the coupling algorithm (the libcosim idea). The recorder
//! writes chosen variables every k-th step to a CSV as it goes, so that a run stopped by an error
//! leaves what it recorded on disk.

use std::io::Write;

use anyhow::{Context, Result};

use crate::master::system::CoSimulation;

/// Sees the system after initialization and after each macro step.
pub trait Observer {
    /// Called at time t (step count `step`, 0 after initialization).
    fn observe(&mut self, step: usize, t: f64, sim: &mut CoSimulation) -> Result<()>;
    /// Whether it looks at step `step` (the master makes the interface consistent only then).
    fn looks_at(&self, _step: usize) -> bool {
        true
    }
}

/// A recorded column: `<instance>.<variable>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Column {
    /// Instance index.
    pub instance: usize,
    /// Value reference.
    pub vr: u32,
    /// Header.
    pub name: String,
}

/// Records columns every `every` steps into memory and, if given, a CSV writer.
pub struct Recorder {
    columns: Vec<Column>,
    every: usize,
    /// Recorded rows: time, then the columns.
    pub rows: Vec<Vec<f64>>,
    csv: Option<csv::Writer<Box<dyn Write>>>,
    by_instance: Vec<(Vec<u32>, Vec<usize>)>,
    scratch: Vec<f64>,
}

impl Recorder {
    /// A recorder of `columns`, every `every` steps, streaming to `csv` if given.
    pub fn new(columns: Vec<Column>, every: usize, instances: usize, out: Option<Box<dyn Write>>) -> Result<Self> {
        let mut by_instance = vec![(vec![], vec![]); instances];
        for (k, c) in columns.iter().enumerate() {
            by_instance[c.instance].0.push(c.vr);
            by_instance[c.instance].1.push(k + 1);
        }
        let mut csv = out.map(csv::Writer::from_writer);
        if let Some(w) = csv.as_mut() {
            let header: Vec<&str> = std::iter::once("time").chain(columns.iter().map(|c| c.name.as_str())).collect();
            w.write_record(&header)?;
        }
        Ok(Recorder { columns, every: every.max(1), rows: vec![], csv, by_instance, scratch: vec![] })
    }

    /// The column headers, time first.
    pub fn header(&self) -> Vec<String> {
        std::iter::once("time".to_string()).chain(self.columns.iter().map(|c| c.name.clone())).collect()
    }

    /// The recorded column called `name`.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let k = self.header().iter().position(|h| h == name)?;
        Some(self.rows.iter().map(|r| r[k]).collect())
    }

    /// Flushes the CSV.
    pub fn flush(&mut self) -> Result<()> {
        if let Some(w) = self.csv.as_mut() {
            w.flush().context("cannot write the results")?;
        }
        Ok(())
    }
}

impl Observer for Recorder {
    fn looks_at(&self, step: usize) -> bool {
        step % self.every == 0
    }

    fn observe(&mut self, step: usize, t: f64, sim: &mut CoSimulation) -> Result<()> {
        if !self.looks_at(step) {
            return Ok(());
        }
        let mut row = vec![0.0; self.columns.len() + 1];
        row[0] = t;
        for (k, (vrs, slots)) in self.by_instance.iter().enumerate() {
            if vrs.is_empty() {
                continue;
            }
            self.scratch.resize(vrs.len(), 0.0);
            sim.instances[k].get_real(vrs, &mut self.scratch)?;
            for (slot, v) in slots.iter().zip(&self.scratch) {
                row[*slot] = *v;
            }
        }
        if let Some(w) = self.csv.as_mut() {
            w.write_record(row.iter().map(|v| v.to_string()))?;
        }
        self.rows.push(row);
        Ok(())
    }
}

impl Drop for Recorder {
    fn drop(&mut self) {
        let _ = self.flush();
    }
}
