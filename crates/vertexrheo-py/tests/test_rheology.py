import os
import signal
import threading
import time

import numpy as np
import pytest

import vertexrheo as vr
from conftest import read_csv


def floats(col):
    return np.array([float(x) for x in col])


@pytest.mark.parametrize("mode", ["shear", "bulk"])
def test_linear_sweep_equals_the_clis(cli, tmp_path, hex4, mode):
    p = tmp_path / "t.json"
    hex4.save(p)
    csv = read_csv(
        cli.run("sweep", p, "--mode", mode, "--omega-min", 1e-3, "--omega-max", 1e2, "--points", 12)
    )
    r = vr.sweep(hex4, omega_min=1e-3, omega_max=1e2, points=12, mode=mode)
    assert r.method == csv["method"][0] == "linear-krylov"
    for name in ("omega", "storage", "loss"):
        a = getattr(r, name)
        assert a.dtype == np.float64 and a.shape == (12,)
        np.testing.assert_allclose(a, floats(csv[name]), rtol=1e-12, atol=0)
    assert r.cycles.dtype == np.int64 and r.converged.dtype == np.bool_
    assert np.all(np.isnan(r.dt)) and np.all(r.converged)
    assert r.complex.dtype == np.complex128 and len(r) == 12
    # the same frequencies as an array
    s = vr.sweep(hex4, r.omega, mode=mode)
    np.testing.assert_array_equal(s.storage, r.storage)


def test_time_domain_sweep_equals_the_clis(cli, tmp_path, hex4):
    p = tmp_path / "t.json"
    hex4.save(p)
    args = ("--method", "time", "--omega-min", 3, "--omega-max", 10, "--points", 2, "--tol", 1e-4)
    csv = read_csv(cli.run("sweep", p, *args))
    r = vr.sweep(hex4, omega_min=3, omega_max=10, points=2, method="time", tol=1e-4)
    assert r.method == "time"
    for name in ("omega", "storage", "loss", "dt", "last_change"):
        np.testing.assert_allclose(getattr(r, name), floats(csv[name]), rtol=1e-12)
    assert list(r.cycles) == [int(c) for c in csv["cycles"]]
    assert list(r.converged) == [c == "true" for c in csv["converged"]]
    # the exact steady state of the discrete protocol agrees with it
    d = vr.sweep(hex4, r.omega, discrete=True)
    np.testing.assert_allclose(d.storage, r.storage, rtol=1e-3)
    np.testing.assert_array_equal(d.dt, r.dt)


def test_sweep_refuses_bad_input_as_the_cli(cli, tmp_path, hex4):
    t = vr.hexagonal(nx=4, p0=3.6, perturb=1e-2, seed=1)
    p = tmp_path / "t.json"
    t.save(p)
    msg = cli.error("sweep", p, "--omega-min", 1, "--omega-max", 2)
    with pytest.raises(ValueError) as e:
        vr.sweep(t, omega_min=1, omega_max=2)
    assert str(e.value) == msg and "not force-free" in msg
    with pytest.raises(ValueError, match="frequencies need 0 < omega_min <= omega_max"):
        vr.sweep(hex4, omega_min=2, omega_max=1)
    with pytest.raises(ValueError, match=r"omega\[1\] = -1 must be finite and > 0"):
        vr.sweep(hex4, [1.0, -1.0])
    with pytest.raises(ValueError, match="give either omega"):
        vr.sweep(hex4)
    with pytest.raises(ValueError, match="mode 'twist'"):
        vr.sweep(hex4, [1.0], mode="twist")
    with pytest.raises(ValueError, match="method 'fast'"):
        vr.sweep(hex4, [1.0], method="fast")
    with pytest.raises(ValueError, match="needs discrete=True"):
        vr.sweep(hex4, [1.0], dt=0.01)
    with pytest.raises(TypeError):
        vr.sweep(hex4, "abc")


