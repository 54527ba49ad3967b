"""tests/h5compare.py: dataset-by-dataset comparison of two HDF5 files, shared by the Python tests.

same_datasets(a, b) is true when both files hold the same datasets (every group visited) with the
same dtype, shape and bits (floats compared as their bit patterns, so NaN equals NaN and -0 is not 0).
first_difference(a, b) says where they first differ (None when they do not).

As a command: /usr/bin/python3 tests/h5compare.py A.h5 B.h5 prints "identical datasets" and exits 0,
or prints the first difference and exits 1 (2 when a file cannot be read).
"""
import sys

import h5py
import numpy as np


BARE_DIMENSION = b"This is a netCDF dimension but not a netCDF variable"


def datasets(path):
    """Every dataset's values by name. Two layouts of the same contents compare equal: a netCDF
    dimension without a variable holds no values and is left out, and the catalogue's labels
    (netCDF characters along label_length, or the fixed-length strings of earlier versions) are
    compared as their strings."""
    out = {}

    def visit(k, v):
        if not isinstance(v, h5py.Dataset):
            return
        name = v.attrs.get("NAME", b"")
        if (name.encode() if isinstance(name, str) else bytes(name)).startswith(BARE_DIMENSION):
            return
        x = v[()]
        if k == "label" and x.dtype.kind == "S" and x.dtype.itemsize == 1 and x.ndim >= 1:
            x = np.ascontiguousarray(x).view(f"S{x.shape[-1]}").reshape(x.shape[:-1])
        if k == "label" and x.dtype.kind == "S":
            x = np.array([s.rstrip(b"\0") for s in x.reshape(-1)], dtype=object).reshape(x.shape)
        out[k] = x

    with h5py.File(path, "r") as f:
        f.visititems(visit)
    return out


def first_difference(a, b):
    da, db = datasets(a), datasets(b)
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


def same_datasets(a, b):
    return first_difference(a, b) is None


if __name__ == "__main__":
    if len(sys.argv) != 3:
        print("usage: h5compare.py A.h5 B.h5", file=sys.stderr)
        sys.exit(2)
    try:
        diff = first_difference(sys.argv[1], sys.argv[2])
    except OSError as e:
        print(f"h5compare.py: cannot read: {e}", file=sys.stderr)
        sys.exit(2)
    print("identical datasets" if diff is None else diff)
    sys.exit(0 if diff is None else 1)
