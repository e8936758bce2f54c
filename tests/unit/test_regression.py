"""Two short runs, one past a body and one in free space, against their stored outputs
(tests/data/regression/README.md says at which commits): a change of structure that is
meant to leave the results alone leaves them alone.

On the machine the data were made on the runs repeat them bit for bit; the bound below,
1e-12 of max(|a|, |b|, 1), leaves room only for round-off of another CPU's vector width
(the runs' scales, circulation, speed and radius, are of order one, so a sum that is 0.0
on one CPU and 4e-19 on another is the same result)."""

import csv
import json
import math

import pytest

from tests.helpers import CASES, ROOT
from vortexblob import load_case
from vortexblob.simulation import Simulation

DATA = ROOT / "tests" / "data" / "regression"
RUNS = {"cylinder_re100": 0.3, "lamb_oseen": 1.08}
#: The columns and keys that hold wall-clock time, not results.
CLOCK = {"wall_seconds", "timers"}
ROUND_OFF = 1e-12


def differences(a, b, where=""):
    """Where the JSON-like values a and b differ beyond round-off, as 'path: a != b'."""
    if isinstance(a, dict) and isinstance(b, dict):
        if set(a) - CLOCK != set(b) - CLOCK:
            return [f"{where}: keys {sorted(set(a) ^ set(b))}"]
        return [d for k in a if k not in CLOCK for d in differences(a[k], b[k], f"{where}/{k}")]
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return [f"{where}: {len(a)} != {len(b)} entries"]
        return [d for i, (x, y) in enumerate(zip(a, b)) for d in differences(x, y, f"{where}[{i}]")]
    if isinstance(a, float) and isinstance(b, (int, float)):
        same = a == b or (math.isnan(a) and math.isnan(b)) or \
            abs(a - b) <= ROUND_OFF * max(abs(a), abs(b), 1.0)
        return [] if same else [f"{where}: {a!r} != {b!r}"]
    return [] if a == b else [f"{where}: {a!r} != {b!r}"]


def read_rows(path):
    def value(text):
        try:
            return float(text)
        except ValueError:
            return text
    with open(path, newline="") as f:
        return [{k: value(v) for k, v in row.items()} for row in csv.DictReader(f)]


@pytest.mark.parametrize("name", sorted(RUNS))
def test_a_short_run_repeats_its_stored_outputs(name, tmp_path):
    scene = load_case(CASES / f"{name}.toml", {"time.end": RUNS[name], "output.every": 1})
    Simulation(scene).run(out=tmp_path)
    stored = DATA / name
    files = sorted(p.name for p in stored.iterdir() if p.suffix in (".json", ".csv"))
    assert ("forces.csv" in files) == (name == "cylinder_re100")
    for file in files:
        if file.endswith(".json"):
            new, old = (json.loads((d / file).read_text()) for d in (tmp_path, stored))
        else:
            new, old = read_rows(tmp_path / file), read_rows(stored / file)
        assert differences(new, old, file) == []
