//! Large-amplitude oscillatory shear (LAOS, issue 13): the time-domain
//! oscillatory protocol ([`super::time_domain`]) at a series of strain
//! amplitudes `e0` at one frequency, with the stress signal of the last
//! steady block kept and analysed for its odd harmonics.
//!
//! # Protocol
//!
//! At each amplitude the protocol of [`super::oscillate_interruptible`]
//! runs from rest on the reference state (the input, force-free) with the
//! strain `e(t) = e0 sin(omega t)`, T1 transitions allowed (default), until
//! its steady-state test holds: two successive blocks of
//! [`LaosParams::cycles_per_block`] cycles agree in `G*_1` within
//! [`LaosParams::rel_tol`] and the last one started after the settling time
//! of the linear spectrum. The samples of the last
//! `cycles_per_block` cycles (the last block when converged) are the
//! analysed signal. Every amplitude starts from the same reference state,
//! so the rows are independent of the order of the sweep.
//!
//! # Analysis ([`harmonics`])
//!
//! `sigma(t) = e0 sum_n [G'_n sin(n omega t) + G''_n cos(n omega t)]`
//! (plus a constant), `n = 1, 3, 5`, in the crate's convention
//! (`G''_1 >= 0` dissipative, [`crate::rheology`]); intensities
//! `I_n = |G*_n|`, ratios `I_3/I_1`, `I_5/I_1`; the Chebyshev coefficients
//! of Ewoldt, Hosoi and McKinley (2008), `e_n = G'_n (-1)^((n-1)/2)`
//! (`K A0`), `v_n = G''_n/omega` (`gamma0`), and the ratios `e_3/e_1`,
//! `v_3/v_1`. In the weakly nonlinear regime of a stress odd in the strain
//! `G*_1 - G*_lin ~ e0^2` and `I_3/I_1 ~ e0^2`.
//!
//! # Linear reference
//!
//! The first harmonic at small amplitude is the exact steady response of
//! the same discrete scheme, `G*_dt` ([`super::linear`], the time step of
//! the schedule at [`LaosParams::samples_per_cycle`] and the same sampling
//! order); the continuous `G*(omega)` differs from it by `O(omega dt)`. Both
//! are reported; the onset amplitude ([`onset_amplitude`]) is measured
//! against `G'_dt`, so that it is the amplitude of the nonlinearity alone.
//!
//! # Sampling
//!
//! 100 samples a cycle by default (the paper's 25 suffice for `G*_1`):
//! harmonic `m` aliases onto `n` when `m = k M +- n`, so the 5th harmonic
//! picks up the 20th and 30th at `M = 25`, the 95th and 105th at
//! `M = 100`. For a smooth, weakly nonlinear signal (harmonics falling as
//! `e0^(n-1)`) both are negligible; for a stress that jumps at a T1 (a
//! spectrum falling as `1/n`) the aliases are bounded by `(1/20 + 1/30) /
//! (1/5) = 42%` of `I_5` at `M = 25` and by `10%` at `M = 100`. At
//! `omega = 1` the time step is about the same (800 steps of 0.00785 a
//! cycle, against 750 of 0.00838 with 25 samples); a sample costs one
//! stress evaluation and one T1 test.
//!
//! # Tolerance
//!
//! The harmonics carry the transient left in the block, `~ rel_tol I_1`
//! in absolute terms, so `I_3/I_1` and `I_5/I_1` are resolved above
//! `~rel_tol`. The default `1e-5` resolves them above `1e-5` and still
//! lets a run whose T1s recur at slightly different samples each cycle
//! converge; the linear protocol's `1e-6` may not be reached there (the
//! run then stops at [`LaosParams::max_cycles`] with `converged = false`).

pub mod harmonics;

