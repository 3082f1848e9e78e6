//! `vertexrheo spectrum tissue.json [--mode shear|bulk] -o spectrum.json`
//!
//! Normal modes of the Hessian (dense eigendecomposition, `O(n^3)`: meant
//! for systems up to a few thousand vertices), the cumulative density of
//! states and the discrete relaxation spectrum of the strain mode.

use crate::cmd::sweep::ModeArg;
use crate::output::{emit, json};
use clap::Args;
use std::path::PathBuf;
use vertexrheo::io::read_tissue;
use vertexrheo::rheology::{require_force_free, Spectrum, SpectrumOptions, FORCE_TOLERANCE};

/// Options of `spectrum`.
#[derive(Debug, Args)]
pub struct SpectrumArgs {
    /// Input tissue file (force-free).
    pub input: PathBuf,
    /// Strain mode of the couplings and relaxation spectrum.
    #[arg(long, value_enum, default_value_t = ModeArg::Shear)]
    pub mode: ModeArg,
    /// Zero-mode tolerance relative to the largest eigenvalue.
    #[arg(long, default_value_t = 1e-8)]
    pub zero_tolerance: f64,
    /// Output JSON (stdout if absent).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

/// Compute and write the spectrum.
pub fn run(a: &SpectrumArgs) -> anyhow::Result<()> {
    let (t, _) = read_tissue(&a.input)?;
    require_force_free(&t, FORCE_TOLERANCE)?;
    let opts = SpectrumOptions {
        zero_tolerance: a.zero_tolerance,
        ..SpectrumOptions::default()
    };
    let s = Spectrum::compute(&t, a.mode.into(), &opts)?;
    let (omega, cumulative) = s.dos();
    let (tau, weight): (Vec<f64>, Vec<f64>) = s.relaxation_spectrum().into_iter().unzip();
    let v = serde_json::json!({
        "mode": s.mode,
        "cells": t.n_cells(),
        "vertices": t.n_vertices(),
        "eigenvalues": s.eigenvalues,
        "translation_modes": s.translation_modes,
        "translation_residual": s.translation_residual,
        "zero_modes": s.zero_modes,
        "zero_mode_tolerance": s.zero_mode_tolerance,
        "zero_mode_relative_tolerance": s.zero_mode_relative_tolerance,
        "zero_mode_coupling": s.zero_mode_coupling,
        "zero_modes_coupled": s.zero_modes_coupled,
        "lambda_min_nontrivial": s.lambda_min_nontrivial,
        "phase": s.phase,
        "affine_modulus": s.affine_modulus,
        "equilibrium_modulus": s.equilibrium_modulus(),
        "dos": { "omega": omega, "cumulative": cumulative },
        "relaxation_spectrum": { "tau": tau, "weight": weight },
        "units": "eigenvalues K A0; omega sqrt(K A0); tau gamma/(K A0); weight and moduli K A0",
    });
    emit(a.output.as_deref(), &json(&v)?)
}
