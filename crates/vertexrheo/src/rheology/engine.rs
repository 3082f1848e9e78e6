//! The time-stepping engine of the oscillatory protocol.
//!
//! # Protocol (paper, Model and Methods)
//!
//! Every time step first applies the affine increment
//! `F(e_{n+1}) F(e_n)^{-1}` to box and vertices, then makes one explicit
//! Euler step `r <- r + (dt/gamma) F(r)` of the overdamped dynamics.
//!
//! # Round-off
//!
//! At `e0 = 1e-7` the per-step strain increment (`~1e-9`) moves vertices by
//! amounts close to the resolution of their coordinates (`~1e-15` for
//! coordinates of order 10), and updating positions in place would
//! accumulate that error over `1e4`-`1e6` steps. The engine therefore keeps
//! the state as the exactly known strain `e` plus the small non-affine
//! displacement `w` in the *reference* frame, `r = F(e) (R + w)`, and never
//! forms absolute positions: the corner vectors of every cell are computed
//! as `F(e) (Q_k + w_k - w_0)` from reference corner vectors `Q_k` (of order
//! one, precomputed once). The Euler step becomes
//! `w <- w + (dt/gamma) F(e_{n+1})^{-1} f(F(e_{n+1})(R + w))`, which is the
//! paper's update written in reference coordinates (identical in exact
//! arithmetic). The stress is evaluated from these well-conditioned corner
//! vectors; the protocol subtracts the reference-state stress from every
//! sample (and a residual constant offset drops out of the block transform
//! over whole cycles).

//!
//! # Internal dissipation
//!
//! With internal dissipation ([`crate::model::dissipation`]) the Euler
//! step solves `D(r) V = F - beta de/dt` for the velocity `V` relative to
//! the affine flow (`rheology/viscous.rs`), with the strain rate of the step
//! `de/dt = (e_{n+1} - e_n)/dt` and `D`, `beta` at the state the forces are
//! evaluated in, and updates `w <- w + dt F^{-1} V`. The measured stress
//! adds the dissipative stress of that step's velocity to the elastic one,
//! in both sampling orders ([`OscillatoryEngine::dissipative_stress`]).
//! With substrate friction alone the step is the one above, unchanged.

use super::viscous::ViscousSolver;
use super::RheologyError;
use crate::geometry::{det, inverse, mat_mul, mat_vec, Mat2, StrainMode, Vec2};
use crate::model::kernel::cell_pass;
use crate::model::terms::{Model, MODEL};
use crate::model::CellParams;
use crate::tissue::Tissue;

/// Largest number of stress evaluations of one stress-controlled step
/// ([`OscillatoryEngine::step_at_stress`]).
pub const MAX_CONTROL_EVALUATIONS: usize = 30;

/// Residual of the stress control (`K A0`) below which an iteration that no
/// longer halves it is taken as the round-off of the stress evaluation and
/// accepted ([`OscillatoryEngine::step_at_stress`]).
pub const CONTROL_NOISE: f64 = 1e-12;

/// Smallest strain difference (relative to `1 + |e|`) from which the
/// stress control updates its slope by a secant.
const SECANT_MIN_STEP: f64 = 1e-9;

/// Oscillatory-strain integrator state (see the module docs).
#[derive(Debug, Clone)]
pub struct OscillatoryEngine {
    mode: StrainMode,
    offsets: Vec<usize>,
    vertex: Vec<u32>,
    q_ref: Vec<Vec2>,
    params: CellParams,
    volume0: f64,
    w: Vec<Vec2>,
    strain: f64,
    forces: Vec<Vec2>,
    q: Vec<Vec2>,
    u: Vec<Vec2>,
    friction: f64,
    viscous: Option<Box<ViscousSolver>>,
    corners: Vec<Vec2>,
}

