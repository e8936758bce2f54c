import pytest

from vortexblob import SceneError, load_case
from vortexblob.scene import parse_value
from tests.helpers import CASES, write_case

GOOD = """
schema = 1
name = "t"
[flow]
viscosity = 0.01
[[vortices]]
type = "lamb_oseen"
circulation = 1.0
[discretization]
spacing = 0.05
[time]
start = 1.0
end = 1.1
dt = 0.05
"""


def case(tmp_path, text=GOOD, name="c.toml"):
    return write_case(tmp_path / name, text)


def test_defaults_and_effective_scheme(tmp_path):
    s = load_case(case(tmp_path))
    assert s.discretization.overlap == 1.0
    assert s.time.integrator == "rk2"
    assert s.scheme == "sph"
    assert not s.flow.has_freestream
    inviscid = load_case(case(tmp_path, GOOD.replace("viscosity = 0.01", "viscosity = 0.0")
                              .replace('"lamb_oseen"', '"gaussian"\ncore_radius = 0.2')))
    assert inviscid.scheme == "none"


@pytest.mark.parametrize("edit, table, key", [
    (("[time]", "[time]\nstep = 3"), "time", "step"),
    (("[flow]", "[flows]"), "", "flows"),
    (("spacing = 0.05", "spacing = -0.05"), "discretization", "spacing"),
    (("spacing = 0.05", 'spacing = "fine"'), "discretization", "spacing"),
    (("spacing = 0.05", "spacing = nan"), "discretization", "spacing"),
    (("spacing = 0.05", ""), "discretization", "spacing"),
    (("end = 1.1", "end = 0.5"), "time", "end"),
    (("viscosity = 0.01", "viscosity = -1"), "flow", "viscosity"),
    (('type = "lamb_oseen"', 'type = "hill"'), "vortices[0]", "type"),
    (("circulation = 1.0", "circulation = 1.0\nradius = 2"), "vortices[0]", "radius"),
    (("circulation = 1.0", ""), "vortices[0]", "circulation"),
    (("viscosity = 0.01", "viscosity = 0.0"), "vortices[0]", "type"),
    (("schema = 1", "schema = 7"), "", "schema"),
    (("[time]", "[diffusion]\nscheme = \"magic\"\n[time]"), "diffusion", "scheme"),
    (("[time]", "[output]\nevery = 0\n[time]"), "output", "every"),
    (("[time]", "[remesh]\nevery = -1\n[time]"), "remesh", "every"),
    (("[time]", "[velocity]\nprecision = \"float32\"\n[time]"), "velocity", "precision"),
    (("[time]", "[output]\nfield_extent = [1, 0, 0, 1]\n[time]"), "output", "field_extent"),
    (("[time]", "[output]\nfield_spacing = 1e-4\nfield_extent = [0, 1, 0, 1]\n[time]"),
     "output", "field_spacing"),
    (("spacing = 0.05", "spacing = 1e300"), "discretization", "spacing"),
])
def test_bad_values_name_file_table_and_key(tmp_path, edit, table, key):
    path = case(tmp_path, GOOD.replace(*edit))
    with pytest.raises(SceneError) as info:
        load_case(path)
    error = info.value
    assert error.table == table and error.key == key
    assert str(path) in str(error)


def test_syntax_errors_and_missing_files(tmp_path):
    with pytest.raises(SceneError, match="TOML syntax error"):
        load_case(case(tmp_path, GOOD + "\n[time\n"))
    with pytest.raises(SceneError, match="no such file"):
        load_case(tmp_path / "absent.toml")
    with pytest.raises(SceneError, match="vortices"):
        load_case(case(tmp_path, GOOD.split("[[vortices]]")[0] + "[discretization]\nspacing=1\n"
                       "[time]\nend=1\ndt=0.1\n"))


def test_overrides(tmp_path):
    path = case(tmp_path)
    s = load_case(path, {"time.end": 1.5, "vortices.0.circulation": -2.0,
                         "diffusion.scheme": "core_spreading", "remesh.every": 3})
    assert s.time.end == 1.5
    assert s.vortices[0].circulation == -2.0
    assert s.scheme == "core_spreading"
    assert s.remesh.every == 3
    for bad in ({"time": 1}, {"times.end": 1}, {"vortices.4.circulation": 1},
                {"time.end.x": 1}, {"time.end": "late"}):
        with pytest.raises(SceneError):
            load_case(path, bad)


def test_parse_value():
    assert parse_value("1.5") == 1.5
    assert parse_value("[0, 1]") == [0, 1]
    assert parse_value("true") is True
    assert parse_value("sph") == "sph"
    assert parse_value('"sph"') == "sph"


def test_point_vortices_alone_cannot_diffuse_with_sph(tmp_path):
    text = GOOD.replace('"lamb_oseen"', '"point"')
    with pytest.raises(SceneError, match="core_spreading"):
        load_case(case(tmp_path, text))


def test_to_dict_round_trips(tmp_path):
    from vortexblob.scene import from_dict

    s = load_case(CASES / "lamb_oseen.toml")
    again = from_dict(s.to_dict(), s.source)
    assert again == s


def test_relative_errors_are_undefined_against_a_zero_field():
    import numpy as np

    from vortexblob.diagnostics import relative_errors

    assert relative_errors(np.ones(4), np.zeros(4)) == {"l2": None, "linf": None}
    got = relative_errors(np.array([1.0, 2.0]), np.array([1.0, 1.0]))
    assert got["l2"] == np.sqrt(0.5) and got["linf"] == 1.0
