#!/usr/bin/python3
"""The regression tier: a few small runs whose known-good results are kept in
known_good.json, and any difference from them reported by name.

    regression.py DIEFILL SOURCE_DIR [--case NAME ...] [--update]

Each case runs `diefill` on a shipped study with a few --set overrides, then:
- a DEM case hashes its final state (checkpoint.h5: positions, velocities,
  spins, bit for bit: SHA-256 of the float64 arrays) and keeps its cycle count
  and time. The DEM is deterministic for any thread count (docs/dem.md), so
  every thread count a case lists must give the one hash kept. Tolerance: none.
- a CFD case runs `diefill study` on one model and keeps the numbers of its
  comparison (compare/MODEL/metrics.json). OpenFOAM writes its fields with six
  significant digits and the comparison is computed from them; the same build
  gives the same digits, so a relative tolerance of 1e-6 (the sixth digit)
  allows only for the last printed digit.
A changed result fails the test with each key, the value kept and the value
found. For a change that is meant (a new contact law default, a fixed bug),
run with --update: the file is rewritten and the differences are printed, to
be committed with the change that caused them and said in its message.
"""
import argparse
import hashlib
import json
import math
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import h5py
import numpy as np

HERE = Path(__file__).resolve().parent
KNOWN_GOOD = HERE / "known_good.json"
CFD_RELATIVE_TOLERANCE = 1e-6

# Short runs of the CI study: each a few seconds. The 3D one gives the die a
# walled depth of 30 mm (the measurement circles, radius 15 mm, must fit in it).
SHORT_DEM = ["--set", "dem.end.time=0.3", "--set", "dem.end.equilibrium=false", "--set", "dem.output.vtk=false"]
CASES = {
    "dem-2d": {"kind": "dem", "study": "ci-small", "sets": SHORT_DEM, "threads": [1, 2]},
    "dem-3d": {"kind": "dem", "study": "ci-small",
               "sets": SHORT_DEM + ["--set", "die.depth=0.03", "--set", "die.front_back=walls"], "threads": [1, 2]},
    "cfd-interfoam": {"kind": "cfd", "study": "ci-small", "model": "interfoam",
                      "sets": ["--set", 'cfd.models=["interfoam"]', "--set", "cfd.end_time=0.3",
                               "--set", "dem.end.time=0.6", "--set", "dem.end.equilibrium=false"]},
}


def run(command, cwd):
    result = subprocess.run(command, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if result.returncode != 0:
        sys.exit(f"FAIL: {' '.join(command)} exited {result.returncode}:\n{result.stdout[-2000:]}")


def state_hash(checkpoint):
    digest = hashlib.sha256()
    with h5py.File(checkpoint, "r") as f:
        for name in ("particles/position", "particles/velocity", "particles/spin"):
            digest.update(np.ascontiguousarray(f[name][...], dtype="<f8").tobytes())
    return digest.hexdigest()


def dem_result(diefill, study, case, work):
    results = []
    for threads in case["threads"]:
        out = work / f"dem-{threads}"
        run([diefill, "dem", str(study), "--quiet", "--threads", str(threads), "--out", str(out), *case["sets"]], work)
        summary = json.loads((out / "summary.json").read_text())
        results.append((threads, {"state_sha256": state_hash(out / "checkpoint.h5"), "cycles": summary["cycles"],
                                  "time": summary["time"], "particles": summary["particles"]}))
    first = results[0][1]
    for threads, r in results[1:]:
        if r != first:
            sys.exit(f"FAIL: {threads} threads gave another result than {results[0][0]}: {r} against {first}")
    return first


def numbers(tree, prefix=""):
    """The metrics' numeric leaves by dotted key; where the inputs lie is left out."""
    found = {}
    if isinstance(tree, dict):
        for k, v in tree.items():
            if prefix == "" and k == "inputs":
                continue
            found.update(numbers(v, f"{prefix}{k}."))
    elif isinstance(tree, list):
        for k, v in enumerate(tree):
            found.update(numbers(v, f"{prefix}{k}."))
    elif isinstance(tree, (int, float)) and not isinstance(tree, bool):
        found[prefix[:-1]] = tree
    return found


def cfd_result(diefill, study, case, work):
    bashrc = os.environ.get("DIEFILL_OPENFOAM_BASHRC") or "/usr/share/openfoam/etc/bashrc"
    if not Path(bashrc).exists():
        print(f"SKIPPED: OpenFOAM is not installed ({bashrc} is missing)")
        sys.exit(77)
    run([diefill, "study", str(study), "--quiet", *case["sets"]], work)
    metrics = json.loads((work / "out" / study.stem / "compare" / case["model"] / "metrics.json").read_text())
    return {"metrics": numbers(metrics)}


def same(kept, found):
    if isinstance(kept, float) or isinstance(found, float):
        if isinstance(kept, (int, float)) and isinstance(found, (int, float)):
            if math.isnan(kept) or math.isnan(found):
                return math.isnan(kept) and math.isnan(found)
            return abs(kept - found) <= CFD_RELATIVE_TOLERANCE * max(abs(kept), abs(found)) + 1e-300
        return False
    return kept == found


def differences(kept, found, exact):
    lines = []
    for key in sorted(set(kept) | set(found)):
        a, b = kept.get(key, "(none)"), found.get(key, "(none)")
        if isinstance(a, dict) or isinstance(b, dict):
            lines += differences(a if isinstance(a, dict) else {}, b if isinstance(b, dict) else {}, exact)
        elif (a != b) if exact else not same(a, b):
            lines.append(f"{key}: {a} kept, {b} now")
    return lines


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("diefill")
    parser.add_argument("source_dir")
    parser.add_argument("--case", action="append", choices=sorted(CASES), help="run only these (default: all)")
    parser.add_argument("--update", action="store_true", help="keep what the runs give now as known good")
    args = parser.parse_args()
    known = json.loads(KNOWN_GOOD.read_text()) if KNOWN_GOOD.exists() else {}
    failures, found_all = [], dict(known)
    for name in args.case or sorted(CASES):
        case = CASES[name]
        study = Path(args.source_dir).resolve() / "studies" / f"{case['study']}.toml"
        with tempfile.TemporaryDirectory(prefix=f"diefill-regression-{name}-") as tmp:
            work = Path(tmp)
            found = (dem_result if case["kind"] == "dem" else cfd_result)(os.path.abspath(args.diefill), study, case, work)
        found_all[name] = found
        diff = differences(known.get(name, {}), found, exact=case["kind"] == "dem")
        if not diff:
            print(f"{name}: as known good")
        elif args.update:
            print(f"{name}: updated\n  " + "\n  ".join(diff))
        else:
            failures.append(f"{name}: differs from tests/regression/known_good.json\n  " + "\n  ".join(diff))
    if args.update:
        KNOWN_GOOD.write_text(json.dumps(found_all, indent=2, sort_keys=True) + "\n")
        print(f"wrote {KNOWN_GOOD}")
    if failures:
        print("\n".join("FAIL: " + f for f in failures))
        print("If the change is meant: tests/regression/regression.py build/cli/diefill . --update, and say why in "
              "the commit.")
        sys.exit(1)


if __name__ == "__main__":
    main()
