import copy
import json

import numpy as np
import pytest

import vertexrheo as vr


def test_shapes_and_dtypes():
    t = vr.hexagonal(nx=4, p0=3.6)
    nc, nv = t.n_cells, t.n_vertices
    assert (nc, nv) == (24, 48) and len(t) == nc
    for arr, shape, dtype in [
        (t.vertices, (nv, 2), np.float64),
        (t.box, (2, 2), np.float64),
        (t.areas, (nc,), np.float64),
        (t.perimeters, (nc,), np.float64),
        (t.shape_index, (nc,), np.float64),
        (t.neighbours, (nc,), np.int64),
        (t.cell_stress, (nc, 2, 2), np.float64),
        (t.forces(), (nv, 2), np.float64),
        (t.stress(), (2, 2), np.float64),
    ]:
        assert arr.shape == shape and arr.dtype == dtype
    assert len(t.cells) == nc and all(c.dtype == np.int64 and c.shape == (6,) for c in t.cells)
    assert all(c.shape == (6, 3) for c in t.corners)
    assert all(p.shape == (6, 2) for p in t.polygons)
    assert np.all(t.neighbours == 6)
    np.testing.assert_allclose(t.shape_index, t.perimeters / np.sqrt(t.areas))
    assert t.areas.sum() == pytest.approx(t.box_area)
    assert t.parameters["uniform"]["p0"] == 3.6
    assert t.parameters["p0"].shape == (nc,)
    assert t.provenance["generator"] == "hex"
    assert "24 cells" in repr(t)


def test_generated_tissue_equals_the_clis(cli, tmp_path):
    p = tmp_path / "hex.json"
    cli.run("tissue", "hex", "--nx", 5, "--p0", 3.7, "--perturb", 1e-3, "--seed", 3, "-o", p)
    t = vr.hexagonal(nx=5, p0=3.7, perturb=1e-3, seed=3)
    assert vr.Tissue.load(p) == t
    p = tmp_path / "dis.json"
    cli.run("tissue", "disordered", "--cells", 20, "--box", 5, "--seed", 2, "--p0", 3.7, "-o", p)
    d = vr.disordered(cells=20, box=5, seed=2, p0=3.7)
    assert vr.Tissue.load(p) == d
    assert d.provenance["options"] == json.loads(p.read_text())["provenance"]["options"]


def test_measure_energy_stress_equal_the_clis(cli, tmp_path, hex4):
    p = tmp_path / "t.json"
    hex4.save(p)
    m = cli.json("measure", p)
    assert hex4.measure() == m
    assert hex4.energy() == m["energy"]
    s = hex4.stress()
    assert [s[0, 0], s[0, 1], s[1, 1]] == [m["stress"][k] for k in ("xx", "xy", "yy")]
    assert hex4.pressure() == m["pressure"]


def test_save_load_round_trip(tmp_path):
    t = vr.disordered(cells=16, box=4, seed=5, relax=True)
    p = tmp_path / "t.json"
    t.save(p)
    u = vr.Tissue.load(str(p))
    assert u == t
    assert p.read_text() == t.to_json() == u.to_json()
    assert vr.Tissue.from_json(t.to_json()) == t
    assert u.provenance == t.provenance
    np.testing.assert_array_equal(u.vertices, t.vertices)


def test_relax_equals_the_clis(cli, tmp_path):
    t = vr.hexagonal(nx=4, p0=3.85, perturb=1e-3, seed=1)
    p, q = tmp_path / "in.json", tmp_path / "out.json"
    t.save(p)
    cli.run("relax", p, "-o", q)
    report = t.relax()
    assert t.max_force() <= 1e-12
    assert report["t1"] is None  # hexagonal: topology fixed by the library's rule
    r = vr.Tissue.load(q)
    np.testing.assert_array_equal(r.vertices, t.vertices)
    assert r.provenance["options"]["relax"]["report"] == report["report"]


def test_relax_not_converged_is_a_convergence_error():
    t = vr.disordered(cells=20, box=5, seed=1)
    before = t.vertices.copy()
    with pytest.raises(vr.ConvergenceError, match="FIRE did not converge in 10 iterations"):
        t.relax(max_iter=10, polish=False)
    assert issubclass(vr.ConvergenceError, RuntimeError)
    # a failed relaxation leaves the tissue as it was
    np.testing.assert_array_equal(t.vertices, before)