use super::linear::{sweep_linear_stoppable, LinearMethod, LinearOptions};
use super::time_domain::{oscillate_interruptible, schedule, Sample, Schedule, TimeDomainParams};
use super::{RheologyError, SampleOrder, Stop};
use crate::geometry::StrainMode;
use crate::t1::T1Params;
use crate::tissue::Tissue;
use harmonics::{harmonic, Harmonic};
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// Parameters of the LAOS protocol (also the TOML schema; every field has a
/// default).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LaosParams {
    /// Frequency `omega` (`K A0 / gamma0`, default 1).
    pub omega: f64,
    /// Smallest strain amplitude (default 0.01; `0 < e0 < 1`).
    pub amplitude_min: f64,
    /// Largest strain amplitude (default 0.5; `amplitude_min <= e0 < 1`).
    pub amplitude_max: f64,
    /// Number of amplitudes, log-spaced from `amplitude_min` to
    /// `amplitude_max` inclusive (default 12; 1 when the two are equal).
    pub points: usize,
    /// Stress samples per cycle (default 100, at least 11 for the 5th
    /// harmonic; module docs, "Sampling").
    pub samples_per_cycle: usize,
    /// Cycles per Fourier block (default 3, the paper's); also the cycles
    /// of the analysed signal.
    pub cycles_per_block: usize,
    /// Steady state: relative change of `G*_1` between successive blocks
    /// at most this (default 1e-5; module docs, "Tolerance").
    pub rel_tol: f64,
    /// Settling time of the steady-state test (`gamma0/(K A0)`); `None`
    /// (default) computes it from the linear relaxation spectrum as the
    /// oscillatory protocol does ([`super::settling_time`]).
    pub settle_time: Option<f64>,
    /// Largest number of cycles per amplitude (default 2000); reaching it
    /// is reported as `converged = false`.
    pub max_cycles: usize,
    /// Largest time step (`gamma0/(K A0)`); `None` (default) for the
    /// paper's (0.00866 below `omega = 29.02`, 0.000866 above), lowered to
    /// a whole number of steps per sample ([`super::schedule`]).
    pub dt: Option<f64>,
    /// When the stress is sampled: `after` the Euler update (default) or
    /// `before` it ([`super::time_domain`]).
    pub sample: SampleOrder,
    /// T1 transitions during the protocol (default the FIRE rule at
    /// threshold `0.01 sqrt(A0)`, checked at every sample); `None` keeps
    /// the topology fixed.
    pub t1: Option<T1Params>,
}

impl Default for LaosParams {
    fn default() -> Self {
        LaosParams {
            omega: 1.0,
            amplitude_min: 0.01,
            amplitude_max: 0.5,
            points: 12,
            samples_per_cycle: 100,
            cycles_per_block: 3,
            rel_tol: 1e-5,
            settle_time: None,
            max_cycles: 2000,
            dt: None,
            sample: SampleOrder::After,
            t1: Some(T1Params::default()),
        }
    }
}

/// Most amplitudes of one sweep.
pub const MAX_AMPLITUDES: usize = 10_000;

impl LaosParams {
    /// Check the ranges.
    pub fn validate(&self) -> Result<(), RheologyError> {
        let bad = |m: String| Err(RheologyError::BadParameter(m));
        if !(self.omega.is_finite() && self.omega > 0.0) {
            return bad(format!("frequency {} must be finite and > 0", self.omega));
        }
        let (a, b) = (self.amplitude_min, self.amplitude_max);
        if !(a.is_finite() && b.is_finite() && a > 0.0 && a <= b && b < 1.0) {
            return bad(format!(
                "strain amplitudes need 0 < amplitude_min <= amplitude_max < 1 (got {a}, {b})"
            ));
        }
        if self.points == 0 || self.points > MAX_AMPLITUDES {
            return bad(format!(
                "the number of amplitudes {} must be in 1..={MAX_AMPLITUDES}",
                self.points
            ));
        }
        if a == b && self.points > 1 {
            return bad(format!(
                "amplitude range {a}..{b} holds one value: use 1 point (got {})",
                self.points
            ));
        }
        if a != b && self.points == 1 {
            return bad(format!(
                "one point for the amplitude range {a}..{b}: give one amplitude (min = max) or more points"
            ));
        }
        if self.samples_per_cycle < 11 {
            return bad(format!(
                "samples per cycle {} must be >= 11 (the 5th harmonic needs more than 10)",
                self.samples_per_cycle
            ));
        }
        if self.cycles_per_block == 0 || self.max_cycles < 2 * self.cycles_per_block {
            return bad(format!(
                "need cycles_per_block >= 1 and max_cycles >= 2 blocks (got {} and {})",
                self.cycles_per_block, self.max_cycles
            ));
        }
        if !(self.rel_tol.is_finite() && self.rel_tol > 0.0) {
            return bad(format!(
                "relative tolerance {} must be finite and > 0",
                self.rel_tol
            ));
        }
        if let Some(ts) = self.settle_time {
            if !(ts.is_finite() && ts >= 0.0) {
                return bad(format!("settling time {ts} must be finite and >= 0"));
            }
        }
        if let Some(t1) = &self.t1 {
            t1.validate().map_err(RheologyError::BadParameter)?;
        }
        // the time grid (frequency and time step)
        schedule(self.omega, self.dt, self.samples_per_cycle)?;
        Ok(())
    }

