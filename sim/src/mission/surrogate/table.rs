//! Reading flight-log CSV files: a header row of column names, one row per sample, `#` comment
//! lines allowed (a synthetic log says so in its first comment line and in a `synthetic`
//! column). Only the columns a fit asks for are parsed; every value must be a finite number, and
//! errors name the column, the data row (1-based) and the file line.

use super::SurrogateError;
use std::path::Path;

/// Marker written in the first comment line of synthetic logs (and looked for when reading).
pub const SYNTHETIC_MARKER: &str = "SYNTHETIC";

/// Selected numeric columns of a log file.
#[derive(Debug, Clone, PartialEq)]
pub struct LogTable {
    /// File name (without directories), as recorded in a model.
    pub file_name: String,
    /// Column names in the requested order.
    pub columns: Vec<String>,
    /// `data[c][r]`: column-major values.
    pub data: Vec<Vec<f64>>,
    /// The file declared itself synthetic (comment marker or a `synthetic` column of 1s).
    pub synthetic: bool,
}

impl LogTable {
    pub fn rows(&self) -> usize {
        self.data.first().map(|c| c.len()).unwrap_or(0)
    }
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.columns
            .iter()
            .position(|c| c == name)
            .map(|i| self.data[i].as_slice())
    }
}

/// Read the named columns of a CSV log.
pub fn read_columns(path: &Path, wanted: &[String]) -> Result<LogTable, SurrogateError> {
    let file = path.display().to_string();
    let text = crate::input_file::read_text_bounded(path, crate::input_file::MAX_CSV_BYTES)
        .map_err(|source| SurrogateError::Io {
            file: file.clone(),
            source,
        })?;
    read_columns_str(&text, &file, wanted)
}

/// As [`read_columns`], from text; `file` names the source in errors.
pub fn read_columns_str(
    text: &str,
    file: &str,
    wanted: &[String],
) -> Result<LogTable, SurrogateError> {
    let marked = text
        .lines()
        .take_while(|l| l.trim_start().starts_with('#') || l.trim().is_empty())
        .any(|l| l.contains(SYNTHETIC_MARKER));
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let header = rdr
        .headers()
        .map_err(|e| SurrogateError::Csv {
            file: file.to_owned(),
            message: e.to_string(),
        })?
        .clone();
    let names: Vec<String> = header.iter().map(|s| s.to_owned()).collect();
    let mut idx = Vec::with_capacity(wanted.len());
    for w in wanted {
        let i = names
            .iter()
            .position(|n| n == w)
            .ok_or_else(|| SurrogateError::MissingColumn {
                file: file.to_owned(),
                column: w.clone(),
                available: names.join(", "),
            })?;
        idx.push(i);
    }
    let synth_col = names.iter().position(|n| n == "synthetic");
    let mut all_synthetic_rows = synth_col.is_some();
    let mut data = vec![Vec::new(); wanted.len()];
    let mut row = 0usize;
    for rec in rdr.records() {
        let rec = rec.map_err(|e| SurrogateError::Csv {
            file: file.to_owned(),
            message: e.to_string(),
        })?;
        row += 1;
        let line = rec.position().map(|p| p.line()).unwrap_or(0);
        for (k, &i) in idx.iter().enumerate() {
            let raw = rec.get(i).unwrap_or("");
            let v = raw.parse::<f64>().ok().filter(|v| v.is_finite());
            match v {
                Some(v) => data[k].push(v),
                None => {
                    return Err(SurrogateError::NotANumber {
                        file: file.to_owned(),
                        column: wanted[k].clone(),
                        row,
                        line,
                        value: raw.to_owned(),
                    });
                }
            }
        }
        if let Some(s) = synth_col {
            all_synthetic_rows &= rec.get(s).map(|v| v.trim() == "1").unwrap_or(false);
        }
    }
    if row == 0 {
        all_synthetic_rows = false;
    }
    Ok(LogTable {
        file_name: Path::new(file)
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| file.to_owned()),
        columns: wanted.to_vec(),
        data,
        synthetic: marked || all_synthetic_rows,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cols(v: &[&str]) -> Vec<String> {
        v.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn reads_selected_columns_and_the_synthetic_marker() {
        let text = "# SYNTHETIC flight log\na,b,note\n1,2,x\n3,4.5,y\n";
        let t = read_columns_str(text, "dir/log.csv", &cols(&["b", "a"])).unwrap();
        assert_eq!(t.file_name, "log.csv");
        assert_eq!(t.data, vec![vec![2.0, 4.5], vec![1.0, 3.0]]);
        assert!(t.synthetic);
        let t = read_columns_str("a\n1\n", "f.csv", &cols(&["a"])).unwrap();
        assert!(!t.synthetic);
    }

    #[test]
    fn missing_and_non_numeric_columns_are_named() {
        let text = "# comment\na,b\n1,2\n3,oops\n";
        let e = read_columns_str(text, "f.csv", &cols(&["a", "c"])).unwrap_err();
        let m = e.to_string();
        assert!(
            m.contains("`c`") && m.contains("a, b") && m.contains("f.csv"),
            "{m}"
        );
        let e = read_columns_str(text, "f.csv", &cols(&["a", "b"])).unwrap_err();
        let m = e.to_string();
        assert!(
            m.contains("column `b`") && m.contains("row 2") && m.contains("line 4"),
            "{m}"
        );
        assert!(m.contains("`oops`"), "{m}");
        let e = read_columns_str("a,b\n1,\n", "f.csv", &cols(&["b"])).unwrap_err();
        assert!(e.to_string().contains("row 1"), "{e}");
        let e = read_columns_str("a\nNaN\n", "f.csv", &cols(&["a"])).unwrap_err();
        assert!(e.to_string().contains("not a finite number"), "{e}");
    }
}
