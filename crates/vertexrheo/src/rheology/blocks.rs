//! Block Fourier analysis of the stress signal (paper, Model and Methods and
//! SI "Approach of the response stress towards the steady state").
//!
//! The signal is cut into blocks of a whole number of cycles (3 by
//! default); within each block the sampled stress and strain are
//! transformed at the driving frequency,
//! `x~_n = (1/M) sum_{k in block n} x(t_k) e^{-i omega t_k}` (`M` samples),
//! and `G*_n = tau~_n / e~_n`. With this sign `Im G* = G'' >= 0` for
//! `e = e0 sin(omega t)`. The paper prints `e^{+i omega t}`, which gives the
//! complex conjugate `G' - i G''` ([`BlockFourier::paper_convention`]
//! reproduces it; see `docs/paper-notes.md, "Rheology"`).
//!
//! Samples are equally spaced in phase over whole cycles, so a constant
//! offset of the stress (the reference stress, or a static drift from a
//! residual force) drops out of the transform exactly.

use super::C64;
use serde::{Deserialize, Serialize};

/// The estimate of one block.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BlockEstimate {
    /// Block number (1-based, as in the paper).
    pub block: usize,
    /// Storage modulus `Re G*_n` (`K A0`).
    pub storage: f64,
    /// Loss modulus `Im G*_n` (`K A0`).
    pub loss: f64,
    /// `|G*_n - G*_{n-1}| / |G*_n|` (absent for the first block).
    pub rel_change: Option<f64>,
}

impl BlockEstimate {
    /// `G*_n` as a complex number.
    pub fn modulus(&self) -> C64 {
        C64::new(self.storage, self.loss)
    }
}

/// Accumulates samples and closes a block every `samples_per_block` samples.
#[derive(Debug, Clone)]
pub struct BlockFourier {
    samples_per_block: usize,
    sign: f64,
    count: usize,
    stress: C64,
    strain: C64,
    blocks: Vec<BlockEstimate>,
}

impl BlockFourier {
    /// Transform with `e^{-i omega t}` (the convention giving `G'' >= 0`).
    pub fn new(samples_per_block: usize) -> Self {
        Self::with_sign(samples_per_block, -1.0)
    }

    /// Transform with the paper's printed `e^{+i omega t}`: the resulting
    /// `G*` is the complex conjugate of the physical one.
    pub fn paper_convention(samples_per_block: usize) -> Self {
        Self::with_sign(samples_per_block, 1.0)
    }

    fn with_sign(samples_per_block: usize, sign: f64) -> Self {
        assert!(samples_per_block > 0, "a block needs at least one sample");
        BlockFourier {
            samples_per_block,
            sign,
            count: 0,
            stress: C64::new(0.0, 0.0),
            strain: C64::new(0.0, 0.0),
            blocks: Vec::new(),
        }
    }

    /// Add a sample at phase `omega t` (radians) of strain and stress (the
    /// stress may include a constant offset). Returns the new block estimate
    /// when this sample closes a block.
    pub fn push(&mut self, phase: f64, strain: f64, stress: f64) -> Option<BlockEstimate> {
        let (s, c) = (self.sign * phase).sin_cos();
        let w = C64::new(c, s);
        self.stress += w * stress;
        self.strain += w * strain;
        self.count += 1;
        if self.count < self.samples_per_block {
            return None;
        }
        let g = self.stress / self.strain;
        let rel_change = self
            .blocks
            .last()
            .map(|b| (g - b.modulus()).norm() / g.norm());
        let est = BlockEstimate {
            block: self.blocks.len() + 1,
            storage: g.re,
            loss: g.im,
            rel_change,
        };
        self.blocks.push(est);
        self.count = 0;
        self.stress = C64::new(0.0, 0.0);
        self.strain = C64::new(0.0, 0.0);
        Some(est)
    }

    /// All closed blocks.
    pub fn blocks(&self) -> &[BlockEstimate] {
        &self.blocks
    }

    /// The last closed block.
    pub fn last(&self) -> Option<&BlockEstimate> {
        self.blocks.last()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `e = e0 sin`, `tau = e0 (G' sin + G'' cos) + offset`: the transform
    /// recovers `G' + i G''`, the paper's sign gives `G' - i G''`.
    #[test]
    fn recovers_storage_and_loss_and_paper_sign() {
        let (g1, g2, e0) = (0.7, 0.25, 1e-7);
        let m = 25;
        let mut ours = BlockFourier::new(3 * m);
        let mut paper = BlockFourier::paper_convention(3 * m);
        for k in 1..=6 * m {
            let th = 2.0 * std::f64::consts::PI * k as f64 / m as f64;
            let e = e0 * th.sin();
            let tau = 0.3 + e0 * (g1 * th.sin() + g2 * th.cos());
            ours.push(th, e, tau);
            paper.push(th, e, tau);
        }
        assert_eq!(ours.blocks().len(), 2);
        let b = ours.last().unwrap();
        assert!((b.storage - g1).abs() < 1e-8 && (b.loss - g2).abs() < 1e-8);
        assert!(b.rel_change.unwrap() < 1e-8);
        let p = paper.last().unwrap();
        assert!((p.storage - g1).abs() < 1e-8 && (p.loss + g2).abs() < 1e-8);
    }
}
