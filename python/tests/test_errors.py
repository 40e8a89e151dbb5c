"""Bad arrays, files and options raise vorotet.Error (a ValueError) with the library's message,
naming the array or file and the vertex, triangle or line; nothing crashes the interpreter."""
import warnings

import numpy as np
import pytest

import vorotet
from conftest import cube


def raises(fn, *args, **kwargs):
    with pytest.raises(vorotet.Error) as info:
        fn(*args, **kwargs)
    return info.value


def test_error_is_a_value_error_with_the_place():
    V, F = cube()
    V[2, 1] = np.nan
    e = raises(vorotet.info, V, F)
    assert isinstance(e, ValueError)
    assert str(e) == "mesh: vertex 2: non-finite coordinate nan (non-finite-coordinate)"
    assert (e.status, e.file, e.line, e.element, e.element_kind) == (
        "non-finite-coordinate", "mesh", 0, 2, "vertex")


@pytest.mark.parametrize("fn", [vorotet.info, vorotet.offset, vorotet.nearest, vorotet.voronoi,
                                vorotet.distance_field, vorotet.convex_medial_axis, vorotet.shell])
def test_every_function_checks_its_arrays(fn):
    V, F = cube()
    extra = {vorotet.offset: (0.1,), vorotet.shell: (0.1,), vorotet.nearest: (np.zeros((1, 3)),)}
    args = extra.get(fn, ())
    kw = {"resolution": 8} if fn is vorotet.distance_field else {}
    bad = F.copy()
    bad[5, 2] = 8
    e = raises(fn, V, bad, *args, **kw)
    assert str(e) == "mesh: face 5: index 8 out of range [0, 8) (bad-index)"
    bad[5, 2] = -1
    assert raises(fn, V, bad, *args, **kw).status == "bad-index"
    inf = V.copy()
    inf[7, 0] = np.inf
    assert raises(fn, inf, F, *args, **kw).element == 7
    assert raises(fn, [(V, bad)], *args, **kw).file == "mesh 0"


@pytest.mark.parametrize("V, F, message", [
    (np.zeros((8, 2)), cube()[1], "mesh: V must be a (k, 3) array of numbers, got shape (8, 2)"),
    (np.zeros(24), cube()[1], "got shape (24,)"),
    (cube()[0], cube()[1].reshape(-1, 4), "mesh: F must be a (k, 3) array of integers, got shape (9, 4)"),
    (cube()[0], cube()[1].astype(float), "got dtype float64"),
    (cube()[0].astype(complex), cube()[1], "got dtype complex128"),
    (cube()[0] > 0, cube()[1], "got dtype bool"),
    (np.array([["a", "b", "c"]]), [[0, 0, 0]], "got dtype <U1"),
    ("not an array", cube()[1], "shape ()"),
    (np.zeros((0, 3)), np.zeros((0, 3), int), "mesh: the mesh has no triangles (no-triangles)"),
    (np.zeros((0, 3)), [[0, 1, 2]], "index 0 out of range [0, 0)"),
])
def test_bad_shapes_and_dtypes(V, F, message):
    assert message in str(raises(vorotet.info, V, F))


def test_lists_work_and_bad_lists_raise():
    V, F = cube()
    assert vorotet.info(V.tolist(), F.tolist())["triangles"] == 12  # plain lists are arrays
    assert vorotet.info(V.astype(np.float32), F.astype(np.uint16))["triangles"] == 12
    assert "the list is empty" in str(raises(vorotet.info, []))
    assert "objects[1]: must be a (V, F) or (V, F, name) tuple" in str(
        raises(vorotet.info, [(V, F), V]))
    assert "the name must be a str" in str(raises(vorotet.info, [(V, F, 3)]))
    assert "got one array (V without F?)" in str(raises(vorotet.offset, V, 0.1))
    assert "must be a list" in str(raises(vorotet.info, 7))
    e = raises(vorotet.info, [(V, F, "a"), (V, np.zeros((0, 3), int), "b")])
    assert (e.status, e.file) == ("no-triangles", "b")


def test_bad_points():
    V, F = cube()
    assert "points: point 1 has a non-finite coordinate" in str(
        raises(vorotet.nearest, V, F, [[0, 0, 0], [0, np.nan, 0]]))
    assert "points: points must be a (k, 3) array" in str(raises(vorotet.nearest, V, F, [1, 2, 3]))


def test_bad_files(tmp_path):
    e = raises(vorotet.load, tmp_path / "missing.off")
    assert (e.status, e.file) == ("file-not-found", str(tmp_path / "missing.off"))
    bad = tmp_path / "bad.off"
    bad.write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n")
    e = raises(vorotet.load, bad)
    assert (e.status, e.line, e.element, e.element_kind) == ("bad-index", 6, 0, "face")
    assert str(e).startswith(f"{bad}:6: face 0: ")
    assert raises(vorotet.load, tmp_path / "x.txt").status == "unsupported-format"
    (tmp_path / "empty.stl").write_text("")
    assert raises(vorotet.load, tmp_path / "empty.stl").status == "empty-file"
    assert raises(vorotet.load, bad, weld_tolerance=0.5).status == "invalid-argument"


def test_bad_options_name_the_option():
    V, F = cube()
    assert "tolerance" in str(raises(vorotet.offset, V, F, 0.1, tolerance=-1.0))
    assert raises(vorotet.offset, V, F, 0.0).status == "invalid-argument"
    assert raises(vorotet.offset, V, F[:-2], -0.1).status == "invalid-argument"  # open: a tube
    assert "closed" in str(raises(vorotet.shell, V, F[:-2], 0.1))
    assert "unknown filter 'bogus'" in str(raises(vorotet.voronoi, V, F, filter="bogus"))
    assert "max-depth must be in [0, 60]" in str(raises(vorotet.voronoi, V, F, max_depth=99))
    assert "domain" in str(raises(vorotet.voronoi, V, F, domain=(0, 0, 0, 1, 1)))
    assert "domain" in str(raises(vorotet.voronoi, V, F, domain="abcdef"))
    assert str(raises(vorotet.voronoi, V, F, threads=-1)).startswith("threads must be in [0, 1024]")
    assert "exactly one of" in str(raises(vorotet.distance_field, V, F))
    assert "exactly one of" in str(raises(vorotet.distance_field, V, F, resolution=8, spacing=1.0))
    assert "bad grid" in str(raises(vorotet.distance_field, V, F, resolution=1))
    notch = vorotet.load(__import__("conftest").DATA / "l_bracket.off")
    assert raises(vorotet.convex_medial_axis, notch).status == "not-convex"
    with pytest.raises(TypeError):  # not a number: Python's own error
        vorotet.offset(V, F, "2%")


def test_warnings_follow_the_warnings_filter():
    V, F = cube()
    with pytest.warns(UserWarning, match="not closed"):  # as the CLI warns on stderr
        vorotet.voronoi(V, F[:-2], filter="medial", resolution=4, max_depth=3)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(UserWarning, match="not closed"):
            vorotet.voronoi(V, F[:-2], filter="medial", resolution=4, max_depth=3)
