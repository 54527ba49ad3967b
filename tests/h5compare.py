"""tests/h5compare.py: dataset-by-dataset comparison of two HDF5 files, shared by the Python tests.

same_datasets(a, b) is true when both files hold the same datasets (every group visited) with the
same dtype, shape and bits (floats compared as their bit patterns, so NaN equals NaN and -0 is not 0).
"""
import h5py
import numpy as np


def datasets(path):
    out = {}
    with h5py.File(path, "r") as f:
        f.visititems(lambda k, v: out.__setitem__(k, v[()]) if isinstance(v, h5py.Dataset) else None)
    return out


def same_datasets(a, b):
    da, db = datasets(a), datasets(b)
    if da.keys() != db.keys():
        return False
    for k in da:
        x, y = np.asarray(da[k]), np.asarray(db[k])
        if x.dtype != y.dtype or x.shape != y.shape:
            return False
        if x.dtype.kind == "f":
            x, y = x.reshape(-1).view(np.uint8), y.reshape(-1).view(np.uint8)
        if not np.array_equal(x, y):
            return False
    return True
