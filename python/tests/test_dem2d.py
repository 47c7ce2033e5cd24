"""The Python package against the Rust API, bit for bit.

The reference (``$DEM2D_REFERENCE``) is written by tests/python.rs from the
Rust API: one line per quantity, a name and the bits of each double in hex.
``cargo test --test python`` builds the library, writes the reference and
runs this suite; run alone, the tests that need the reference skip.
"""

import math
import os

import numpy as np
import pytest

import dem2d

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HEX_PATCH = os.path.join(ROOT, "examples-c", "data", "hex_patch.txt")


@pytest.fixture(scope="module")
def reference():
    path = os.environ.get("DEM2D_REFERENCE")
    if not path:
        pytest.skip("DEM2D_REFERENCE not set (cargo test --test python sets it)")
    ref = {}
    with open(path) as f:
        for line in f:
            w = line.split()
            ref[w[0]] = np.array([int(b, 16) for b in w[1:]], dtype=np.uint64).view(np.float64)
    return ref


def bits(a):
    return np.ascontiguousarray(a, dtype=np.float64).reshape(-1).view(np.uint64)


def assert_bits(got, want):
    got, want = bits(got), bits(want)
    assert got.shape == want.shape
    assert np.array_equal(got, want), np.nonzero(got != want)


def read_hex_patch():
    with open(HEX_PATCH) as f:
        rows = [l.split() for l in f if l.strip() and not l.startswith("#")]
    h = np.array(rows[0][1:], dtype=float).reshape(2, 2)
    l = np.array(rows[1][1:], dtype=float).reshape(2, 2)
    n = int(rows[2][1])
    p = np.array(rows[3 : 3 + n], dtype=float)
    nc = int(rows[3 + n][1])
    c = np.array(rows[4 + n : 4 + n + nc], dtype=float)
    return dict(
        positions=p[:, 0:2],
        radii=p[:, 2],
        motion=p[:, 3:5],
        spins=p[:, 5],
        pairs=c[:, 0:2].astype(np.uint32),
        shifts=c[:, 2:4].astype(np.int32),
        normal_forces=c[:, 4],
        h=h,
        cell_gradient=l,
    )


def test_version_is_the_package_version():
    assert ".".join(map(str, dem2d.version())) == dem2d.__version__


def test_voidcells_match_rust(reference):
    a = read_hex_patch()
    vc = dem2d.voidcell_analyse(slip_beta=0.5, slip_sense=dem2d.SLIP_MINUS, **a)
    assert_bits(vc.area, reference["cells_area"])
    assert np.array_equal(vc.valence, reference["cells_valence"].astype(np.uint32))
    assert_bits(vc.centroid, reference["cells_centroid"])
    assert_bits(vc.gradient, reference["cells_gradient"])
    assert_bits(vc.d_norm, reference["cells_d_norm"])
    assert_bits(vc.material_spin, reference["cells_material_spin"])
    assert_bits(vc.slip, reference["cells_slip"])
    s = vc.summary
    assert_bits([s["area"], s["d_norm"], s["material_spin"], s["particle_spin"]], reference["means"])
    # On the torus V - E + F = 0 and the cells tile the cell.
    assert s["nodes"] - s["edges"] + s["cells"] == 0
    assert abs(vc.area.sum() - np.linalg.det(a["h"])) < 1e-12 * np.linalg.det(a["h"])


def test_fabric_matches_rust(reference):
    a = read_hex_patch()
    f = dem2d.contact_fabric(a["positions"], a["pairs"], a["shifts"], a["normal_forces"], a["h"])
    r = reference["fabric"]
    assert f.contacts == int(r[0])
    assert_bits(f.moment, r[1:5])
    assert_bits(f.anisotropy, r[5:9])
    assert_bits([f.magnitude, f.direction], r[9:11])
    assert abs(np.trace(f.moment) - 1.0) < 1e-15


def lattice_scene():
    n = 6
    sc = dem2d.Scene(n * n, cell=np.eye(2) * n, kn=1e6, kt=1e6, mu=0.5, skin=0.1)
    for i in range(n):
        for j in range(n):
            k = float(i * n + j)
            x = i + 0.5 + 0.02 * math.sin(1.7 * k)
            y = j + 0.5 + 0.015 * math.cos(2.3 * k)
            sc.add_disk(x, y, 0.52 + 0.01 * math.sin(k), 1.0)
    return sc


def test_scene_matches_rust(reference):
    with lattice_scene() as sc:
        sc.compute_forces()
        assert_bits(sc.stress(), reference["scene_stress0"])
        sc.set_velocity_gradient([[0.0, 0.05], [0.0, 0.0]])
        sc.run(1e-4, 200)
        assert_bits(sc.positions(), reference["scene_positions"])
        assert_bits(sc.velocities(), reference["scene_velocities"])
        assert_bits(sc.spins(), reference["scene_spins"])
        assert_bits(sc.stress(kinetic=True), reference["scene_stress"])
        assert_bits(sc.cell(), reference["scene_cell"])


def test_scene_contacts_feed_the_analysis():
    with lattice_scene() as sc:
        sc.compute_forces()
        pairs, shifts, forces = sc.contacts()
        assert len(pairs) > 36
        vc = dem2d.voidcell_analyse(
            sc.positions(), np.full(36, 0.5), pairs, forces[:, 0], shifts, h=sc.cell(), slip=False
        )
        assert abs(vc.area.sum() - 36.0) < 1e-12
        fab = dem2d.contact_fabric(sc.positions(), pairs, shifts, forces, sc.cell())
        assert fab.contacts == len(pairs)


def test_affine_motion_gives_every_cell_the_imposed_gradient():
    a = read_hex_patch()
    l = np.array([[0.01, 0.03], [-0.02, 0.005]])
    motion = a["positions"] @ l.T
    a.update(motion=motion, cell_gradient=l, spins=None)
    vc = dem2d.voidcell_analyse(**a)
    assert np.abs(vc.gradient - l).max() < 1e-14


def test_errors_raise_with_the_status():
    a = read_hex_patch()
    a["radii"] = a["radii"].copy()
    a["radii"][3] = float("nan")
    with pytest.raises(dem2d.Dem2dError) as e:
        dem2d.voidcell_analyse(slip=False, **a)
    assert e.value.status == 5  # DEM2D_STATUS_NON_FINITE_INPUT
    with pytest.raises(TypeError):
        dem2d.voidcell_analyse(slip_angle=1.0, **read_hex_patch())


def test_open_plane_analysis():
    # The contacts of the patch that do not cross the cell, in the plane.
    a = read_hex_patch()
    inside = np.all(a["shifts"] == 0, axis=1)
    vc = dem2d.voidcell_analyse(
        a["positions"],
        a["radii"],
        a["pairs"][inside],
        a["normal_forces"][inside],
        motion=a["positions"] @ np.array([[0.0, 0.02], [0.0, 0.0]]).T,
        cell_gradient=None,
    )
    s = vc.summary
    assert s["cells"] > 0
    assert s["nodes"] - s["edges"] + s["cells"] == 1
    assert np.all(vc.area > 0)
    # An affine motion gives every cell its gradient.
    assert np.abs(vc.gradient - np.array([[0.0, 0.02], [0.0, 0.0]])).max() < 1e-14