    /// The amplitudes: `points` log-spaced values from `amplitude_min` to
    /// `amplitude_max`, both ends exact.
    pub fn amplitudes(&self) -> Vec<f64> {
        let n = self.points;
        let (a, b) = (self.amplitude_min.ln(), self.amplitude_max.ln());
        (0..n)
            .map(|k| match k {
                0 => self.amplitude_min,
                _ if k == n - 1 => self.amplitude_max,
                _ => (a + (b - a) * k as f64 / (n - 1) as f64).exp(),
            })
            .collect()
    }

    /// The parameters of the oscillatory protocol at amplitude `e0`.
    fn time_domain(&self, e0: f64) -> TimeDomainParams {
        TimeDomainParams {
            amplitude: e0,
            dt: self.dt,
            samples_per_cycle: self.samples_per_cycle,
            cycles_per_block: self.cycles_per_block,
            sample: self.sample,
            rel_tol: self.rel_tol,
            settle_time: self.settle_time,
            max_cycles: self.max_cycles,
            t1: self.t1,
        }
    }
}

/// One sample of the kept last cycle (for Lissajous–Bowditch figures).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SignalPoint {
    /// Time since the start of the run (`gamma0/(K A0)`).
    pub time: f64,
    /// Strain `e0 sin(omega t)`.
    pub strain: f64,
    /// Strain rate `e0 omega cos(omega t)` of the imposed strain at that
    /// time (`K A0/gamma0`).
    pub strain_rate: f64,
    /// Conjugate stress minus that of the reference state (`K A0`).
    pub stress: f64,
}

/// The result at one amplitude.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LaosRow {
    /// Strain amplitude `e0`.
    pub amplitude: f64,
    /// First, third and fifth harmonics (`K A0`, module docs).
    pub harmonics: [Harmonic; 3],
    /// `I_3/I_1`.
    pub i3_i1: f64,
    /// `I_5/I_1`.
    pub i5_i1: f64,
    /// Chebyshev coefficients `e_1, e_3, e_5` (`K A0`).
    pub elastic: [f64; 3],
    /// Chebyshev coefficients `v_1, v_3, v_5` (`gamma0`).
    pub viscous: [f64; 3],
    /// T1 transitions that changed the topology during the analysed
    /// cycles, per cycle.
    pub t1_per_cycle: f64,
    /// T1 transitions that changed the topology during the whole run.
    pub t1_total: usize,
    /// Cycles simulated.
    pub cycles: usize,
    /// Whether the steady state was reached (module docs).
    pub converged: bool,
    /// Relative change of `G*_1` between the last two blocks.
    pub last_change: Option<f64>,
    /// The last cycle of the signal.
    pub last_cycle: Vec<SignalPoint>,
}

impl LaosRow {
    /// `G'_1` (`K A0`).
    pub fn storage1(&self) -> f64 {
        self.harmonics[0].storage
    }

    /// `G''_1` (`K A0`).
    pub fn loss1(&self) -> f64 {
        self.harmonics[0].loss
    }

    /// `e_3/e_1`.
    pub fn e3_e1(&self) -> f64 {
        self.elastic[1] / self.elastic[0]
    }

