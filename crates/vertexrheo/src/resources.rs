//! Memory estimates of a request, checked against a budget before anything
//! is allocated, so that a request that cannot fit is refused with one line
//! (the estimate and the limit) instead of aborting the process.
//!
//! The estimates are upper bounds calibrated on release builds (peak
//! resident memory of the CLI, 2-core machine, December 2026):
//!
//! | what | measured | estimate |
//! |---|---|---|
//! | hexagonal tiling, 160 800 cells, built and written | 137 MB | [`BYTES_PER_CELL`] = 4 kB a cell |
//! | disordered tiling, 20 000 cells, built and written | 60 MB | 4 kB a cell |
//! | dense spectrum, 960 dofs | 47 MB | 6 dense `n x n` matrices ([`DENSE_MATRICES`]) |
//! | sparse LU sweep, 10 608 dofs, 2 threads | 551 MB | 32 kB a dof per thread ([`SPARSE_BYTES_PER_DOF`]) |
//! | Krylov sweep, 10 608 dofs | 21 MB | 2 kB a dof ([`KRYLOV_BYTES_PER_DOF`]) |
//! | 100 000-frequency sweep | 31 MB | 256 B a frequency and member ([`BYTES_PER_FREQUENCY`]) |
//!
//! A tissue has about two vertices per cell, so `dofs ~ 4 cells`.
//!
//! The default budget ([`MemoryBudget::machine`]) is 80 % of the machine's
//! physical memory (`MemTotal` of `/proc/meminfo`; 8 GiB where that cannot
//! be read); a front end may set another limit.

use crate::rheology::LinearMethod;

/// Estimated bytes per cell of a tissue (positions, topology, derived
/// measures and its JSON text).
pub const BYTES_PER_CELL: u64 = 4096;
/// Dense `n x n` `f64` matrices held by a dense eigendecomposition
/// (Hessian, eigenvectors and workspace).
pub const DENSE_MATRICES: u64 = 6;
/// Bytes per degree of freedom and thread of a sparse LU sweep.
pub const SPARSE_BYTES_PER_DOF: u64 = 32 * 1024;
/// Bytes per degree of freedom of a Krylov (Lanczos) sweep.
pub const KRYLOV_BYTES_PER_DOF: u64 = 2048;
/// Bytes per degree of freedom of a relaxation's Newton polish (the sparse
/// Hessian, its assembly and two sparse Cholesky factors). Measured peak of
/// a whole relaxation (`vertexrheo tissue disordered --relax`, p0 = 3.85):
/// 25 MB for 10^3 cells, 236 MB for 10^4 cells (4 10^4 degrees of freedom),
/// i.e. about 6 kB per degree of freedom with the tissue; 8 kB leaves room
/// for the slow growth of the Cholesky fill (`n log n`).
pub const RELAX_BYTES_PER_DOF: u64 = 8 * 1024;
/// Bytes per frequency and member of a sweep's results and output.
pub const BYTES_PER_FREQUENCY: u64 = 256;
/// Share of the physical memory in the default budget.
pub const MACHINE_SHARE: f64 = 0.8;

/// A request's memory estimate.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimate {
    /// Bytes (saturating: a request too large to count is `u64::MAX`).
    pub bytes: u64,
    /// What was estimated, e.g. `a hexagonal tiling of 10000200000 cells`.
    pub what: String,
}

impl Estimate {
    /// The larger of two estimates (things that do not coexist).
    pub fn max(self, other: Estimate) -> Estimate {
        if other.bytes > self.bytes {
            other
        } else {
            self
        }
    }
}

/// A request that does not fit in the memory budget.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{what} needs about {} of memory, more than the limit of {} ({origin}){hint}", human(*needed), human(*limit))]
pub struct ResourceError {
    /// What was estimated.
    pub what: String,
    /// Estimated bytes.
    pub needed: u64,
    /// The limit in bytes.
    pub limit: u64,
    /// Where the limit comes from.
    pub origin: String,
    /// How to change it (starts with `; ` or is empty).
    pub hint: String,
}

/// The memory a request may use.
#[derive(Debug, Clone, PartialEq)]
pub struct MemoryBudget {
    /// Limit in bytes.
    pub limit: u64,
    /// Where the limit comes from (shown in errors).
    pub origin: String,
    /// How a user raises it (shown in errors after `; `), empty if none.
    pub hint: String,
}

