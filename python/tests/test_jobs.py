"""vorotet.offset, shell, voronoi, convex_medial_axis: the same arrays as the vorotet program's
files on the same input, and analytic answers (a cube's inward offset, shell and medial axis)."""
import json
import threading

import numpy as np
import pytest

import vorotet
from conftest import assert_ctrl_c_cancels, cube, read_ply, write_off


def signed_volume(V, F):
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    return np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0


def assert_closed_oriented(F):
    """Every directed edge once and its reverse once: closed, manifold-edged, oriented."""
    edges = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    directed = {tuple(e) for e in edges}
    assert len(directed) == len(edges)
    assert all((b, a) in directed for a, b in directed)


def mesh_ply(path):
    ply = read_ply(path)
    V = np.stack([ply["vertex"][k] for k in "xyz"], axis=1)
    return V, ply["face"]["vertex_indices"], ply


@pytest.mark.parametrize("percent", ["2", "-2"])
def test_offset_is_the_cli_mesh(cli, bracket, tmp_path, percent):
    out, stats = tmp_path / "o.ply", tmp_path / "o.json"
    cli("offset", bracket, f"--distance={percent}%", "-o", out, "--stats", stats)
    V0, F0, ply = mesh_ply(out)
    V, F, s = vorotet.offset(vorotet.load(bracket), float(percent) / 100, relative=True)
    assert V.dtype == np.float64 and F.dtype == np.int64
    assert np.array_equal(V, V0) and np.array_equal(F, F0)  # bit for bit, same order
    expected = json.loads(stats.read_text())
    for key in ("distance", "L", "tube", "cells", "leaves", "crease_cells", "fallback_cells",
                "inexact_vertices", "rejected_triangles", "vertices", "triangles"):
        assert s[key] == expected[key], key
    assert_closed_oriented(F)
    # The thread count never changes the output.
    V1, F1, _ = vorotet.offset(vorotet.load(bracket), float(percent) / 100, relative=True,
                               threads=1)
    assert np.array_equal(V1, V) and np.array_equal(F1, F)


def test_inward_offset_of_a_cube_is_the_inner_cube():
    V, F = cube(-1.0, 1.0)
    r = 0.25
    W, G, s = vorotet.offset(V, F, -r)
    assert not s["tube"] and s["fallback_cells"] == 0
    # Every vertex at distance r from the cube's surface (inside: the nearest face's distance).
    d = np.min(1.0 - np.abs(W), axis=1)
    assert np.abs(d - r).max() <= 1e-12
    assert np.abs(W).max() == pytest.approx(1.0 - r, abs=1e-12)
    assert_closed_oriented(G)
    assert signed_volume(W, G) == pytest.approx((2 * (1 - r)) ** 3, rel=1e-12)


def test_shell_of_a_cube(cli, tmp_path):
    V, F = cube(-1.0, 1.0)
    write_off(tmp_path / "cube.off", V, F)
    cli("shell", tmp_path / "cube.off", "--thickness", 0.25, "-o", tmp_path / "s.ply")
    V0, F0, _ = mesh_ply(tmp_path / "s.ply")
    W, G, s = vorotet.shell(V, F, 0.25)
    assert np.array_equal(W, V0) and np.array_equal(G, F0)
    assert s["thickness"] == 0.25
    assert_closed_oriented(G)
    assert signed_volume(W, G) == pytest.approx(8.0 - 1.5**3, rel=1e-12)


