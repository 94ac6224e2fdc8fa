//! [`CsvWriter`]: the trajectory's CSV, written row by row as a [`RowSink`].

use super::decimal::push_decimal;
use super::sink::{CsvLayout, Row, RowSink, TrajectoryHeader};
use std::io::{self, Write};

/// Writes a run's rows as CSV onto `W` as they come: the header line of
/// [`TrajectoryHeader::csv_header`], then one line per row, numbers in Rust's shortest round-trip form as
/// `Display` writes them. Each line is formatted into a reused buffer, so a run written through it holds
/// no row; give a buffered writer. [`CsvWriter::finish`] flushes it.
pub struct CsvWriter<W: Write> {
    w: W,
    /// The header and its layout, from [`RowSink::begin`].
    columns: Option<(TrajectoryHeader, CsvLayout)>,
    row: Vec<f64>,
    line: Vec<u8>,
    digits: zmij::Buffer,
    rows: usize,
}

impl<W: Write> std::fmt::Debug for CsvWriter<W> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CsvWriter")
            .field("rows", &self.rows)
            .finish_non_exhaustive()
    }
}

impl<W: Write> CsvWriter<W> {
    /// A writer onto `w`.
    pub fn new(w: W) -> Self {
        Self {
            w,
            columns: None,
            row: Vec::new(),
            line: Vec::new(),
            digits: zmij::Buffer::new(),
            rows: 0,
        }
    }

    /// Rows written so far.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Columns of each row (0 before [`RowSink::begin`]).
    pub fn columns(&self) -> usize {
        self.columns
            .as_ref()
            .map_or(0, |(h, _)| h.csv_header().len())
    }

    /// Flushes the writer and returns it.
    ///
    /// # Errors
    /// The writer's I/O error.
    pub fn finish(mut self) -> io::Result<W> {
        self.w.flush()?;
        Ok(self.w)
    }
}

impl<W: Write> RowSink for CsvWriter<W> {
    fn begin(&mut self, header: &TrajectoryHeader) -> io::Result<()> {
        writeln!(self.w, "{}", header.csv_header().join(","))?;
        self.columns = Some((header.clone(), header.csv_layout()));
        Ok(())
    }

    fn row(&mut self, row: &Row<'_>) -> io::Result<()> {
        let Some((header, layout)) = &self.columns else {
            return Err(io::Error::other("a CSV row before its header"));
        };
        self.row.clear();
        row.extend_csv(header, layout, &mut self.row);
        self.line.clear();
        for (i, &v) in self.row.iter().enumerate() {
            if i > 0 {
                self.line.push(b',');
            }
            push_decimal(&mut self.line, &mut self.digits, v);
        }
        self.line.push(b'\n');
        self.w.write_all(&self.line)?;
        self.rows += 1;
        Ok(())
    }
}