def test_spectrum_equals_the_clis(cli, tmp_path, hex4):
    p = tmp_path / "t.json"
    hex4.save(p)
    ref = cli.json("spectrum", p)
    s = vr.spectrum(hex4)
    assert s.phase == ref["phase"] == "solid"
    assert s.zero_modes == ref["zero_modes"]
    assert s.eigenvalues.shape == (2 * hex4.n_vertices,)
    np.testing.assert_allclose(s.eigenvalues, ref["eigenvalues"], rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(s.dos[0], ref["dos"]["omega"], rtol=1e-12)
    np.testing.assert_allclose(s.dos[1], ref["dos"]["cumulative"], rtol=1e-12)
    tau, w = s.relaxation_spectrum
    np.testing.assert_allclose(tau, ref["relaxation_spectrum"]["tau"], rtol=1e-10)
    np.testing.assert_allclose(w, ref["relaxation_spectrum"]["weight"], rtol=1e-10, atol=1e-15)
    assert s.affine_modulus == pytest.approx(ref["affine_modulus"], rel=1e-12)
    assert s.equilibrium_modulus == pytest.approx(ref["equilibrium_modulus"], rel=1e-10)
    r = vr.sweep(hex4, [0.1, 1.0])
    np.testing.assert_allclose(s.modulus([0.1, 1.0]), r.complex, rtol=1e-12)
    assert "solid" in repr(s)


def test_fluid_phase():
    t = vr.hexagonal(nx=4, p0=3.9, perturb=1.5e-4, seed=1, relax=True)
    assert vr.spectrum(t).phase == "fluid"


def test_hessian():
    t = vr.hexagonal(nx=4, relax=True)
    n = 2 * t.n_vertices
    data, indices, indptr, m, xi = vr.hessian_csc(t)
    assert m == n and indptr.shape == (n + 1,) and xi.shape == (n,)
    assert data.dtype == np.float64 and indices.dtype == np.int64
    sp = pytest.importorskip("scipy.sparse")
    h = vr.hessian(t)
    assert sp.issparse(h) and h.shape == (n, n)
    dense = h.toarray()
    np.testing.assert_allclose(dense, dense.T, atol=1e-12)
    ev = np.linalg.eigvalsh(dense)
    np.testing.assert_allclose(ev[2:], vr.spectrum(t).eigenvalues[2:], rtol=1e-8, atol=1e-10)


def test_theory_equals_the_clis(cli):
    assert vr.theory(p0=3.6) == cli.json("theory", "--p0", 3.6)
    assert vr.theory(3.5, predeform="biaxial:1.02") == cli.json(
        "theory", "--p0", 3.5, "--predeform", "biaxial:1.02"
    )
    with pytest.raises(ValueError):
        vr.theory(p0=-1.0)


def test_to_pandas(hex4):
    pd = pytest.importorskip("pandas")
    df = vr.sweep(hex4, [0.1, 1.0]).to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns[:3]) == ["omega", "storage", "loss"]


def test_a_long_sweep_can_be_interrupted(hex4):
    # 40 frequencies of the time-domain protocol take tens of seconds; a
    # SIGINT (Ctrl-C) half a second in stops the sweep between frequencies
    omega = np.geomspace(0.05, 0.5, 40)
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            vr.sweep(hex4, omega, method="time", tol=1e-12)
    finally:
        timer.cancel()
    assert time.monotonic() - start < 15


def test_a_long_relaxation_can_be_interrupted():
    # a 2000-cell disordered tiling relaxes for many seconds at this
    # tolerance; a SIGINT half a second in stops FIRE at its next iteration
    # and leaves the tissue as it was
    t = vr.disordered(cells=2000, box=2000**0.5, seed=3, p0=3.7)
    before = t.vertices.copy()
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            t.relax(ftol=1e-14)
    finally:
        timer.cancel()
    assert time.monotonic() - start < 10
    np.testing.assert_array_equal(t.vertices, before)


def test_a_long_linear_sweep_can_be_interrupted():
    # the sparse path factorises once per frequency: 3000 frequencies of a
    # 1680-cell honeycomb (force-free as built) take far longer than the
    # half second before SIGINT, which stops it at the next frequency
    t = vr.hexagonal(nx=40, p0=3.6)
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            vr.sweep(t, np.geomspace(1e-3, 1e3, 3000), path="sparse")
    finally:
        timer.cancel()
    assert time.monotonic() - start < 10


def test_sizes_above_the_memory_budget_are_refused_before_allocating():
    limit = vr.memory_limit()
    assert limit > 0
    try:
        vr.set_memory_limit("1M")
        assert vr.memory_limit() == 1_000_000
        with pytest.raises(MemoryError, match="set_memory_limit"):
            vr.hexagonal(nx=200)
        vr.set_memory_limit(200_000_000)
        t = vr.hexagonal(nx=30)  # 960 cells
        with pytest.raises(MemoryError, match="dense eigendecomposition"):
            vr.spectrum(t)
        with pytest.raises(MemoryError):
            vr.sweep(t, [1.0], path="dense")
        with pytest.raises(ValueError, match="memory limit"):
            vr.set_memory_limit("12 parsecs")
        with pytest.raises(ValueError, match="memory limit"):
            vr.set_memory_limit(0)
    finally:
        vr.set_memory_limit(None)
    assert vr.memory_limit() == limit