def test_outward_shell_of_a_cube(cli, tmp_path):
    V, F = cube(-1.0, 1.0)
    write_off(tmp_path / "cube.off", V, F)
    cli("shell", tmp_path / "cube.off", "--thickness", 0.25, "--outward", "-o",
        tmp_path / "s.ply")
    V0, F0, _ = mesh_ply(tmp_path / "s.ply")
    W, G, s = vorotet.shell(V, F, 0.25, outward=True)
    assert np.array_equal(W, V0) and np.array_equal(G, F0)
    assert_closed_oriented(G)
    # Between the cube and its outward offset: the rounded box (faces pushed out by r, quarter
    # cylinders along the 12 edges, eighth balls at the corners) minus the cube. The rounded
    # parts are chords of the exact offset (its vertices are on it, it is convex), each within
    # the default tolerance (1e-3 L) of it: the volume is below the exact one by at most that
    # times their area.
    r = 0.25
    exact = 6 * 4.0 * r + 12 * 2.0 * (np.pi * r * r / 4) + 4.0 / 3.0 * np.pi * r**3
    curved = 12 * 2.0 * (np.pi * r / 2) + 4.0 * np.pi * r * r
    tol = 1e-3 * np.linalg.norm(V.max(axis=0) - V.min(axis=0))
    assert exact - tol * curved <= signed_volume(W, G) < exact


def test_several_objects_offset_as_the_cli_offsets_several_files(cli, tmp_path):
    A, FA = cube()
    B = A + [2.0, 0.5, 0.0]
    write_off(tmp_path / "a.off", A, FA)
    write_off(tmp_path / "b.off", B, FA)
    cli("offset", tmp_path / "a.off", tmp_path / "b.off", "--distance", 0.1, "-o",
        tmp_path / "ab.ply")
    V0, F0, _ = mesh_ply(tmp_path / "ab.ply")
    V, F, s = vorotet.offset([(A, FA), (B, FA)], 0.1)
    assert np.array_equal(V, V0) and np.array_equal(F, F0)
    assert_closed_oriented(F)


def test_the_gil_is_released_during_a_long_call(bracket):
    objects = vorotet.load(bracket)
    started, done, result = threading.Event(), threading.Event(), []

    def work():
        started.set()
        result.append(vorotet.offset(objects, 0.02, relative=True))
        done.set()

    worker = threading.Thread(target=work)
    worker.start()
    started.wait()
    ticks = 0
    while not done.is_set():  # runs only while the worker is in C++ without the GIL
        ticks += 1
    worker.join()
    assert len(result) == 1 and ticks > 1000, ticks


def voronoi_ply(cli, path, tmp_path, *args):
    cli("voronoi", path, *args, "-o", tmp_path / "s.ply", "--edges", tmp_path / "e.ply")
    return read_ply(tmp_path / "s.ply"), read_ply(tmp_path / "e.ply")


def assert_soup_is_ply(soup, ply, kind):
    assert np.array_equal(soup["vertices"], np.stack([ply["vertex"][k] for k in "xyz"], 1))
    for name, values in soup["vertex"].items():
        assert values.dtype == ply["vertex"][name].dtype, name
        assert np.array_equal(values, ply["vertex"][name]), name
    assert set(soup["vertex"]) | set("xyz") == set(ply["vertex"])
    if kind == "face":
        faces = ply["face"]["vertex_indices"]
        if isinstance(faces, list):
            assert len(soup["faces"]) == len(faces)
            assert all(np.array_equal(a, b) for a, b in zip(soup["faces"], faces))
        else:
            assert np.array_equal(soup["faces"], faces)
        props = {k: v for k, v in ply["face"].items() if k != "vertex_indices"}
    else:
        assert np.array_equal(soup["edges"], np.stack([ply["edge"]["vertex1"],
                                                       ply["edge"]["vertex2"]], 1))
        props = {k: v for k, v in ply["edge"].items() if k not in ("vertex1", "vertex2")}
    assert set(soup[kind]) == set(props)
    for name, values in props.items():
        assert np.array_equal(soup[kind][name], values), name


