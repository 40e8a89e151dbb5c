"""vorotet.load, info, nearest, distance_field: against the vorotet program's outputs on the same
input, and against hand-computed answers on a unit cube."""
import json
import math

import numpy as np
import pytest

import vorotet
from conftest import assert_ctrl_c_cancels, cube, read_csv, read_nrrd


def parse_off(path):
    """A triangle-only OFF without comments after the counts, parsed here."""
    lines = [l for l in open(path) if l.strip() and not l.startswith("#")]
    nv, nf, _ = map(int, lines[1].split())
    V = np.array([[float(x) for x in l.split()] for l in lines[2 : 2 + nv]])
    F = np.array([[int(x) for x in l.split()[1:]] for l in lines[2 + nv : 2 + nv + nf]])
    return V, F


def test_load_gives_the_file_arrays(bracket):
    objects = vorotet.load(bracket)
    assert len(objects) == 1
    V, F, name = objects[0]
    assert name == "l_bracket"
    assert V.dtype == np.float64 and V.shape == (12, 3)
    assert F.dtype == np.int64 and F.shape == (20, 3)
    V0, F0 = parse_off(bracket)  # no duplicate or unused vertex in it: nothing welded
    assert np.array_equal(V, V0) and np.array_equal(F, F0)
    # Several files, and an OBJ's groups, are several objects.
    assert [o[2] for o in vorotet.load([bracket, str(bracket)])] == ["l_bracket", "l_bracket"]


def test_load_welds_as_the_reader_does(tmp_path):
    # Vertex 3 repeats vertex 0 (with -0.0), vertex 4 is unused.
    path = tmp_path / "w.off"
    path.write_text("OFF\n5 2 0\n0 0 0\n1 0 0\n0 1 0\n-0.0 0 0\n7 7 7\n3 0 1 2\n3 3 2 1\n")
    (V, F, _), = vorotet.load(path)
    assert np.array_equal(V, [[0, 0, 0], [1, 0, 0], [0, 1, 0]])
    assert np.array_equal(F, [[0, 1, 2], [0, 2, 1]])


def test_info_is_the_cli_json(cli, bracket, tmp_path):
    out = tmp_path / "info.json"
    cli("info", bracket, "--stats", out)
    expected = json.loads(out.read_text())
    del expected["files"]
    for o in expected["objects"]:
        del o["file"]
    assert vorotet.info(vorotet.load(bracket)) == expected
    # The same from the bare arrays, named "mesh".
    V, F, _ = vorotet.load(bracket)[0]
    got = vorotet.info(V, F)
    assert got["objects"][0].pop("name") == "mesh"
    expected["objects"][0].pop("name")
    assert got == expected
    assert vorotet.info(V, F, self_intersections=False)["defects"]["self_intersections_checked"] is False


def test_info_counts_the_defects_of_an_open_box():
    V, F = cube()
    d = vorotet.info(V, F[:-2])["defects"]  # one square left out: 4 boundary edges
    assert (d["boundary_edges"], d["closed"], d["sign_method"]) == (4, False, "winding-number")
    two = vorotet.info([(V, F), (V + 3, F, "far")])
    assert [o["name"] for o in two["objects"]] == ["mesh 0", "far"]
    assert two["defects"]["components"] == 2 and two["triangles"] == 24


# Points around the unit cube of conftest.cube and their answers by hand: (point, distance,
# closest point, site kind, lowest triangle holding the site). Squares are split along the
# diagonal from their first corner; triangle 3 is (4, 7, 6) on top, 8 is (0, 4, 6) at x = 0.
CUBE_POINTS = [
    ((0.2, 0.7, 2.0), 1.0, (0.2, 0.7, 1.0), "face", 3),
    ((2.0, 2.0, 2.0), math.sqrt(3.0), (1.0, 1.0, 1.0), "vertex", 2),
    ((0.3, 2.0, 2.0), math.sqrt(2.0), (0.3, 1.0, 1.0), "edge", 3),
    ((-1.0, 0.5, 0.5), 1.0, (0.0, 0.5, 0.5), "edge", 8),  # on the diagonal of x = 0
    ((0.5, 0.6, 0.25), 0.25, (0.5, 0.6, 0.0), "face", 0),  # inside
]


