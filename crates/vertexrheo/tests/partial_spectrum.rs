//! The partial spectrum (shift-invert Lanczos) and the KPM density of
//! states against the dense eigendecomposition of small disordered tilings.

mod common;
use common::*;
use vertexrheo::geometry::StrainMode;
use vertexrheo::model::hessian;
use vertexrheo::rheology::*;
use vertexrheo::tissue::Tissue;

/// Non-trivial eigenvalues (translations excluded), ascending, dense.
fn dense(t: &Tissue) -> Vec<f64> {
    let s = Spectrum::compute(t, StrainMode::Shear, &SpectrumOptions::default()).unwrap();
    assert_eq!(s.zero_modes, 0, "a solid");
    s.modes.iter().map(|m| m.lambda).collect()
}

#[test]
fn lowest_twenty_eigenvalues_match_the_dense_spectrum() {
    for (cells, seed) in [(60, 3), (100, 7)] {
        let t = relaxed_disordered(cells, 3.71, seed);
        let d = dense(&t);
        let l = lowest_modes(
            &hessian(&t),
            &LowestModesOptions {
                count: 20,
                ..LowestModesOptions::default()
            },
        )
        .unwrap();
        assert_eq!(l.eigenvalues.len(), 20);
        for (i, (a, b)) in l.eigenvalues.iter().zip(&d).enumerate() {
            let e = (a - b).abs() / b.abs();
            assert!(
                e <= 1e-8,
                "{cells} cells, mode {i}: Lanczos {a:e}, dense {b:e}, rel {e:e}"
            );
        }
        assert!(l.residuals.iter().all(|r| *r <= 1e-10));
    }
}

#[test]
fn half_the_modes_of_a_small_tiling_match_the_dense_spectrum() {
    // half the non-trivial modes (the most that may be asked for): the
    // Krylov space fills the whole complement of the translations
    let t = relaxed_disordered(30, 3.71, 2);
    let d = dense(&t);
    let h = hessian(&t);
    let l = lowest_modes(
        &h,
        &LowestModesOptions {
            count: (h.n - 2) / 2,
            ..LowestModesOptions::default()
        },
    )
    .unwrap();
    assert_eq!(l.eigenvalues.len(), d.len() / 2);
    for (i, (a, b)) in l.eigenvalues.iter().zip(&d).enumerate() {
        let e = (a - b).abs() / b.abs();
        assert!(e <= 1e-8, "mode {i}: Lanczos {a:e}, dense {b:e}, rel {e:e}");
    }
    // one more is refused
    assert_bad_parameter(
        lowest_modes(
            &h,
            &LowestModesOptions {
                count: (h.n - 2) / 2 + 1,
                ..LowestModesOptions::default()
            },
        ),
        "half the",
    );
}

#[test]
fn lowest_modes_refuse_bad_input_in_one_line() {
    let t = relaxed_disordered(30, 3.71, 1);
    let h = hessian(&t);
    for (o, what) in [
        (
            LowestModesOptions {
                count: 0,
                ..Default::default()
            },
            "count",
        ),
        (
            LowestModesOptions {
                count: h.n,
                ..Default::default()
            },
            "count",
        ),
        (
            LowestModesOptions {
                relative_shift: -1.0,
                ..Default::default()
            },
            "shift",
        ),
        (
            LowestModesOptions {
                tolerance: f64::NAN,
                ..Default::default()
            },
            "tolerance",
        ),
        (
            LowestModesOptions {
                count: 10,
                max_steps: 5,
                ..Default::default()
            },
            "max_steps",
        ),
    ] {
        let r = lowest_modes(&h, &o);
        if let Err(e) = &r {
            assert!(!e.to_string().contains('\n'), "{e}");
        }
        assert_bad_parameter(r, what);
    }
}

#[test]
fn lowest_modes_of_a_saddle_are_refused() {
    // the regular honeycomb above p_c is a saddle point
    let t = hex(6, 3.9, 0.0, 0);
    let e = lowest_modes(&hessian(&t), &LowestModesOptions::default()).unwrap_err();
    assert!(matches!(e, RheologyError::Unstable { .. }), "{e}");
}

