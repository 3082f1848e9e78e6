//! Reader for moduli CSV files.
//!
//! Format: optional `#` comment lines and blank lines anywhere; the first
//! other line is a comma-separated header that contains the columns `omega`,
//! `storage` and `loss` (written by the rheology code as a header starting
//! `omega,storage,loss`; further diagnostic columns are ignored, and the three
//! columns are found by name). Every following line is a data row: `omega`
//! (angular frequency, `(K A0)/gamma`) must be finite, positive and strictly
//! increasing; `storage` `G'` and `loss` `G''` (`K A0`) must be finite. Values
//! `<= 0` are accepted here and skipped by the fit (see [`super::lm`]).

use std::path::Path;

/// Storage and loss moduli sampled at increasing angular frequencies.
#[derive(Debug, Clone, PartialEq)]
pub struct ModuliData {
    /// Angular frequency `omega`, in `(K A0)/gamma`, strictly increasing.
    pub omega: Vec<f64>,
    /// Storage modulus `G'`, in `K A0`.
    pub storage: Vec<f64>,
    /// Loss modulus `G''` (`>= 0` for dissipation), in `K A0`.
    pub loss: Vec<f64>,
}

impl ModuliData {
    /// Number of frequencies.
    pub fn len(&self) -> usize {
        self.omega.len()
    }

    /// Whether there are no rows.
    pub fn is_empty(&self) -> bool {
        self.omega.is_empty()
    }
}

/// What is wrong with a moduli CSV file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CsvProblem {
    #[error("empty file: expected a header starting `omega,storage,loss`")]
    Empty,
    #[error("header has no column `{0}` (expected a header starting `omega,storage,loss`)")]
    MissingColumn(String),
    #[error("no data rows after the header")]
    NoRows,
    #[error("expected at least {expected} fields, found {found}")]
    TooFewFields { expected: usize, found: usize },
    #[error("column `{column}`: `{text}` is not a number")]
    NotANumber { column: String, text: String },
    #[error("column `{column}`: value `{text}` is not finite")]
    NotFinite { column: String, text: String },
    #[error("non-positive frequency omega = {0}")]
    NonPositiveFrequency(f64),
    #[error("omega = {0} is not greater than omega = {1} on the previous row")]
    NotIncreasing(f64, f64),
}

/// An error reading a moduli CSV file, naming the file and the line (1-based).
#[derive(Debug, thiserror::Error)]
pub enum CsvError {
    #[error("{file}: cannot read: {source}")]
    Io {
        file: String,
        #[source]
        source: std::io::Error,
    },
    #[error("{file}: line {line}: {problem}")]
    Bad {
        file: String,
        line: usize,
        problem: CsvProblem,
    },
}

/// Read a moduli CSV file.
pub fn read_moduli_csv(path: impl AsRef<Path>) -> Result<ModuliData, CsvError> {
    let path = path.as_ref();
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| CsvError::Io {
        file: file.clone(),
        source,
    })?;
    parse_moduli_csv(&text, &file)
}

/// One data row of a moduli CSV file: the three columns by name, as text
/// (checked and parsed by [`parse_moduli_csv`], so an error names the
/// column); other columns are ignored.
#[derive(serde::Deserialize)]
struct Row<'a> {
    omega: &'a str,
    storage: &'a str,
    loss: &'a str,
}

