//! Acceleration records for the comfort analysis: columns of a results CSV (`time` first, as `vbi
//! run` and `vbi reference` write them; rows before t = 0, a run-in, are left out) or a measurement (`time;acceleration` per line with decimal
//! commas, as the thesis author's in-train recordings), on an even time grid (uneven samples are
//! resampled linearly at their median interval).

use std::path::Path;

use anyhow::{Context, Result, bail};
use vbi_comfort::spectrum::resample;

/// The largest file `vbi comfort` reads, bytes (256 MiB: some 60 bytes a row for the most samples a
/// record may have, [`vbi_comfort::MAX_SAMPLES`]).
pub const MAX_RECORD_BYTES: u64 = 256 << 20;

/// A line as an error message shows it: at most 80 characters.
fn shown(line: &str) -> String {
    if line.chars().count() <= 80 {
        line.to_string()
    } else {
        format!("{}…", line.chars().take(80).collect::<String>())
    }
}

/// One acceleration signal on an even grid.
#[derive(Clone, Debug, PartialEq)]
pub struct Record {
    /// The column's name (`vehicle.body[1].a`, or the measurement file's stem).
    pub name: String,
    /// Time of the first sample, s.
    pub start: f64,
    /// Sampling interval, s.
    pub dt: f64,
    /// m/s².
    pub values: Vec<f64>,
    /// Whether the samples were uneven and resampled.
    pub resampled: bool,
}

impl Record {
    /// Its comfort measures ([`vbi_comfort::assess`]); an error names the record.
    pub fn assess(&self) -> Result<vbi_comfort::Assessment> {
        vbi_comfort::assess(&self.values, self.dt).map_err(|e| anyhow::anyhow!("`{}`: {e}", self.name))
    }
}

/// The records of `path`: the named columns (the `vehicle.body[i].a` columns if none is named) of a
/// results CSV, or the one signal of a measurement file.
pub fn read(path: &Path, columns: &[String]) -> Result<Vec<Record>> {
    // Checked before it is read: a record of the most samples a measure takes is far smaller.
    let size = std::fs::metadata(path).with_context(|| format!("cannot read {}", path.display()))?.len();
    if size > MAX_RECORD_BYTES {
        bail!("{}: {size} bytes, more than the {MAX_RECORD_BYTES} a record may have", path.display());
    }
    let text = std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let origin = path.display().to_string();
    let first = text.lines().find(|l| !l.trim().is_empty()).unwrap_or_default();
    let (names, times, series) = if first.contains(';') {
        if !columns.is_empty() {
            bail!(
                "{origin} is a measurement (`time;acceleration`): it has one signal, no columns to name with --column"
            );
        }
        let stem = path.file_stem().map_or("measurement".into(), |s| s.to_string_lossy().into_owned());
        let (t, a) = measurement(&text, &origin)?;
        (vec![stem], t, vec![a])
    } else {
        results(&text, &origin, columns)?
    };
    names.into_iter().zip(series).map(|(name, values)| even(name, &times, values, &origin)).collect()
}

/// (time, acceleration) of a measurement: `t;a` lines, decimal commas.
fn measurement(text: &str, origin: &str) -> Result<(Vec<f64>, Vec<f64>)> {
    let (mut t, mut a) = (vec![], vec![]);
    for (k, line) in text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty()) {
        let number = |s: &str| s.trim().replace(',', ".").parse::<f64>().ok().filter(|v| v.is_finite());
        match line.split_once(';').and_then(|(x, y)| Some((number(x)?, number(y)?))) {
            Some((x, y)) => {
                t.push(x);
                a.push(y);
            }
            None => bail!("{origin}, line {}: `{}` is not `time;acceleration` (decimal commas)", k + 1, shown(line)),
        }
    }
    Ok((t, a))
}

/// Column names, the time column, and the named columns' values.
type Columns = (Vec<String>, Vec<f64>, Vec<Vec<f64>>);

/// (names, times, columns) of a results CSV.
fn results(text: &str, origin: &str, wanted: &[String]) -> Result<Columns> {
    let mut reader = csv::ReaderBuilder::new().from_reader(text.as_bytes());
    let header: Vec<String> =
        reader.headers().with_context(|| origin.to_string())?.iter().map(str::to_string).collect();
    if header.first().map(String::as_str) != Some("time") {
        bail!(
            "{origin}: the first column must be `time` (a CSV of `vbi run` or `vbi reference`), not {:?}",
            header.first()
        );
    }
    let names: Vec<String> = if wanted.is_empty() {
        header.iter().filter(|n| n.starts_with("vehicle.body[") && n.ends_with("].a")).cloned().collect()
    } else {
        wanted.to_vec()
    };
    if names.is_empty() {
        bail!("{origin} has no `vehicle.body[i].a` column: name one with --column ({})", header[1..].join(", "));
    }
    let index: Vec<usize> = names
        .iter()
        .map(|n| header.iter().position(|h| h == n).with_context(|| format!("{origin} has no column `{n}`")))
        .collect::<Result<_>>()?;
    let (mut times, mut columns) = (vec![], vec![vec![]; names.len()]);
    for (k, row) in reader.records().enumerate() {
        let row = row.with_context(|| format!("{origin}, row {}", k + 2))?;
        let value = |i: usize| -> Result<f64> {
            let cell = row.get(i).unwrap_or_default();
            cell.parse::<f64>().ok().filter(|v| v.is_finite()).with_context(|| {
                format!("{origin}, row {}: `{}` is `{}`, not a finite number", k + 2, header[i], shown(cell))
            })
        };
        let time = value(0)?;
        // A run's approach track before t = 0 (`[track] run_in`) is left out: the comfort is the
        // passage's, as `vbi sweep` takes it.
        if time < 0.0 {
            continue;
        }
        times.push(time);
        for (column, &i) in columns.iter_mut().zip(&index) {
            column.push(value(i)?);
        }
    }
    Ok((names, times, columns))
}

/// The signal on an even grid: as it is if its intervals agree to 1e-6, else resampled.
fn even(name: String, t: &[f64], values: Vec<f64>, origin: &str) -> Result<Record> {
    if t.len() < 2 {
        bail!("{origin}: `{name}` has {} samples; need two or more", t.len());
    }
    let steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    if let Some(k) = steps.iter().position(|d| d.is_nan() || *d <= 0.0) {
        bail!("{origin}: the times do not increase at sample {} ({} after {})", k + 2, t[k + 1], t[k]);
    }
    let mean = (t[t.len() - 1] - t[0]) / steps.len() as f64;
    let uneven = steps.iter().any(|d| (d - mean).abs() > 1e-6 * mean);
    // A run's last step may be shorter (an end that is no multiple of the step): drop its row.
    let last_short = uneven && steps[..steps.len() - 1].iter().all(|d| (d - steps[0]).abs() <= 1e-6 * steps[0]);
    if last_short {
        let n = values.len() - 1;
        return Ok(Record { name, start: t[0], dt: steps[0], values: values[..n].to_vec(), resampled: false });
    }
    // Even: the first interval is the step (t₁ − t₀ = h exactly for a run's CSV, as the run used).
    if !uneven {
        return Ok(Record { name, start: t[0], dt: steps[0], values, resampled: false });
    }
    let (dt, resampled) = resample(t, &values, None).map_err(|e| anyhow::anyhow!("{origin}: `{name}`: {e}"))?;
    Ok(Record { name, start: t[0], dt, values: resampled, resampled: true })
}
