"""RheoVM / ActiveJunctionModel configuration JSON: round trips, and a
honeycomb written the way RheoVM's configuration builders lay it out
(periodic box centred on the origin, faces as vertex-id loops, the
parameters kappa, gamma, lambda, A0 per face) has the same energy and
stress here after the unit conversion."""

import json
import math

import numpy as np
import pytest

import vertexrheo as vr


def test_round_trip(tmp_path):
    t = vr.disordered(cells=16, box=4, seed=5, relax=True)
    p = tmp_path / "rheovm.json"
    t.save_rheovm(p)
    doc = json.loads(p.read_text())
    assert doc["mesh"]["box"]["periodic"] and len(doc["mesh"]["faces"]) == t.n_cells
    u = vr.Tissue.load_rheovm(p)
    np.testing.assert_array_equal(u.vertices, t.vertices)
    np.testing.assert_array_equal(u.parameters["p0"], t.parameters["p0"])
    np.testing.assert_allclose(u.areas, t.areas, rtol=1e-13)
    assert u.energy() == pytest.approx(t.energy(), rel=1e-13)
    np.testing.assert_allclose(u.stress(), t.stress(), atol=1e-14)
    assert u.to_rheovm_json() == p.read_text()
    assert u.provenance["options"]["rheovm_units"] == {"length": 1.0, "energy": 1.0, "stress": 1.0}
    # and through vertexrheo.convert, both ways
    q, r = tmp_path / "back.json", tmp_path / "again.json"
    vr.convert(p, q, from_="rheovm", to="vertexrheo")
    vr.convert(q, r, from_="vertexrheo", to="rheovm")
    assert r.read_text() == p.read_text()
    with pytest.raises(ValueError, match="from_ = 'vtk'"):
        vr.convert(p, q, from_="vtk")


def test_cli_convert_equals_python(cli, tmp_path):
    t = vr.hexagonal(nx=4, p0=3.8, perturb=1e-3, seed=2)
    a, b, c = tmp_path / "t.json", tmp_path / "r.json", tmp_path / "back.json"
    t.save(a)
    cli.run("convert", a, "--from", "vertexrheo", "--to", "rheovm", "-o", b)
    assert b.read_text() == t.to_rheovm_json()
    cli.run("convert", b, "--from", "rheovm", "--to", "vertexrheo", "-o", c)
    assert vr.Tissue.load(c).energy() == vr.Tissue.load_rheovm(b).energy()


def rheovm_honeycomb(nx, ny, kappa, gamma, lam, a0):
    """A regular honeycomb of cell area a0 as a RheoVM configuration."""
    s = math.sqrt(2 * a0 / (3 * math.sqrt(3)))  # side of a regular hexagon of area a0
    lx, ly = nx * math.sqrt(3) * s, ny * 1.5 * s

    def wrap(x, y):
        x = (x + lx / 2) % lx - lx / 2
        y = (y + ly / 2) % ly - ly / 2
        return x, y

    ids, verts, faces = {}, [], []
    for j in range(ny):
        for i in range(nx):
            cx = math.sqrt(3) * s * (i + 0.5 * (j % 2)) - lx / 2
            cy = 1.5 * s * j - ly / 2
            loop = []
            for k in range(6):
                ang = math.radians(30 + 60 * k)
                x, y = wrap(cx + s * math.cos(ang), cy + s * math.sin(ang))
                # vertices lie on a grid of (sqrt(3) s/2, s/2)
                key = (
                    round((x + lx / 2) / (math.sqrt(3) * s / 2)) % (2 * nx),
                    round((y + ly / 2) / (s / 2)) % (3 * ny),
                )
                if key not in ids:
                    ids[key] = len(verts)
                    verts.append(
                        {"id": len(verts), "r": [x, y], "boundary": False, "erased": False,
                         "type": "regular", "constraint": "none"}
                    )
                loop.append(ids[key])
            faces.append(
                {"id": len(faces), "vertices": loop, "nsides": 6, "outer": False, "type": "passive",
                 "kappa": kappa, "gamma": gamma, "lambda": lam, "A0": a0, "P0": lam / gamma}
            )
    box = {"periodic": True, "lx": lx, "ly": ly}
    return {"mesh": {"box": box, "vertices": verts, "faces": faces}}, s


def test_rheovm_honeycomb_has_the_same_energy_and_stress(cli, tmp_path):
    # RheoVM's builder defaults: kappa = 1, gamma = 0.25, A0 = sqrt(3)/2;
    # lambda for a target shape index 3.6 (P0 = lambda/gamma = 3.6 sqrt(A0))
    kappa, gamma, a0 = 1.0, 0.25, math.sqrt(3) / 2
    lam = gamma * 3.6 * math.sqrt(a0)
    doc, side = rheovm_honeycomb(6, 6, kappa, gamma, lam, a0)
    p = tmp_path / "hexagonal.json"
    p.write_text(json.dumps(doc))
    t = vr.Tissue.load_rheovm(p)
    units = t.provenance["options"]["rheovm_units"]
    assert units["length"] == pytest.approx(math.sqrt(a0))
    assert units["energy"] == pytest.approx(kappa * a0**2)
    assert t.n_cells == 36 and np.all(t.neighbours == 6)
    np.testing.assert_allclose(t.areas, 1.0, rtol=1e-12)
    # RheoVM's energy in its units, from its force code's convention:
    # kappa/2 (A - A0)^2 + gamma/2 (P - lambda/gamma)^2 per cell
    e_rheovm = 36 * (0.5 * gamma * (6 * side - lam / gamma) ** 2)
    assert t.energy() * units["energy"] == pytest.approx(e_rheovm, rel=1e-12)
    # our hexagonal tiling with the converted parameters: same state
    h = vr.hexagonal(nx=4, p0=3.6, gamma=gamma / (kappa * a0))
    assert t.parameters["uniform"]["gamma"] == pytest.approx(vr.theory()["gamma"], rel=1e-14)
    assert t.energy() / t.n_cells == pytest.approx(h.energy() / h.n_cells, rel=1e-12)
    np.testing.assert_allclose(t.stress(), h.stress(), atol=1e-13)
    assert t.max_force() < 1e-12
    # its stress in RheoVM's units: isotropic tension sigma = (P/(2A)) gamma (P - P0)
    tension = gamma * (6 * side - lam / gamma) * 6 * side / (2 * a0)
    np.testing.assert_allclose(t.stress() * units["stress"], tension * np.eye(2), atol=1e-13)
    # the CLI reads it the same
    q = tmp_path / "t.json"
    cli.run("convert", p, "--from", "rheovm", "--to", "vertexrheo", "-o", q)
    assert cli.json("measure", q)["energy"] == t.energy()


def test_bad_rheovm_files(tmp_path):
    p = tmp_path / "bad.json"
    p.write_text('{"mesh": {"vertices": [], "faces": []}}')
    with pytest.raises(ValueError, match="not a RheoVM configuration: no `mesh.box`"):
        vr.Tissue.load_rheovm(p)
    with pytest.raises(FileNotFoundError):
        vr.Tissue.load_rheovm(tmp_path / "missing.json")
