#!/usr/bin/python3
"""bench/bench_python.py: per-call overhead of the Python module against the same C++ work.

    PYTHONPATH=build/release/python /usr/bin/python3 bench/bench_python.py CATALOGUE.h5 [--blocks 21]

For each call the C++ side is timed inside the module with no Python in between
(orbmaint._orbmaint._time_simulate / _time_solve: the same resolve, integration, JSON report or
lookup answer and JSON that the Python call runs), and the Python side around the public call.
Prints the median over blocks of the CPU seconds per call (of the calling thread, so that other
work on the machine does not count), and the difference: what Python adds
(keyword arguments to JSON, the result back to Python objects, the call itself).
"""
import argparse
import statistics
import time

import numpy as np

import orbmaint
from orbmaint import _orbmaint


def block(fn, calls):
    """Mean CPU seconds of this thread per call over `calls` calls."""
    t0 = time.thread_time()
    for _ in range(calls):
        fn()
    return (time.thread_time() - t0) / calls


def compare(python_call, cpp_block, calls, blocks):
    """Medians over `blocks` of (C++, Python) seconds per call, the blocks interleaved so that a
    change of the machine's speed hits both sides alike."""
    cpp, py = [], []
    for _ in range(blocks):
        cpp.append(cpp_block(calls))
        py.append(block(python_call, calls))
    return statistics.median(cpp), statistics.median(py)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    ap.add_argument("catalogue", help="a catalogue file, e.g. out/thesis-1994.h5")
    ap.add_argument("--blocks", type=int, default=21)
    args = ap.parse_args()

    rows = []
    simulations = [
        ("simulate, 1 orbit (taylor)", {"td": 75.0, "band_km": 13.75, "orbits": 1.0}, 200),
        ("simulate, 50 orbits (taylor)", {"td": 75.0, "band_km": 13.75, "orbits": 50.0}, 10),
    ]
    for name, settings, calls in simulations:
        cpp, py = compare(lambda: orbmaint.simulate(**settings),
                          lambda n: sum(_orbmaint._time_simulate(settings, n)) / n, calls, args.blocks)
        rows.append((name, cpp, py))

    table = orbmaint.Lookup(args.catalogue)
    label, band, calls = table.labels[len(table.labels) // 2], 0.0086, 2000
    cpp, py = compare(lambda: table.solve(label=label, band=band),
                      lambda n: _orbmaint._time_solve(table._table, label, band, 1, n)[0], calls, args.blocks)
    rows.append((f"Lookup.solve (label {label}, band {band})", cpp, py))

    bands = np.linspace(0.002, 0.012, 10000)
    py_many = statistics.median(block(lambda: table.solve_many(bands, label=label), 1)
                                for _ in range(args.blocks)) / bands.size
    rows.append(("Lookup.solve_many, per band (10 000 bands)", None, py_many))

    print(f"{'call':<46} {'C++ us/call':>12} {'Python us/call':>15} {'overhead us':>12}")
    for name, cpp, py in rows:
        c = f"{cpp * 1e6:12.2f}" if cpp is not None else f"{'-':>12}"
        o = f"{(py - cpp) * 1e6:12.2f}" if cpp is not None else f"{'-':>12}"
        print(f"{name:<46} {c} {py * 1e6:15.2f} {o}")
    print(f"CPU time of the calling thread, medians over {args.blocks} interleaved blocks; catalogue {args.catalogue}")


if __name__ == "__main__":
    main()
