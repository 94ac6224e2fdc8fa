//! `CsvTable`: a run's rows held in memory in the columns of the CSV, the same names and values that
//! [`CsvWriter`](super::CsvWriter) writes, for a caller that wants the numbers rather than text.

use super::sink::{CsvLayout, Row, RowSink, TrajectoryHeader};
use std::io;

/// The rows of a run as numbers, in the columns of [`TrajectoryHeader::csv_header`], row-major.
#[derive(Debug, Clone, Default)]
pub struct CsvTable {
    /// The column names (empty before the run begins).
    pub columns: Vec<String>,
    /// The values, one row after another (`rows() × columns.len()`).
    pub values: Vec<f64>,
    layout: Option<(TrajectoryHeader, CsvLayout)>,
}

impl CsvTable {
    /// An empty table.
    pub fn new() -> Self {
        Self::default()
    }

    /// The rows taken.
    pub fn rows(&self) -> usize {
        self.values
            .len()
            .checked_div(self.columns.len())
            .unwrap_or(0)
    }

    /// The values of the column `c` (`None` past the last column).
    pub fn column(&self, c: usize) -> Option<Vec<f64>> {
        let n = self.columns.len();
        (c < n).then(|| self.values.iter().skip(c).step_by(n).copied().collect())
    }
}

impl RowSink for CsvTable {
    fn begin(&mut self, header: &TrajectoryHeader) -> io::Result<()> {
        self.columns = header.csv_header();
        self.values.clear();
        self.layout = Some((header.clone(), header.csv_layout()));
        Ok(())
    }

    fn row(&mut self, row: &Row<'_>) -> io::Result<()> {
        let Some((header, layout)) = &self.layout else {
            return Err(io::Error::other("a row before the table's header"));
        };
        row.extend_csv(header, layout, &mut self.values);
        Ok(())
    }
}
