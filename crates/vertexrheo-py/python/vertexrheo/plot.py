"""Optional matplotlib helpers (matplotlib is imported when a helper runs,
not when ``vertexrheo`` is imported)."""

# Colours by number of neighbours, as in the paper's Fig. 1 and
# ``vertexrheo render``: 4 white, 5 red, 6 grey, 7 blue, 8 yellow;
# <= 3 green, >= 9 purple.
NEIGHBOUR_COLOURS = {
    4: "#ffffff",
    5: "#d62728",
    6: "#b0b0b0",
    7: "#1f77b4",
    8: "#ffd92f",
}
FEW_COLOUR = "#2ca02c"
MANY_COLOUR = "#9467bd"


def neighbour_colour(n):
    """The Fig. 1 colour of a cell with ``n`` neighbours."""
    if n <= 3:
        return FEW_COLOUR
    if n >= 9:
        return MANY_COLOUR
    return NEIGHBOUR_COLOURS[n]


def _axes(ax):
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots()
    return ax


def moduli(result, ax=None, fit=None, label=None):
    """Storage (filled) and loss (open) moduli of a ``SweepResult`` against
    frequency, log-log; with ``fit`` (a ``FitResult``) its curves too.
    Returns the axes."""
    import numpy as np

    ax = _axes(ax)
    prefix = f"{label} " if label else ""
    ax.loglog(result.omega, result.storage, "o", color="C0", label=prefix + "G'")
    ax.loglog(result.omega, result.loss, "o", mfc="none", color="C1", label=prefix + "G''")
    if fit is not None:
        w = np.geomspace(result.omega.min(), result.omega.max(), 200)
        g = fit(w)
        ax.loglog(w, g.real, "-", color="C0", label=f"{fit.model} G'")
        ax.loglog(w, g.imag, "--", color="C1", label=f"{fit.model} G''")
    ax.set_xlabel(r"$\omega$ [$K A_0/\gamma$]")
    ax.set_ylabel(r"$G', G''$ [$K A_0$]")
    ax.legend()
    return ax


def tissue(t, ax=None, edgecolor="black", linewidth=0.5):
    """Draw the cells of a ``Tissue`` (unwrapped polygons) coloured by their
    number of neighbours as in the paper's Fig. 1, with the box outline.
    Returns the axes."""
    from matplotlib.collections import PolyCollection
    import numpy as np

    ax = _axes(ax)
    polys = t.polygons
    colours = [neighbour_colour(int(n)) for n in t.neighbours]
    ax.add_collection(
        PolyCollection(polys, facecolors=colours, edgecolors=edgecolor, linewidths=linewidth)
    )
    b = t.box
    corners = np.array([[0, 0], b[:, 0], b[:, 0] + b[:, 1], b[:, 1], [0, 0]])
    ax.plot(corners[:, 0], corners[:, 1], "k--", lw=0.8)
    allpts = np.concatenate(polys)
    ax.set_xlim(allpts[:, 0].min(), allpts[:, 0].max())
    ax.set_ylim(allpts[:, 1].min(), allpts[:, 1].max())
    ax.set_aspect("equal")
    return ax
