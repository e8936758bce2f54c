"""Property-based: broken and random case files and command lines never end in a
traceback, and the command exits with 0, 2 or 3 only."""

import json
import os
import math

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from vortexblob import cli

BASE = {
    "schema": 1, "name": "fuzz",
    "flow": {"viscosity": 0.01},
    "vortices": [{"type": "gaussian", "circulation": 1.0, "center": [0.0, 0.0],
                  "core_radius": 0.2}],
    "discretization": {"spacing": 0.1, "overlap": 1.0, "threshold": 1e-6},
    "time": {"start": 0.0, "end": 0.1, "dt": 0.05, "integrator": "rk2"},
    "remesh": {"every": 1},
    "output": {"every": 1, "checkpoint_every": 1},
}

odd_values = st.one_of(
    st.sampled_from([0, -1, 1, 2, 0.5, -0.5, 1e-300, 1e300, -1e300, math.nan, math.inf,
                     -math.inf, True, False, "", "sph", "gaussian", "rk4", "direct",
                     [0.0], [1.0, 2.0], [1.0, "x"], []]),
    st.text(max_size=8), st.integers(-5, 5), st.floats(-3, 3, allow_nan=False))


def toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, int):
        return str(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{json.dumps(k)} = {toml_value(x)}" for k, x in v.items()) + "}"
    raise TypeError(v)


def to_toml(data):
    lines = [f"{json.dumps(k)} = {toml_value(v)}" for k, v in data.items()
             if not isinstance(v, (dict, list)) or (isinstance(v, list) and
                                                     not all(isinstance(x, dict) for x in v))
             or v == []]
    for k, v in data.items():
        if isinstance(v, dict):
            lines.append(f"[{json.dumps(k)}]")
            lines += [f"{json.dumps(a)} = {toml_value(b)}" for a, b in v.items()]
        elif isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
            for entry in v:
                lines.append(f"[[{json.dumps(k)}]]")
                lines += [f"{json.dumps(a)} = {toml_value(b)}" for a, b in entry.items()]
    return "\n".join(lines) + "\n"


@st.composite
def mutated_cases(draw):
    data = json.loads(json.dumps(BASE))
    for _ in range(draw(st.integers(1, 3))):
        table = draw(st.sampled_from(sorted(data)))
        action = draw(st.sampled_from(["set", "delete", "add"]))
        node = data[table]
        if isinstance(node, list):
            node = node[0]
        if action == "delete":
            if isinstance(node, dict) and node:
                del node[draw(st.sampled_from(sorted(node)))]
            else:
                del data[table]
        elif action == "add":
            if isinstance(node, dict):
                node[draw(st.text("abcdefgh_", min_size=1, max_size=6))] = draw(odd_values)
        elif isinstance(node, dict) and node:
            node[draw(st.sampled_from(sorted(node)))] = draw(odd_values)
        else:
            data[table] = draw(odd_values)
    return data


def run_cli(capsys, args):
    code = cli.main(args)
    out, err = capsys.readouterr()
    assert code in (0, 2, 3), (code, err)
    assert "Traceback" not in out + err
    if code:
        assert err.strip(), "a failure says why"
    return code


FUZZ = settings(max_examples=int(os.environ.get("VORTEXBLOB_FUZZ_EXAMPLES", 40)), deadline=None,
                suppress_health_check=[HealthCheck.function_scoped_fixture,
                                       HealthCheck.too_slow])


@FUZZ
@given(data=mutated_cases())
def test_mutated_case_files(tmp_path, capsys, data):
    path = tmp_path / "case.toml"
    path.write_text(to_toml(data))
    run_cli(capsys, ["run", str(path), "--out", str(tmp_path / "out"), "--quiet", "--force"])


@FUZZ
@given(text=st.text(max_size=200))
def test_random_text_is_refused(tmp_path, capsys, text):
    path = tmp_path / "junk.toml"
    path.write_text(text)
    assert run_cli(capsys, ["run", str(path), "--out", str(tmp_path / "o"), "--quiet"]) == 2


@FUZZ
@given(sets=st.lists(st.tuples(st.sampled_from(
    ["time.end", "time.dt", "flow.viscosity", "discretization.spacing", "diffusion.scheme",
     "vortices.0.circulation", "vortices.1.center", "nothing", "time", "flow.viscosity.x",
     "output.every", "remesh.every", "velocity.method"]), odd_values), max_size=3))
def test_random_overrides(tmp_path, capsys, sets):
    path = tmp_path / "case.toml"
    path.write_text(to_toml(BASE))
    args = ["run", str(path), "--out", str(tmp_path / "o"), "--quiet", "--force"]
    for key, value in sets:
        args += ["--set", f"{key}={toml_value(value)}"]
    run_cli(capsys, args)


def test_the_base_case_of_the_fuzzer_runs(tmp_path, capsys):
    path = tmp_path / "case.toml"
    path.write_text(to_toml(BASE))
    assert run_cli(capsys, ["run", str(path), "--out", str(tmp_path / "o"), "--quiet"]) == 0