/// Parse the text of a moduli CSV file; `file` is used in error messages.
pub fn parse_moduli_csv(text: &str, file: &str) -> Result<ModuliData, CsvError> {
    let bad = |line: u64, problem| CsvError::Bad {
        file: file.to_string(),
        line: line as usize,
        problem,
    };
    let mut reader = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .flexible(true)
        .from_reader(text.as_bytes());
    let not_text = |line: u64| {
        bad(
            line,
            CsvProblem::NotANumber {
                column: "?".into(),
                text: "(not UTF-8 text)".into(),
            },
        )
    };
    let header = reader.headers().map_err(|_| not_text(1))?.clone();
    // the header's line: the first that is neither blank nor a comment
    let hline = text
        .lines()
        .position(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .map_or(1, |i| i as u64 + 1);
    if header.is_empty() || header.iter().all(str::is_empty) {
        return Err(bad(1, CsvProblem::Empty));
    }
    let mut cols = [0usize; 3];
    for (slot, want) in cols.iter_mut().zip(["omega", "storage", "loss"]) {
        *slot = header
            .iter()
            .position(|n| n == want)
            .ok_or_else(|| bad(hline, CsvProblem::MissingColumn(want.to_string())))?;
    }
    let need = cols.iter().max().copied().unwrap_or(0) + 1;
    let mut data = ModuliData {
        omega: Vec::new(),
        storage: Vec::new(),
        loss: Vec::new(),
    };
    let mut last_line = hline;
    let mut record = csv::StringRecord::new();
    loop {
        let ln = reader.position().line();
        match reader.read_record(&mut record) {
            Ok(true) => {}
            Ok(false) => break,
            Err(_) => return Err(not_text(ln)),
        }
        let ln = record.position().map_or(ln, |p| p.line());
        // blank lines and comments (`#` after leading blanks too)
        if record.iter().all(str::is_empty) || record.get(0).is_some_and(|f| f.starts_with('#')) {
            continue;
        }
        last_line = ln;
        if record.len() < need {
            return Err(bad(
                ln,
                CsvProblem::TooFewFields {
                    expected: need,
                    found: record.len(),
                },
            ));
        }
        let row: Row = record
            .deserialize(Some(&header))
            .map_err(|_| not_text(ln))?;
        let mut v = [0.0; 3];
        for ((out, text), name) in v
            .iter_mut()
            .zip([row.omega, row.storage, row.loss])
            .zip(["omega", "storage", "loss"])
        {
            let x: f64 = text.parse().map_err(|_| {
                bad(
                    ln,
                    CsvProblem::NotANumber {
                        column: name.to_string(),
                        text: text.to_string(),
                    },
                )
            })?;
            if !x.is_finite() {
                return Err(bad(
                    ln,
                    CsvProblem::NotFinite {
                        column: name.to_string(),
                        text: text.to_string(),
                    },
                ));
            }
            *out = x;
        }
        if v[0] <= 0.0 {
            return Err(bad(ln, CsvProblem::NonPositiveFrequency(v[0])));
        }
        if let Some(&prev) = data.omega.last() {
            if v[0] <= prev {
                return Err(bad(ln, CsvProblem::NotIncreasing(v[0], prev)));
            }
        }
        data.omega.push(v[0]);
        data.storage.push(v[1]);
        data.loss.push(v[2]);
    }
    if data.is_empty() {
        return Err(bad(last_line, CsvProblem::NoRows));
    }
    Ok(data)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn msg(text: &str) -> String {
        parse_moduli_csv(text, "m.csv").unwrap_err().to_string()
    }

    #[test]
    fn reads_extra_columns_and_comments() {
        let d = parse_moduli_csv(
            "# run 1\nomega,storage,loss,residual\n0.1,1,2,3\n\n# x\n1,4,5,6\n",
            "m.csv",
        )
        .unwrap();
        assert_eq!(d.omega, [0.1, 1.0]);
        assert_eq!(d.storage, [1.0, 4.0]);
        assert_eq!(d.loss, [2.0, 5.0]);
    }

    /// Regression (the csv-crate reader): blank-looking lines and comments
    /// after leading blanks are skipped as by the hand-written reader.
    #[test]
    fn whitespace_lines_and_indented_comments_are_skipped() {
        let d = parse_moduli_csv("omega,storage,loss\n  \n  # note\n1,2,3\n", "m.csv").unwrap();
        assert_eq!(d.omega, [1.0]);
    }

    #[test]
    fn errors_name_the_line() {
        assert_eq!(
            msg(""),
            "m.csv: line 1: empty file: expected a header starting `omega,storage,loss`"
        );
        assert!(msg("# c\nomega,storage\n1,2\n")
            .starts_with("m.csv: line 2: header has no column `loss`"));
        assert_eq!(
            msg("omega,storage,loss\n1,2,3\n1,2,3\n"),
            "m.csv: line 3: omega = 1 is not greater than omega = 1 on the previous row"
        );
        assert_eq!(
            msg("omega,storage,loss\n1,2,inf\n"),
            "m.csv: line 2: column `loss`: value `inf` is not finite"
        );
        assert_eq!(
            msg("omega,storage,loss\n1,2\n"),
            "m.csv: line 2: expected at least 3 fields, found 2"
        );
        assert_eq!(
            msg("omega,storage,loss\n# only comments\n"),
            "m.csv: line 1: no data rows after the header"
        );
    }
}
