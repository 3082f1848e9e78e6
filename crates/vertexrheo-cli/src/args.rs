//! Value parsers for command-line options: a value that breaks the option's
//! rule is refused by clap with one line that names the option, the value
//! and the rule (`invalid value '-1' for '--omega-min <OMEGA_MIN>': must be
//! finite and > 0`), before anything runs.

/// A finite number `> 0`.
pub fn positive(s: &str) -> Result<f64, String> {
    let x = number(s)?;
    if x > 0.0 {
        Ok(x)
    } else {
        Err("must be finite and > 0".into())
    }
}

/// A finite number `>= 0`.
pub fn non_negative(s: &str) -> Result<f64, String> {
    let x = number(s)?;
    if x >= 0.0 {
        Ok(x)
    } else {
        Err("must be finite and >= 0".into())
    }
}

/// A junction line tension `Lambda`: finite, `|Lambda| <= 1e6`
/// ([`vertexrheo::model::param_ranges::MAX_LINE_TENSION`]).
pub fn line_tension(s: &str) -> Result<f64, String> {
    let x = number(s)?;
    if x.abs() <= vertexrheo::model::param_ranges::MAX_LINE_TENSION {
        Ok(x)
    } else {
        Err("must be finite and in [-1e6, 1e6]".into())
    }
}

/// A whole number `>= 1`.
pub fn count(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(0) => Err("must be >= 1".into()),
        Ok(n) => Ok(n),
        Err(_) => Err("must be a whole number >= 1".into()),
    }
}

/// Any finite number.
pub fn number(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        Ok(_) => Err("must be a finite number".into()),
        Err(_) => Err("not a number".into()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rules() {
        assert_eq!(positive("2.5"), Ok(2.5));
        assert!(positive("0").is_err());
        assert!(positive("-1").is_err());
        assert!(positive("nan").is_err());
        assert!(positive("inf").is_err());
        assert_eq!(non_negative("0"), Ok(0.0));
        assert!(non_negative("-1e-9").is_err());
        assert_eq!(count("3"), Ok(3));
        assert!(count("0").is_err());
        assert!(count("-2").is_err());
        assert!(number("x").is_err());
    }
}
