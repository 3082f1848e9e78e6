//! Ensemble statistics: members grouped by tissue family, strain mode,
//! `p0` and pre-deformation, split into solid and fluid members by the
//! presence of non-trivial zero modes (as the paper does near the
//! transition), with the mean and the standard error of the mean per
//! frequency.

use super::compute::PointResult;
use serde::{Deserialize, Serialize};
use vertexrheo::geometry::StrainMode;
use vertexrheo::rheology::Phase;

/// Mean and standard error of a set of equal-length series.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeanSem {
    /// Mean per index.
    pub mean: Vec<f64>,
    /// Standard error of the mean (`sd / sqrt(n)`, sample sd with `n - 1`;
    /// 0 for a single member).
    pub sem: Vec<f64>,
    /// Sample standard deviation across the members (`n - 1`; 0 for a
    /// single member).
    pub sd: Vec<f64>,
}

/// Mean, SEM and standard deviation across `series` (all of the same
/// length).
pub fn mean_sem(series: &[&[f64]]) -> MeanSem {
    let n = series.len();
    let len = series.first().map(|s| s.len()).unwrap_or(0);
    let mut mean = vec![0.0; len];
    let mut sem = vec![0.0; len];
    let mut sd = vec![0.0; len];
    for i in 0..len {
        let m = series.iter().map(|s| s[i]).sum::<f64>() / n as f64;
        mean[i] = m;
        if n > 1 {
            let var = series.iter().map(|s| (s[i] - m).powi(2)).sum::<f64>() / (n - 1) as f64;
            sem[i] = (var / n as f64).sqrt();
            sd[i] = var.sqrt();
        }
    }
    MeanSem { mean, sem, sd }
}

/// One ensemble: the members of a group that share a phase.
#[derive(Debug, Clone)]
pub struct Ensemble<'a> {
    /// Family.
    pub family: String,
    /// Mode.
    pub mode: StrainMode,
    /// `p0`.
    pub p0: f64,
    /// Pre-deformation label.
    pub predeform: Option<String>,
    /// Phase of the members (`None`: unknown, systems above
    /// [`super::compute::PHASE_MAX_DOFS`]).
    pub phase: Option<Phase>,
    /// Members.
    pub members: Vec<&'a PointResult>,
    /// Number of members of the whole group (all phases).
    pub group_size: usize,
}

impl Ensemble<'_> {
    /// Frequencies (of the first member).
    pub fn omega(&self) -> &[f64] {
        &self.members[0].omega
    }
    /// Storage modulus statistics.
    pub fn storage(&self) -> MeanSem {
        mean_sem(
            &self
                .members
                .iter()
                .map(|m| m.storage.as_slice())
                .collect::<Vec<_>>(),
        )
    }
    /// Loss modulus statistics.
    pub fn loss(&self) -> MeanSem {
        mean_sem(
            &self
                .members
                .iter()
                .map(|m| m.loss.as_slice())
                .collect::<Vec<_>>(),
        )
    }
    /// Label such as `p0 = 3.80` (plus the pre-deformation and phase when
    /// relevant).
    pub fn label(&self) -> String {
        let mut s = format!("p0 = {:.3}", self.p0);
        if let Some(pd) = &self.predeform {
            s.push_str(&format!(", {pd}"));
        }
        if self.members.len() < self.group_size {
            if let Some(ph) = self.phase {
                s.push_str(&format!(" ({})", phase_name(ph)));
            }
        }
        s
    }
}

/// Name of a phase.
pub fn phase_name(p: Phase) -> &'static str {
    match p {
        Phase::Solid => "solid",
        Phase::Fluid => "fluid",
        Phase::Unstable => "unstable",
    }
}

/// Group points (given in study order) into ensembles, in study order.
pub fn ensembles(points: &[PointResult]) -> Vec<Ensemble<'_>> {
    let mut out: Vec<Ensemble> = Vec::new();
    for p in points.iter().filter(|p| p.failure.is_none()) {
        let k = &p.key;
        let same_group = |e: &Ensemble| {
            e.family == k.tissue.family
                && e.mode == k.mode
                && e.p0 == k.tissue.p0
                && e.predeform == k.tissue.predeform
        };
        match out.iter_mut().find(|e| same_group(e) && e.phase == p.phase) {
            Some(e) => e.members.push(p),
            None => {
                out.push(Ensemble {
                    family: k.tissue.family.clone(),
                    mode: k.mode,
                    p0: k.tissue.p0,
                    predeform: k.tissue.predeform.clone(),
                    phase: p.phase,
                    members: vec![p],
                    group_size: 0,
                });
            }
        }
    }
    // group sizes
    let sizes: Vec<usize> = out
        .iter()
        .map(|e| {
            out.iter()
                .filter(|o| {
                    o.family == e.family
                        && o.mode == e.mode
                        && o.p0 == e.p0
                        && o.predeform == e.predeform
                })
                .map(|o| o.members.len())
                .sum()
        })
        .collect();
    for (e, s) in out.iter_mut().zip(sizes) {
        e.group_size = s;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_and_sem_of_known_values() {
        let a = [1.0, 2.0];
        let b = [3.0, 2.0];
        let m = mean_sem(&[&a, &b]);
        assert_eq!(m.mean, vec![2.0, 2.0]);
        // sd of {1, 3} is sqrt(2); sem = sqrt(2)/sqrt(2) = 1
        assert!((m.sem[0] - 1.0).abs() < 1e-15);
        assert_eq!(m.sem[1], 0.0);
        assert!((m.sd[0] - 2f64.sqrt()).abs() < 1e-15);
        assert_eq!(m.sd[1], 0.0);
        assert_eq!(mean_sem(&[&a]).sem, vec![0.0, 0.0]);
        assert_eq!(mean_sem(&[&a]).sd, vec![0.0, 0.0]);
    }
}
