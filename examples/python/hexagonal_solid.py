"""The core of the paper's Fig. 2 from Python: storage and loss shear moduli
of the hexagonal solid (Nx = 15, 240 cells) at four p0 below the transition,
SLS fits, and the fitted constants against the closed forms.

Run: python examples/python/hexagonal_solid.py [--nx 15] [--out fig2.png]
(the figure needs matplotlib; without it the table is printed only).
"""

import argparse

import numpy as np

import vertexrheo as vr

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--nx", type=int, default=15, help="cells per row")
parser.add_argument("--out", default="fig2_hex_shear.png", help="figure file")
args = parser.parse_args()

omega = np.geomspace(1e-5, 1e3, 36)  # K A0 / gamma, as the paper's study
results = {}
print(f"{'p0':>5} {'E1 fit':>10} {'E1 exact':>10} {'E2 fit':>10} {'E2 exact':>10} {'eta1 fit':>10}")
for p0 in (3.4, 3.5, 3.6, 3.7):
    tissue = vr.hexagonal(nx=args.nx, p0=p0)  # the exact honeycomb is force-free
    res = vr.sweep(tissue, omega, mode="shear")  # exact linear response
    fit = vr.fit(res, model="sls")
    exact = vr.theory(p0=p0)["sls"]
    p = fit.parameters
    print(f"{p0:5.2f} {p['E1']:10.4e} {exact['e1']:10.4e} {p['E2']:10.4e} {exact['e2']:10.4e} {p['eta1']:10.4e}")
    # the hexagonal solid is exactly an SLS: the fit recovers the closed forms
    assert abs(p["E1"] / exact["e1"] - 1) < 1e-6 and abs(p["E2"] / exact["e2"] - 1) < 1e-6
    results[p0] = (res, fit)

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib is not installed: no figure")
else:
    fig, ax = plt.subplots(figsize=(5, 4))
    for k, (p0, (res, fit)) in enumerate(results.items()):
        ax.loglog(res.omega, res.storage, "o", color=f"C{k}", ms=3, label=f"p0 = {p0}")
        ax.loglog(res.omega, res.loss, "s", mfc="none", color=f"C{k}", ms=3)
        g = fit(res.omega)
        ax.loglog(res.omega, g.real, "--", color=f"C{k}", lw=0.8)
        ax.loglog(res.omega, g.imag, ":", color=f"C{k}", lw=0.8)
    ax.set_xlabel(r"$\omega$ [$K A_0/\gamma$]")
    ax.set_ylabel(r"$G'$ (filled), $G''$ (open) [$K A_0$]")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=150)
    print(f"figure: {args.out}")
