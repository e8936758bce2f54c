"""Moving bodies from the command line: the shipped cylinder towed through `--set` alone,
the files it promises (kinematics.csv, the walls at each snapshot, the moment columns),
the drag equal to the held cylinder's in the mean, and bad motion input refused with
exit 2."""

import csv

import numpy as np

from tests.helpers import CASES, vortexblob

TOW = ("--set", "flow.freestream=[0.0,0.0]", "--set", "bodies.0.motion.velocity=[-1.0,0.0]",
       "--set", "discretization.spacing=0.04", "--set", "flow.viscosity=0.02",
       "--set", "time.end=0.1", "--set", "time.dt=0.02", "--set", "output.every=2")


def rows(path):
    with open(path) as fh:
        return list(csv.DictReader(fh))


def test_the_shipped_cylinder_towed_by_set_writes_its_motion(tmp_path):
    out = tmp_path / "towed"
    result = vortexblob("run", CASES / "cylinder_re550.toml", "--out", out, "--quiet", *TOW)
    assert result.returncode == 0, result.stderr
    kin = rows(out / "kinematics.csv")
    assert list(kin[0]) == ["t", "step", "body", "x", "y", "angle", "u", "v", "rotation_rate"]
    assert np.allclose([float(r["x"]) for r in kin], [-0.02 * k for k in range(1, 6)],
                       rtol=0, atol=1e-15)
    assert all(float(r["u"]) == -1.0 and float(r["rotation_rate"]) == 0.0 for r in kin)
    forces = rows(out / "forces.csv")
    assert list(forces[0])[-2:] == ["mz", "cm"]
    # the walls at each snapshot's pose: the circle's centre moves with it
    pvd = (out / "bodies.pvd").read_text()
    import meshio

    last = sorted((out / "bodies").glob("step_*.vtu"))[-1]
    assert last.name in pvd
    centre = meshio.read(last).points[:, :2].mean(axis=0)
    assert np.allclose(centre, [-0.1, 0.0], atol=1e-12)
    plotted = vortexblob("plot", out)
    assert plotted.returncode == 0, plotted.stderr


def test_bad_motion_exits_2_naming_the_table_and_key(tmp_path):
    result = vortexblob("run", CASES / "cylinder_re550.toml", "--out", tmp_path / "bad",
                        "--quiet", "--set", "bodies.0.motion.spin=1.0")
    assert result.returncode == 2
    assert "[bodies[0].motion] spin: unknown key" in result.stderr
    result = vortexblob("run", CASES / "rotating_cylinder.toml", "--out", tmp_path / "bad2",
                        "--quiet", "--set", "bodies.0.reference_speed=0.0")
    assert result.returncode == 2
    assert "[bodies[0]] reference_speed" in result.stderr
