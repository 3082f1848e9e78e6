//! Where a family's fluid fraction crosses 1/2: the ensemble's rigidity
//! transition `p_c`, and what the sampled `p0` values allow one to say about
//! it.
//!
//! The rows of a family (one per sampled `p0`, pre-deformation fixed) are
//! read in increasing `p0`; the crossing is the first pair of neighbouring
//! rows with fluid fractions `f_a < 1/2 <= f_b`.
//! - If at least one of the two is a **mixed** ensemble (`0 < f < 1`), `p_c`
//!   is interpolated linearly between them ([`Transition::Interpolated`]),
//!   with a bootstrap error: the members of every row are resampled with
//!   replacement ([`BOOTSTRAP_RESAMPLES`] times, a fixed seed, so reports
//!   are reproducible) and the standard deviation of the resampled
//!   interpolated values is reported.
//! - If the pair goes from all solid to all fluid, the sampling has not
//!   resolved the transition: only the bracket is reported
//!   ([`Transition::Bracketed`]), never a number interpolated across the gap.
//! - If the first sampled row is already at least half fluid, `p_c` is at or
//!   below it ([`Transition::AtOrBelow`]); if no row reaches 1/2, it is above
//!   the last ([`Transition::Above`]).

use super::merge::PhaseRow;
use rand::{Rng, SeedableRng};

/// Bootstrap resamples of [`transition`]'s error.
pub const BOOTSTRAP_RESAMPLES: usize = 1000;

/// A family's transition, as far as its sampling resolves it.
#[derive(Debug, Clone, PartialEq)]
pub enum Transition {
    /// Interpolated between two neighbouring rows, one of them mixed.
    Interpolated {
        /// The interpolated `p0` of fluid fraction 1/2.
        p_c: f64,
        /// Bootstrap standard deviation over members (`None` if fewer than
        /// half of the resamples have a resolved crossing).
        error: Option<f64>,
        /// `(p0, fluid fraction)` of the row below.
        below: (f64, f64),
        /// `(p0, fluid fraction)` of the row above.
        above: (f64, f64),
    },
    /// Between an all-solid row and the next, all-fluid row.
    Bracketed {
        /// `p0` of the all-solid row.
        below: f64,
        /// `p0` of the all-fluid row.
        above: f64,
    },
    /// The first row (this `p0`) is already at least half fluid.
    AtOrBelow(f64),
    /// No row reaches 1/2; the last row's `p0`.
    Above(f64),
}

impl Transition {
    /// The interpolated `p_c`, when the sampling resolves one.
    pub fn value(&self) -> Option<f64> {
        match self {
            Transition::Interpolated { p_c, .. } => Some(*p_c),
            _ => None,
        }
    }

    /// One sentence for reports (`p_c = 3.893 ± 0.004 (interpolated ...)`).
    pub fn describe(&self) -> String {
        match self {
            Transition::Interpolated {
                p_c,
                error,
                below,
                above,
            } => {
                let err = match error {
                    Some(e) => format!(" ± {e:.3} (bootstrap over members)"),
                    None => String::new(),
                };
                format!(
                    "p_c ≈ {p_c:.3}{err}, interpolated between p0 = {} (fluid fraction {:.2}) and {} ({:.2})",
                    below.0, below.1, above.0, above.1
                )
            }
            Transition::Bracketed { below, above } => format!(
                "p_c between {below} (all solid) and {above} (all fluid); no mixed ensemble was sampled in between, so no value is interpolated"
            ),
            Transition::AtOrBelow(p) => {
                format!("p_c ≤ {p}: the lowest sampled p0 is already at least half fluid")
            }
            Transition::Above(p) => {
                format!("p_c > {p}: no sampled p0 is half fluid")
            }
        }
    }
}

/// `(p0, members, fluid)` of a family's rows, in increasing `p0`.
fn family_rows(
    rows: &[PhaseRow],
    family: &str,
    predeform: &Option<String>,
) -> Vec<(f64, usize, usize)> {
    let mut sel: Vec<(f64, usize, usize)> = rows
        .iter()
        .filter(|r| r.family == family && &r.predeform == predeform && r.members > 0)
        .map(|r| (r.p0, r.members, r.fluid))
        .collect();
    sel.sort_by(|a, b| a.0.total_cmp(&b.0));
    sel
}

