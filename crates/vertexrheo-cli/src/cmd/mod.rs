//! One module per subcommand.

pub mod bench;
pub mod convert;
pub mod creep;
pub mod ensemble;
pub mod fit;
pub mod flow;
pub mod laos;
pub mod measure;
pub mod plan;
pub mod quasistatic;
pub mod relax;
pub mod render;
pub mod run;
pub mod slopes;
pub mod spectrum;
pub mod step;
pub mod sweep;
pub mod theory;
pub mod tissue;

/// `Ok` when `value` is finite, else the error
/// `"{command}: {quantity} is {value}"` (e.g. `sweep: storage modulus at
/// omega = 1e-1 is NaN`): a non-finite number is never written.
pub fn check_finite(
    command: &str,
    value: f64,
    quantity: impl FnOnce() -> String,
) -> anyhow::Result<()> {
    if value.is_finite() {
        Ok(())
    } else {
        anyhow::bail!("{command}: {} is {value}", quantity())
    }
}

/// [`check_finite`] for every element of `values`, `quantity(i)` naming element `i`.
pub fn check_all_finite(
    command: &str,
    values: &[f64],
    quantity: impl Fn(usize) -> String,
) -> anyhow::Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(i) => check_finite(command, values[i], || quantity(i)),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn check_finite_names_the_quantity() {
        let e = check_finite("sweep", f64::NAN, || {
            "storage modulus at omega = 1e-1".into()
        });
        assert_eq!(
            e.unwrap_err().to_string(),
            "sweep: storage modulus at omega = 1e-1 is NaN"
        );
        let e = check_all_finite("spectrum", &[1.0, f64::INFINITY], |i| {
            format!("eigenvalue {i}")
        });
        assert_eq!(e.unwrap_err().to_string(), "spectrum: eigenvalue 1 is inf");
        assert!(check_all_finite("x", &[0.0, -1.0], |_| String::new()).is_ok());
    }
}
