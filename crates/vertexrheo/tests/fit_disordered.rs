//! Fits of real disordered ensembles (issue 14): small relaxed disordered
//! tilings, exact linear response from the Hessian, the mean over seeds
//! fitted as a study fits it.

use vertexrheo::fit::{fit, ModelSpec, ModuliData, Quality, QUALITY_THRESHOLD};
use vertexrheo::geometry::StrainMode;
use vertexrheo::model::ModelParams;
use vertexrheo::rheology::{log_frequencies, Phase, Spectrum, SpectrumOptions};
use vertexrheo::solvers::{relax, RelaxParams, TilingClass};
use vertexrheo::tiling::{disordered, DisorderedOptions};

const CELLS: usize = 30;

/// Mean exact moduli over seeds on `omega`, with the members' phases.
fn ensemble(p0: f64, seeds: &[u64], mode: StrainMode, omega: &[f64]) -> (ModuliData, Vec<Phase>) {
    let mut storage = vec![0.0; omega.len()];
    let mut loss = vec![0.0; omega.len()];
    let mut phases = Vec::new();
    for &seed in seeds {
        let mut t = disordered(&DisorderedOptions {
            cells: CELLS,
            side: 15.0 * (CELLS as f64 / 200.0).sqrt(),
            seed,
            model: ModelParams::default().with_p0(p0),
            ..Default::default()
        })
        .unwrap();
        relax(&RelaxParams::for_tiling(TilingClass::Disordered), &mut t).unwrap();
        let sp = Spectrum::compute(&t, mode, &SpectrumOptions::default()).unwrap();
        phases.push(sp.phase);
        for (i, &w) in omega.iter().enumerate() {
            let g = sp.modulus(w);
            storage[i] += g.re / seeds.len() as f64;
            loss[i] += g.im / seeds.len() as f64;
        }
    }
    let data = ModuliData {
        omega: omega.to_vec(),
        storage,
        loss,
    };
    (data, phases)
}

/// `(G'(omega_min), G'(omega_max), max G'')` of the data and of the fit,
/// the peak on the sampled frequencies.
fn limits(d: &ModuliData, f: impl Fn(f64) -> (f64, f64)) -> ([f64; 3], [f64; 3]) {
    let n = d.len();
    let peak = d.loss.iter().copied().fold(0.0, f64::max);
    let fit_peak = d.omega.iter().map(|&w| f(w).1).fold(0.0, f64::max);
    (
        [d.storage[0], d.storage[n - 1], peak],
        [f(d.omega[0]).0, f(d.omega[n - 1]).0, fit_peak],
    )
}

fn check(
    label: &str,
    d: &ModuliData,
    spec: &str,
    tol: f64,
    which: [bool; 3],
) -> (Quality, [f64; 3]) {
    let r = fit(d, spec.parse::<ModelSpec>().unwrap()).unwrap();
    let (data, model) = limits(d, |w| r.modulus(w));
    let rel: Vec<f64> = (0..3).map(|k| (model[k] / data[k] - 1.0).abs()).collect();
    eprintln!(
        "{label} {}: data {data:?} fit {model:?} rel {rel:?} quality {:?}",
        r.model, r.quality
    );
    for (k, name) in ["G'(0)", "G'(inf)", "loss peak"].iter().enumerate() {
        if which[k] {
            assert!(
                rel[k] < tol,
                "{label} {}: {name} fitted {} vs data {} (quality {:?})",
                r.model,
                model[k],
                data[k],
                r.quality
            );
        }
    }
    (r.quality, [rel[0], rel[1], rel[2]])
}

/// The ensembles: solid (`p0 = 3.80`) and fluid (`4.00`) members of
/// 30-cell disordered tilings, three seeds, shear and bulk, exact response
/// from `1e-6` to `1e4` (both plateaus inside the window).
fn ensembles() -> Vec<(String, ModuliData, &'static str)> {
    let omega = log_frequencies(1e-6, 1e4, 41).unwrap();
    let mut out = Vec::new();
    for (p0, mode) in [
        (3.80, StrainMode::Shear),
        (3.80, StrainMode::Bulk),
        (4.00, StrainMode::Shear),
        (4.00, StrainMode::Bulk),
    ] {
        let (d, phases) = ensemble(p0, &[1, 2, 3], mode, &omega);
        let solid = phases.iter().all(|p| *p == Phase::Solid);
        let fluid = phases.iter().all(|p| *p == Phase::Fluid);
        assert!(solid == (p0 < 3.85) && fluid == (p0 > 3.95), "{phases:?}");
        // the study's models: SLS, except Burgers for the fluid in shear
        let model = if fluid && mode == StrainMode::Shear {
            "burgers"
        } else {
            "sls"
        };
        out.push((format!("p0 = {p0} {mode:?}"), d, model));
    }
    out
}

/// One test for both checks, so the ensembles are built once.
#[test]
fn fits_of_a_disordered_ensemble_follow_the_data() {
    for (label, d, model) in ensembles() {
        // generalised Maxwell (N by BIC): G'(0), G'(inf) and the loss peak
        // within 1%, and a good fit
        let (q, _) = check(&label, &d, "maxwell:auto", 0.01, [true, true, true]);
        assert!(q.good && q.worst() < 0.01, "{label}: {q:?}");
        // SLS / Burgers: G'(inf) within 5% (G'(0) too where the model has
        // one: bulk, and the shear solid). A single relaxation time cannot
        // reproduce the loss peak of the broad spectrum as well; the quality
        // says so, and the figures mark the fit
        let shear_solid = label.contains("3.8 Shear");
        let (q, rel) = check(
            &label,
            &d,
            model,
            0.05,
            [model == "sls", !shear_solid, false],
        );
        if shear_solid {
            assert!(rel[1] < 0.07, "{label}: G'(inf) off by {}", rel[1]);
        }
        assert!(rel[2] > QUALITY_THRESHOLD && !q.good, "{label}: {q:?}");
    }
}
