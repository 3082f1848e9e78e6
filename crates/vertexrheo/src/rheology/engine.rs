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
//!
//! # Force assembly
//!
//! The forces of a step are three passes over arrays built once at
//! construction: every junction's length and unit vector from its reference
//! vector `D_j` (`F (D_j + w_b - w_a)`, once for both of its cells), the
//! per-cell kernel ([`crate::model::kernel`], the one of the tissue's force
//! loop) reading them and writing the force of each corner, and a gather of
//! every vertex's corner forces in a fixed order. Large tilings run the
//! passes on the current rayon pool; every quantity is computed by the same
//! arithmetic in the same order whatever the number of threads (the cells'
//! virial is summed over a fixed binary split of the cells), so the results
//! are bitwise identical across thread counts.

use super::viscous::ViscousSolver;
use super::RheologyError;
use crate::geometry::{det, inverse, mat_mul, mat_vec, Mat2, StrainMode, Vec2};
use crate::model::kernel::{cell_pass, edge_measures, CellEdges};
use crate::model::terms::{Model, MODEL};
use crate::model::{CellParams, MAX_SIDES};
use crate::tissue::Tissue;
use rayon::prelude::*;
use std::collections::HashMap;
use std::time::{Duration, Instant};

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

/// Smallest number of cells from which the force passes run on the
/// current rayon pool (below it the fork-join costs more than it saves).
pub const PARALLEL_MIN_CELLS: usize = 1024;

/// Cells of one leaf of the fixed binary split of the cell pass.
const CELL_LEAF: usize = 64;

/// Junctions (and vertices) of one parallel chunk.
const CHUNK: usize = 512;

/// Wall time of the phases of the steps made by
/// [`OscillatoryEngine::step_profiled`], accumulated.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StepProfile {
    /// Steps without a stress sample.
    pub force_steps: usize,
    /// Time of their force evaluation (junction, cell and gather passes).
    pub force: Duration,
    /// Steps with a stress sample (the `before` order).
    pub stress_steps: usize,
    /// Time of their force and stress evaluation.
    pub force_and_stress: Duration,
    /// Time of the displacement updates of all steps.
    pub update: Duration,
}

/// The junctions of the cells, each once (structure of arrays): edge `a ->
/// b` with reference vector `d` (from the corner of `a` to the corner of
/// `b`), and per step its length and unit vector `[l, ux, uy]` and, for a
/// stress evaluation, `e (x) e / l`.
#[derive(Debug, Clone)]
struct Junctions {
    a: Vec<u32>,
    b: Vec<u32>,
    d: Vec<Vec2>,
    measures: Vec<[f64; 3]>,
    tensor: Vec<[f64; 3]>,
}

/// One chunk of the junction pass's outputs (measures, tensors).
type JunctionChunk<'a> = (&'a mut [[f64; 3]], &'a mut [[f64; 3]]);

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
    friction: f64,
    viscous: Option<Box<ViscousSolver>>,
    corners: Vec<Vec2>,
    junctions: Junctions,
    /// Junction of the edge from corner `k` to `k + 1` of every cell, and
    /// `+1` if the cell traverses it `a -> b`, `-1` if `b -> a`.
    corner_junction: Vec<u32>,
    corner_sign: Vec<f64>,
    /// The negated force of every corner (written by the cell pass).
    corner_force: Vec<Vec2>,
    /// The corners of every vertex, ascending (`vertex_corners[
    /// vertex_offsets[i]..vertex_offsets[i + 1]]`).
    vertex_offsets: Vec<u32>,
    vertex_corners: Vec<u32>,
}

/// The edge measures of one cell read from the junction pass.
struct JunctionEdges<'a> {
    junction: &'a [u32],
    sign: &'a [f64],
    measures: &'a [[f64; 3]],
    tensor: &'a [[f64; 3]],
}

impl CellEdges for JunctionEdges<'_> {
    #[inline(always)]
    fn edge(&self, k: usize) -> (f64, Vec2) {
        let [l, ux, uy] = self.measures[self.junction[k] as usize];
        let s = self.sign[k];
        (l, [s * ux, s * uy])
    }

    #[inline(always)]
    fn tensor(&self, k: usize) -> [f64; 3] {
        self.tensor[self.junction[k] as usize]
    }
}

