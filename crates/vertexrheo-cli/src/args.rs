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

/// A range of positive numbers `R1..R2` (`0 < R1 <= R2`, finite), e.g.
/// the shear rates of `flow --rates 1e-3..0.1`.
pub fn positive_range(s: &str) -> Result<(f64, f64), String> {
    let Some((a, b)) = s.split_once("..") else {
        return Err("must be a range R1..R2".into());
    };
    let (a, b) = (positive(a)?, positive(b)?);
    if a <= b {
        Ok((a, b))
    } else {
        Err("must be a range R1..R2 with R1 <= R2".into())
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

/// The dissipation options of `tissue`, `sweep` and `spectrum`: each
/// unset option keeps the tissue's value (the tissue file's, else the
/// default of [`vertexrheo::model::Dissipation`]: friction 1, no internal
/// term, total rates). Units: `gamma0` (the friction unit; time in
/// `gamma0/(K A0)`), the area viscosity in `gamma0/A0`.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct DissipationArgs {
    /// Substrate friction gamma (> 0).
    #[arg(long, value_parser = positive)]
    pub friction: Option<f64>,
    /// Junction viscosity gJ: 1/2 gJ sum_j (dl_j/dt)^2 (>= 0).
    #[arg(long, value_parser = non_negative)]
    pub junction_viscosity: Option<f64>,
    /// Perimeter viscosity gP: 1/2 gP sum_C (dP_C/dt)^2 (>= 0).
    #[arg(long, value_parser = non_negative)]
    pub perimeter_viscosity: Option<f64>,
    /// Area viscosity gA: 1/2 gA sum_C (dA_C/dt)^2 (>= 0).
    #[arg(long, value_parser = non_negative)]
    pub area_viscosity: Option<f64>,
    /// Friction between neighbouring cell centres zeta: 1/2 zeta sum |v_C - v_C'|^2 (>= 0).
    #[arg(long, value_parser = non_negative)]
    pub cell_friction: Option<f64>,
    /// Rates of the internal terms: total (default; the affine flow
    /// included) or nonaffine (relative to the affine flow, as the paper's
    /// code).
    #[arg(long, value_parser = vertexrheo::model::RateReading::parse)]
    pub dissipation_rates: Option<vertexrheo::model::RateReading>,
}

impl DissipationArgs {
    /// The options as overrides of a tissue's dissipation.
    pub fn overrides(&self) -> vertexrheo::model::DissipationOverrides {
        vertexrheo::model::DissipationOverrides {
            friction: self.friction,
            junction_viscosity: self.junction_viscosity,
            perimeter_viscosity: self.perimeter_viscosity,
            area_viscosity: self.area_viscosity,
            cell_friction: self.cell_friction,
            rates: self.dissipation_rates,
        }
    }

    /// Any internal viscosity given (> 0).
    pub fn internal(&self) -> bool {
        self.overrides().internal()
    }

    /// The tissue `t` with these options applied.
    pub fn applied(
        &self,
        t: &vertexrheo::tissue::Tissue,
    ) -> anyhow::Result<vertexrheo::tissue::Tissue> {
        Ok(t.clone()
            .with_dissipation(self.overrides().apply(t.dissipation))?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges() {
        assert_eq!(positive_range("1e-3..0.1"), Ok((1e-3, 0.1)));
        assert_eq!(positive_range("2..2"), Ok((2.0, 2.0)));
        assert!(positive_range("0.1..1e-3").is_err());
        assert!(positive_range("0..1").is_err());
        assert!(positive_range("1").is_err());
    }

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