impl OscillatoryEngine {
    /// Engine at strain 0 and zero non-affine displacement, with `t` as the
    /// reference state and `t.dissipation` as its dissipation. Fails only
    /// for invalid dissipation parameters (or a dissipation matrix that is
    /// not positive definite to round-off).
    pub fn new(t: &Tissue, mode: StrainMode) -> Result<Self, RheologyError> {
        let mut offsets = vec![0usize];
        let mut vertex = Vec::new();
        let mut q_ref = Vec::new();
        let mut max_m = 0;
        for cs in t.topology.cells() {
            let r0 = t.corner_position(cs[0]);
            for &c in cs {
                let r = t.corner_position(c);
                vertex.push(c.vertex);
                q_ref.push([r[0] - r0[0], r[1] - r0[1]]);
            }
            max_m = max_m.max(cs.len());
            offsets.push(vertex.len());
        }
        t.dissipation
            .validate()
            .map_err(|e| RheologyError::BadParameter(e.to_string()))?;
        let viscous = if t.dissipation.is_substrate_only() {
            None
        } else {
            Some(Box::new(ViscousSolver::new(
                t,
                &mode.generator(),
                &offsets,
                &vertex,
                &q_ref,
            )?))
        };
        let corners = if viscous.is_some() {
            q_ref.clone()
        } else {
            Vec::new()
        };
        Ok(OscillatoryEngine {
            mode,
            offsets,
            vertex,
            q_ref,
            params: t.params.clone(),
            volume0: t.pbox.area(),
            w: vec![[0.0; 2]; t.n_vertices()],
            strain: 0.0,
            forces: vec![[0.0; 2]; t.n_vertices()],
            q: vec![[0.0; 2]; max_m],
            u: vec![[0.0; 2]; max_m],
            friction: t.dissipation.friction,
            viscous,
            corners,
        })
    }

    /// Counters of the velocity solves of the internal dissipation (`None`
    /// with substrate friction alone).
    pub fn solve_stats(&self) -> Option<super::viscous::SolveStats> {
        self.viscous.as_ref().map(|v| v.stats())
    }

    /// Whether a velocity solve of the internal dissipation failed to
    /// converge (then the state is meaningless and the protocol stops).
    pub fn failed(&self) -> bool {
        self.viscous.as_ref().is_some_and(|v| v.failed())
    }

    /// The engine with its current strain set to `e` (after rebuilding it
    /// from a state at strain `e`, e.g. after a T1, so that the next step's
    /// strain rate is right).
    pub fn at_strain(mut self, e: f64) -> Self {
        self.strain = e;
        self
    }

    /// Current strain.
    pub fn strain(&self) -> f64 {
        self.strain
    }

    /// Non-affine displacement of every vertex in the reference frame.
    pub fn nonaffine(&self) -> &[Vec2] {
        &self.w
    }

    /// Number of vertices.
    /// Length of the shortest junction of the current state at strain `e`
    /// (`sqrt(A0)`), without building the tissue: the T1 check of the
    /// protocol.
    pub fn shortest_junction(&self, e: f64) -> f64 {
        let f = self.mode.gradient(e);
        let mut min2 = f64::INFINITY;
        for c in 0..self.offsets.len() - 1 {
            let (lo, hi) = (self.offsets[c], self.offsets[c + 1]);
            let corner = |k: usize| {
                let qr = self.q_ref[lo + k];
                let wk = self.w[self.vertex[lo + k] as usize];
                [qr[0] + wk[0], qr[1] + wk[1]]
            };
            let m = hi - lo;
            for k in 0..m {
                let (a, b) = (corner(k), corner((k + 1) % m));
                let d = mat_vec(&f, [b[0] - a[0], b[1] - a[1]]);
                min2 = min2.min(d[0] * d[0] + d[1] * d[1]);
            }
        }
        min2.sqrt()
    }

    pub fn n_vertices(&self) -> usize {
        self.w.len()
    }

    /// Apply the affine increment to strain `e_new`, then make one Euler
    /// step of length `dt`.
    pub fn step(&mut self, e_new: f64, dt: f64) {
        self.advance::<false>(e_new, dt);
    }

    /// Apply the affine increment to strain `e_new`, sample the conjugate
    /// stress of that state (before the displacement update, as the
    /// paper's code does), then make the Euler step as
    /// [`OscillatoryEngine::step`]. The forces and the stress come from the
    /// same kernel pass, so the update is identical to `step`'s.
    pub fn step_sampling_before(&mut self, e_new: f64, dt: f64) -> f64 {
        let s = self.advance::<true>(e_new, dt);
        self.mode.conjugate_stress(&s) + self.dissipative_stress()
    }