#[test]
fn lanczos_step_limit_is_an_error() {
    let t = relaxed_disordered(60, 3.71, 3);
    let e = lowest_modes(
        &hessian(&t),
        &LowestModesOptions {
            count: 20,
            max_steps: 20,
            tolerance: 1e-15,
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(
        matches!(e, RheologyError::LanczosNotConverged { wanted: 20, .. }),
        "{e}"
    );
}

/// Midpoints of the `k` widest gaps of the sorted eigenvalues `d` (in
/// units of the kernel's local width at `moments`), away from the edges.
fn gap_midpoints(d: &[f64], k: usize) -> Vec<f64> {
    let hi = d[d.len() - 1];
    let mut gaps: Vec<(f64, f64)> = d
        .windows(2)
        .map(|w| {
            let mid = 0.5 * (w[0] + w[1]);
            let x = 2.0 * mid / hi - 1.0;
            let width = (1.0 - x * x).sqrt().max(1e-3);
            ((w[1] - w[0]) / width, mid)
        })
        .collect();
    gaps.sort_by(|a, b| b.0.total_cmp(&a.0));
    gaps.iter().take(k).map(|g| g.1).collect()
}

#[test]
fn kpm_count_agrees_with_the_dense_count_within_its_statistical_error() {
    let t = relaxed_disordered(100, 3.71, 5);
    let d = dense(&t);
    let mut at = gap_midpoints(&d, 12);
    // and the two ends: nothing below the spectrum, everything above it
    at.push(-1e-3);
    at.push(2.0 * d[d.len() - 1]);
    let opts = KpmOptions {
        moments: 4000,
        vectors: 40,
        ..KpmOptions::default()
    };
    let k = kpm_counts(&hessian(&t), &at, &opts).unwrap();
    assert_eq!(k.modes, d.len());
    let mut worst: f64 = 0.0;
    for (i, &l) in at.iter().enumerate() {
        let exact = d.iter().filter(|&&x| x <= l).count() as f64;
        let dev = (k.count[i] - exact).abs();
        // the statistical error, and a floor for the trace estimate's exact
        // ends (0 and all modes, where the spread vanishes)
        let err = k.stderr[i].max(1e-6);
        worst = worst.max(dev / err);
        assert!(
            dev <= 4.0 * err + 0.05,
            "lambda = {l:e}: KPM {} +- {}, dense {exact}",
            k.count[i],
            k.stderr[i]
        );
    }
    eprintln!("KPM: worst deviation {worst:.2} standard errors");
}

#[test]
fn kpm_is_reproducible_by_seed_and_refuses_bad_input() {
    let t = relaxed_disordered(30, 3.71, 1);
    let h = hessian(&t);
    let o = KpmOptions {
        moments: 200,
        vectors: 4,
        ..KpmOptions::default()
    };
    let a = kpm_counts(&h, &[0.01, 0.1], &o).unwrap();
    let b = kpm_counts(&h, &[0.01, 0.1], &o).unwrap();
    assert_eq!(a, b);
    let c = kpm_counts(&h, &[0.01, 0.1], &KpmOptions { seed: 2, ..o }).unwrap();
    assert_ne!(a.count, c.count);
    for (o2, what) in [
        (KpmOptions { moments: 1, ..o }, "moments"),
        (KpmOptions { vectors: 1, ..o }, "vectors"),
        (
            KpmOptions {
                lower_margin: f64::NAN,
                ..o
            },
            "margin",
        ),
    ] {
        assert_bad_parameter(kpm_counts(&h, &[0.1], &o2), what);
    }
    assert_bad_parameter(kpm_counts(&h, &[f64::INFINITY], &o), "finite");
}

#[test]
fn jackson_kernel_of_exact_moments_reproduces_a_flat_count() {
    // two eigenvalues at x = -0.5 and 0.5: exact moments cos(n acos x)
    let m = 400;
    let g = jackson(m);
    assert!((g[0] - 1.0).abs() < 1e-12);
    let damped: Vec<f64> = (0..m)
        .map(|n| {
            g[n] * [-0.5f64, 0.5]
                .iter()
                .map(|x| (n as f64 * x.acos()).cos())
                .sum::<f64>()
        })
        .collect();
    for (x, want) in [(-0.9, 0.0), (0.0, 1.0), (0.9, 2.0)] {
        let got = integrated(&damped, x);
        assert!((got - want).abs() < 1e-6, "N({x}) = {got}, want {want}");
    }
}