def test_nearest_on_a_unit_cube():
    V, F = cube()
    P = np.array([p[0] for p in CUBE_POINTS])
    distance, closest, kind, triangle = vorotet.nearest(V, F, P)
    signed = vorotet.nearest(V, F, P, signed=True)[0]
    for i, (_, d, c, k, t) in enumerate(CUBE_POINTS):
        assert distance[i] == pytest.approx(d, rel=1e-15)
        assert np.allclose(closest[i], c, rtol=0, atol=1e-15)
        assert (kind[i], triangle[i]) == (k, t)
    assert np.array_equal(signed, [1.0, distance[1], distance[2], 1.0, -0.25])
    # The grid locates the same answers.
    assert np.array_equal(vorotet.nearest(V, F, P, grid=True, threads=1)[0], distance)
    assert vorotet.nearest(V, F, np.zeros((0, 3)))[0].shape == (0,)


def test_nearest_is_the_cli_csv(cli, bracket, tmp_path):
    rng = np.random.default_rng(28)
    print("seed 28")
    P = rng.uniform(-1.0, 5.0, (200, 3))
    pts = tmp_path / "p.txt"
    pts.write_text("".join("%.17g %.17g %.17g\n" % tuple(p) for p in P))
    cli("nearest", bracket, "--points", pts, "-o", tmp_path / "n.csv")
    rows = read_csv(tmp_path / "n.csv")
    V, F, _ = vorotet.load(bracket)[0]
    distance, closest, kind, triangle = vorotet.nearest(V, F, P)
    signed = vorotet.nearest(V, F, P, signed=True)[0]
    assert np.array_equal(distance, [float(r["distance"]) for r in rows])
    assert np.array_equal(signed, [float(r["signed_distance"]) for r in rows])
    assert np.array_equal(closest, [[float(r[k]) for k in ("cx", "cy", "cz")] for r in rows])
    assert list(kind) == [r["site_kind"] for r in rows]
    assert list(triangle) == [int(r["triangle"]) for r in rows]


@pytest.mark.parametrize("signed", [False, True])
def test_distance_field_is_the_cli_nrrd(cli, bracket, tmp_path, signed):
    out = tmp_path / "d.nrrd"
    cli("distance", bracket, "--resolution", 24, *(["--signed"] if signed else []), "-o", out)
    values, origin, spacing = read_nrrd(out)
    got, got_origin, got_spacing = vorotet.distance_field(vorotet.load(bracket), resolution=24,
                                                          signed=signed)
    assert got.dtype == np.float32 and got.shape == values.shape
    assert np.array_equal(got, values)
    assert np.array_equal(got_origin, origin) and got_spacing == spacing
    one_thread = vorotet.distance_field(vorotet.load(bracket), resolution=24, signed=signed,
                                        threads=1)[0]
    assert np.array_equal(one_thread, values)


def test_distance_field_of_a_cube_is_the_analytic_one():
    V, F = cube()
    values, origin, h = vorotet.distance_field(V, F, resolution=11, signed=True)
    i, j, k = np.meshgrid(*[np.arange(n) for n in values.shape], indexing="ij")
    p = origin + h * np.stack([i, j, k], axis=-1)
    q = np.abs(p - 0.5) - 0.5  # > 0 outside the slab of that axis
    outside = np.linalg.norm(np.maximum(q, 0.0), axis=-1)
    inside = np.minimum(np.max(q, axis=-1), 0.0)
    np.testing.assert_allclose(values, outside + inside, rtol=1e-6, atol=1e-7)
    assert (values < 0).sum() > 0
    # By spacing, with the nearest site per sample.
    v2, o2, h2, sites = vorotet.distance_field(V, F, spacing=0.25, closest_site=True)
    assert h2 == 0.25 and sites.dtype == np.uint32 and sites.shape == v2.shape
    assert (v2 >= 0).all()


def test_ctrl_c_cancels_a_distance_field(bracket):
    objects = vorotet.load(bracket)
    # about 1 s uninterrupted
    assert_ctrl_c_cancels(lambda: vorotet.distance_field(objects, resolution=400))
