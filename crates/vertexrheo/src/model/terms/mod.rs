//! The terms of the energy, each written once.
//!
//! Every term is a function of the measures of one cell, its area `A_C`
//! and perimeter `P_C` ([`Measures`]), and of that cell's parameters. A
//! term states its energy and its first and second derivatives with
//! respect to the measures ([`EnergyTerm`]); everything else is chain rule
//! through the geometry of the cell, written once for all terms:
//!
//! | quantity | from the term | geometry (shared) |
//! |---|---|---|
//! | forces `-dE/dr` | `dE/dA`, `dE/dP` | `dA/dq`, `dP/dq` (`model/kernel.rs`, used by [`super::energy`](mod@super::energy) and [`crate::rheology::OscillatoryEngine`]) |
//! | Hessian blocks | the above and `d2E/dA2`, `d2E/dA dP`, `d2E/dP2` | `d2A/dq2`, `d2P/dq2` ([`super::cell::CellCorners::energy_hessian`]) |
//! | `Xi`, affine moduli | the cell Hessian and gradient | `G q` ([`super::hessian`](mod@super::hessian)) |
//! | average stress | `dE/dA A I + dE/dP sum_e l_e (x) l_e / len(l_e)` over the cell's edge vectors `l_e` | (`model/kernel.rs`) |
//! | per-cell stress | pressure `-dE/dA`, tension `dE/dP` | ([`super::stress`](mod@super::stress)) |
//!
//! so the force loop, the oscillatory engine, the Hessian and the stresses
//! all evaluate the same [`EnergyTerm::derivatives`] and cannot disagree.
//!
//! The model is the tuple [`Model`] of all terms; a tuple of terms is a term
//! whose derivatives are the sums, monomorphised and inlined (no dynamic
//! dispatch in the force loop). The kernels are generic in the term, so a
//! single term can be evaluated on its own (`*_of` functions, used by the
//! finite-difference tests of every term).
//!
//! Adding a term (see `docs/developing.md`): a file here with a unit struct
//! implementing [`EnergyTerm`], its entry in [`Model`], its parameter in
//! [`super::CellParams`] / [`super::ModelParams`], and its CLI and study
//! field.

mod area;
mod line_tension;
mod perimeter;

pub use area::AreaElasticity;
pub use line_tension::LineTension;
pub use perimeter::PerimeterElasticity;

use super::CellParams;

/// The measures of one cell every term is a function of.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measures {
    /// Area `A_C` (positive for counter-clockwise loops).
    pub area: f64,
    /// Perimeter `P_C`.
    pub perimeter: f64,
}

/// A term's energy of one cell and its derivatives with respect to the
/// cell's [`Measures`].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Derivatives {
    /// Energy `e_C` (units `K A0^2`).
    pub energy: f64,
    /// `de/dA`, minus the cell's pressure (units `K A0`).
    pub d_area: f64,
    /// `de/dP`, the tension the cell adds to each of its junctions (units
    /// `K A0^{3/2}`).
    pub d_perimeter: f64,
}

/// A term's second derivatives with respect to the cell's [`Measures`].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Curvature {
    /// `d2e/dA2`.
    pub aa: f64,
    /// `d2e/dA dP`.
    pub ap: f64,
    /// `d2e/dP2`.
    pub pp: f64,
}

/// One term of the energy `E = sum_C e(A_C, P_C; parameters of C)`.
///
/// Implementations are small (unit structs reading their parameters from
/// [`CellParams`]) and must be consistent: `derivatives` and `curvature`
/// are the first and second derivatives of `derivatives().energy`, which the
/// finite-difference tests (`tests/energy_terms.rs`) check for every term.
pub trait EnergyTerm {
    /// Short name (for messages and tests).
    fn name(&self) -> &'static str;

    /// Energy of cell `c` and its first derivatives.
    fn derivatives(&self, p: &CellParams, c: usize, m: Measures) -> Derivatives;

    /// Second derivatives for cell `c`.
    fn curvature(&self, p: &CellParams, c: usize, m: Measures) -> Curvature;
}

/// Every term of the model, in the order they are summed.
pub type Model = (AreaElasticity, PerimeterElasticity, LineTension);

/// The model's terms (see [`Model`]).
pub const MODEL: Model = (AreaElasticity, PerimeterElasticity, LineTension);

impl std::ops::Add for Derivatives {
    type Output = Derivatives;

    #[inline(always)]
    fn add(self, o: Derivatives) -> Derivatives {
        Derivatives {
            energy: self.energy + o.energy,
            d_area: self.d_area + o.d_area,
            d_perimeter: self.d_perimeter + o.d_perimeter,
        }
    }
}

impl std::ops::Add for Curvature {
    type Output = Curvature;

    #[inline(always)]
    fn add(self, o: Curvature) -> Curvature {
        Curvature {
            aa: self.aa + o.aa,
            ap: self.ap + o.ap,
            pp: self.pp + o.pp,
        }
    }
}

/// A tuple of terms is the term whose energy and derivatives are the sums,
/// left to right.
macro_rules! sum_of_terms {
    ($h:ident . $hi:tt $(, $t:ident . $i:tt)+) => {
        impl<$h: EnergyTerm, $($t: EnergyTerm),+> EnergyTerm for ($h, $($t,)+) {
            fn name(&self) -> &'static str {
                "sum"
            }

            #[inline(always)]
            fn derivatives(&self, p: &CellParams, c: usize, m: Measures) -> Derivatives {
                let d = self.$hi.derivatives(p, c, m);
                $(let d = d + self.$i.derivatives(p, c, m);)+
                d
            }

            #[inline(always)]
            fn curvature(&self, p: &CellParams, c: usize, m: Measures) -> Curvature {
                let k = self.$hi.curvature(p, c, m);
                $(let k = k + self.$i.curvature(p, c, m);)+
                k
            }
        }
    };
}

sum_of_terms!(A.0, B.1);
sum_of_terms!(A.0, B.1, C.2);

impl<T: EnergyTerm + ?Sized> EnergyTerm for &T {
    fn name(&self) -> &'static str {
        (**self).name()
    }

    #[inline(always)]
    fn derivatives(&self, p: &CellParams, c: usize, m: Measures) -> Derivatives {
        (**self).derivatives(p, c, m)
    }

    #[inline(always)]
    fn curvature(&self, p: &CellParams, c: usize, m: Measures) -> Curvature {
        (**self).curvature(p, c, m)
    }
}