/// The read-only inputs of the cell pass at one deformation gradient.
struct CellPass<'a> {
    f: Mat2,
    offsets: &'a [usize],
    vertex: &'a [u32],
    q_ref: &'a [Vec2],
    w: &'a [Vec2],
    params: &'a CellParams,
    corner_junction: &'a [u32],
    corner_sign: &'a [f64],
    measures: &'a [[f64; 3]],
    tensor: &'a [[f64; 3]],
}

impl CellPass<'_> {
    /// Cells `lo..hi`, with internal dissipation keeping their corners in
    /// `corners` (else empty; starting at the first corner of cell `lo`);
    /// returns their virial with `STRESS`. Without `SCATTER` (parallel)
    /// the corners' negated forces go to `out` (starting at the first
    /// corner of cell `lo`) for the gather per vertex; with `SCATTER`
    /// (serial) they are subtracted from the zeroed forces `out` of all
    /// vertices at once, in cell order, which is the order of the gather:
    /// the same arithmetic. Split in halves down to [`CELL_LEAF`] cells
    /// whether or not the halves run in parallel, so the virial is the same
    /// for every thread count.
    fn run<const STRESS: bool, const SCATTER: bool>(
        &self,
        lo: usize,
        hi: usize,
        out: &mut [Vec2],
        corners: &mut [Vec2],
    ) -> [f64; 3] {
        if hi - lo > CELL_LEAF {
            let mid = lo + (hi - lo) / 2;
            let n = self.offsets[mid] - self.offsets[lo];
            let (cl, cr) = if corners.is_empty() {
                (&mut [][..], &mut [][..])
            } else {
                corners.split_at_mut(n)
            };
            let (a, b) = if SCATTER {
                (
                    self.run::<STRESS, SCATTER>(lo, mid, out, cl),
                    self.run::<STRESS, SCATTER>(mid, hi, out, cr),
                )
            } else {
                let (fl, fr) = out.split_at_mut(n);
                rayon::join(
                    || self.run::<STRESS, SCATTER>(lo, mid, fl, cl),
                    || self.run::<STRESS, SCATTER>(mid, hi, fr, cr),
                )
            };
            return [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
        }
        let base = self.offsets[lo];
        let mut virial = [0.0; 3];
        let mut q_buf = [[0.0; 2]; MAX_SIDES];
        let mut u = [[0.0; 2]; MAX_SIDES];
        let f = &self.f;
        for c in lo..hi {
            let (clo, chi) = (self.offsets[c], self.offsets[c + 1]);
            let m = chi - clo;
            let vs = &self.vertex[clo..chi];
            let qr = &self.q_ref[clo..chi];
            let w0 = self.w[vs[0] as usize];
            // with internal dissipation the corners are kept for the
            // velocity solve of the same step (`viscous_solve`)
            let q = if corners.is_empty() {
                &mut q_buf[..m]
            } else {
                &mut corners[clo - base..chi - base]
            };
            for ((qk, &v), r) in q.iter_mut().zip(vs).zip(qr) {
                let wk = self.w[v as usize];
                *qk = mat_vec(f, [r[0] + (wk[0] - w0[0]), r[1] + (wk[1] - w0[1])]);
            }
            let edges = JunctionEdges {
                junction: &self.corner_junction[clo..chi],
                sign: &self.corner_sign[clo..chi],
                measures: self.measures,
                tensor: self.tensor,
            };
            if SCATTER {
                cell_pass::<STRESS, Model, _>(
                    &MODEL,
                    self.params,
                    c,
                    q,
                    &edges,
                    &mut u[..m],
                    |k, g| {
                        let fv = &mut out[vs[k] as usize];
                        fv[0] -= g[0];
                        fv[1] -= g[1];
                    },
                    &mut virial,
                );
            } else {
                let cf = &mut out[clo - base..chi - base];
                cell_pass::<STRESS, Model, _>(
                    &MODEL,
                    self.params,
                    c,
                    q,
                    &edges,
                    &mut u[..m],
                    |k, g| cf[k] = g,
                    &mut virial,
                );
            }
        }
        virial
    }
}

