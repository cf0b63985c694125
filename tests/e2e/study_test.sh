#!/usr/bin/env bash
# Shows that `diefill study` on the CI study runs every stage (DEM, the CFD models,
# the comparison, plots, report), that each comparison's metrics.json has every
# field with a finite value, that the report exists and links only to files that
# exist, that every figure is a valid PNG of non-trivial content, and that a second
# run skips the stages that are up to date.
set -u
diefill=$1
source_dir=$2
. "$source_dir/tests/lib/cli_test_lib.sh"
require_openfoam
cd "$work" || exit 1
"$diefill" study "$source_dir/studies/ci-small.toml" --quiet >"$work/first.log" 2>&1 || { cat "$work/first.log"; echo "FAIL: the study failed"; exit 1; }
grep -q "Report: out/ci-small/report/index.html" "$work/first.log" || { echo "FAIL: no report path printed"; exit 1; }

/usr/bin/python3 - "$work/out/ci-small" <<'PY' || exit 1
import json, math, re, sys
from html.parser import HTMLParser
from pathlib import Path
import matplotlib.image as image

out = Path(sys.argv[1])
failures = []

def walk(value, where):
    if isinstance(value, dict):
        for k, v in value.items():
            walk(v, f"{where}.{k}")
    elif isinstance(value, list):
        for k, v in enumerate(value):
            walk(v, f"{where}[{k}]")
    elif value is None or (isinstance(value, float) and not math.isfinite(value)):
        failures.append(f"{where} is not a finite value: {value}")

models = tomllib_models = None
import tomllib
models = tomllib.loads((out / "study.toml").read_text())["cfd"]["models"]
for model in models:
    d = out / "compare" / model
    for name in ("metrics.json", "compare.h5", "compare.vti", "profiles.csv", "series.h5"):
        if not (d / name).exists():
            failures.append(f"{d / name} missing")
    metrics = json.loads((d / "metrics.json").read_text())
    walk(metrics, f"{model}/metrics.json")
    for key in ("regions", "density_correlation", "density_rms_difference", "empty_share", "profile", "dem_fluctuations"):
        if key not in metrics:
            failures.append(f"{model}/metrics.json lacks {key}")
    if not metrics["dem_fluctuations"]:
        failures.append(f"{model}: no DEM fluctuation rows")

class Links(HTMLParser):
    def __init__(self):
        super().__init__()
        self.links = []
    def handle_starttag(self, tag, attrs):
        for k, v in attrs:
            if k in ("src", "href") and v and not v.startswith(("http:", "https:", "#")):
                self.links.append(v)

report = out / "report" / "index.html"
parser = Links()
parser.feed(report.read_text())
if len(parser.links) < 8:
    failures.append(f"the report links only {len(parser.links)} files")
for link in parser.links:
    target = report.parent / link
    if not target.exists():
        failures.append(f"the report links {link}, which does not exist")
    elif target.suffix == ".png":
        data = target.read_bytes()
        if not data.startswith(b"\x89PNG\r\n\x1a\n"):
            failures.append(f"{link} is not a PNG")
            continue
        pixels = image.imread(target)
        colours = len({tuple(p) for p in pixels.reshape(-1, pixels.shape[-1])[::11]})
        if colours < 30:
            failures.append(f"{link} looks blank ({colours} colours)")
text = report.read_text()
if re.search(r"@[A-Z]+@", text):
    failures.append("a template placeholder is left in the report")
if failures:
    print("\n".join("FAIL: " + f for f in failures))
    sys.exit(1)
print(f"report links {len(parser.links)} files, all present; metrics of {', '.join(models)} all finite")
PY

"$diefill" study "$source_dir/studies/ci-small.toml" --quiet >"$work/second.log" 2>&1 || { echo "FAIL: the second run failed"; exit 1; }
for stage in dem cfd-interfoam cfd-kinetic; do
  grep -q "== $stage: up to date, skipped" "$work/second.log" || { echo "FAIL: $stage was not skipped on the second run"; cat "$work/second.log"; exit 1; }
done
echo "study tests passed"
