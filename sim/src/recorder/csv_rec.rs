//! CSV output: first column `t_s`, then one column per scalar series named by its entity path,
//! in the order the series first appear (deterministic for a given scene).

use super::{Recorder, RecorderError};
use std::collections::HashMap;

#[derive(Debug, Default)]
pub struct CsvRecorder {
    columns: Vec<String>,
    index: HashMap<String, usize>,
    rows: Vec<(f64, Vec<f64>)>,
}

impl CsvRecorder {
    pub fn new() -> Self {
        Self::default()
    }
    /// Write to `path` atomically (temporary file in the same folder, then rename).
    pub fn write_to(&self, path: &std::path::Path) -> Result<(), RecorderError> {
        let mut text = String::with_capacity(self.rows.len() * (self.columns.len() + 1) * 12);
        text.push_str("t_s");
        for c in &self.columns {
            text.push(',');
            text.push_str(c);
        }
        text.push('\n');
        for (t, vals) in &self.rows {
            text.push_str(&format!("{t}"));
            for i in 0..self.columns.len() {
                text.push(',');
                if let Some(v) = vals.get(i).filter(|v| !v.is_nan()) {
                    text.push_str(&format!("{v}"));
                }
            }
            text.push('\n');
        }
        crate::assets::write_atomic(path, text.as_bytes()).map_err(|source| RecorderError::Io {
            path: path.display().to_string(),
            source,
        })
    }
    pub fn columns(&self) -> &[String] {
        &self.columns
    }
}

impl Recorder for CsvRecorder {
    fn wants_geometry(&self) -> bool {
        false
    }
    fn set_time(&mut self, t_s: f64) {
        self.rows.push((t_s, vec![f64::NAN; self.columns.len()]));
    }
    fn scalar(&mut self, path: &str, value: f64) {
        let i = match self.index.get(path) {
            Some(i) => *i,
            None => {
                self.columns.push(path.to_owned());
                self.index.insert(path.to_owned(), self.columns.len() - 1);
                self.columns.len() - 1
            }
        };
        if let Some((_, row)) = self.rows.last_mut() {
            if row.len() <= i {
                row.resize(i + 1, f64::NAN);
            }
            row[i] = value;
        }
    }
}
