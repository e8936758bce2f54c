"""Gridded fields and films: the Lamb-Oseen fields against the analytic vortex, the
stream function against the velocity, masking inside bodies, the movie's frames."""

import json

import numpy as np
import pytest

from vortexblob import analytic, fields, io
from tests.helpers import CASES, vortexblob


def run(tmp_path, case, *sets):
    out = tmp_path / case
    args = [a for s in sets for a in ("--set", s)]
    result = vortexblob("run", CASES / f"{case}.toml", "--out", out, "--quiet", *args)
    assert result.returncode == 0, result.stderr
    return out


def last_field(out):
    t, name = io.read_pvd(out / "fields.pvd")[-1]
    return (t, *fields.read(out / name))


@pytest.fixture(scope="module")
def lamb_oseen(tmp_path_factory):
    base = tmp_path_factory.mktemp("fields")
    return {h: run(base / str(h), "lamb_oseen", "time.end=1.4", f"output.field_spacing={h}")
            for h in (0.04, 0.02)}


def test_field_vorticity_and_velocity_match_the_vortex_to_the_blob_fields_error(lamb_oseen):
    out = lamb_oseen[0.02]
    run_error = json.loads((out / "summary.json").read_text())["error"]["l2"]
    t, xs, ys, d = last_field(out)
    error = np.linalg.norm(d["vorticity"] - d["exact_vorticity"]) / \
        np.linalg.norm(d["exact_vorticity"])
    assert error == pytest.approx(run_error, rel=0.1)
    assert np.array_equal(d["error"], d["vorticity"] - d["exact_vorticity"])
    gx, gy = np.meshgrid(xs, ys)
    exact = analytic.lamb_oseen_velocity(np.column_stack((gx.ravel(), gy.ravel())), 1.0,
                                         (0.0, 0.0), 4 * 0.01 * t).reshape(d["velocity"].shape)
    assert np.abs(d["velocity"] - exact).max() < 2 * run_error * np.abs(exact).max()
    timers = json.loads((out / "summary.json").read_text())["timers"]
    assert timers["fields"] > 0


def test_stream_function_gives_the_velocity_at_second_order(lamb_oseen):
    """(d psi / dy, -d psi / dx) by central differences against the velocity array: the
    mismatch falls about fourfold when the field spacing halves."""
    mismatch = []
    for h in (0.04, 0.02):
        _, xs, ys, d = last_field(lamb_oseen[h])
        psi, u = d["stream_function"], d["velocity"][1:-1, 1:-1]
        dy = (psi[2:, 1:-1] - psi[:-2, 1:-1]) / (2 * h)
        dx = (psi[1:-1, 2:] - psi[1:-1, :-2]) / (2 * h)
        mismatch.append(max(np.abs(dy - u[..., 0]).max(), np.abs(-dx - u[..., 1]).max())
                        / np.abs(u).max())
    assert mismatch[1] < 0.01
    assert mismatch[0] / mismatch[1] > 3.0


def film_frames(out, printed) -> int:
    """The frames of the film `plot --movie` says it wrote: vorticity.mp4 where ffmpeg
    is found, else vorticity.gif (never both)."""
    films = sorted(p.name for p in out.glob("vorticity.*") if p.suffix in (".mp4", ".gif"))
    assert len(films) == 1 and films[0] in printed
    if films[0].endswith(".gif"):
        from PIL import Image

        with Image.open(out / films[0]) as gif:
            return gif.n_frames
    import imageio_ffmpeg

    return imageio_ffmpeg.count_frames_and_secs(str(out / films[0]))[0]


def test_bodies_are_masked_written_and_filmed(tmp_path):
    out = run(tmp_path, "cylinder_re550", "time.end=0.1", "time.dt=0.02",
              "discretization.spacing=0.04", "flow.viscosity=0.02", "output.every=1",
              "output.field_spacing=0.05")
    _, xs, ys, d = last_field(out)
    gx, gy = np.meshgrid(xs, ys)
    inside = np.hypot(gx, gy) < 0.99
    assert (d["fluid"][inside] == 0).all() and (d["vorticity"][inside] == 0).all()
    assert (d["fluid"][np.hypot(gx, gy) > 1.01] == 1).all()
    points, _ = io.read_vtu(out / "bodies.vtu")
    assert np.allclose(np.hypot(*points.T), 1.0)
    result = vortexblob("plot", out, "--movie")
    assert result.returncode == 0, result.stderr
    assert film_frames(out, result.stdout) == len(io.read_pvd(out / "fields.pvd")) == 6


def test_movie_from_particle_snapshots_alone(tmp_path):
    out = run(tmp_path, "corotating_pair", "time.end=0.5")
    result = vortexblob("plot", out, "--movie")
    assert result.returncode == 0, result.stderr
    assert film_frames(out, result.stdout) == len(io.read_pvd(out / "particles.pvd"))
