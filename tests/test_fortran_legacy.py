#!/usr/bin/python3
"""tests/test_fortran_legacy.py: orbmaint's legacy law against the 1994 program itself.

Compiles bench/legacy-fortran/orbmaint.f (the Appendix C listing with its OCR repairs) with
gfortran, runs it on the Appendix D input with the prompted values, and requires that orbmaint's
`--law legacy` gives the identical ACTBAND (all 17 digits) and the identical ORBPAR, ORBEL and
ORBETC records at the program's own print precision, for 20 orbits at alpha 70 and 0.

Usage: test_fortran_legacy.py ORBMAINT_BINARY SOURCE_DIR
"""
import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import check, finish  # noqa: E402

BIN, SRC = sys.argv[1], sys.argv[2]




def fortran_fields(line, columns):
    return dict(zip(columns, line.split()))


def same_print(ours, printed):
    """orbmaint's double, formatted with the decimals FORTRAN printed, equals the printed text."""
    decimals = len(printed.split(".")[1])
    a = f"{float(ours):.{decimals}f}"
    # Fw.d drops the leading zero when the field is full ("-.500133172").
    return a == printed or a.replace("0.", ".", 1) == printed


if shutil.which("gfortran") is None:
    print("gfortran missing: install it with scripts/install-deps.sh")
    sys.exit(1)

with tempfile.TemporaryDirectory() as d:
    exe = os.path.join(d, "orbmaint_f")
    subprocess.run(["gfortran", "-O2", "-std=legacy", "-o", exe, os.path.join(SRC, "bench/legacy-fortran/orbmaint.f")],
                   check=True)
    for alpha in ("70", "0"):
        run_dir = os.path.join(d, "alpha" + alpha)
        os.mkdir(run_dir)
        # The Appendix D input file with FORBIT = 20 (the printed tables' length), read list-directed.
        values = [line.split()[0].replace("D", "E") for line in open(os.path.join(SRC, "configs/appendix-d.input"))]
        values[2] = "2.0E+01"
        open(os.path.join(run_dir, "input"), "w").write("\n".join(values) + "\n")
        out = subprocess.run([exe], input=f"{alpha}\n0.001035681\n-0.499492695\n", capture_output=True, text=True,
                             cwd=run_dir, check=True).stdout
        f_actband = [l.split()[1] for l in out.splitlines() if l.strip().startswith("ACTBAND17")][0]

        series = os.path.join(run_dir, "ours.csv")
        res = json.loads(subprocess.run(
            [BIN, "simulate", "--legacy-input", os.path.join(SRC, "configs/appendix-d.input"), "--alpha-deg", alpha,
             "--dr", "0.001035681", "--eth", "-0.499492695", "--orbits", "20", "--law", "legacy", "--series", series,
             "--json"], capture_output=True, text=True, check=True).stdout)
        check(f"{res['actband']:.17E}" == f_actband,
              f"alpha {alpha}: ACTBAND orbmaint {res['actband']:.17E} vs FORTRAN {f_actband}")

        ours = list(csv.DictReader(open(series)))
        files = {"orpar": ["orbit", "radius", "velocity", "fuel", "energy"],
                 "orbel": ["orbit", "sma", "ecc", "apogee", "perigee", "period"],
                 "orbetc": ["orbit", "drag", "gamma_deg", "thrust", "fkt_fuel"]}
        for name, columns in files.items():
            lines = open(os.path.join(run_dir, name)).read().splitlines()
            check(len(lines) == len(ours), f"alpha {alpha} {name}: {len(lines)} records vs {len(ours)}")
            bad = 0
            for line, row in zip(lines, ours):
                for col, text in fortran_fields(line, columns).items():
                    if not same_print(row[col], text):
                        bad += 1
                        if bad <= 3:
                            print(f"  alpha {alpha} {name} orbit {row['orbit']} {col}: ours {row[col]} printed {text}")
            check(bad == 0, f"alpha {alpha} {name}: {bad} fields differ")

finish()
