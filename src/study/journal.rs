//! The journal of a sweep: its samples recorded one line each as they finish, so that a sweep stopped by
//! a signal or a crash can be finished without recomputing them ([`Design::sweep_resuming`]).
//!
//! The text is three header lines, then one line per finished sample in completion order:
//!
//! ```text
//! # flexrobot sweep journal: finished samples in completion order, partial until all 8 are in
//! # study 5f0c3a9e12d4b761: zeta_L; metrics peak_error; LatinHypercube { samples: 8, seed: 0 }
//! index,zeta_L (rad),peak_error (m),error
//! 3,-1.1e-1,4.2e-3,
//! ```
//!
//! The study's key hashes everything that decides the results (the robot file, the parameters and their
//! intervals, the maneuver, the metrics, the end point and the sampling), so a journal is only taken back
//! by the study that wrote it. Numbers are written in Rust's shortest round-trip form (`{:e}`) and an
//! error as a JSON string, so a sample read back is the sample written, bit for bit. An incomplete last
//! line (a crash in the middle of a write) is dropped.

use crate::study::design::{Design, Sample};
use crate::study::error::StudyError;
use crate::study::sampling::Sampling;

/// The 64-bit FNV-1a hash of `bytes` (the study's key: identification, not security).
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

impl Design {
    /// The journal's three header lines for this study sampled by `sampling` (module docs), each ending
    /// in a newline.
    ///
    /// # Errors
    /// [`StudyError::InvalidOption`] from the sampling.
    pub fn journal_header(&self, sampling: &Sampling) -> Result<String, StudyError> {
        let total = self.sample_values(sampling)?.len();
        let key = fnv1a(format!("{}\n{}", self.source, self.identity(sampling)).as_bytes());
        let mut columns = vec!["index".to_string()];
        columns.extend(
            self.params
                .iter()
                .map(|p| format!("{} ({})", p.label, p.unit)),
        );
        columns.extend(self.metrics.iter().map(|m| format!("{m} ({})", m.unit())));
        columns.push("error".into());
        let metrics: Vec<String> = self.metrics.iter().map(ToString::to_string).collect();
        Ok(format!(
            "# flexrobot sweep journal: finished samples in completion order, partial until all {total} are \
             in\n# study {key:016x}: {}; metrics {}; {sampling:?}\n{}\n",
            self.parameter_labels().join(", "),
            metrics.join(", "),
            columns.join(",")
        ))
    }

    /// Everything besides the robot file that decides the study's results, as text.
    fn identity(&self, sampling: &Sampling) -> String {
        format!(
            "{:?}\n{:?}\n{:?}\n{:?}\n{sampling:?}",
            self.params, self.maneuver, self.metrics, self.end_point
        )
    }

    /// The journal line of the sample at `index` of the sampling, ending in a newline.
    pub fn journal_line(&self, index: usize, sample: &Sample) -> String {
        let mut fields = vec![index.to_string()];
        fields.extend(sample.values.iter().map(|v| format!("{v:e}")));
        match &sample.outcome {
            Ok(m) => {
                fields.extend(m.iter().map(|v| format!("{v:e}")));
                fields.push(String::new());
            }
            Err(e) => {
                fields.extend(self.metrics.iter().map(|_| String::new()));
                // A JSON string: quotes, commas and newlines of the message survive the round trip.
                fields.push(serde_json::Value::String(e.clone()).to_string());
            }
        }
        let mut line = fields.join(",");
        line.push('\n');
        line
    }

    /// The finished samples of a journal written by this study (with `sampling`), with their indices;
    /// check them against the sampling with [`Design::sweep_resuming`].
    ///
    /// # Errors
    /// [`StudyError::Journal`] naming the line: a header that is not this study's, or a line that does not
    /// parse; [`StudyError::InvalidOption`] from the sampling.
    pub fn read_journal(
        &self,
        sampling: &Sampling,
        text: &str,
    ) -> Result<Vec<(usize, Sample)>, StudyError> {
        let header = self.journal_header(sampling)?;
        let error = |line: usize, reason: String| StudyError::Journal { line, reason };
        let mut lines = text.split_inclusive('\n');
        for (k, expected) in header.split_inclusive('\n').enumerate() {
            if lines.next() != Some(expected) {
                return Err(error(
                    k + 1,
                    format!(
                        "not the journal of this study (expected `{}`)",
                        expected.trim_end()
                    ),
                ));
            }
        }
        let (np, nm) = (self.params.len(), self.metrics.len());
        let mut samples = Vec::new();
        for (k, line) in lines.enumerate() {
            let number = k + 4;
            let Some(line) = line.strip_suffix('\n') else {
                break; // an incomplete last line
            };
            let bad = |what: &str| error(number, format!("{what} in `{line}`"));
            let mut fields = line.splitn(2 + np + nm, ',');
            let mut next = || fields.next().ok_or_else(|| bad("too few fields"));
            let index: usize = next()?.parse().map_err(|_| bad("a bad index"))?;
            let number_of = |f: &str| f.parse::<f64>().map_err(|_| bad("a bad number"));
            let values = (0..np)
                .map(|_| number_of(next()?))
                .collect::<Result<Vec<_>, _>>()?;
            let metrics: Vec<&str> = (0..nm).map(|_| next()).collect::<Result<_, _>>()?;
            let message = next()?;
            let outcome = if message.is_empty() {
                Ok(metrics
                    .iter()
                    .map(|f| number_of(f))
                    .collect::<Result<Vec<_>, _>>()?)
            } else {
                Err(serde_json::from_str::<String>(message)
                    .map_err(|_| bad("a bad error message"))?)
            };
            samples.push((index, Sample { values, outcome }));
        }
        Ok(samples)
    }
}