/// The junction pass over one chunk: lengths and unit vectors (and with
/// `STRESS` the tensors) of junctions `lo..` at deformation gradient `f`.
/// The edge vectors are gathered first, so that the square roots and
/// divisions run in a loop the compiler vectorises.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn junction_chunk<const STRESS: bool>(
    f: &Mat2,
    lo: usize,
    a: &[u32],
    b: &[u32],
    d: &[Vec2],
    w: &[Vec2],
    measures: &mut [[f64; 3]],
    tensor: &mut [[f64; 3]],
) {
    let n = measures.len();
    let mut e = [[0.0; 2]; CHUNK];
    let e = &mut e[..n];
    for (((ei, &a), &b), d) in e
        .iter_mut()
        .zip(&a[lo..lo + n])
        .zip(&b[lo..lo + n])
        .zip(&d[lo..lo + n])
    {
        let (wa, wb) = (w[a as usize], w[b as usize]);
        *ei = mat_vec(f, [d[0] + (wb[0] - wa[0]), d[1] + (wb[1] - wa[1])]);
    }
    for (m, ei) in measures.iter_mut().zip(e.iter()) {
        let (l, u, _) = edge_measures::<false>(*ei);
        *m = [l, u[0], u[1]];
    }
    if STRESS {
        for (t, ei) in tensor.iter_mut().zip(e.iter()) {
            *t = edge_measures::<true>(*ei).2;
        }
    }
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
        let mut junctions = Junctions {
            a: Vec::new(),
            b: Vec::new(),
            d: Vec::new(),
            measures: Vec::new(),
            tensor: Vec::new(),
        };
        let mut corner_junction = Vec::new();
        let mut corner_sign = Vec::new();
        // directed edge (from vertex, to vertex, image of `to` relative to
        // `from`) -> junction
        let mut directed: HashMap<(u32, u32, [i32; 2]), u32> = HashMap::new();
        for cs in t.topology.cells() {
            let r0 = t.corner_position(cs[0]);
            for (k, &c) in cs.iter().enumerate() {
                let r = t.corner_position(c);
                vertex.push(c.vertex);
                q_ref.push([r[0] - r0[0], r[1] - r0[1]]);
                let n = cs[(k + 1) % cs.len()];
                let s = [n.shift[0] - c.shift[0], n.shift[1] - c.shift[1]];
                if let Some(&j) = directed.get(&(n.vertex, c.vertex, [-s[0], -s[1]])) {
                    corner_junction.push(j);
                    corner_sign.push(-1.0);
                } else {
                    let j = junctions.a.len() as u32;
                    directed.insert((c.vertex, n.vertex, s), j);
                    let (ra, rb) = (
                        t.positions[c.vertex as usize],
                        t.positions[n.vertex as usize],
                    );
                    let o = t.pbox.image(s);
                    junctions.a.push(c.vertex);
                    junctions.b.push(n.vertex);
                    junctions
                        .d
                        .push([rb[0] - ra[0] + o[0], rb[1] - ra[1] + o[1]]);
                    corner_junction.push(j);
                    corner_sign.push(1.0);
                }
            }
            offsets.push(vertex.len());
        }
        let nj = junctions.a.len();
        junctions.measures = vec![[0.0; 3]; nj];
        junctions.tensor = vec![[0.0; 3]; nj];
        let mut vertex_offsets = vec![0u32; t.n_vertices() + 1];
        for &v in &vertex {
            vertex_offsets[v as usize + 1] += 1;
        }
        for i in 0..t.n_vertices() {
            vertex_offsets[i + 1] += vertex_offsets[i];
        }
        let mut fill = vertex_offsets.clone();
        let mut vertex_corners = vec![0u32; vertex.len()];
        for (k, &v) in vertex.iter().enumerate() {
            vertex_corners[fill[v as usize] as usize] = k as u32;
            fill[v as usize] += 1;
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
            q_ref,
            params: t.params.clone(),
            volume0: t.pbox.area(),
            w: vec![[0.0; 2]; t.n_vertices()],
            strain: 0.0,
            forces: vec![[0.0; 2]; t.n_vertices()],
            friction: t.dissipation.friction,
            viscous,
            corners,
            corner_force: vec![[0.0; 2]; vertex.len()],
            junctions,
            corner_junction,
            corner_sign,
            vertex_offsets,
            vertex_corners,
            offsets,
            vertex,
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

    /// Length of the shortest junction of the current state at strain `e`
    /// (`sqrt(A0)`), without building the tissue: the T1 check of the
    /// protocol.
    pub fn shortest_junction(&self, e: f64) -> f64 {
        let f = self.mode.gradient(e);
        let j = &self.junctions;
        let mut min2 = f64::INFINITY;
        for ((&a, &b), d) in j.a.iter().zip(&j.b).zip(&j.d) {
            let (wa, wb) = (self.w[a as usize], self.w[b as usize]);
            let e = mat_vec(&f, [d[0] + (wb[0] - wa[0]), d[1] + (wb[1] - wa[1])]);
            min2 = min2.min(e[0] * e[0] + e[1] * e[1]);
        }
        min2.sqrt()
    }

    /// Number of vertices.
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

    /// [`OscillatoryEngine::step`] (`sample` false) or
    /// [`OscillatoryEngine::step_sampling_before`] (`sample` true, returns
    /// its stress sample; else NaN), the same arithmetic, with the wall time
    /// of the force (and stress) evaluation and of the update added to
    /// `profile`.
    pub fn step_profiled(
        &mut self,
        e_new: f64,
        dt: f64,
        sample: bool,
        profile: &mut StepProfile,
    ) -> f64 {
        let e_old = self.strain;
        let start = Instant::now();
        let stress = if sample {
            let s = self.prepare::<true>(e_old, e_new, dt);
            profile.force_and_stress += start.elapsed();
            profile.stress_steps += 1;
            self.mode.conjugate_stress(&s) + self.dissipative_stress()
        } else {
            self.prepare::<false>(e_old, e_new, dt);
            profile.force += start.elapsed();
            profile.force_steps += 1;
            f64::NAN
        };
        let start = Instant::now();
        self.update(dt);
        profile.update += start.elapsed();
        stress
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

    /// Whether the force passes run on the current rayon pool.
    fn parallel(&self) -> bool {
        self.offsets.len() > PARALLEL_MIN_CELLS && rayon::current_num_threads() > 1
    }

    /// Forces (into `self.forces`) and stress tensor at deformation
    /// gradient `f` of the state `F (R + w)`, from the same per-cell kernel
    /// as the tissue's force loop ([`crate::model::energy`]); see the
    /// module docs (force assembly).
    fn kernel<const STRESS: bool>(&mut self, f: &Mat2) -> Mat2 {
        let par = self.parallel();
        // junction pass
        let j = &mut self.junctions;
        let (a, b, d, w) = (&j.a[..], &j.b[..], &j.d[..], &self.w[..]);
        let pass = |(i, (m, t)): (usize, JunctionChunk<'_>)| {
            junction_chunk::<STRESS>(f, i * CHUNK, a, b, d, w, m, t)
        };
        // (the tensors are written for a stress evaluation only)
        if par {
            j.measures
                .par_chunks_mut(CHUNK)
                .zip(j.tensor.par_chunks_mut(CHUNK))
                .enumerate()
                .for_each(pass);
        } else {
            j.measures
                .chunks_mut(CHUNK)
                .zip(j.tensor.chunks_mut(CHUNK))
                .enumerate()
                .for_each(pass);
        }
        // cell pass
        let cells = CellPass {
            f: *f,
            offsets: &self.offsets,
            vertex: &self.vertex,
            q_ref: &self.q_ref,
            w: &self.w,
            params: &self.params,
            corner_junction: &self.corner_junction,
            corner_sign: &self.corner_sign,
            measures: &self.junctions.measures,
            tensor: &self.junctions.tensor,
        };
        let n_cells = self.offsets.len() - 1;
        let virial = if par {
            let virial =
                cells.run::<STRESS, false>(0, n_cells, &mut self.corner_force, &mut self.corners);
            // gather per vertex, in ascending corner order
            let (vo, vc, cf) = (
                &self.vertex_offsets,
                &self.vertex_corners,
                &self.corner_force,
            );
            self.forces
                .par_chunks_mut(CHUNK)
                .enumerate()
                .for_each(|(i, out)| {
                    for (n, fv) in out.iter_mut().enumerate() {
                        let v = i * CHUNK + n;
                        let mut s = [0.0; 2];
                        for &k in &vc[vo[v] as usize..vo[v + 1] as usize] {
                            let g = cf[k as usize];
                            s[0] -= g[0];
                            s[1] -= g[1];
                        }
                        *fv = s;
                    }
                });
            virial
        } else {
            self.forces.fill([0.0; 2]);
            cells.run::<STRESS, true>(0, n_cells, &mut self.forces, &mut self.corners)
        };
        if STRESS {
            let v = self.volume0 * det(f);
            let [sxx, sxy, syy] = virial;
            [[sxx / v, sxy / v], [sxy / v, syy / v]]
        } else {
            [[0.0; 2]; 2]
        }
    }
}
