//! The bridge's own response in a results CSV: the peak of each `bridge.*.u` and `bridge.*.a`
//! column, for the comfort report's summary beside the deck-acceleration limits of EN 1990 A2.

use std::path::Path;

use anyhow::{Context, Result};

/// The largest |value| of one bridge column, with its sign and time.
#[derive(Clone, Debug, PartialEq)]
pub struct BridgePeak {
    /// The column (`bridge.midspan.u`, `bridge.point[2].a`, …).
    pub name: String,
    /// The value of largest magnitude, m or m/s².
    pub value: f64,
    /// When it occurs, s.
    pub time: f64,
}

/// EN 1990 A2.4.4.2.1(4)P: the largest deck acceleration for ballasted track, m/s² (γ_bt).
pub const DECK_ACCELERATION_BALLASTED: f64 = 3.5;
/// The same for direct-fastened track (γ_df), m/s².
pub const DECK_ACCELERATION_DIRECT: f64 = 5.0;

/// The peaks of `path`'s bridge columns; none for a measurement (`time;acceleration`) or a CSV
/// without bridge columns.
pub fn bridge_peaks(path: &Path) -> Result<Vec<BridgePeak>> {
    let origin = path.display().to_string();
    let mut reader = csv::Reader::from_path(path).with_context(|| format!("cannot read {origin}"))?;
    let header = reader.headers().with_context(|| format!("{origin}: no header"))?.clone();
    if header.len() < 2 || header.get(0) != Some("time") {
        return Ok(vec![]);
    }
    let wanted: Vec<usize> = (1..header.len())
        .filter(|&k| header[k].starts_with("bridge.") && (header[k].ends_with(".u") || header[k].ends_with(".a")))
        .collect();
    let mut peaks: Vec<BridgePeak> =
        wanted.iter().map(|&k| BridgePeak { name: header[k].to_string(), value: 0.0, time: 0.0 }).collect();
    for (row, record) in reader.records().enumerate() {
        let record = record.with_context(|| format!("{origin}: row {}", row + 2))?;
        let number = |k: usize| -> Result<f64> {
            let text = record.get(k).unwrap_or("");
            text.parse::<f64>().with_context(|| format!("{origin}: row {}: `{text}` is not a number", row + 2))
        };
        let t = number(0)?;
        for (peak, &k) in peaks.iter_mut().zip(&wanted) {
            let v = number(k)?;
            if v.abs() > peak.value.abs() {
                (peak.value, peak.time) = (v, t);
            }
        }
    }
    Ok(peaks)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_peak_keeps_its_sign_and_time_and_body_columns_are_left_out() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("r.csv");
        std::fs::write(
            &path,
            "time,bridge.midspan.u,bridge.midspan.a,vehicle.body[1].a\n0,0,0.1,5\n0.5,-0.002,0.3,9\n1,0.001,-0.4,1\n",
        )
        .unwrap();
        let peaks = bridge_peaks(&path).unwrap();
        assert_eq!(
            peaks,
            [
                BridgePeak { name: "bridge.midspan.u".into(), value: -0.002, time: 0.5 },
                BridgePeak { name: "bridge.midspan.a".into(), value: -0.4, time: 1.0 },
            ]
        );
        std::fs::write(&path, "1,5;0,1\n1,0;0,2\n").unwrap();
        assert!(bridge_peaks(&path).unwrap().is_empty(), "a measurement has no bridge");
    }
}
