//! What a study fits to a point's moduli: a model, a frequency-independent
//! `spring`, or `none`. Parsed once when the study file is read, so a
//! misspelt model name is an error with line and column, never a silently
//! skipped fit.

use super::models::{ModelSpec, ParseModelError};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::fmt;
use std::str::FromStr;

/// A fit request of a study.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FitChoice {
    /// No fit.
    None,
    /// A frequency-independent modulus: the mean storage modulus `E`.
    Spring,
    /// Any `fit --model` model or automatic choice.
    Model(ModelSpec),
}

/// Error parsing a fit request.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown model `{0}`: expected none, spring, sls, burgers, jeffreys, burgers-jeffreys, maxwell:N, maxwell:auto, maxwell-fluid:N, maxwell-fluid:auto, fractional or auto (N >= 1)")]
pub struct ParseFitChoiceError(pub String);

impl FromStr for FitChoice {
    type Err = ParseFitChoiceError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "none" => Ok(FitChoice::None),
            "spring" => Ok(FitChoice::Spring),
            _ => s
                .parse::<ModelSpec>()
                .map(FitChoice::Model)
                .map_err(|ParseModelError(m)| ParseFitChoiceError(m)),
        }
    }
}

impl fmt::Display for FitChoice {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FitChoice::None => write!(f, "none"),
            FitChoice::Spring => write!(f, "spring"),
            FitChoice::Model(m) => write!(f, "{m}"),
        }
    }
}

impl Serialize for FitChoice {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for FitChoice {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        s.parse().map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_name_round_trips_through_its_canonical_text() {
        for name in [
            "none",
            "spring",
            "sls",
            "burgers",
            "jeffreys",
            "burgers-jeffreys",
            "fractional",
            "auto",
            "maxwell:3",
            "maxwell-fluid:2",
            "maxwell:auto",
            "maxwell-fluid:auto",
        ] {
            let c: FitChoice = name.parse().unwrap();
            assert_eq!(c.to_string(), name);
        }
        assert_eq!("SLS".parse::<FitChoice>().unwrap().to_string(), "sls");
    }

    #[test]
    fn a_misspelt_model_is_an_error() {
        let e = "burger".parse::<FitChoice>().unwrap_err();
        assert!(e.to_string().starts_with("unknown model `burger`"), "{e}");
        assert!("maxwell:0".parse::<FitChoice>().is_err());
    }
}
