import json
import os
import signal
import threading
import time

import numpy as np
import pytest

import vertexrheo as vr
from conftest import read_csv


def sweep_csv(cli, tmp_path, t, points=20):
    p, m = tmp_path / "t.json", tmp_path / "moduli.csv"
    t.save(p)
    cli.run("sweep", p, "--omega-min", 1e-3, "--omega-max", 1e2, "--points", points, "-o", m)
    cols = read_csv(m)
    return m, [np.array([float(x) for x in cols[k]]) for k in ("omega", "storage", "loss")]


@pytest.mark.parametrize(
    "model", ["sls", "burgers", "jeffreys", "burgers-jeffreys", "maxwell:2", "auto"]
)
def test_fit_equals_the_clis(cli, tmp_path, model):
    t = vr.hexagonal(nx=4, p0=3.9, perturb=1.5e-4, seed=1, relax=True)
    m, (w, s, l) = sweep_csv(cli, tmp_path, t)
    ref = cli.json("fit", m, "--model", model)
    f = vr.fit(w, s, l, model=model)
    assert f.model == ref["model"]
    assert list(f.parameters) == list(ref["parameters"])
    assert list(f.errors) == list(ref["stderr"])
    for k, v in ref["parameters"].items():
        assert f.parameters[k] == pytest.approx(v, rel=1e-9)
    assert f.aic == pytest.approx(ref["aic"], rel=1e-9, abs=1e-9)
    assert f.bic == pytest.approx(ref["bic"], rel=1e-9, abs=1e-9)
    assert f.to_dict()["model"] == ref["model"]
    g = f(w)
    assert g.dtype == np.complex128 and g.shape == w.shape


def test_fit_sls_of_the_hexagonal_solid(hex4):
    r = vr.sweep(hex4, omega_min=1e-4, omega_max=1e3, points=30)
    f = vr.fit(r, model="sls")
    p = f.parameters
    assert set(p) == {"E1", "E2", "eta1"} and set(f.errors) == set(p)
    th = vr.theory(p0=3.6)["sls"]
    for k in ("E1", "E2", "eta1"):
        assert p[k] == pytest.approx(th[k.lower()], rel=1e-6), k
    # the model's modulus: G* = E2 + E1 i w tau / (1 + i w tau), tau = eta1/E1
    w = np.array([0.1, 1.0, 10.0])
    tau = p["eta1"] / p["E1"]
    expect = p["E2"] + p["E1"] * 1j * w * tau / (1 + 1j * w * tau)
    np.testing.assert_allclose(f(w), expect, rtol=1e-12)
    assert "sls" in repr(f)


def test_fit_refuses_bad_data(cli, tmp_path):
    w = np.geomspace(1e-2, 1e2, 8)
    g = np.ones(8)
    with pytest.raises(ValueError, match="same length"):
        vr.fit(w, g[:5], g)
    with pytest.raises(ValueError, match=r"omega\[3\]: omega = .* is not greater than"):
        vr.fit(np.r_[w[:3], w[2], w[4:]], g, g)
    with pytest.raises(ValueError, match=r"omega\[0\]: non-positive frequency"):
        vr.fit(np.r_[-1.0, w[1:]], g, g)
    with pytest.raises(ValueError, match=r"loss\[2\]: column `loss`: value `NaN` is not finite"):
        vr.fit(w, g, np.r_[g[:2], np.nan, g[3:]])
    # an unknown model and a channel that is never positive: the CLI's messages
    m = tmp_path / "m.csv"
    m.write_text("omega,storage,loss\n" + "".join(f"{float(a)!r},-1.0,1.0\n" for a in w))
    with pytest.raises(ValueError) as e:
        vr.fit(w, -g, g, model="sls")
    assert str(e.value).startswith("fit failed: G' (storage) is <= 0")
    assert cli.error("fit", m, "--model", "sls") == f"{m}: {e.value}"
    with pytest.raises(ValueError) as e:
        vr.fit(w, g, g, model="spring")
    # the CLI's `fit` also takes the flow-curve models and lists them after
    # the moduli models, whose message is the library's
    assert str(e.value) in cli.error("fit", m, "--model", "spring")


STUDY = """
name = "tiny"
description = "A 24-cell hexagonal solid and a perturbed fluid, shear, linear response."

[frequencies]
min = 1e-3
max = 1e2
points = 8

[[tissues]]
name = "solid"
kind = "hex"
nx = 4
p0 = [3.6]

[[tissues]]
name = "fluid"
kind = "hex"
nx = 4
p0 = [3.9]
perturb = 1.5e-4
seeds = [1, 2]
relax = true

[analysis]
modes = ["shear"]
method = "linear"
"""


def test_study_equals_the_clis_and_resumes(cli, tmp_path):
    f = tmp_path / "tiny.toml"
    f.write_text(STUDY)
    cli.run("run", f, "--results", tmp_path / "cli", "-q")
    s = vr.run_study(STUDY, results=tmp_path / "py")
    assert s["name"] == "tiny" and s["points"] == 3 and s["computed"] == 3 and s["merged"]
    for name in ("solid-shear.csv", "fluid-shear-mean.csv", "fluid-shear-fits.csv", "phases.csv"):
        a = (tmp_path / "cli" / "tiny" / "data" / name).read_text()
        b = (tmp_path / "py" / "tiny" / "data" / name).read_text()
        assert a == b, name
    assert (tmp_path / "py" / "tiny" / "report.md").is_file()
    # a rerun finds every point done; a path works as well as the text
    again = vr.run_study(f, results=tmp_path / "py")
    assert again["computed"] == 0 and again["skipped"] == 3
    # an edited study stops before writing anything, naming the field
    with pytest.raises(ValueError, match="nx"):
        vr.run_study(STUDY.replace("nx = 4", "nx = 6"), results=tmp_path / "py")
    fresh = vr.run_study(STUDY.replace("points = 8", "points = 6"), results=tmp_path / "py", fresh=True)
    assert fresh["computed"] == 3


def test_study_errors(tmp_path):
    with pytest.raises(FileNotFoundError):
        vr.run_study(tmp_path / "missing.toml", results=tmp_path)
    with pytest.raises(ValueError):
        vr.run_study("name = 'x'\n[frequencies]\nmin = -1\n", results=tmp_path)
    with pytest.raises(ValueError, match="shard"):
        vr.run_study(STUDY, results=tmp_path, shard="3/2")


def test_a_study_can_be_interrupted_and_resumed(tmp_path):
    # twelve relaxed 250-cell disordered tissues take about 6 s; a SIGINT one
    # second in stops the run before its next tissue or point, the finished
    # points stay stored and a rerun computes only the rest
    study = """
name = "stoppable"
[frequencies]
min = 1e-2
max = 1e1
points = 4

[[tissues]]
name = "dis"
kind = "disordered"
cells = 250
box = 15.8
p0 = [3.7]
seeds = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12]

[analysis]
modes = ["shear"]
method = "linear"
"""
    timer = threading.Timer(1.0, os.kill, (os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            vr.run_study(study, results=tmp_path)
    finally:
        timer.cancel()
    assert time.monotonic() - start < 30
    done = len(list((tmp_path / "stoppable" / "points").glob("*.json")))
    assert done < 12
    again = vr.run_study(study, results=tmp_path)
    assert again["skipped"] == done and again["computed"] == 12 - done
