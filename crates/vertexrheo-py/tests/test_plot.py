import pytest

import vertexrheo as vr


def test_neighbour_colours_need_no_matplotlib():
    assert vr.plot.neighbour_colour(6) == "#b0b0b0"
    assert vr.plot.neighbour_colour(3) == vr.plot.FEW_COLOUR
    assert vr.plot.neighbour_colour(10) == vr.plot.MANY_COLOUR


def test_plot_helpers(tmp_path, hex4):
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    res = vr.sweep(hex4, omega_min=1e-3, omega_max=1e2, points=8)
    ax = vr.plot.moduli(res, fit=vr.fit(res, model="sls"))
    ax = vr.plot.tissue(vr.disordered(cells=20, box=5, seed=1))
    ax.figure.savefig(tmp_path / "t.png")
    assert (tmp_path / "t.png").stat().st_size > 0