    /// `v_3/v_1`.
    pub fn v3_v1(&self) -> f64 {
        self.viscous[1] / self.viscous[0]
    }
}

/// The result of a LAOS sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LaosResult {
    /// Strain mode.
    pub mode: StrainMode,
    /// Frequency (`K A0/gamma0`).
    pub omega: f64,
    /// Time grid of every amplitude.
    pub schedule: Schedule,
    /// Path of the linear reference (dense, sparse or Krylov).
    pub linear_method: LinearMethod,
    /// Exact linear `G'_dt`, `G''_dt` of the same discrete scheme (`K A0`).
    pub linear_discrete: [f64; 2],
    /// Continuous linear `G'(omega)`, `G''(omega)` (`K A0`).
    pub linear_continuous: [f64; 2],
    /// One row per amplitude, ascending.
    pub rows: Vec<LaosRow>,
}

/// Run the LAOS protocol on `t` (the reference state, force-free): the
/// linear reference first, then every amplitude of `p`. `stop` is polled
/// at every stress sample (and by the linear reference); `true` ends the
/// run with [`RheologyError::Interrupted`]. `observer`, when given, sees
/// each row as it is finished (progress).
pub fn laos(
    t: &Tissue,
    mode: StrainMode,
    p: &LaosParams,
    stop: &Stop<'_>,
    mut observer: Option<&mut dyn FnMut(&LaosRow)>,
) -> Result<LaosResult, RheologyError> {
    p.validate()?;
    let sched = schedule(p.omega, p.dt, p.samples_per_cycle)?;
    let linear = |dt: Option<f64>| {
        let opts = LinearOptions {
            dt,
            sample: p.sample,
            ..LinearOptions::default()
        };
        sweep_linear_stoppable(t, mode, &[p.omega], &opts, stop)
    };
    let discrete = linear(Some(sched.dt))?;
    let continuous = linear(None)?;
    let (d, c) = (discrete.points[0], continuous.points[0]);
    for x in [d.storage, d.loss, c.storage, c.loss] {
        if !x.is_finite() {
            return Err(RheologyError::BadParameter(format!(
                "the linear response at omega = {} is not finite",
                p.omega
            )));
        }
    }
    let mut rows = Vec::with_capacity(p.points);
    for e0 in p.amplitudes() {
        let row = one_amplitude(t, mode, p, e0, stop)?;
        if let Some(obs) = observer.as_deref_mut() {
            obs(&row);
        }
        rows.push(row);
    }
    Ok(LaosResult {
        mode,
        omega: p.omega,
        schedule: sched,
        linear_method: discrete.method,
        linear_discrete: [d.storage, d.loss],
        linear_continuous: [c.storage, c.loss],
        rows,
    })
}

