//! The recorder: chosen variables every k-th step, streamed to a CSV as the run goes (so that a run
//! stopped by an error leaves what it recorded on disk), or kept in memory for studies. Rows are
//! handed in batches to a writer thread that formats them (shortest round-trip decimal, `ryu`), so
//! that a recorded row costs the stepping thread little more than reading its values.

use std::io::Write;
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::thread::JoinHandle;

use crate::observer::Observer;
use crate::system::System;
use crate::{Error, Result};

/// A recorded column: `<instance>.<variable>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Column {
    /// Simulator index.
    pub instance: usize,
    /// Value reference.
    pub vr: u32,
    /// Header.
    pub name: String,
}

impl Column {
    /// The column of `<instance>.<variable>` in `sim`.
    pub fn of(sim: &System, name: &str) -> Result<Self> {
        let p = sim.port(name)?;
        Ok(Column { instance: p.instance, vr: p.vr, name: p.name })
    }
}

/// The largest |value| of a column and when it occurred.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Peak {
    /// max |value|.
    pub value: f64,
    /// Its time, s.
    pub time: f64,
}

/// Rows per batch handed to the writer thread.
const BATCH_ROWS: usize = 256;

/// The writer thread and the channels to it.
struct Stream {
    batches: SyncSender<Vec<f64>>,
    empties: Receiver<Vec<f64>>,
    thread: JoinHandle<std::io::Result<()>>,
}

/// Records columns every `every` steps, to a CSV stream or to memory.
pub struct Recorder {
    columns: Vec<Column>,
    every: usize,
    /// The run's last step (recorded whatever `every` says).
    last: usize,
    by_instance: Vec<(Vec<u32>, Vec<usize>)>,
    row: Vec<f64>,
    batch: Vec<f64>,
    stream: Option<Stream>,
    memory: bool,
    peaks: Vec<Peak>,
    rows: usize,
    scratch: Vec<f64>,
}

fn quoted(field: &str) -> String {
    if field.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", field.replace('"', "\"\""))
    } else {
        field.to_string()
    }
}

/// Formats batches of rows `width` wide as CSV lines into `out`.
fn write_rows(
    out: Box<dyn Write + Send>,
    width: usize,
    header: String,
    batches: Receiver<Vec<f64>>,
    empties: SyncSender<Vec<f64>>,
) -> std::io::Result<()> {
    let mut out = std::io::BufWriter::with_capacity(1 << 16, out);
    out.write_all(header.as_bytes())?;
    let mut number = ryu::Buffer::new();
    let mut line = Vec::with_capacity(width * 24);
    for batch in batches {
        for row in batch.chunks_exact(width) {
            line.clear();
            for (j, v) in row.iter().enumerate() {
                if j > 0 {
                    line.push(b',');
                }
                line.extend_from_slice(number.format(*v).as_bytes());
            }
            line.push(b'\n');
            out.write_all(&line)?;
        }
        let _ = empties.try_send(batch);
    }
    out.flush()
}

impl Recorder {
    fn new(columns: Vec<Column>, every: usize, instances: usize) -> Self {
        let mut by_instance = vec![(vec![], vec![]); instances];
        for (k, c) in columns.iter().enumerate() {
            if c.instance >= by_instance.len() {
                by_instance.resize(c.instance + 1, (vec![], vec![]));
            }
            by_instance[c.instance].0.push(c.vr);
            by_instance[c.instance].1.push(k + 1);
        }
        let width = columns.len() + 1;
        Recorder {
            peaks: vec![Peak::default(); columns.len()],
            columns,
            every: every.max(1),
            last: usize::MAX,
            by_instance,
            row: vec![0.0; width],
            batch: Vec::new(),
            stream: None,
            memory: false,
            rows: 0,
            scratch: vec![],
        }
    }

    /// A recorder of `columns` every `every` steps that keeps its rows in memory.
    pub fn in_memory(columns: Vec<Column>, every: usize) -> Self {
        let mut r = Recorder::new(columns, every, 0);
        r.memory = true;
        r
    }

