"""tests/checks.py: the tiny harness the Python tests share.

check(cond, what) counts a result and prints what failed; finish() prints the closing line
'N passed, N failed' that CI reads and exits non-zero on any failure.
"""
import sys

_counts = {"passed": 0, "failed": 0}


def check(cond, what):
    if cond:
        _counts["passed"] += 1
    else:
        _counts["failed"] += 1
        print("FAIL:", what)


def finish():
    print(f"{_counts['passed']} passed, {_counts['failed']} failed")
    sys.exit(1 if _counts["failed"] else 0)