/// The protocol at amplitude `e0`, keeping the samples of the last block.
fn one_amplitude(
    t: &Tissue,
    mode: StrainMode,
    p: &LaosParams,
    e0: f64,
    stop: &Stop<'_>,
) -> Result<LaosRow, RheologyError> {
    let m = p.samples_per_cycle;
    let window = m * p.cycles_per_block;
    let mut kept: VecDeque<Sample> = VecDeque::with_capacity(window + 1);
    let mut count = 0usize;
    let mut keep = |s: Sample| {
        if kept.len() == window {
            kept.pop_front();
        }
        kept.push_back(s);
        count += 1;
    };
    let r = oscillate_interruptible(t, mode, p.omega, &p.time_domain(e0), &mut keep, stop)?
        .ok_or(RheologyError::Interrupted)?;
    // the run ends at a cycle boundary after at least two blocks
    if kept.len() != window || !count.is_multiple_of(m) {
        return Err(RheologyError::BadParameter(format!(
            "the kept signal is not whole cycles ({} samples, {m} a cycle)",
            kept.len()
        )));
    }
    let stress: Vec<f64> = kept.iter().map(|s| s.stress).collect();
    let mut hs = [Harmonic {
        n: 0,
        storage: 0.0,
        loss: 0.0,
    }; 3];
    for (h, n) in hs.iter_mut().zip([1, 3, 5]) {
        *h = harmonic(&stress, m, e0, n)?;
    }
    let i1 = hs[0].intensity();
    let elastic = hs.map(|h| h.elastic_chebyshev());
    let viscous = hs.map(|h| h.viscous_chebyshev(p.omega));
    let window_start = kept.front().map_or(0.0, |s| s.time);
    let performed = r.t1_events.iter().filter(|e| e.changed_topology());
    let t1_window = performed.clone().filter(|e| e.time >= window_start).count();
    let last_cycle: Vec<SignalPoint> = kept
        .iter()
        .skip(window - m)
        .map(|s| SignalPoint {
            time: s.time,
            strain: s.strain,
            strain_rate: e0 * p.omega * (p.omega * s.time).cos(),
            stress: s.stress,
        })
        .collect();
    let row = LaosRow {
        amplitude: e0,
        harmonics: hs,
        i3_i1: hs[1].intensity() / i1,
        i5_i1: hs[2].intensity() / i1,
        elastic,
        viscous,
        t1_per_cycle: t1_window as f64 / p.cycles_per_block as f64,
        t1_total: performed.count(),
        cycles: r.cycles,
        converged: r.converged,
        last_change: r.last_change,
        last_cycle,
    };
    let finite = row
        .harmonics
        .iter()
        .flat_map(|h| [h.storage, h.loss])
        .chain([row.i3_i1, row.i5_i1, row.e3_e1(), row.v3_v1()])
        .chain(row.elastic)
        .chain(row.viscous)
        .all(f64::is_finite);
    if !finite {
        return Err(RheologyError::NonFinite(r.cycles));
    }
    Ok(row)
}

/// The amplitude at which `|G'_1/G'_lin - 1|` first reaches `threshold`
/// (e.g. 0.01), with `G'_lin = linear_storage` (the discrete linear
/// response, [`LaosResult::linear_discrete`]): between the two sampled
/// amplitudes that bracket the first crossing, interpolated linearly in
/// `(ln e0, ln d)` of the departure `d` (exact for the weakly nonlinear
/// `d ~ e0^2`), or linearly in `ln e0` when the lower departure is 0.
/// `None` when the departure never reaches the threshold, and when it has
/// already reached it at the smallest amplitude (no bracket: sweep lower).
pub fn onset_amplitude(rows: &[LaosRow], linear_storage: f64, threshold: f64) -> Option<f64> {
    let points: Vec<(f64, f64)> = rows.iter().map(|r| (r.amplitude, r.storage1())).collect();
    onset_of(&points, linear_storage, threshold)
}

