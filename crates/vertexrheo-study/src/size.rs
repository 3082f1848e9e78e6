//! The memory a study needs, estimated from its file before anything runs
//! (see [`vertexrheo::resources`] for the per-item figures): the tissues being
//! built and probed at once (one per thread), each with its linear-response
//! solver (and the dense spectrum that decides the phase, up to
//! [`super::compute::PHASE_MAX_DOFS`], and the partial spectrum of a
//! slow-modes figure point), plus every point's results, which the merge
//! holds together.

use super::points::tissues;
use super::schema::{Study, TilingKind};
use vertexrheo::resources::{self, Estimate};
use vertexrheo::rheology::LinearMethod;

/// Default cells of a family when the study file does not say (hexagonal
/// `nx = 15`, disordered `cells = 200`, as in [`super::compute`]).
pub(crate) fn cells_of(fam: &super::TissueFamily) -> u64 {
    match fam.kind {
        TilingKind::Hex => resources::hex_cells(fam.nx.unwrap_or(15)),
        TilingKind::Disordered => fam.cells.unwrap_or(200) as u64,
    }
}

/// Peak memory of running `study` with `threads` worker threads.
pub fn estimate(study: &Study, threads: usize) -> Estimate {
    let all = tissues(study);
    let n_modes = study.analysis.modes.len() as u64;
    let freqs = study.frequencies.points as u64;
    let mut per_tissue = 0u64;
    let mut results = 0u64;
    let mut largest = 0u64;
    for fam in &study.tissues {
        let cells = cells_of(fam);
        largest = largest.max(cells);
        let dofs = resources::dofs_of_cells(cells);
        let mut solver = resources::linear_sweep(
            LinearMethod::Auto,
            dofs,
            !fam.dissipation().is_substrate_only(),
            freqs,
            1,
            1,
        );
        // the Hessian eigenvalues that decide the phase of a sparse-solved
        // system (bounded by the dense spectrum's memory)
        if dofs <= super::compute::PHASE_MAX_DOFS as u64 {
            solver.bytes = solver.bytes.max(resources::dense_spectrum(dofs).bytes);
        }
        // a slow-modes figure point: the Lanczos basis and Cholesky factor
        // of the lowest modes (or the dense count up to DENSE_MAX_DOFS)
        if study
            .plots
            .iter()
            .any(|p| p.kind == super::schema::PlotKind::SlowModes)
        {
            let count = super::figure_points::SLOW_MODES_COUNT as u64;
            solver.bytes = solver
                .bytes
                .max(resources::partial_spectrum(dofs, count).bytes);
        }
        let tissue = resources::tissue(cells, "a tissue");
        // building a tissue relaxes it (the Newton polish) before any point
        let relax = resources::relaxation(cells, "a tissue");
        per_tissue = per_tissue
            .max(solver.bytes.saturating_add(tissue.bytes))
            .max(relax.bytes);
        let members = all.iter().filter(|(_, f)| f.name == fam.name).count() as u64;
        // stored point: moduli per frequency, the density of states per dof
        let point = freqs
            .saturating_mul(resources::BYTES_PER_FREQUENCY)
            .saturating_add(dofs.saturating_mul(16));
        results = results.saturating_add(members.saturating_mul(n_modes).saturating_mul(point));
    }
    let at_once = (threads.max(1) as u64).min(all.len().max(1) as u64);
    Estimate {
        bytes: per_tissue.saturating_mul(at_once).saturating_add(results),
        what: format!(
            "study '{}' ({} tissues of up to {largest} cells, {freqs} frequencies)",
            study.name,
            all.len()
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn study(body: &str) -> Study {
        Study::from_toml(&format!("name = \"s\"\n{body}"), "test").unwrap()
    }

    #[test]
    fn a_huge_tiling_or_grid_is_estimated_beyond_any_machine() {
        let big = study("[[tissues]]\nname = \"h\"\nkind = \"hex\"\np0 = [3.6]\nnx = 40000\n");
        assert!(estimate(&big, 2).bytes > 1 << 40);
        let grid = study(
            "[frequencies]\npoints = 1000000000\n[[tissues]]\nname = \"h\"\nkind = \"hex\"\np0 = [3.6]\nnx = 5\n",
        );
        assert!(estimate(&grid, 2).bytes > 100 << 30);
    }

    #[test]
    fn the_quickstart_is_small() {
        let q = Study::from_toml(super::super::QUICKSTART, "quickstart").unwrap();
        let e = estimate(&q, 2).bytes;
        assert!(e < 1 << 30, "{e}");
    }
}
