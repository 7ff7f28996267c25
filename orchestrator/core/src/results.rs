//! Results on disk: the CSV streamed during the run and the JSON summary written at the end.
//!
//! The CSV has a header `time,<instance.variable>,...` and one row per recorded sample.
//! Reals are written in the shortest form that reads back to the same f64 (`ryu`), Integers
//! and Booleans as integers (Booleans 0/1), Strings as text (quoted where CSV needs it), time rounded to the nanosecond (so 0.015 reads
//! "0.015", not "0.015000000000000001"). FMPy's `read_csv` and pandas read it as is.
//!
//! Rows are kept in a buffer and written out whole every `flush_rows` rows (by default half
//! a second of simulated time), with the file's OS buffer in between: a run that is killed
//! leaves every row written up to the last flush. A SIGKILL that lands during that write can
//! cut it short (Linux stops a write to a file between pages on a fatal signal), so the file
//! then ends in part of the batch and an unterminated line; a reader drops a last line without
//! its newline, as a resumed sweep does with its table.

use crate::error::{Error, Result};
use crate::observe::{Column, Observer};
use fmi2_import::VarType;
use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Streams samples to a CSV file.
pub struct CsvWriter {
    path: PathBuf,
    file: File,
    buf: Vec<u8>,
    types: Vec<VarType>,
    /// The String columns' values of the next row.
    texts: Vec<String>,
    rows: u64,
    rows_in_buf: u64,
    flush_rows: u64,
}

impl CsvWriter {
    /// Create (truncate) `path`; rows are written out every `flush_rows` rows (>= 1).
    pub fn create(path: &Path, flush_rows: u64) -> Result<Self> {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, "create the results directory", e))?;
        }
        let file = File::create(path).map_err(|e| Error::io(path, "create the results file", e))?;
        Ok(CsvWriter {
            path: path.to_path_buf(),
            file,
            buf: Vec::with_capacity(64 * 1024),
            types: Vec::new(),
            texts: Vec::new(),
            rows: 0,
            rows_in_buf: 0,
            flush_rows: flush_rows.max(1),
        })
    }

    /// Rows written so far (including buffered ones).
    pub fn rows(&self) -> u64 {
        self.rows
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    fn write_out(&mut self) -> Result<()> {
        if !self.buf.is_empty() {
            self.file.write_all(&self.buf).map_err(|e| Error::io(&self.path, "write the results file", e))?;
            self.buf.clear();
        }
        self.rows_in_buf = 0;
        Ok(())
    }
}

/// Time rounded to the nanosecond for printing.
fn print_time(t: f64) -> f64 {
    let r = (t * 1e9).round() / 1e9;
    if r.is_finite() {
        r
    } else {
        t
    }
}

fn push_f64(buf: &mut Vec<u8>, x: f64) {
    if x.is_finite() && x == x.trunc() && x.abs() < 1e15 {
        // Integral values: "3" rather than "3.0" (both read back the same).
        let _ = write!(buf, "{}", x as i64);
    } else {
        let mut b = ryu::Buffer::new();
        buf.extend_from_slice(b.format(x).as_bytes());
    }
}

/// A String value as a CSV field: quoted (quotes doubled) when it holds a comma, quote,
/// line break or surrounding space.
fn push_text(buf: &mut Vec<u8>, s: &str) {
    if s.contains([',', '"', '\n', '\r']) || s.trim() != s {
        buf.push(b'"');
        buf.extend_from_slice(s.replace('"', "\"\"").as_bytes());
        buf.push(b'"');
    } else {
        buf.extend_from_slice(s.as_bytes());
    }
}

impl Observer for CsvWriter {
    fn start(&mut self, columns: &[Column]) -> Result<()> {
        self.types = columns.iter().map(|c| c.ty).collect();
        self.texts = vec![String::new(); columns.iter().filter(|c| c.ty == VarType::String).count()];
        self.buf.extend_from_slice(b"time");
        for c in columns {
            self.buf.push(b',');
            // Names are instance.variable with [A-Za-z0-9_-.]: no quoting needed.
            self.buf.extend_from_slice(c.name.as_bytes());
        }
        self.buf.push(b'\n');
        self.write_out()
    }

    fn texts(&mut self, texts: &[String]) -> Result<()> {
        self.texts.clone_from_slice(texts);
        Ok(())
    }