/// [`onset_amplitude`] on `(amplitude, G'_1)` pairs.
pub fn onset_of(points: &[(f64, f64)], linear_storage: f64, threshold: f64) -> Option<f64> {
    if !(linear_storage.is_finite() && linear_storage != 0.0 && threshold > 0.0) {
        return None;
    }
    let mut pts: Vec<(f64, f64)> = points
        .iter()
        .filter(|(a, g)| a.is_finite() && *a > 0.0 && g.is_finite())
        .map(|&(a, g)| (a, (g / linear_storage - 1.0).abs()))
        .collect();
    pts.sort_by(|x, y| x.0.total_cmp(&y.0));
    let k = pts.iter().position(|&(_, d)| d >= threshold)?;
    if k == 0 {
        return None;
    }
    let ((a0, d0), (a1, d1)) = (pts[k - 1], pts[k]);
    let (l0, l1) = (a0.ln(), a1.ln());
    let f = if d0 > 0.0 {
        (threshold.ln() - d0.ln()) / (d1.ln() - d0.ln())
    } else {
        (threshold - d0) / (d1 - d0)
    };
    Some((l0 + f * (l1 - l0)).exp())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A power law `d = c e0^2` is interpolated exactly between bracketing
    /// samples; no bracket gives `None`.
    #[test]
    fn onset_is_interpolated_between_the_bracketing_amplitudes() {
        let (g, c) = (0.5, 4.0);
        // departure 4 e0^2 reaches 1% at e0 = 0.05; storage softens
        let pts: Vec<(f64, f64)> = [0.01, 0.02, 0.04, 0.08, 0.16]
            .iter()
            .map(|&a| (a, g * (1.0 - c * a * a)))
            .collect();
        let a = onset_of(&pts, g, 0.01).unwrap();
        assert!((a - 0.05).abs() < 1e-12, "{a}");
        // stiffening counts the same; the order of the rows does not matter
        let mut up: Vec<(f64, f64)> = pts
            .iter()
            .map(|&(a, _)| (a, g * (1.0 + c * a * a)))
            .collect();
        up.reverse();
        assert!((onset_of(&up, g, 0.01).unwrap() - 0.05).abs() < 1e-12);
        // a zero departure below: linear in ln e0
        let z = [(0.01, g), (0.1, g * 1.02)];
        let a = onset_of(&z, g, 0.01).unwrap();
        assert!((a - 0.01f64.sqrt() * 0.1f64.sqrt()).abs() < 1e-12, "{a}");
        // never departs / departs at the smallest amplitude
        assert_eq!(onset_of(&pts[..2], g, 0.01), None);
        assert_eq!(onset_of(&pts[3..], g, 0.01), None);
        assert_eq!(onset_of(&[], g, 0.01), None);
    }

    #[test]
    fn amplitudes_are_log_spaced_with_exact_ends() {
        let p = LaosParams {
            amplitude_min: 0.01,
            amplitude_max: 1.0 - 1e-9,
            points: 5,
            ..LaosParams::default()
        };
        let a = p.amplitudes();
        assert_eq!(a.len(), 5);
        assert_eq!((a[0], a[4]), (0.01, 1.0 - 1e-9));
        assert!((a[2] / a[1] - a[1] / a[0]).abs() < 1e-12);
        let one = LaosParams {
            amplitude_min: 0.1,
            amplitude_max: 0.1,
            points: 1,
            ..LaosParams::default()
        };
        assert_eq!(one.amplitudes(), vec![0.1]);
        assert!(one.validate().is_ok());
    }

    /// The TOML schema: every field defaults, unknown fields are refused.
    #[test]
    fn toml_schema_defaults_and_refuses_unknown_fields() {
        let p: LaosParams = toml::from_str("omega = 2.0\namplitude_max = 0.3\nt1 = {}").unwrap();
        assert_eq!(p.omega, 2.0);
        assert_eq!(p.amplitude_max, 0.3);
        assert_eq!(p.samples_per_cycle, 100);
        assert_eq!(p.t1, Some(T1Params::default()));
        let back: LaosParams = toml::from_str(&toml::to_string(&p).unwrap()).unwrap();
        assert_eq!(back, p);
        assert!(toml::from_str::<LaosParams>("amplitude = 0.1").is_err());
    }

    #[test]
    fn bad_parameters_are_refused() {
        let d = LaosParams::default();
        assert!(d.validate().is_ok());
        for (p, expect) in [
            (
                LaosParams {
                    omega: 0.0,
                    ..d.clone()
                },
                "frequency 0",
            ),
            (
                LaosParams {
                    amplitude_max: 1.5,
                    ..d.clone()
                },
                "amplitude_max < 1",
            ),
            (
                LaosParams {
                    amplitude_min: 0.6,
                    ..d.clone()
                },
                "amplitude_min <= amplitude_max",
            ),
            (
                LaosParams {
                    amplitude_min: 0.5,
                    ..d.clone()
                },
                "holds one value",
            ),
            (
                LaosParams {
                    samples_per_cycle: 10,
                    ..d.clone()
                },
                "samples per cycle 10",
            ),
            (
                LaosParams {
                    rel_tol: -1.0,
                    ..d.clone()
                },
                "relative tolerance -1",
            ),
            (
                LaosParams {
                    max_cycles: 5,
                    ..d.clone()
                },
                "max_cycles >= 2 blocks",
            ),
        ] {
            match p.validate() {
                Err(RheologyError::BadParameter(m)) => assert!(m.contains(expect), "{m}"),
                other => panic!("expected '{expect}', got {other:?}"),
            }
        }
    }
}