impl MemoryBudget {
    /// [`MACHINE_SHARE`] of this machine's physical memory.
    pub fn machine() -> Self {
        match physical_memory() {
            Some(total) => MemoryBudget {
                limit: (total as f64 * MACHINE_SHARE) as u64,
                origin: format!(
                    "{:.0}% of this machine's {}",
                    100.0 * MACHINE_SHARE,
                    human(total)
                ),
                hint: String::new(),
            },
            None => MemoryBudget {
                limit: 8 << 30,
                origin: "default; the machine's memory is unknown".into(),
                hint: String::new(),
            },
        }
    }

    /// An explicit limit.
    pub fn bytes(limit: u64, origin: &str) -> Self {
        MemoryBudget {
            limit,
            origin: origin.into(),
            hint: String::new(),
        }
    }

    /// The same budget with a hint on how to raise it.
    pub fn with_hint(mut self, hint: &str) -> Self {
        self.hint = if hint.is_empty() {
            String::new()
        } else {
            format!("; {hint}")
        };
        self
    }

    /// Refuse an estimate above the limit.
    pub fn check(&self, e: &Estimate) -> Result<(), ResourceError> {
        if e.bytes <= self.limit {
            Ok(())
        } else {
            Err(ResourceError {
                what: e.what.clone(),
                needed: e.bytes,
                limit: self.limit,
                origin: self.origin.clone(),
                hint: self.hint.clone(),
            })
        }
    }
}

/// `MemTotal` of `/proc/meminfo` in bytes.
fn physical_memory() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    kb.checked_mul(1024)
}

/// Bytes as `12.3 GB` (decimal units).
pub fn human(bytes: u64) -> String {
    let b = bytes as f64;
    for (unit, scale) in [("TB", 1e12), ("GB", 1e9), ("MB", 1e6), ("kB", 1e3)] {
        if b >= scale {
            return format!("{:.1} {unit}", b / scale);
        }
    }
    format!("{bytes} B")
}

/// Parse a size such as `32G`, `500MB`, `2.5GiB`, `1e9` (bytes).
pub fn parse_size(s: &str) -> Result<u64, String> {
    let t = s.trim();
    // the unit is the trailing run of letters (so `1e9` has none)
    let split = t
        .rfind(|c: char| !c.is_ascii_alphabetic())
        .map_or(0, |i| i + 1);
    let (num, unit) = t.split_at(split);
    let x: f64 = num
        .trim()
        .parse()
        .map_err(|_| format!("'{s}' is not a size (e.g. 16G, 500M)"))?;
    let scale = match unit.trim().to_ascii_lowercase().as_str() {
        "" | "b" => 1.0,
        "k" | "kb" => 1e3,
        "m" | "mb" => 1e6,
        "g" | "gb" => 1e9,
        "t" | "tb" => 1e12,
        "kib" => 1024.0,
        "mib" => 1024f64.powi(2),
        "gib" => 1024f64.powi(3),
        "tib" => 1024f64.powi(4),
        u => {
            return Err(format!(
                "'{s}': unknown unit '{u}' (B, K, M, G, T, KiB, ...)"
            ))
        }
    };
    let b = x * scale;
    if b.is_finite() && b >= 1.0 {
        Ok(b.min(u64::MAX as f64) as u64)
    } else {
        Err(format!("'{s}' must be a positive size"))
    }
}

fn mul(a: u64, b: u64) -> u64 {
    a.saturating_mul(b)
}

/// Cells of a hexagonal tiling with `nx` cells per row (saturating).
pub fn hex_cells(nx: usize) -> u64 {
    // rows as in `tiling::hex::rows_for`: nx + 1 (odd) or nx + 2 (even)
    let nx = nx as u64;
    let rows = nx.saturating_add(if nx % 2 == 1 { 1 } else { 2 });
    mul(nx, rows)
}

/// Building (and writing) a tissue of `cells` cells.
pub fn tissue(cells: u64, what: &str) -> Estimate {
    Estimate {
        bytes: mul(cells, BYTES_PER_CELL),
        what: format!("{what} of {cells} cells"),
    }
}

/// Relaxing a tissue of `cells` cells (FIRE, then the Newton polish on the
/// sparse Hessian: [`RELAX_BYTES_PER_DOF`]), the tissue included.
pub fn relaxation(cells: u64, what: &str) -> Estimate {
    Estimate {
        bytes: mul(cells, BYTES_PER_CELL)
            .saturating_add(mul(dofs_of_cells(cells), RELAX_BYTES_PER_DOF)),
        what: format!("relaxing {what} of {cells} cells"),
    }
}