    /// The affine increment and Euler step of both steps; with `STRESS`, the
    /// stress tensor of the state before the update (else zero).
    #[inline(always)]
    fn advance<const STRESS: bool>(&mut self, e_new: f64, dt: f64) -> Mat2 {
        let e_old = self.strain;
        let s = self.prepare::<STRESS>(e_old, e_new, dt);
        self.update(dt);
        s
    }

    /// The affine increment from `e_old` to `e_new` and the forces of that
    /// state (with internal dissipation also the velocity of the step); `w`
    /// is not changed. With `STRESS`, the elastic stress tensor of the
    /// state (else zero).
    #[inline(always)]
    fn prepare<const STRESS: bool>(&mut self, e_old: f64, e_new: f64, dt: f64) -> Mat2 {
        self.strain = e_new;
        let f = self.mode.gradient(e_new);
        let s = self.kernel::<STRESS>(&f);
        if self.viscous.is_some() {
            let finv = inverse(&f).expect("the strain keeps the box non-degenerate");
            self.viscous_solve(&finv, (e_new - e_old) / dt);
        }
        s
    }

    /// The Euler update of `w` from the forces (or the velocity) of the
    /// state [`OscillatoryEngine::prepare`]d last.
    #[inline(always)]
    fn update(&mut self, dt: f64) {
        let finv = inverse(&self.mode.gradient(self.strain))
            .expect("the strain keeps the box non-degenerate");
        if let Some(vs) = self.viscous.as_ref() {
            for (i, w) in self.w.iter_mut().enumerate() {
                let d = mat_vec(&finv, vs.velocity(i));
                w[0] += dt * d[0];
                w[1] += dt * d[1];
            }
            return;
        }
        let c = dt / self.friction;
        for (w, fv) in self.w.iter_mut().zip(&self.forces) {
            let d = mat_vec(&finv, *fv);
            w[0] += c * d[0];
            w[1] += c * d[1];
        }
    }

    /// Stress control (the creep protocol): choose the strain `e` of the
    /// next step so that the stress it measures, the conjugate stress of
    /// the strained state before the update plus the dissipative stress of
    /// the step (the `before` sample of [`OscillatoryEngine::step_sampling_before`]),
    /// equals `target` within `tol` (`K A0`; or, below [`CONTROL_NOISE`],
    /// when an iteration no longer halves the residual), then make the
    /// Euler step.
    /// Newton iteration from `guess` with the derivative `slope`
    /// (`d sigma/d e` at fixed `w`, `K A0`), which is updated by the secant
    /// of the iterates and carried to the next step; in the linear regime
    /// the stress is affine in `e` and one correction suffices. Returns the
    /// measured stress and the number of stress evaluations; fails with
    /// [`RheologyError::StressControl`] after
    /// [`MAX_CONTROL_EVALUATIONS`].
    pub fn step_at_stress(
        &mut self,
        target: f64,
        guess: f64,
        slope: &mut f64,
        tol: f64,
        dt: f64,
    ) -> Result<(f64, usize), RheologyError> {
        let e_old = self.strain;
        let mut e = guess;
        let mut g = self.trial_stress(e_old, e, dt) - target;
        let mut evaluations = 1;
        while g.is_nan() || g.abs() > tol {
            if evaluations >= MAX_CONTROL_EVALUATIONS
                || !g.is_finite()
                || !(slope.is_finite() && *slope != 0.0)
            {
                self.strain = e_old;
                return Err(RheologyError::StressControl {
                    residual: g,
                    tolerance: tol,
                    evaluations,
                });
            }
            let e_next = e - g / *slope;
            let g_next = self.trial_stress(e_old, e_next, dt) - target;
            evaluations += 1;
            // the secant only from strains far enough apart that the
            // round-off of the stresses does not decide it
            let secant = (g_next - g) / (e_next - e);
            if secant.is_finite()
                && secant != 0.0
                && (e_next - e).abs() > SECANT_MIN_STEP * (1.0 + e.abs())
            {
                *slope = secant;
            }
            // no longer halving the residual at the round-off of a stress
            // evaluation: as close as the arithmetic resolves
            let stalled = g_next.abs() > 0.5 * g.abs() && g_next.abs() <= CONTROL_NOISE;
            if stalled && g_next.abs() > g.abs() {
                // keep the better iterate: its forces again for the update
                g = self.trial_stress(e_old, e, dt) - target;
                evaluations += 1;
                break;
            }
            e = e_next;
            g = g_next;
            if stalled {
                break;
            }
        }
        self.update(dt);
        Ok((g + target, evaluations))
    }

