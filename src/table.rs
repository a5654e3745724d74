//! A table of time series with named columns, written as CSV (first column `time`).

use std::io::Write;

/// Columns of equal length; the first is `time`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SeriesTable {
    /// Column names (`time`, then `<instance>.<variable>`).
    pub names: Vec<String>,
    /// Column values, one vector per name.
    pub columns: Vec<Vec<f64>>,
}

impl SeriesTable {
    /// A table whose first column is `time`.
    pub fn new(time: Vec<f64>) -> Self {
        SeriesTable { names: vec!["time".into()], columns: vec![time] }
    }

    /// Appends a column; it must be as long as `time`.
    pub fn push(&mut self, name: impl Into<String>, values: Vec<f64>) {
        assert_eq!(values.len(), self.columns[0].len(), "column length");
        self.names.push(name.into());
        self.columns.push(values);
    }

    /// The column called `name`.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.names.iter().position(|n| n == name).map(|i| self.columns[i].as_slice())
    }

    /// Writes a header row and one row per sample. Numbers are written in the shortest form that reads
    /// back to the same f64, so a CSV round trip is exact.
    pub fn write_csv(&self, out: impl Write) -> csv::Result<()> {
        let mut w = csv::Writer::from_writer(out);
        w.write_record(&self.names)?;
        let mut row = Vec::with_capacity(self.names.len());
        for k in 0..self.columns[0].len() {
            row.clear();
            row.extend(self.columns.iter().map(|c| c[k].to_string()));
            w.write_record(&row)?;
        }
        w.flush()?;
        Ok(())
    }
}
