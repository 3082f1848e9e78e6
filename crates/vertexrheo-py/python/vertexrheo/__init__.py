"""vertexrheo: mechanics and linear rheology of the 2D vertex model of
epithelial tissues, from Python.

The pipeline of the library (and of the ``vertexrheo`` CLI):

>>> import vertexrheo as vr
>>> t = vr.hexagonal(nx=6, p0=3.6, relax=True)
>>> res = vr.sweep(t, omega_min=1e-3, omega_max=1e2, points=30)
>>> fit = vr.fit(res.omega, res.storage, res.loss, model="sls")

Units: lengths ``sqrt(A0)``, energies ``K A0^2``, stresses and moduli
``K A0``, forces ``K A0^{3/2}``, time ``gamma/(K A0)``, frequency
``K A0/gamma``. Stress is tension-positive.

Errors are exceptions with the CLI's one-line messages: ``ValueError`` for
bad parameters and input, ``OSError`` for files, ``ConvergenceError`` for a
minimiser that does not converge, ``MemoryError`` for a size whose memory
estimate is above the budget (``set_memory_limit``), ``InternalError`` for
a bug (a panic). Long calls (relaxation, sweeps, studies) release the GIL
and stop on Ctrl-C with ``KeyboardInterrupt``; a study keeps the points it
finished.
"""

from ._core import (
    FORCE_TOLERANCE,
    ConvergenceError,
    FitResult,
    InternalError,
    Spectrum,
    SweepResult,
    Tissue,
    __version__,
    creep,
    disordered,
    fit,
    hessian_csc,
    hexagonal,
    memory_limit,
    run_study,
    set_memory_limit,
    spectrum,
    step_strain,
    sweep,
    theory,
)
from . import plot  # matplotlib is imported only when a helper runs

__all__ = [
    "FORCE_TOLERANCE",
    "ConvergenceError",
    "FitResult",
    "InternalError",
    "Spectrum",
    "SweepResult",
    "Tissue",
    "__version__",
    "convert",
    "disordered",
    "fit",
    "hessian",
    "hessian_csc",
    "hexagonal",
    "load",
    "memory_limit",
    "plot",
    "run_study",
    "set_memory_limit",
    "spectrum",
    "step_strain",
    "creep",
    "sweep",
    "theory",
]


def load(path):
    """Read a tissue file (the CLI's versioned JSON): ``Tissue.load(path)``."""
    return Tissue.load(path)


def convert(source, destination, *, from_="rheovm", to="vertexrheo"):
    """Convert a configuration file (``vertexrheo convert``): ``from_`` and
    ``to`` are ``"vertexrheo"`` (our tissue file) or ``"rheovm"`` (RheoVM /
    ActiveJunctionModel configuration JSON). Returns the tissue."""
    readers = {"vertexrheo": Tissue.load, "rheovm": Tissue.load_rheovm}
    for name, value in (("from_", from_), ("to", to)):
        if value not in readers:
            raise ValueError(f"{name} = '{value}' is not one of 'vertexrheo', 'rheovm'")
    t = readers[from_](source)
    (t.save if to == "vertexrheo" else t.save_rheovm)(destination)
    return t


def hessian(tissue, mode="shear"):
    """The Hessian ``d2E/dr dr`` of ``tissue`` (``K A0``), degrees of freedom
    ordered ``x0, y0, x1, y1, ...``.

    Returns a ``scipy.sparse.csc_matrix`` of shape ``(2 Nv, 2 Nv)`` when
    scipy is installed, else the tuple ``(data, indices, indptr, shape)`` of
    its compressed-column arrays (float64, int64, int64). ``mode`` is
    accepted for symmetry with ``hessian_csc`` (the Hessian does not depend
    on it; ``hessian_csc`` also returns the force-strain coupling ``Xi``).
    """
    data, indices, indptr, n, _xi = hessian_csc(tissue, mode)
    try:
        import scipy.sparse as sp
    except ImportError:
        return data, indices, indptr, (n, n)
    return sp.csc_matrix((data, indices, indptr), shape=(n, n))
