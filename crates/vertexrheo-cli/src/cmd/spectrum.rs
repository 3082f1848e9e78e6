//! `vertexrheo spectrum tissue.json [--mode shear|bulk] -o spectrum.json`
//!
//! Normal modes of the Hessian (dense eigendecomposition, `O(n^3)`: meant
//! for systems up to a few thousand vertices), the cumulative density of
//! states and the discrete relaxation spectrum of the strain mode.

use crate::cmd::ensemble::{members, GenerateArgs};
use crate::cmd::sweep::ModeArg;
use crate::cmd::{check_all_finite, check_finite};
use crate::output::{emit, json};
use anyhow::Context;
use clap::Args;
use std::path::PathBuf;
use vertexrheo::rheology::{require_force_free, Phase, Spectrum, SpectrumOptions, FORCE_TOLERANCE};

/// Options of `spectrum`.
#[derive(Debug, Args)]
pub struct SpectrumArgs {
    /// Input tissue file(s) (force-free). With several files (or
    /// `--seeds`), a per-member summary and the fraction of fluid members.
    pub inputs: Vec<PathBuf>,
    /// Generate the members instead of reading files.
    #[command(flatten)]
    pub generate: GenerateArgs,
    /// Strain mode of the couplings and relaxation spectrum.
    #[arg(long, value_enum, default_value_t = ModeArg::Shear)]
    pub mode: ModeArg,
    /// Dissipation (each option overrides the tissue's): the modes solve
    /// H v = lambda (D/gamma) v.
    #[command(flatten)]
    pub dissipation: crate::args::DissipationArgs,
    /// Zero-mode tolerance relative to the largest eigenvalue.
    #[arg(long, default_value_t = 1e-8, value_parser = crate::args::positive)]
    pub zero_tolerance: f64,
    /// Output JSON (stdout if absent).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

/// Compute and write the spectrum.
pub fn run(a: &SpectrumArgs) -> anyhow::Result<()> {
    let members = members(&a.inputs, &a.generate, |dofs, _| {
        vertexrheo::resources::dense_spectrum(dofs)
    })?;
    let opts = SpectrumOptions {
        zero_tolerance: a.zero_tolerance,
        ..SpectrumOptions::default()
    };
    if members.len() > 1 || a.generate.seeds.is_some() {
        let mut rows = Vec::new();
        let (mut solid, mut fluid, mut unstable) = (0, 0, 0);
        for (label, t) in &members {
            let t = &a.dissipation.applied(t)?;
            require_force_free(t, FORCE_TOLERANCE).with_context(|| label.clone())?;
            let s = Spectrum::compute(t, a.mode.into(), &opts)?;
            check_summary(&s).with_context(|| label.clone())?;
            match s.phase {
                Phase::Solid => solid += 1,
                Phase::Fluid => fluid += 1,
                Phase::Unstable => unstable += 1,
            }
            rows.push(serde_json::json!({
                "member": label,
                "phase": s.phase,
                "zero_modes": s.zero_modes,
                "zero_mode_tolerance": s.zero_mode_tolerance,
                "lambda_min_nontrivial": s.lambda_min_nontrivial,
                "affine_modulus": s.affine_modulus,
                "equilibrium_modulus": s.equilibrium_modulus(),
            }));
        }
        let n = members.len();
        let v = serde_json::json!({
            "members": rows,
            "count": n,
            "solid": solid,
            "fluid": fluid,
            "unstable": unstable,
            "fluid_fraction": fluid as f64 / n as f64,
        });
        return emit(a.output.as_deref(), &json(&v)?);
    }
    let t = a.dissipation.applied(&members[0].1)?;
    require_force_free(&t, FORCE_TOLERANCE)?;
    let s = Spectrum::compute(&t, a.mode.into(), &opts)?;
    check_summary(&s)?;
    let (omega, cumulative) = s.dos();
    let (tau, weight): (Vec<f64>, Vec<f64>) = s.relaxation_spectrum().into_iter().unzip();
    check_all_finite("spectrum", &s.eigenvalues, |i| format!("eigenvalue {i}"))?;
    check_all_finite("spectrum", &omega, |i| {
        format!("density-of-states frequency {i}")
    })?;
    check_all_finite("spectrum", &cumulative, |i| {
        format!("density of states {i}")
    })?;
    check_all_finite("spectrum", &tau, |i| format!("relaxation time {i}"))?;
    check_all_finite("spectrum", &weight, |i| format!("relaxation weight {i}"))?;
    let elements = s.elements();
    let eta_inf = s.high_frequency_viscosity();
    check_finite("spectrum", eta_inf, || "high-frequency viscosity".into())?;
    let parallel: Vec<f64> = elements.iter().map(|e| e[3]).collect();
    check_all_finite("spectrum", &parallel, |i| format!("parallel dashpot {i}"))?;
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
        "dissipation": t.dissipation,
        "affine_viscosity": s.affine_viscosity,
        "high_frequency_viscosity": eta_inf,
        "elements": {
            "spring": weight,
            "series_dashpot": elements.iter().map(|e| e[2]).collect::<Vec<_>>(),
            "parallel_dashpot": parallel,
        },
        "reconstruction": "G* = equilibrium_modulus + i omega high_frequency_viscosity + sum_n spring_n i omega tau_n / (1 + i omega tau_n); high_frequency_viscosity = affine_viscosity + sum_n parallel_dashpot_n",
        "units": "eigenvalues K A0 (of H v = lambda (D/gamma) v); omega sqrt(K A0); tau gamma0/(K A0); weight, springs and moduli K A0; viscosities and dashpots gamma0",
    });
    emit(a.output.as_deref(), &json(&v)?)
}

/// The scalar results of a spectrum are finite.
fn check_summary(s: &Spectrum) -> anyhow::Result<()> {
    for (name, v) in [
        ("affine modulus", s.affine_modulus),
        ("equilibrium modulus", s.equilibrium_modulus()),
        ("zero-mode tolerance", s.zero_mode_tolerance),
        ("zero-mode coupling", s.zero_mode_coupling),
        ("translation residual", s.translation_residual),
        (
            "smallest non-trivial eigenvalue",
            s.lambda_min_nontrivial.unwrap_or(0.0),
        ),
    ] {
        check_finite("spectrum", v, || name.to_string())?;
    }
    Ok(())
}
