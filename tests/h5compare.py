"""tests/h5compare.py: dataset-by-dataset comparison of two HDF5 files, shared by the Python tests.

same_datasets(a, b) is true when both files hold the same datasets (every group visited) with the
same dtype, shape and bits (floats compared as their bit patterns, so NaN equals NaN and -0 is not 0).
first_difference(a, b) says where they first differ (None when they do not). With
across_versions=True both compare a file of another version by what it holds, not its layout
(see datasets()); the benchmarks use that against an earlier build.

As a command: /usr/bin/python3 tests/h5compare.py [--across-versions] A.h5 B.h5 prints "identical
datasets" and exits 0,
or prints the first difference and exits 1 (2 when a file cannot be read).
"""
import sys

import h5py
import numpy as np


BARE_DIMENSION = b"This is a netCDF dimension but not a netCDF variable"


def datasets(path, across_versions=False):
    """Every dataset's values by name. across_versions: compare what the values say, not how the
    file lays them out, for a file of another version of orbmaint: the catalogue's labels (netCDF
    characters along label_length, or the fixed-length strings of earlier versions) as strings, and
    the label_length dimension, which holds no values, left out."""
    out = {}

    def visit(k, v):
        if not isinstance(v, h5py.Dataset):
            return
        x = v[()]
        if across_versions:
            name = v.attrs.get("NAME", b"")
            if k == "label_length" and (name.encode() if isinstance(name, str) else bytes(name)).startswith(BARE_DIMENSION):
                return
            if k == "label" and x.dtype.kind == "S" and x.dtype.itemsize == 1 and x.ndim >= 1:
                x = np.ascontiguousarray(x).view(f"S{x.shape[-1]}").reshape(x.shape[:-1])
            if k == "label" and x.dtype.kind == "S":
                x = np.array([s.rstrip(b"\0") for s in x.reshape(-1)], dtype=object).reshape(x.shape)
        out[k] = x

    with h5py.File(path, "r") as f:
        f.visititems(visit)
    return out


def first_difference(a, b, across_versions=False):
    da, db = datasets(a, across_versions), datasets(b, across_versions)
    if da.keys() != db.keys():
        only_a, only_b = sorted(da.keys() - db.keys()), sorted(db.keys() - da.keys())
        return f"datasets only in the first: {only_a}, only in the second: {only_b}"
    for k in sorted(da):
        x, y = np.asarray(da[k]), np.asarray(db[k])
        if x.dtype != y.dtype or x.shape != y.shape:
            return f"{k}: {x.dtype}{list(x.shape)} against {y.dtype}{list(y.shape)}"
        bits_x, bits_y = (x.reshape(-1).view(np.uint8), y.reshape(-1).view(np.uint8)) if x.dtype.kind == "f" else (x, y)
        if not np.array_equal(bits_x, bits_y):
            if x.dtype.kind != "f":
                return f"{k}: differs"
            bits = f"u{x.dtype.itemsize}"
            where = np.flatnonzero(x.reshape(-1).view(bits) != y.reshape(-1).view(bits))
            return f"{k}: {where.size} values differ, the first at flat index {where[0]}: {x.reshape(-1)[where[0]]!r} against {y.reshape(-1)[where[0]]!r}"
    return None


def same_datasets(a, b, across_versions=False):
    return first_difference(a, b, across_versions) is None


if __name__ == "__main__":
    args = sys.argv[1:]
    across = args[:1] == ["--across-versions"]
    files = args[1:] if across else args
    if len(files) != 2:
        print("usage: h5compare.py [--across-versions] A.h5 B.h5", file=sys.stderr)
        sys.exit(2)
    try:
        diff = first_difference(files[0], files[1], across)
    except OSError as e:
        print(f"h5compare.py: cannot read: {e}", file=sys.stderr)
        sys.exit(2)
    print("identical datasets" if diff is None else diff)
    sys.exit(0 if diff is None else 1)