def test_two_stage_relax_equals_the_clis(cli, tmp_path):
    # the paper code's rule at its run scripts' lengths
    t = vr.disordered(cells=40, box=40**0.5, seed=2, p0=3.85)
    p, q = tmp_path / "in.json", tmp_path / "out.json"
    t.save(p)
    cli.run("relax", p, "--t1-rule", "two-stage", "--t1-threshold", 0.2149,
            "--t1-new-length-factor", 1.1, "-o", q)
    report = t.relax(t1_rule="two-stage", t1_threshold=0.2149, t1_new_length_factor=1.1)
    assert report["t1"]["rule"] == "two-stage"
    r = vr.Tissue.load(q)
    np.testing.assert_array_equal(r.vertices, t.vertices)
    assert t.max_force() <= 1e-12
    with pytest.raises(ValueError, match="t1_rule 'twostage' is not one of"):
        t.relax(t1_rule="twostage")


def test_relax_bad_option_is_a_value_error(cli, tmp_path):
    t = vr.hexagonal(nx=4)
    p = tmp_path / "t.json"
    t.save(p)
    msg = cli.error("relax", p, "--t1-new-length-factor", 0.5)
    with pytest.raises(ValueError) as e:
        t.relax(t1_new_length_factor=0.5)
    assert str(e.value) == msg


def test_deform_and_copy():
    t = vr.hexagonal(nx=4)
    u = t.copy()
    b = t.box
    t.deform("shear", 0.01)
    np.testing.assert_allclose(t.box, np.array([[1, 0.01], [0, 1]]) @ b)
    assert u != t and np.all(u.box == b)
    v = copy.deepcopy(u)
    v.deform("biaxial", 1.1)
    np.testing.assert_allclose(v.areas, 1.21 * u.areas)
    v.deform("bulk", -0.5)
    np.testing.assert_allclose(v.box, 0.55 * b)
    u.apply([[1.0, 0.0], [0.0, 2.0]])
    np.testing.assert_allclose(u.box_area, 2 * t.box_area)
    with pytest.raises(ValueError, match="unknown pre-deformation kind 'twist'"):
        t.deform("twist", 1.0)
    with pytest.raises(ValueError, match="-1"):
        t.deform("uniaxial", -1.0)
    with pytest.raises(ValueError):
        t.deform("shear", float("nan"))
    with pytest.raises(ValueError, match="degenerate"):
        t.apply([[1.0, 0.0], [0.0, 0.0]])


def test_bad_parameters_are_value_errors_with_the_clis_messages(cli):
    cases = [
        (("tissue", "hex", "--nx", 1), lambda: vr.hexagonal(nx=1)),
        (("tissue", "hex", "--p0", 200), lambda: vr.hexagonal(p0=200.0)),
        (("tissue", "hex", "--gamma", 1e7), lambda: vr.hexagonal(gamma=1e7)),
        (("tissue", "disordered", "--cells", 2), lambda: vr.disordered(cells=2)),
        (
            ("tissue", "hex", "--predeform", "twist:1"),
            lambda: vr.hexagonal(predeform="twist:1"),
        ),
    ]
    for args, call in cases:
        msg = cli.error(*args)
        with pytest.raises(ValueError) as e:
            call()
        assert msg.endswith(str(e.value).removeprefix("predeform: ")), (args, msg, str(e.value))


def test_file_errors(cli, tmp_path):
    missing = tmp_path / "missing.json"
    with pytest.raises(FileNotFoundError) as e:
        vr.Tissue.load(missing)
    assert str(e.value) == cli.error("measure", missing)
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    with pytest.raises(ValueError) as e:
        vr.load(bad)
    assert str(e.value) == cli.error("measure", bad)
    t = vr.hexagonal(nx=4)
    doc = json.loads(t.to_json())
    doc["parameters"]["uniform"]["k"] = -1
    bad.write_text(json.dumps(doc))
    with pytest.raises(ValueError, match="K = -1 is not physical") as e:
        vr.load(bad)
    assert str(e.value) == cli.error("measure", bad)
    with pytest.raises(OSError):
        t.save(tmp_path / "no" / "such" / "dir" / "t.json")


def test_no_panic_reaches_python():
    with pytest.raises(vr.InternalError, match="deliberate test panic"):
        vr._core._panic_for_tests()
