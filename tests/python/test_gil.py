"""simulate releases the GIL while it integrates: two Python threads integrate at the same time; one
Lookup serves two threads at once with the answers of one.

Each result carries the time.monotonic() interval of its integration (the region that runs without
the GIL). If the GIL were held there, the two intervals could not overlap: one thread's call could
start only after the other's had returned. No timing threshold: only the order of the instants.
"""
import threading
import time

import orbmaint

# About 0.05-0.3 s each on this machine: long enough for the other thread to start within it.
RUN = {"law": "legacy", "orbits": 20.0, "steps_per_orbit": 5000.0}


def test_two_threads_integrate_concurrently():
    barrier = threading.Barrier(2)
    results = [None, None]

    def work(i):
        barrier.wait()
        results[i] = orbmaint.simulate(**RUN)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    (a0, a1), (b0, b1) = (r._integration_interval for r in results)
    assert a0 < a1 and b0 < b1
    assert a0 < b1 and b0 < a1, f"integrations did not overlap: [{a0}, {a1}] and [{b0}, {b1}]"
    # Concurrency does not change the numbers.
    assert results[0].to_dict() == results[1].to_dict() == orbmaint.simulate(**RUN).to_dict()


def test_python_runs_while_simulate_integrates():
    """The main thread executes Python bytecode inside the other thread's integration interval."""
    ticks = []
    done = threading.Event()
    result = []

    def work():
        result.append(orbmaint.simulate(**RUN))
        done.set()

    t = threading.Thread(target=work)
    t.start()
    while not done.is_set():
        ticks.append(time.monotonic())  # Python bytecode, run holding the GIL
        time.sleep(0.0005)
    t.join()
    start, end = result[0]._integration_interval
    assert any(start < tick < end for tick in ticks)


def test_one_lookup_shared_by_threads(thesis_catalogue):
    """One Lookup used by two threads at once: one answers many bands of a configuration (with the
    GIL released) while the other asks about every configuration, each of which is read into the
    shared tables on first use. The answers equal those of a Lookup used by one thread. (Reading a
    configuration while another thread's answer read the tables returned wrong numbers or raised.)"""
    import numpy as np

    path, _ = thesis_catalogue
    bands = np.linspace(0.0005, 0.014, 5000)
    serial = orbmaint.Lookup(path)
    labels = serial.labels
    many_ref = serial.solve_many(bands, label="234")
    one_ref = {label: serial.solve(label=label, band=0.0086) for label in labels}
    errors = []
    for _ in range(3):
        shared = orbmaint.Lookup(path)
        shared.solve(label="234", band=0.0086)
        done = threading.Event()

        def many():
            try:
                while not done.is_set():
                    got = shared.solve_many(bands, label="234")
                    errors.extend(k for k in many_ref if not np.array_equal(got[k], many_ref[k]))
            except Exception as e:  # noqa: BLE001 - any failure is the test's
                errors.append(repr(e))

        def each():
            try:
                for label in labels:
                    if shared.solve(label=label, band=0.0086) != one_ref[label]:
                        errors.append(label)
            except Exception as e:  # noqa: BLE001
                errors.append(repr(e))
            finally:
                done.set()

        threads = [threading.Thread(target=many), threading.Thread(target=each)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
    assert errors == []