/// The crossing of rows given as `(p0, fluid fraction)`.
fn crossing(rows: &[(f64, f64)]) -> Option<Transition> {
    let first = rows.first()?;
    if first.1 >= 0.5 {
        return Some(Transition::AtOrBelow(first.0));
    }
    for w in rows.windows(2) {
        let ((pa, a), (pb, b)) = (w[0], w[1]);
        if a < 0.5 && b >= 0.5 {
            if a == 0.0 && b == 1.0 {
                return Some(Transition::Bracketed {
                    below: pa,
                    above: pb,
                });
            }
            return Some(Transition::Interpolated {
                p_c: pa + (0.5 - a) / (b - a) * (pb - pa),
                error: None,
                below: (pa, a),
                above: (pb, b),
            });
        }
    }
    rows.last().map(|r| Transition::Above(r.0))
}

/// The transition of `family` (with pre-deformation `predeform`) from the
/// phase table; `None` if the family has no row with a known phase.
pub fn transition(
    rows: &[PhaseRow],
    family: &str,
    predeform: &Option<String>,
) -> Option<Transition> {
    let sel = family_rows(rows, family, predeform);
    let fractions: Vec<(f64, f64)> = sel
        .iter()
        .map(|&(p, n, k)| (p, k as f64 / n as f64))
        .collect();
    let mut t = crossing(&fractions)?;
    if let Transition::Interpolated { error, .. } = &mut t {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0);
        let mut values = Vec::with_capacity(BOOTSTRAP_RESAMPLES);
        let mut resampled = fractions.clone();
        for _ in 0..BOOTSTRAP_RESAMPLES {
            for (r, &(_, n, k)) in resampled.iter_mut().zip(&sel) {
                let fluid = (0..n).filter(|_| rng.gen_range(0..n) < k).count();
                r.1 = fluid as f64 / n as f64;
            }
            if let Some(v) = crossing(&resampled).and_then(|c| c.value()) {
                values.push(v);
            }
        }
        if 2 * values.len() >= BOOTSTRAP_RESAMPLES {
            let m = values.iter().sum::<f64>() / values.len() as f64;
            let var =
                values.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (values.len() - 1) as f64;
            *error = Some(var.sqrt());
        }
    }
    Some(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(p0: f64, members: usize, fluid: usize) -> PhaseRow {
        PhaseRow {
            family: "f".into(),
            p0,
            predeform: None,
            members,
            fluid,
            unstable: 0,
        }
    }

    /// Issue 14: a family sampled only at 3.80 (all solid) and 3.99 (all
    /// fluid) printed "p0 ≈ 3.895", a number interpolated across the gap.
    #[test]
    fn transition_is_not_interpolated_across_an_unresolved_gap() {
        let rows = [row(3.80, 10, 0), row(3.99, 10, 10)];
        let t = transition(&rows, "f", &None).unwrap();
        assert_eq!(
            t,
            Transition::Bracketed {
                below: 3.80,
                above: 3.99
            }
        );
        assert_eq!(t.value(), None);
        assert!(t.describe().contains("between 3.8 (all solid) and 3.99"));
    }

    #[test]
    fn transition_is_interpolated_next_to_a_mixed_ensemble_with_an_error() {
        let rows = [
            row(3.86, 10, 0),
            row(3.88, 10, 2),
            row(3.90, 10, 7),
            row(3.92, 10, 10),
        ];
        let t = transition(&rows, "f", &None).unwrap();
        let Transition::Interpolated {
            p_c,
            error,
            below,
            above,
        } = t
        else {
            panic!("{t:?}")
        };
        // 3.88 + (0.5 - 0.2)/(0.7 - 0.2) * 0.02
        assert!((p_c - 3.892).abs() < 1e-12, "{p_c}");
        assert_eq!((below, above), ((3.88, 0.2), (3.90, 0.7)));
        // binomial noise of 10 members: a few thousandths
        let e = error.unwrap();
        assert!(e > 1e-3 && e < 2e-2, "{e}");
        // reproducible
        assert_eq!(transition(&rows, "f", &None).unwrap(), t);
    }

    #[test]
    fn transition_outside_the_sampled_range_is_a_bound() {
        let low = [row(3.70, 4, 2), row(3.80, 4, 4)];
        assert_eq!(
            transition(&low, "f", &None),
            Some(Transition::AtOrBelow(3.70))
        );
        let high = [row(3.70, 4, 0), row(3.80, 4, 1)];
        assert_eq!(transition(&high, "f", &None), Some(Transition::Above(3.80)));
        assert_eq!(transition(&high, "other", &None), None);
    }
}