    /// A recorder of `columns` every `every` steps that streams a CSV (a header `time,<columns>`, then
    /// one line per recorded step) to `out`, and keeps only each column's peak.
    pub fn to_csv(columns: Vec<Column>, every: usize, out: Box<dyn Write + Send>) -> Result<Self> {
        let mut r = Recorder::new(columns, every, 0);
        let header: Vec<String> = r.header().iter().map(|h| quoted(h)).collect();
        let header = header.join(",") + "\n";
        let (batches, received) = sync_channel::<Vec<f64>>(4);
        let (give_back, empties) = sync_channel::<Vec<f64>>(4);
        let width = r.columns.len() + 1;
        let thread = std::thread::Builder::new()
            .name("vbi-csv".into())
            .spawn(move || write_rows(out, width, header, received, give_back))
            .map_err(Error::io("cannot start the CSV writer"))?;
        r.stream = Some(Stream { batches, empties, thread });
        Ok(r)
    }

    /// The column headers, time first.
    pub fn header(&self) -> Vec<String> {
        std::iter::once("time".to_string()).chain(self.columns.iter().map(|c| c.name.clone())).collect()
    }

    /// Rows recorded.
    pub fn len(&self) -> usize {
        self.rows
    }

    /// Whether nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.rows == 0
    }

    /// The rows kept in memory (time first), for a recorder made by [`Recorder::in_memory`].
    pub fn rows(&self) -> impl Iterator<Item = &[f64]> {
        self.batch.chunks_exact(self.columns.len() + 1).filter(|_| self.memory)
    }

    /// The column called `name`, from memory (None for a recorder that streams its rows).
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        if !self.memory {
            return None;
        }
        let k = self.header().iter().position(|h| h == name)?;
        Some(self.rows().map(|r| r[k]).collect())
    }

    /// Each column's peak so far, in column order.
    pub fn peaks(&self) -> impl Iterator<Item = (&str, Peak)> {
        self.columns.iter().map(|c| c.name.as_str()).zip(self.peaks.iter().copied())
    }

    /// Hands over the last rows and waits until the writer has written and flushed them (also
    /// done on drop, where an error cannot be reported).
    pub fn finish(&mut self) -> Result<()> {
        <Self as Observer>::finish(self)
    }

    fn send_batch(&mut self) -> Result<()> {
        let Some(stream) = self.stream.as_ref() else { return Ok(()) };
        let fresh = stream.empties.try_recv().unwrap_or_default();
        let full = std::mem::replace(&mut self.batch, fresh);
        self.batch.clear();
        if stream.batches.send(full).is_err() {
            // The writer stopped: its error says why.
            return self.finish();
        }
        Ok(())
    }
}

impl Observer for Recorder {
    /// Every `every`-th step, and the last: the final row is at the end time.
    fn looks_at(&self, step: usize) -> bool {
        step % self.every == 0 || step == self.last
    }

    fn run_length(&mut self, steps: usize) {
        self.last = steps;
    }

    fn observe(&mut self, step: usize, t: f64, sim: &mut System) -> Result<()> {
        if !self.looks_at(step) {
            return Ok(());
        }
        self.row[0] = t;
        for (k, (vrs, slots)) in self.by_instance.iter().enumerate() {
            if vrs.is_empty() {
                continue;
            }
            self.scratch.resize(vrs.len(), 0.0);
            sim.simulator_mut(k).get_real(vrs, &mut self.scratch)?;
            for (slot, v) in slots.iter().zip(&self.scratch) {
                self.row[*slot] = *v;
            }
        }
        for (peak, v) in self.peaks.iter_mut().zip(&self.row[1..]) {
            if v.abs() > peak.value || v.is_nan() {
                *peak = Peak { value: v.abs(), time: t };
            }
        }
        self.batch.extend_from_slice(&self.row);
        self.rows += 1;
        if self.stream.is_some() && self.batch.len() >= BATCH_ROWS * self.row.len() {
            self.send_batch()?;
        }
        Ok(())
    }

    /// Hands over the last rows and waits until the writer has written and flushed them.
    fn finish(&mut self) -> Result<()> {
        if self.stream.is_none() {
            return Ok(());
        }
        if !self.batch.is_empty() {
            let full = std::mem::take(&mut self.batch);
            let _ = self.stream.as_ref().map(|s| s.batches.send(full));
        }
        let Some(Stream { batches, thread, .. }) = self.stream.take() else { return Ok(()) };
        drop(batches);
        match thread.join() {
            Ok(outcome) => outcome.map_err(Error::io("cannot write the results")),
            Err(_) => Err(Error::Invalid("the CSV writer thread panicked".into())),
        }
    }
}

impl Drop for Recorder {
    fn drop(&mut self) {
        let _ = self.finish();
    }
}
