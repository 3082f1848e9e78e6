//! `vertexrheo spectrum tissue.json [--mode shear|bulk] -o spectrum.json`
//!
//! Normal modes of the Hessian (dense eigendecomposition, `O(n^3)`: meant
//! for systems up to a few thousand vertices), the cumulative density of
//! states and the discrete relaxation spectrum of the strain mode.
//!
//! For large tissues, without any dense eigendecomposition:
//! `--lowest K` gives the K lowest non-trivial eigenvalues of the Hessian by
//! shift-invert Lanczos (`rheology::lowest_modes`), `--kpm` the cumulative
//! count of non-trivial modes by the kernel polynomial method
//! (`rheology::kpm`, `--moments`, `--vectors`, `--kpm-seed`) at 8 values per
//! decade from `1e-6` to the Gershgorin bound of `lambda_max` (`K A0`); the
//! two can be combined. They describe the Hessian (substrate friction: rates
//! `lambda/gamma`); the dissipation options do not apply to them.

use crate::cmd::ensemble::{members, GenerateArgs};
use crate::cmd::sweep::ModeArg;
use crate::cmd::{check_all_finite, check_finite};
use crate::output::{emit, json};
use anyhow::Context;
use clap::Args;
use std::path::PathBuf;
use vertexrheo::rheology::{
    gershgorin_bound, kpm_counts, lowest_modes, require_force_free, KpmOptions, LowestModesOptions,
    Phase, Spectrum, SpectrumOptions, FORCE_TOLERANCE,
};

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
    /// The K lowest non-trivial eigenvalues of the Hessian by shift-invert
    /// Lanczos (sparse; any size) instead of the dense spectrum.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    pub lowest: Option<u64>,
    /// The cumulative count of modes by the kernel polynomial method
    /// (sparse; any size) instead of the dense spectrum.
    #[arg(long)]
    pub kpm: bool,
    /// Chebyshev moments of `--kpm`.
    #[arg(long, default_value_t = 2000, value_parser = clap::value_parser!(u64).range(2..=1_000_000))]
    pub moments: u64,
    /// Random vectors of `--kpm`.
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u64).range(2..=100_000))]
    pub vectors: u64,
    /// Seed of the random vectors of `--kpm`.
    #[arg(long, default_value_t = 1)]
    pub kpm_seed: u64,
    /// Output JSON (stdout if absent).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

/// Compute and write the spectrum.
pub fn run(a: &SpectrumArgs) -> anyhow::Result<()> {
    if a.lowest.is_some() || a.kpm {
        return partial(a);
    }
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

/// `--lowest` and `--kpm`: the partial spectrum of each member.
fn partial(a: &SpectrumArgs) -> anyhow::Result<()> {
    let count = a.lowest.unwrap_or(0);
    let members = members(&a.inputs, &a.generate, |dofs, _| {
        vertexrheo::resources::partial_spectrum(dofs, count)
    })?;
    let mut out = Vec::new();
    for (label, t) in &members {
        require_force_free(t, FORCE_TOLERANCE).with_context(|| label.clone())?;
        let h = vertexrheo::model::hessian(t);
        let mut v = serde_json::json!({
            "member": label,
            "cells": t.n_cells(),
            "vertices": t.n_vertices(),
            "dofs": h.n,
            "units": "eigenvalues K A0 (of the Hessian; relaxation rates lambda/gamma with substrate friction gamma)",
        });
        if let Some(k) = a.lowest {
            let opts = LowestModesOptions {
                count: usize::try_from(k).unwrap_or(usize::MAX),
                ..LowestModesOptions::default()
            };
            let l = lowest_modes(&h, &opts).with_context(|| label.clone())?;
            check_all_finite("spectrum", &l.eigenvalues, |i| {
                format!("lowest eigenvalue {i}")
            })?;
            v["lowest"] = serde_json::to_value(&l)?;
        }
        if a.kpm {
            let hi = gershgorin_bound(&h);
            check_finite("spectrum", hi, || "Gershgorin bound".into())?;
            let decades = (hi.max(1e-6) / 1e-6).log10();
            let n = (8.0 * decades).ceil() as usize + 1;
            let lambda: Vec<f64> = (0..n)
                .map(|i| 1e-6 * 10f64.powf(decades * i as f64 / (n - 1).max(1) as f64))
                .collect();
            let opts = KpmOptions {
                moments: a.moments as usize,
                vectors: a.vectors as usize,
                seed: a.kpm_seed,
                ..KpmOptions::default()
            };
            let k = kpm_counts(&h, &lambda, &opts).with_context(|| label.clone())?;
            v["kpm"] = serde_json::to_value(&k)?;
        }
        out.push(v);
    }
    let v = if out.len() == 1 {
        out.pop().expect("one member")
    } else {
        serde_json::json!({ "members": out })
    };
    emit(a.output.as_deref(), &json(&v)?)
}
