"""Shared fixtures of the Python module's tests: the vorotet program, the data folder, and
independent readers of what the program writes (binary PLY, NRRD, CSV), written here from the
format descriptions, not with the library."""
import csv
import os
import pathlib
import signal
import subprocess
import threading
import time

import numpy as np
import pytest

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent.parent
DATA = pathlib.Path(os.environ.get("VOROTET_DATA", ROOT / "data"))
DOCS = pathlib.Path(os.environ.get("VOROTET_DOCS", ROOT / "docs"))
CLI = os.environ.get("VOROTET_CLI", str(ROOT / "build" / "apps" / "vorotet"))


@pytest.fixture(scope="session")
def cli():
    """Runs `vorotet ARGS...` quietly; fails the test on a non-zero exit."""
    if not os.access(CLI, os.X_OK):
        pytest.skip(f"no vorotet program at {CLI} (set VOROTET_CLI)")

    def run(*args):
        done = subprocess.run([CLI, *map(str, args), "-q"], capture_output=True, text=True)
        assert done.returncode == 0, done.stderr
        return done

    return run


@pytest.fixture(scope="session")
def bracket():
    return DATA / "l_bracket.off"


def write_off(path, V, F):
    """An OFF file of (V, F), every coordinate to 17 digits (round trip)."""
    with open(path, "w") as f:
        f.write(f"OFF\n{len(V)} {len(F)} 0\n")
        for p in V:
            f.write("%.17g %.17g %.17g\n" % tuple(p))
        for t in F:
            f.write("3 %d %d %d\n" % tuple(t))


def cube(lo=0.0, hi=1.0):
    """The cube [lo, hi]^3, outward-oriented, each square split along the diagonal from its
    first corner: V (8, 3), F (12, 3)."""
    V = np.array([[x, y, z] for z in (lo, hi) for y in (lo, hi) for x in (lo, hi)], float)
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    F = np.array([t for a, b, c, d in quads for t in ((a, b, c), (a, c, d))], np.int64)
    return V, F


_PLY_TYPES = {
    "char": "i1", "uchar": "u1", "short": "<i2", "ushort": "<u2", "int": "<i4", "uint": "<u4",
    "float": "<f4", "double": "<f8", "int8": "i1", "uint8": "u1", "int16": "<i2",
    "uint16": "<u2", "int32": "<i4", "uint32": "<u4", "float32": "<f4", "float64": "<f8",
}


def read_ply(path):
    """A binary little-endian PLY as {element: {property: array}}; a face list property comes
    back as 'vertex_indices', an (m, 3) array when every face is a triangle, else a list."""
    data = pathlib.Path(path).read_bytes()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode().splitlines()
    assert header[0] == "ply" and header[1] == "format binary_little_endian 1.0", header[:2]
    elements = []
    for line in header:
        words = line.split()
        if words[0] == "element":
            elements.append((words[1], int(words[2]), []))
        elif words[0] == "property":
            elements[-1][2].append(words[1:])
    out, pos = {}, end
    for name, count, props in elements:
        lists = [p for p in props if p[0] == "list"]
        if not lists:
            dtype = np.dtype([(p[1], _PLY_TYPES[p[0]]) for p in props])
            rec = np.frombuffer(data, dtype, count, pos)
            pos += count * dtype.itemsize
            out[name] = {n: rec[n].copy() for n in dtype.names}
            continue
        assert len(lists) == 1 and props[0][0] == "list", props
        count_t, index_t = np.dtype(_PLY_TYPES[props[0][1]]), np.dtype(_PLY_TYPES[props[0][2]])
        rest = np.dtype([(p[1], _PLY_TYPES[p[0]]) for p in props[1:]])
        faces, values = [], {n: [] for n in (rest.names or ())}
        for _ in range(count):
            k = int(np.frombuffer(data, count_t, 1, pos)[0])
            pos += count_t.itemsize
            faces.append(np.frombuffer(data, index_t, k, pos).astype(np.int64))
            pos += k * index_t.itemsize
            if rest.names:
                rec = np.frombuffer(data, rest, 1, pos)
                pos += rest.itemsize
                for n in rest.names:
                    values[n].append(rec[n][0])
        if all(len(f) == 3 for f in faces):
            faces = np.array(faces, np.int64).reshape(-1, 3)
        out[name] = {"vertex_indices": faces}
        out[name].update({n: np.array(v, rest[n]) for n, v in values.items()})
    assert pos == len(data), "bytes after the last element"
    return out


def read_nrrd(path):
    """The float32 or uint32 samples (x fastest, as an (nx, ny, nz) array), origin, spacing."""
    data = pathlib.Path(path).read_bytes()
    end = data.index(b"\n\n") + 2
    fields = {}
    for line in data[:end].decode().splitlines()[1:]:
        if line and not line.startswith("#") and ": " in line:
            key, value = line.split(": ", 1)
            fields[key] = value
    dims = [int(x) for x in fields["sizes"].split()]
    dtype = {"float": "<f4", "uint32": "<u4"}[fields["type"]]
    values = np.frombuffer(data, dtype, offset=end).reshape(dims, order="F")
    origin = np.array([float(x) for x in fields["space origin"].strip("()").split(",")])
    spacing = float(fields["space directions"].split()[0].strip("()").split(",")[0])
    return values, origin, spacing


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def assert_ctrl_c_cancels(call):
    """A SIGINT 50 ms into call() raises its handler's exception from inside the call, in less
    than half the time the call takes uninterrupted."""

    class Interrupted(Exception):
        pass

    def handler(signum, frame):
        raise Interrupted()

    start = time.perf_counter()
    call()
    full = time.perf_counter() - start
    previous = signal.signal(signal.SIGINT, handler)
    try:
        timer = threading.Timer(0.05, os.kill, (os.getpid(), signal.SIGINT))
        start = time.perf_counter()
        with pytest.raises(Interrupted):
            timer.start()
            call()
            timer.join()  # had the call ended first, the handler would raise here, late
        elapsed = time.perf_counter() - start
    finally:
        signal.signal(signal.SIGINT, previous)
    assert elapsed < 0.5 * full, (elapsed, full)
