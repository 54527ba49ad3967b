"""Exact comparisons: JSON-like values (same types, floats equal bit for bit) and HDF5 files."""
import math

import h5py
import numpy as np


def assert_identical(a, b, where="result"):
    assert type(a) is type(b), f"{where}: {type(a).__name__} {a!r} against {type(b).__name__} {b!r}"
    if isinstance(a, dict):
        assert a.keys() == b.keys(), f"{where}: keys {sorted(a)} against {sorted(b)}"
        for k in a:
            assert_identical(a[k], b[k], f"{where}.{k}")
    elif isinstance(a, list):
        assert len(a) == len(b), f"{where}: {len(a)} items against {len(b)}"
        for i, (x, y) in enumerate(zip(a, b)):
            assert_identical(x, y, f"{where}[{i}]")
    elif isinstance(a, float):
        assert a.hex() == b.hex() or (math.isnan(a) and math.isnan(b)), f"{where}: {a!r} against {b!r}"
    else:
        assert a == b, f"{where}: {a!r} against {b!r}"


# Attributes of HDF5 dimension scales hold object references, which differ between two files.
REFERENCE_ATTRIBUTES = {"DIMENSION_LIST", "REFERENCE_LIST"}


def contents(path):
    """Every dataset's values, dtype and shape and every attribute, by name."""
    out = {}
    with h5py.File(path, "r") as f:
        out["/"] = {k: v for k, v in f.attrs.items()}

        def visit(name, obj):
            if isinstance(obj, h5py.Dataset):
                out[name] = {"data": obj[()], "dtype": obj.dtype, "shape": obj.shape,
                             "dims": [[d.label] + [s.name for s in d.values()] for d in obj.dims],
                             "attrs": {k: v for k, v in obj.attrs.items() if k not in REFERENCE_ATTRIBUTES}}
            else:
                out[name] = {"attrs": dict(obj.attrs)}

        f.visititems(visit)
    return out


def equal(a, b):
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(equal(a[k], b[k]) for k in a)
    if isinstance(a, list):
        return len(a) == len(b) and all(equal(x, y) for x, y in zip(a, b))
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        a, b = np.asarray(a), np.asarray(b)
        # Bit for bit: compare the bytes (NaN and -0.0 included).
        if a.dtype != b.dtype or a.shape != b.shape:
            return False
        return a.tolist() == b.tolist() if a.dtype.kind == "O" else a.tobytes() == b.tobytes()
    if isinstance(a, (float, np.floating)):  # bit for bit, so a NaN _FillValue equals itself
        return type(a) is type(b) and np.float64(a).tobytes() == np.float64(b).tobytes()
    return type(a) is type(b) and a == b


def assert_same_file(a, b):
    ca, cb = contents(a), contents(b)
    assert ca.keys() == cb.keys()
    for name in ca:
        assert equal(ca[name], cb[name]), f"{name} differs"