def test_internal_dissipation_equals_the_clis(cli, tmp_path, hex4):
    t = hex4.copy()
    t.set_dissipation(junction_viscosity=0.5, cell_friction=0.2, friction=0.8)
    assert t.dissipation["junction_viscosity"] == 0.5 and t.dissipation["rates"] == "total"
    p = tmp_path / "t.json"
    hex4.save(p)
    flags = ("--junction-viscosity", 0.5, "--cell-friction", 0.2, "--friction", 0.8)
    grid = ("--omega-min", 1e-2, "--omega-max", 1e3, "--points", 8)
    csv = read_csv(cli.run("sweep", p, *grid, *flags))
    r = vr.sweep(t, omega_min=1e-2, omega_max=1e3, points=8)
    np.testing.assert_allclose(r.loss, floats(csv["loss"]), rtol=1e-12, atol=0)
    # the Jeffreys response: G'' grows with omega at high frequency
    assert r.loss[-1] / r.loss[-2] > 0.9 * r.omega[-1] / r.omega[-2]
    # the dissipation travels in the tissue file
    q = tmp_path / "d.json"
    t.save(q)
    assert vr.Tissue.load(q).dissipation == t.dissipation
    csv2 = read_csv(cli.run("sweep", q, *grid))
    np.testing.assert_allclose(floats(csv2["loss"]), floats(csv["loss"]), rtol=1e-12, atol=0)
    with pytest.raises(ValueError, match="friction 0"):
        t.set_dissipation(friction=0.0)
    with pytest.raises(ValueError, match="rates"):
        t.set_dissipation(rates="sideways")


def test_spectrum_elements_rebuild_the_modulus(hex4):
    t = hex4.copy()
    t.set_dissipation(junction_viscosity=1.0)
    s = vr.spectrum(t, mode="bulk")
    # closed form of the honeycomb: eta_inf = gJ/sqrt(3) in bulk
    assert abs(s.high_frequency_viscosity - 1 / np.sqrt(3)) < 1e-10
    e = vr.spectrum(t, mode="shear")
    tau, g = e.elements[:, 0], e.elements[:, 1]
    w = np.array([1e-2, 1.0, 1e2])
    rebuilt = (
        e.equilibrium_modulus
        + 1j * w * e.high_frequency_viscosity
        + (g * 1j * w[:, None] * tau / (1 + 1j * w[:, None] * tau)).sum(axis=1)
    )
    np.testing.assert_allclose(rebuilt, e.modulus(w), rtol=1e-9)


def test_step_strain_equals_the_clis_and_its_exact_response(cli, tmp_path, hex4):
    p = tmp_path / "t.json"
    hex4.save(p)
    args = ("--t-max", 5, "--points", 6)
    csv = read_csv(cli.run("step", p, *args))
    r = vr.step_strain(hex4, t_max=5, points=6)
    np.testing.assert_allclose(r["time"], floats(csv["time"]), rtol=1e-12)
    np.testing.assert_allclose(
        r["relaxation_modulus"], floats(csv["relaxation_modulus"]), rtol=1e-12
    )
    exact = vr.step_strain(hex4, t_max=5, points=6, method="linear", discrete=True)
    np.testing.assert_allclose(r["relaxation_modulus"], exact["relaxation_modulus"], rtol=1e-6)
    assert r["method"] == "time" and exact["method"] == "linear-discrete"
    assert r["t1_events"].dtype == np.int64 and not r["t1_events"].any()
    with pytest.raises(ValueError, match="strain step 0"):
        vr.step_strain(hex4, 0.0)


def test_creep_equals_the_clis_and_its_exact_response(cli, tmp_path, hex4):
    p = tmp_path / "t.json"
    hex4.save(p)
    csv = read_csv(cli.run("creep", p, "--t-max", 5, "--points", 6))
    r = vr.creep(hex4, t_max=5, points=6)
    np.testing.assert_allclose(r["time"], floats(csv["time"]), rtol=1e-12)
    np.testing.assert_allclose(r["compliance"], floats(csv["compliance"]), rtol=1e-12)
    np.testing.assert_allclose(r["strain"], r["compliance"] * 1e-7, rtol=1e-12)
    exact = vr.creep(hex4, t_max=5, points=6, method="linear", discrete=True)
    np.testing.assert_allclose(r["compliance"], exact["compliance"], rtol=1e-6)
    assert r["end"] == "completed" and exact["end"] is None
    assert r["method"] == "time" and exact["method"] == "linear-discrete"
    with pytest.raises(ValueError, match="imposed stress 0"):
        vr.creep(hex4, 0.0)
    with pytest.raises(ValueError, match="discrete=True applies"):
        vr.creep(hex4, discrete=True)