    fn sample(&mut self, t: f64, values: &[f64]) -> Result<()> {
        push_f64(&mut self.buf, print_time(t));
        let mut texts = self.texts.iter();
        for (&x, ty) in values.iter().zip(&self.types) {
            self.buf.push(b',');
            match ty {
                VarType::Real => push_f64(&mut self.buf, x),
                VarType::String => push_text(&mut self.buf, texts.next().map(String::as_str).unwrap_or("")),
                _ => {
                    let _ = write!(self.buf, "{}", x as i64);
                }
            }
        }
        self.buf.push(b'\n');
        self.rows += 1;
        self.rows_in_buf += 1;
        if self.rows_in_buf >= self.flush_rows {
            self.write_out()?;
        }
        Ok(())
    }

    fn finish(&mut self) -> Result<()> {
        self.write_out()?;
        self.file.flush().map_err(|e| Error::io(&self.path, "write the results file", e))
    }
}

/// Which instance ended a run early (FMI 2.0 `fmi2Discard` with `fmi2Terminated`).
#[derive(Debug, Clone, serde::Serialize)]
pub struct TerminatedBy {
    pub instance: String,
    pub time: f64,
}

/// The JSON summary of a run.
#[derive(Debug, serde::Serialize)]
pub struct Summary {
    pub scenario: String,
    pub scenario_file: String,
    pub description: String,
    /// "fmu" or "monolithic".
    pub path: &'static str,
    pub algorithm: crate::scenario::Algorithm,
    pub start_time: f64,
    pub stop_time: f64,
    pub step: f64,
    /// "running" (written when the run starts), then "completed", "failed" or "interrupted".
    pub status: &'static str,
    pub error: Option<String>,
    pub steps: u64,
    pub time_reached: f64,
    pub wall_time_s: f64,
    /// Simulated seconds per wall-clock second.
    pub real_time_factor: f64,
    pub results_csv: String,
    pub rows: u64,
    pub fmus: Vec<String>,
    pub final_values: serde_json::Map<String, serde_json::Value>,
    pub warning_count: u64,
    pub warnings: Vec<String>,
    /// The instance that ended the run by asking to terminate (status "terminated by the
    /// FMU"), and when.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub terminated_by: Option<TerminatedBy>,
    /// Metrics ([`crate::metrics`]), computed from `metrics_from_time` on.
    pub metrics_from_time: f64,
    pub metrics: serde_json::Map<String, serde_json::Value>,
}

impl Summary {
    /// The summary of a run that is starting: status "running", nothing done yet.
    pub fn running(scenario: &crate::scenario::Scenario, monolithic: bool, fmus: Vec<String>, csv: &Path) -> Summary {
        Summary {
            scenario: scenario.name.clone(),
            scenario_file: scenario.path.display().to_string(),
            description: scenario.description.clone(),
            path: if monolithic { "monolithic" } else { "fmu" },
            algorithm: scenario.algorithm,
            start_time: scenario.start_time,
            stop_time: scenario.stop_time,
            step: scenario.step,
            status: "running",
            error: None,
            steps: 0,
            time_reached: scenario.start_time,
            wall_time_s: 0.0,
            real_time_factor: 0.0,
            results_csv: csv.display().to_string(),
            rows: 0,
            fmus,
            final_values: serde_json::Map::new(),
            warning_count: 0,
            warnings: Vec::new(),
            terminated_by: None,
            metrics_from_time: scenario.metrics.from_time,
            metrics: serde_json::Map::new(),
        }
    }

    pub fn write(&self, path: &Path) -> Result<()> {
        let text = serde_json::to_string_pretty(self).expect("a summary always serialises");
        std::fs::write(path, text + "\n").map_err(|e| Error::io(path, "write the summary", e))
    }
}

/// A JSON number (NaN and infinities, which JSON cannot hold, become null).
pub fn json_number(x: f64) -> serde_json::Value {
    serde_json::Number::from_f64(x).map(serde_json::Value::Number).unwrap_or(serde_json::Value::Null)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_rows_and_flush() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("r.csv");
        let mut w = CsvWriter::create(&p, 2).unwrap();
        let cols = vec![
            Column { name: "a.x".into(), ty: VarType::Real, unit: "m".into() },
            Column { name: "a.n".into(), ty: VarType::Integer, unit: "".into() },
            Column { name: "a.b".into(), ty: VarType::Boolean, unit: "".into() },
        ];
        w.start(&cols).unwrap();
        w.sample(0.0, &[0.1, 3.0, 1.0]).unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "time,a.x,a.n,a.b\n");
        w.sample(0.005 * 3.0, &[1e-7, -2.0, 0.0]).unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "time,a.x,a.n,a.b\n0,0.1,3,1\n0.015,1e-7,-2,0\n");
        w.sample(1.0, &[f64::NAN, 0.0, 0.0]).unwrap();
        w.finish().unwrap();
        assert!(std::fs::read_to_string(&p).unwrap().ends_with("1,NaN,0,0\n"));
        assert_eq!(w.rows(), 3);
    }
}
