//! [`CsvWriter`]: the trajectory's CSV, written row by row as a [`RowSink`].

use super::columns::ColumnSelection;
use super::decimal::push_decimal;
use super::sink::{CsvLayout, Row, RowSink, TrajectoryHeader};
use std::io::{self, Write};

/// Writes a run's rows as CSV onto `W` as they come: the header line of
/// [`TrajectoryHeader::csv_header`], then one line per row, numbers in Rust's shortest round-trip form as
/// `Display` writes them. Each line is formatted into a reused buffer, so a run written through it holds
/// no row; give a buffered writer. [`CsvWriter::finish`] flushes it. With a [`ColumnSelection`]
/// ([`CsvWriter::select`]) it writes the kept columns alone, each value the same bytes as in the full CSV.
pub struct CsvWriter<W: Write> {
    w: W,
    /// The header and its layout, from [`RowSink::begin`].
    columns: Option<(TrajectoryHeader, CsvLayout)>,
    /// The kept columns (all when `None`).
    selection: Option<ColumnSelection>,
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
            selection: None,
            row: Vec::new(),
            line: Vec::new(),
            digits: zmij::Buffer::new(),
            rows: 0,
        }
    }

    /// Writes only the columns of `selection`, which must have been made from the run's header
    /// ([`ColumnSelection::resolve`] on [`Simulation::header`](super::Simulation::header)); a header it does
    /// not fit makes [`RowSink::begin`] fail. A selection without `tau:*` or `i:*` columns lets the run
    /// skip each row's evaluation of the dynamics ([`RowSink::needs_dynamics`]), one without `ee_d*` or
    /// `ee_r*` columns the end point's rigid pose, and one without any `ee_*` column the end point's pose
    /// ([`RowSink::needs_end_point_deviation`], [`RowSink::needs_end_point_position`]).
    pub fn select(mut self, selection: ColumnSelection) -> Self {
        self.selection = Some(selection);
        self
    }

    /// Rows written so far.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Columns of each row (0 before [`RowSink::begin`]).
    pub fn columns(&self) -> usize {
        match (&self.columns, &self.selection) {
            (None, _) => 0,
            (Some(_), Some(s)) => s.names().len(),
            (Some((h, _)), None) => h.csv_header().len(),
        }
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
        let names = header.csv_header();
        match &self.selection {
            None => writeln!(self.w, "{}", names.join(","))?,
            Some(s) if s.fits(&names) => writeln!(self.w, "{}", s.names().join(","))?,
            Some(_) => {
                return Err(io::Error::new(
                    io::ErrorKind::InvalidInput,
                    "a column selection made for another run's columns",
                ));
            }
        }
        self.columns = Some((header.clone(), header.csv_layout()));
        Ok(())
    }

    fn row(&mut self, row: &Row<'_>) -> io::Result<()> {
        let Some((header, layout)) = &self.columns else {
            return Err(io::Error::other("a CSV row before its header"));
        };
        if (self.needs_end_point_position() && row.end_point_position.is_none())
            || (self.needs_end_point_deviation() && row.end_point_deviation.is_none())
        {
            return Err(io::Error::other(
                "a CSV row without the end point's values its columns need",
            ));
        }
        self.row.clear();
        row.extend_csv(header, layout, &mut self.row);
        self.line.clear();
        match &self.selection {
            None => {
                for (i, &v) in self.row.iter().enumerate() {
                    if i > 0 {
                        self.line.push(b',');
                    }
                    push_decimal(&mut self.line, &mut self.digits, v);
                }
            }
            Some(s) => {
                for (i, &k) in s.kept().iter().enumerate() {
                    // The dynamics' columns come last: a row without them is short only there.
                    let Some(&v) = self.row.get(k) else {
                        return Err(io::Error::other(
                            "a CSV row without the dynamics its columns need",
                        ));
                    };
                    if i > 0 {
                        self.line.push(b',');
                    }
                    push_decimal(&mut self.line, &mut self.digits, v);
                }
            }
        }
        self.line.push(b'\n');
        self.w.write_all(&self.line)?;
        self.rows += 1;
        Ok(())
    }

    fn needs_dynamics(&self) -> bool {
        self.selection
            .as_ref()
            .is_none_or(ColumnSelection::needs_dynamics)
    }

    fn needs_end_point_position(&self) -> bool {
        self.selection
            .as_ref()
            .is_none_or(ColumnSelection::needs_end_point_position)
    }

    fn needs_end_point_deviation(&self) -> bool {
        self.selection
            .as_ref()
            .is_none_or(ColumnSelection::needs_end_point_deviation)
    }
}