    /// The stress a step from `e_old` to strain `e` would measure (the
    /// `before` sample), leaving `w` unchanged (`K A0`).
    pub fn trial_stress(&mut self, e_old: f64, e: f64, dt: f64) -> f64 {
        let s = self.prepare::<true>(e_old, e, dt);
        self.mode.conjugate_stress(&s) + self.dissipative_stress()
    }

    /// The velocity solve of the internal dissipation (module docs) at the
    /// state whose forces and corners the last kernel pass wrote.
    #[inline(never)]
    fn viscous_solve(&mut self, finv: &Mat2, rate: f64) {
        // the strain increment at the current state acts on deformed
        // corners: generator dF/de F^-1
        let g = mat_mul(&self.mode.generator(), finv);
        let vs = self
            .viscous
            .as_mut()
            .expect("called with internal dissipation");
        vs.solve(
            &g,
            &self.offsets,
            &self.vertex,
            &self.corners,
            &self.forces,
            rate,
        );
    }

    /// Dissipative conjugate stress of the last step (`K A0`, 0 with
    /// substrate friction alone, which does not enter the tissue stress):
    /// `(1/(c V)) sum_r g_r a_r dq_r/dt`.
    pub fn dissipative_stress(&self) -> f64 {
        match &self.viscous {
            None => 0.0,
            Some(vs) => {
                let v = self.volume0 * det(&self.mode.gradient(self.strain));
                vs.virial() / (self.mode.virial_factor() * v)
            }
        }
    }

    /// Measured conjugate stress of the mode in the current state (units
    /// `K A0`, tension positive): the elastic virial `(1/V) dE/d(strain)`
    /// plus the [`OscillatoryEngine::dissipative_stress`] of the last step.
    pub fn stress(&mut self) -> f64 {
        self.elastic_stress() + self.dissipative_stress()
    }

    /// Elastic conjugate stress of the current state (`K A0`).
    pub fn elastic_stress(&mut self) -> f64 {
        let f = self.mode.gradient(self.strain);
        let s = self.kernel::<true>(&f);
        self.mode.conjugate_stress(&s)
    }

    /// Forces of the current state (after a [`OscillatoryEngine::stress`] or
    /// at the strain of the last step, before the displacement update).
    pub fn forces(&self) -> &[Vec2] {
        &self.forces
    }

    /// Forces (into `self.forces`) and stress tensor at deformation
    /// gradient `f` of the state `F (R + w)`, from the same per-cell kernel
    /// as the tissue's force loop ([`crate::model::energy`]).
    fn kernel<const STRESS: bool>(&mut self, f: &Mat2) -> Mat2 {
        for fv in self.forces.iter_mut() {
            *fv = [0.0; 2];
        }
        let mut virial = [0.0; 3];
        for c in 0..self.offsets.len() - 1 {
            let (lo, hi) = (self.offsets[c], self.offsets[c + 1]);
            let m = hi - lo;
            let vs = &self.vertex[lo..hi];
            let w0 = self.w[vs[0] as usize];
            // with internal dissipation the corners are kept for the
            // velocity solve of the same step (`viscous_solve`)
            let q = if self.corners.is_empty() {
                &mut self.q[..m]
            } else {
                &mut self.corners[lo..hi]
            };
            for k in 0..m {
                let wk = self.w[vs[k] as usize];
                let qr = self.q_ref[lo + k];
                q[k] = mat_vec(f, [qr[0] + (wk[0] - w0[0]), qr[1] + (wk[1] - w0[1])]);
            }
            cell_pass::<STRESS, Model>(
                &MODEL,
                &self.params,
                c,
                q,
                &mut self.u[..m],
                |k| vs[k] as usize,
                &mut self.forces,
                &mut virial,
            );
        }
        if STRESS {
            let v = self.volume0 * det(f);
            let [sxx, sxy, syy] = virial;
            [[sxx / v, sxy / v], [sxy / v, syy / v]]
        } else {
            [[0.0; 2]; 2]
        }
    }
}