/// Degrees of freedom (two per vertex, two vertices per cell) of `cells`.
pub fn dofs_of_cells(cells: u64) -> u64 {
    mul(cells, 4)
}

/// A dense eigendecomposition of `dofs` degrees of freedom.
pub fn dense_spectrum(dofs: u64) -> Estimate {
    Estimate {
        bytes: mul(mul(mul(dofs, dofs), 8), DENSE_MATRICES),
        what: format!("a dense eigendecomposition of {dofs} degrees of freedom"),
    }
}

/// The lowest `count` modes by shift-invert Lanczos
/// ([`crate::rheology::lowest_modes`]): the basis of about `3 count + 100`
/// vectors and the sparse Cholesky factor (as the sparse path's).
pub fn partial_spectrum(dofs: u64, count: u64) -> Estimate {
    let steps = mul(count, 3).saturating_add(100).min(dofs);
    Estimate {
        bytes: mul(mul(dofs, steps), 8).saturating_add(mul(dofs, SPARSE_BYTES_PER_DOF)),
        what: format!("the lowest {count} modes of {dofs} degrees of freedom"),
    }
}

/// A linear sweep of `points` frequencies over `members` tissues of `dofs`
/// degrees of freedom each (one at a time per thread, `threads` threads),
/// with or without internal dissipation (which decides the path of
/// [`LinearMethod::Auto`]).
pub fn linear_sweep(
    method: LinearMethod,
    dofs: u64,
    internal_dissipation: bool,
    points: u64,
    members: u64,
    threads: u64,
) -> Estimate {
    let solver = match crate::rheology::resolve(
        method,
        dofs.min(usize::MAX as u64) as usize,
        internal_dissipation,
    ) {
        LinearMethod::Dense => dense_spectrum(dofs).bytes,
        LinearMethod::Sparse => mul(mul(dofs, SPARSE_BYTES_PER_DOF), threads.max(1)),
        LinearMethod::Krylov | LinearMethod::Auto => mul(dofs, KRYLOV_BYTES_PER_DOF),
    };
    let tissues = mul(members.min(threads.max(1)), mul(dofs / 4, BYTES_PER_CELL));
    let results = mul(mul(points, members), BYTES_PER_FREQUENCY);
    Estimate {
        bytes: solver.saturating_add(tissues).saturating_add(results),
        what: format!(
            "a sweep of {points} frequencies over {members} tissue(s) of {dofs} degrees of freedom"
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_and_print() {
        assert_eq!(parse_size("16G"), Ok(16_000_000_000));
        assert_eq!(parse_size("2GiB"), Ok(2 << 30));
        assert_eq!(parse_size("500 MB"), Ok(500_000_000));
        assert_eq!(parse_size("1e9"), Ok(1_000_000_000));
        assert!(parse_size("-1G").is_err());
        assert!(parse_size("12 parsecs").is_err());
        assert!(parse_size("G").is_err());
        assert_eq!(human(2_500_000_000), "2.5 GB");
        assert_eq!(human(12), "12 B");
    }

    #[test]
    fn estimates_saturate_instead_of_overflowing() {
        assert_eq!(hex_cells(usize::MAX), u64::MAX);
        assert_eq!(tissue(u64::MAX, "x").bytes, u64::MAX);
        assert_eq!(relaxation(u64::MAX, "x").bytes, u64::MAX);
        assert_eq!(dense_spectrum(u64::MAX).bytes, u64::MAX);
    }

    #[test]
    fn the_budget_refuses_what_exceeds_it_with_the_numbers() {
        let b = MemoryBudget::bytes(1_000_000, "test limit").with_hint("raise it");
        assert!(b.check(&tissue(100, "a tiling")).is_ok());
        let e = b
            .check(&tissue(hex_cells(100_000), "a hexagonal tiling"))
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "a hexagonal tiling of 10000200000 cells needs about 41.0 TB of memory, \
             more than the limit of 1.0 MB (test limit); raise it"
        );
    }

    #[test]
    fn the_dense_estimate_bounds_the_measured_peak() {
        // measured: 47 MB peak for the dense spectrum of 960 dofs (nx = 15)
        let e = dense_spectrum(960).bytes;
        assert!(e > 40_000_000 && e < 100_000_000, "{e}");
    }
}
