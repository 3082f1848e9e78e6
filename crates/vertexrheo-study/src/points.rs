//! Expansion of a study into tissues and points, and sharding.
//!
//! The order is deterministic: families as listed, then `p0`, then
//! pre-deformations, then seeds; each tissue gives one point per mode.
//! Shards split by tissue (so a tissue is relaxed by one shard only), by
//! expected cost so that they finish together ([`super::plan`]).

use super::schema::{Study, TissueFamily};
use serde::{Deserialize, Serialize};
use vertexrheo::geometry::StrainMode;

/// One tissue of a study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TissueKey {
    /// Family name.
    pub family: String,
    /// Target shape index.
    pub p0: f64,
    /// Seed.
    pub seed: u64,
    /// Pre-deformation label (`uniaxial:0.95`) or none.
    pub predeform: Option<String>,
}

impl TissueKey {
    /// File-name id, e.g. `hex_p3.6000_s1` or `hex_p3.6000_s1_uniaxial-0.95`.
    pub fn id(&self) -> String {
        let mut s = format!("{}_p{:.4}_s{}", self.family, self.p0, self.seed);
        if let Some(pd) = &self.predeform {
            s.push('_');
            s.push_str(&pd.replace(':', "-"));
        }
        s
    }
}

/// One point: a tissue probed in one mode.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointKey {
    /// The tissue.
    pub tissue: TissueKey,
    /// Strain mode.
    pub mode: StrainMode,
}

impl PointKey {
    /// File-name id.
    pub fn id(&self) -> String {
        format!("{}_{}", self.tissue.id(), self.mode.name())
    }
}

/// A shard `K/N` (1-based `K`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This shard, 1..=count.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Shard {
    /// The whole study.
    pub const ALL: Shard = Shard { index: 1, count: 1 };

    /// Parse `K/N`.
    pub fn parse(s: &str) -> Result<Self, String> {
        let (k, n) = s
            .split_once('/')
            .ok_or_else(|| format!("shard '{s}' is not of the form K/N"))?;
        let k: usize = k
            .trim()
            .parse()
            .map_err(|_| format!("shard index '{k}' is not a whole number"))?;
        let n: usize = n
            .trim()
            .parse()
            .map_err(|_| format!("shard count '{n}' is not a whole number"))?;
        if n == 0 || k == 0 || k > n {
            return Err(format!("shard {k}/{n}: need 1 <= K <= N"));
        }
        Ok(Shard { index: k, count: n })
    }
}

/// Every tissue of the study, in order.
pub fn tissues(study: &Study) -> Vec<(TissueKey, &TissueFamily)> {
    let mut out = Vec::new();
    for fam in &study.tissues {
        let pds: Vec<Option<String>> = if fam.predeform.is_empty() {
            vec![None]
        } else {
            fam.predeform.iter().cloned().map(Some).collect()
        };
        for &p0 in &fam.p0 {
            for pd in &pds {
                for &seed in &fam.seeds {
                    out.push((
                        TissueKey {
                            family: fam.name.clone(),
                            p0,
                            seed,
                            predeform: pd.clone(),
                        },
                        fam,
                    ));
                }
            }
        }
    }
    out
}

/// Every point of the study, in order.
pub fn points(study: &Study) -> Vec<PointKey> {
    tissues(study)
        .into_iter()
        .flat_map(|(t, _)| {
            study.analysis.modes.iter().map(move |&mode| PointKey {
                tissue: t.clone(),
                mode,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_parse() {
        assert_eq!(Shard::parse("2/3").unwrap(), Shard { index: 2, count: 3 });
        assert!(Shard::parse("0/3").is_err());
        assert!(Shard::parse("4/3").is_err());
        assert!(Shard::parse("1-3").is_err());
    }
}