def test_voronoi_is_the_cli_ply(cli, bracket, tmp_path):
    args = dict(filter="medial", resolution=8, max_depth=6)
    sheets_ply, edges_ply = voronoi_ply(cli, bracket, tmp_path, "--filter", "medial",
                                        "--resolution", 8, "--max-depth", 6)
    sheets, edges, stats = vorotet.voronoi(vorotet.load(bracket), **args)
    assert_soup_is_ply(sheets, sheets_ply, "face")
    assert_soup_is_ply(edges, edges_ply, "edge")
    assert stats["triangles"] == len(sheets["faces"]) > 0 and stats["closed"] is True
    # Every exact corner of a sheet triangle from a canonical cell is at its recorded distance
    # from the part: on the Voronoi diagram, no other site nearer.
    V, F, _ = vorotet.load(bracket)[0]
    on_sheet = np.zeros(len(sheets["vertices"]), bool)
    on_sheet[sheets["faces"][sheets["face"]["fallback"] == 0].ravel()] = True
    exact = on_sheet & (sheets["vertex"]["exact"] == 1)
    d = vorotet.nearest(V, F, sheets["vertices"][exact])[0]
    L = vorotet.info(V, F)["diagonal"]
    assert np.abs(d - sheets["vertex"]["distance"][exact]).max() <= 1e-11 * L
    assert exact.sum() > 0


def test_convex_medial_axis_of_a_cube(cli, tmp_path):
    V, F = cube()
    write_off(tmp_path / "cube.off", V, F)
    cli("convex-medial", tmp_path / "cube.off", "-o", tmp_path / "s.ply", "--seams",
        tmp_path / "e.ply")
    sheets, seams, stats = vorotet.convex_medial_axis(V, F)
    assert_soup_is_ply(sheets, read_ply(tmp_path / "s.ply"), "face")
    assert_soup_is_ply(seams, read_ply(tmp_path / "e.ply"), "edge")
    # By hand: one junction, the centre, at radius 1/2; the 8 corners at radius 0; one sheet per
    # pair of adjacent faces (12), one seam from each corner to the centre (8).
    radius = sheets["vertex"]["radius"]
    junction = sheets["vertex"]["junction"] == 1
    assert np.array_equal(sheets["vertices"][junction], [[0.5, 0.5, 0.5]])
    assert np.array_equal(radius[junction], [0.5]) and (radius[~junction] == 0).all()
    assert sorted(map(tuple, sheets["vertices"][~junction])) == sorted(map(tuple, V))
    assert (stats["facets"], stats["sheets"], stats["seams"]) == (6, 12, 8)


def test_equidistant_between_two_boxes_is_their_mid_plane():
    # The boxes of tests/medial/test_equidistant.cpp: facing sides x = 1 and x = 1.6.
    V, F = cube()
    A, B = V * [1.0, 1.2, 0.9], V * [0.9, 0.9, 1.0] + [1.6, 0.1, -0.2]
    W, G, s = vorotet.equidistant([(A, F), (B, F)], resolution=8, max_depth=9)
    assert s["rejected_triangles"] == 0 and s["boundary_edges"] > 0  # cut by the domain box
    assert s["triangles"] == len(G) > 10
    # Between the facing sides the surface is the plane x = 1.3, its normals along +x (a to b):
    # the triangles whose centroids lie there (one planar sheet: no points inside it).
    def mid_normals(W, G):
        c = W[G].mean(axis=1)
        T = G[(c[:, 1] > 0.2) & (c[:, 1] < 0.9) & (c[:, 2] > 0.1) & (c[:, 2] < 0.7)]
        assert len(T) > 0
        assert np.abs(W[T.ravel(), 0] - 1.3).max() <= 1e-12
        n = np.cross(W[T[:, 1]] - W[T[:, 0]], W[T[:, 2]] - W[T[:, 0]])
        n = n[np.linalg.norm(n, axis=1) > 1e-12]
        assert len(n) > 0
        return n

    assert (mid_normals(W, G)[:, 0] > 0).all()
    W2, G2, _ = vorotet.equidistant([(A, F), (B, F)], a=1, b=0, resolution=8, max_depth=9)
    assert (mid_normals(W2, G2)[:, 0] < 0).all()
    assert "two different objects" in str(pytest.raises(vorotet.Error, vorotet.equidistant,
                                                        [(A, F), (B, F)], b=0).value)


def test_ctrl_c_cancels_an_offset(bracket):
    objects = vorotet.load(bracket)
    # about 1 s uninterrupted
    assert_ctrl_c_cancels(
        lambda: vorotet.offset(objects, 0.01, relative=True, tolerance=2.5e-4))
