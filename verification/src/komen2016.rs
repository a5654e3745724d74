//! The thesis author's published result files in `../shared/reference-data/komen2016/` (read there,
//! never copied into this repository), and the parameters of the scripts that produced them.

use std::path::{Path, PathBuf};

use vbi_reference::{Beam, Crossing, GRAVITY, SprungMass};

/// Why a published result file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum DataError {
    /// The shared folder was not found.
    #[error(
        "the thesis data folder reference-data/komen2016 was not found beside the repository \
         (looked in {0}); set VBI_SHARED to the folder that holds reference-data/"
    )]
    NotFound(String),
    /// A file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// A file does not have the published layout.
    #[error("{path}, line {line}: {reason}")]
    Format {
        /// The file.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        reason: String,
    },
}

/// The folder `reference-data/komen2016`: `$VBI_SHARED/reference-data/komen2016` if set, otherwise
/// `shared/reference-data/komen2016` beside the workspace (or beside any of its parent folders).
pub fn data_folder() -> Result<PathBuf, DataError> {
    let tail = Path::new("reference-data").join("komen2016");
    if let Some(shared) = std::env::var_os("VBI_SHARED") {
        let p = PathBuf::from(shared).join(&tail);
        return if p.is_dir() { Ok(p) } else { Err(DataError::NotFound(p.display().to_string())) };
    }
    let mut tried = Vec::new();
    let start = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    for dir in start.ancestors() {
        let p = dir.join("shared").join(&tail);
        if p.is_dir() {
            return Ok(p);
        }
        tried.push(p.display().to_string());
    }
    Err(DataError::NotFound(tried.join(", ")))
}

/// One published result file: a time step and columns of samples at t = k · dt.
#[derive(Clone, Debug, PartialEq)]
pub struct PublishedSeries {
    /// The file's time step, s.
    pub timestep: f64,
    /// Column names.
    pub names: Vec<String>,
    /// Columns of values.
    pub columns: Vec<Vec<f64>>,
}

impl PublishedSeries {
    /// Reads a file in the layout of the data README (4 header lines, comma-separated rows).
    pub fn read(path: &Path) -> Result<Self, DataError> {
        let text = std::fs::read_to_string(path).map_err(|source| DataError::Io { path: path.into(), source })?;
        let format = |line: usize, reason: String| DataError::Format { path: path.into(), line, reason };
        let mut lines = text.lines();
        let first = lines.next().unwrap_or_default();
        let timestep: f64 = first
            .strip_prefix("timestep:")
            .and_then(|v| v.trim().parse().ok())
            .ok_or_else(|| format(1, format!("expected `timestep: <dt>`, found `{first}`")))?;
        // (The Ansys files end their header and rows with a comma.)
        let names: Vec<String> = lines
            .nth(2)
            .unwrap_or_default()
            .split(',')
            .map(|s| s.trim().to_string())
            .filter(|s| !s.is_empty())
            .collect();
        let mut columns = vec![Vec::new(); names.len()];
        for (i, line) in lines.enumerate() {
            let values: Vec<&str> = line.split(',').map(str::trim).filter(|s| !s.is_empty()).collect();
            if values.is_empty() {
                continue;
            }
            if values.len() != names.len() {
                return Err(format(i + 5, format!("{} values for {} columns", values.len(), names.len())));
            }
            for (c, v) in values.iter().enumerate() {
                columns[c].push(v.parse().map_err(|_| format(i + 5, format!("`{v}` is not a number")))?);
            }
        }
        Ok(PublishedSeries { timestep, names, columns })
    }

    /// Sample times k · dt of the rows.
    pub fn times(&self) -> Vec<f64> {
        (0..self.columns.first().map_or(0, Vec::len)).map(|k| k as f64 * self.timestep).collect()
    }
}

/// A Matlab run of the thesis: `matlab/<name>/0.txt` (midspan) and `1.txt` (vehicle displacements).
#[derive(Clone, Debug, PartialEq)]
pub struct MatlabRun {
    /// Midspan deflection, m.
    pub midspan: PublishedSeries,
    /// Vehicle displacements from static equilibrium, m, one column per mass.
    pub vehicles: PublishedSeries,
}

impl MatlabRun {
    /// Reads the run folder `matlab/<name>`.
    pub fn read(name: &str) -> Result<Self, DataError> {
        let dir = data_folder()?.join("matlab").join(name);
        Ok(MatlabRun {
            midspan: PublishedSeries::read(&dir.join("0.txt"))?,
            vehicles: PublishedSeries::read(&dir.join("1.txt"))?,
        })
    }
}

/// The 25 m beam of the scripts: E = 2.87e9 N/m², I = (1/12)·1.63·2.77³ = 2.887 m⁴, 2303 kg/m.
pub fn script_beam_25m(modes: usize) -> Beam {
    Beam {
        table: None,
        length: 25.0,
        bending_stiffness: 2.87e9 * script_inertia(),
        mass_per_length: 2303.0,
        damping_ratio: 0.0,
        modes,
    }
}

/// I = (1/12) · 1.63 · 2.77³ m⁴, the scripts' second moment of area (App. E.1.1 line 19).
pub fn script_inertia() -> f64 {
    1.63 * 2.77f64.powi(3) / 12.0
}

/// The VIRM bogie as a 1-DOF sprung mass in the scripts: 5750 kg on 1.595e6 N/m, undamped.
pub fn script_bogie(offset: f64) -> SprungMass {
    SprungMass::new(offset, 5750.0, 1.595e6, 0.0)
}

/// App. E.1.1: one sprung mass at 100/3.6 m/s over the 25 m beam; the script's end time is 2L/v.
pub fn single_mass_script(modes: usize) -> Crossing {
    Crossing::of_masses(script_beam_25m(modes), 100.0 / 3.6, GRAVITY, vec![script_bogie(0.0)], vec![])
}

/// App. E.2.1: two sprung masses 8 m apart at 27.78 m/s over an L m beam with E = 8.67e10 N/m² (the
/// value in the code behind Figs. K.4–K.6); the script's end time is 2(L + 8)/v.
pub fn two_mass_script(length: f64, modes: usize) -> Crossing {
    Crossing::of_masses(
        Beam { table: None, length, bending_stiffness: 8.67e10 * script_inertia(), ..script_beam_25m(modes) },
        27.78,
        GRAVITY,
        vec![script_bogie(0.0), script_bogie(8.0)],
        vec![],
    )
}
