//! `vertexrheo fit`: fit a viscoelastic model to a moduli CSV file, or a
//! flow-curve model (`herschel-bulkley`, `power-law`, `newtonian`,
//! `flow-auto`) to the CSV of `vertexrheo flow` (columns `rate,stress`
//! and optionally `stress_sem`, read by name; other columns ignored). The
//! flow models are a separate choice, not a `ModelSpec`: those are models
//! of the complex modulus.

use crate::output::write_with as write_atomic;
use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use std::io::Write;
use std::path::PathBuf;
use vertexrheo::fit::{
    collapse, fit, fit_flow_curve, read_moduli_csv, write_collapse_csv, CollapseElement,
    CollapseOptions, FlowCurveData, FlowModel, ModelSpec,
};

/// A `--model`: of the moduli, or of a flow curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FitModel {
    /// A model of `G*(omega)`.
    Moduli(ModelSpec),
    /// A model of the steady stress against the shear rate.
    Flow(FlowModel),
}

fn parse_model(s: &str) -> Result<FitModel, String> {
    if let Ok(m) = s.parse::<FlowModel>() {
        return Ok(FitModel::Flow(m));
    }
    s.parse::<ModelSpec>().map(FitModel::Moduli).map_err(|e| {
        format!("{e}; or a flow-curve model: herschel-bulkley, power-law, newtonian, flow-auto")
    })
}

/// Reference element of the collapse.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum CollapseWhich {
    /// Slowest element (element 1): low-frequency collapse.
    Slow,
    /// Fastest element: high-frequency collapse (Burgers: eta2/E2, E2).
    Fast,
}

/// Fit sls, burgers, jeffreys, burgers-jeffreys, maxwell:N, maxwell-fluid:N,
/// maxwell:auto, fractional or auto to storage and loss moduli (CSV with
/// header starting `omega,storage,loss`); prints JSON, or writes it with `-o`.
#[derive(Debug, Args)]
pub struct FitArgs {
    /// Moduli CSV file (`omega,storage,loss[,...]`, `#` comments allowed).
    pub input: PathBuf,
    /// Model: sls | burgers | jeffreys (sls + parallel dashpot eta_inf) |
    /// burgers-jeffreys (burgers + parallel dashpot eta_inf) | maxwell:N (N
    /// elements + parallel spring E0) | maxwell-fluid:N (no spring) |
    /// maxwell:auto | fractional | auto; for a flow curve (the CSV of
    /// `vertexrheo flow`): herschel-bulkley (sigma_y + k rate^n) |
    /// power-law | newtonian | flow-auto (lowest BIC of the three).
    #[arg(long, short = 'm', default_value = "auto", value_parser = parse_model)]
    pub model: FitModel,
    /// Write the JSON result here (atomically) instead of standard output.
    #[arg(long, short = 'o')]
    pub output: Option<PathBuf>,
    /// Also write the rescaled moduli (`omega,x,storage_scaled,loss_scaled`).
    #[arg(long)]
    pub collapse: Option<PathBuf>,
    /// Element whose E and eta/E set the collapse scales.
    #[arg(long, value_enum, default_value = "slow")]
    pub collapse_element: CollapseWhich,
    /// Collapse (G' - E_spring)/E instead of G'/E (models with a parallel spring).
    #[arg(long)]
    pub collapse_subtract_spring: bool,
}

/// Run `vertexrheo fit`.
pub fn run(args: &FitArgs) -> Result<()> {
    let spec = match args.model {
        FitModel::Moduli(spec) => spec,
        FitModel::Flow(model) => return run_flow(args, model),
    };
    let data = read_moduli_csv(&args.input)?;
    let res = fit(&data, spec).with_context(|| format!("{}: fit failed", args.input.display()))?;
    // Compute the collapse before writing anything, so that an error leaves no output.
    let points = match &args.collapse {
        Some(_) => {
            let opts = CollapseOptions {
                element: match args.collapse_element {
                    CollapseWhich::Slow => CollapseElement::Slow,
                    CollapseWhich::Fast => CollapseElement::Fast,
                },
                subtract_spring: args.collapse_subtract_spring,
            };
            Some(collapse(&res, &data, opts)?)
        }
        None => None,
    };
    let json = serde_json::to_string_pretty(&res)?;
    match &args.output {
        Some(path) => write_atomic(path, |w| writeln!(w, "{json}"))?,
        None => writeln!(std::io::stdout().lock(), "{json}")?,
    }
    if let (Some(path), Some(points)) = (&args.collapse, points) {
        write_atomic(path, |w| write_collapse_csv(&points, w))?;
    }
    Ok(())
}

/// One row of a flow-curve CSV (other columns are ignored).
#[derive(serde::Deserialize)]
struct FlowRow {
    rate: f64,
    stress: f64,
    #[serde(default)]
    stress_sem: Option<f64>,
    /// `vertexrheo flow`'s steady-state flag (`1`/`0`); rows without the
    /// steady state are left out of the fit.
    #[serde(default)]
    converged: Option<u8>,
}

/// Read the flow curve of `vertexrheo flow` (`#` comment lines allowed),
/// leaving out the rates that did not reach the steady state
/// (`converged = 0`: start-up transients, not flow stresses).
fn read_flow_csv(path: &std::path::Path) -> Result<FlowCurveData> {
    let mut r = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_path(path)
        .with_context(|| format!("{}: cannot read", path.display()))?;
    let mut d = FlowCurveData::default();
    let mut sems = Vec::new();
    let mut unsteady = 0usize;
    for (i, row) in r.deserialize::<FlowRow>().enumerate() {
        let row = row.with_context(|| {
            format!(
                "{}: not a flow curve (columns rate,stress[,stress_sem]) at data row {}",
                path.display(),
                i + 1
            )
        })?;
        if row.converged == Some(0) {
            unsteady += 1;
            continue;
        }
        d.rate.push(row.rate);
        d.stress.push(row.stress);
        sems.push(row.stress_sem);
    }
    if d.rate.is_empty() {
        anyhow::bail!(
            "{}: no data rows{}",
            path.display(),
            if unsteady > 0 {
                format!(" that reached the steady state ({unsteady} did not)")
            } else {
                String::new()
            }
        );
    }
    if sems.iter().all(Option::is_some) {
        d.sem = Some(sems.into_iter().flatten().collect());
    }
    Ok(d)
}

/// `fit` of a flow-curve model.
fn run_flow(args: &FitArgs, model: FlowModel) -> Result<()> {
    if args.collapse.is_some() {
        anyhow::bail!("--collapse applies to the moduli models only");
    }
    let data = read_flow_csv(&args.input)?;
    let res = fit_flow_curve(&data, model)
        .with_context(|| format!("{}: fit failed", args.input.display()))?;
    let json = serde_json::to_string_pretty(&res)?;
    match &args.output {
        Some(path) => write_atomic(path, |w| writeln!(w, "{json}"))?,
        None => writeln!(std::io::stdout().lock(), "{json}")?,
    }
    Ok(())
}
