"""The pictures of a run: vorticity at the run's resolution, framed on where the
vorticity is, its colour scale clipped with bodies, and the film as mp4 where ffmpeg is
found and GIF otherwise, at the frame rate and width asked for."""

import numpy as np
import pytest

from vortexblob import cli, plotting
from tests.helpers import CASES


@pytest.fixture(scope="module")
def pair(tmp_path_factory):
    out = tmp_path_factory.mktemp("pair") / "run"
    assert cli.main(["run", str(CASES / "corotating_pair.toml"), "--out", str(out), "--quiet",
                     "--set", "time.end=0.3", "--set", "output.every=10"]) == 0
    return out


def test_the_figure_is_at_the_runs_spacing_up_to_its_cap(pair):
    run = plotting.StoredRun(pair)
    h = run.scene.discretization.spacing
    lo, hi = plotting.field_window(run)
    # the pair's own frame is 70 spacings: finer pixels, FIELD_MIN_PIXELS a side
    xs, ys = plotting.field_grid(run, (lo, hi))
    assert len(xs) >= plotting.FIELD_MIN_PIXELS and xs[1] - xs[0] < h
    assert xs[0] == lo[0] and xs[-1] >= hi[0] - h and ys[-1] >= hi[1] - h
    for spacings, step in ((400, h), (2000, 2000 * h / plotting.FIELD_PIXELS)):
        xs, ys = plotting.field_grid(run, (lo, lo + [spacings * h, 0.5 * spacings * h]))
        assert xs[1] - xs[0] == pytest.approx(step)
        assert len(xs) <= plotting.FIELD_PIXELS + 1


def test_the_frame_holds_the_vorticity_and_not_much_more(pair):
    run = plotting.StoredRun(pair)
    b = run.blobs
    strong = np.abs(b.vorticity) > plotting.FRAME_FRACTION * np.abs(b.vorticity).max()
    lo, hi = plotting.field_window(run)
    assert (b.positions[strong] >= lo).all() and (b.positions[strong] <= hi).all()
    inner = np.ptp(b.positions[strong], axis=0).max()
    assert (hi - lo).max() < 1.2 * inner + 6 * b.core_radius.max()


def test_with_bodies_the_colour_scale_is_clipped_below_the_walls_peak(pair):
    run = plotting.StoredRun(pair)
    layer = np.zeros((100, 100))
    layer[:, :60] = np.linspace(-1.0, 1.0, 60)  # a wake of |omega| <= 1
    layer[:, 0] = 50.0  # and a wall layer one pixel thin
    assert plotting.colour_limit(run, layer) == 50.0  # no bodies: the peak
    with_bodies = type("R", (), {"scene": type("S", (), {"bodies": [object()]})()})()
    top = plotting.colour_limit(with_bodies, layer)
    assert 0.9 < top <= 1.0


def test_the_film_is_mp4_with_ffmpeg_and_gif_without(pair, monkeypatch):
    import imageio_ffmpeg
    from PIL import Image

    snapshots = len(list((pair / "particles").glob("*.vtu")))
    written = plotting.movie(pair, fps=4, width=320)
    assert written == ["vorticity.mp4"]
    frames, seconds = imageio_ffmpeg.count_frames_and_secs(str(pair / "vorticity.mp4"))
    assert frames == snapshots and seconds == pytest.approx(snapshots / 4, abs=0.3)
    reader = imageio_ffmpeg.read_frames(str(pair / "vorticity.mp4"))
    assert next(reader)["size"][0] == 320
    (pair / "vorticity.mp4").unlink()
    monkeypatch.setattr(plotting, "ffmpeg", lambda: None)
    assert plotting.movie(pair, fps=4, width=320) == ["vorticity.gif"]
    with Image.open(pair / "vorticity.gif") as gif:
        assert gif.n_frames == snapshots and gif.size[0] == 320
    assert not (pair / "vorticity.mp4").exists()


def test_contours_and_streamlines_are_drawn_on_request(pair):
    assert cli.main(["plot", str(pair), "--contours", "--streamlines"]) == 0
    assert (pair / "vorticity.png").stat().st_size > 0
    assert cli.main(["plot", str(pair), "--movie", "--fps", "0"]) == 2


def test_the_streamlines_velocity_has_the_walls_sheet(tmp_path):
    """The velocity `plot --streamlines` traces is the run's whole one: half a spacing off
    the cylinder's wall (h = 0.04) its normal part is below 5 % of the stream's speed
    (0.024 measured; the free stream and the blobs alone, without the walls' sheet, cross
    the wall at up to the full speed, cos(theta))."""
    from vortexblob.simulation import snapshot_velocity

    out = tmp_path / "cyl"
    assert cli.main(["run", str(CASES / "cylinder_re550.toml"), "--out", str(out), "--quiet",
                     "--set", "time.end=0.1", "--set", "time.dt=0.02",
                     "--set", "discretization.spacing=0.04", "--set", "output.every=1"]) == 0
    run = plotting.StoredRun(out)
    theta = np.linspace(0.0, 2 * np.pi, 64, endpoint=False)
    normal = np.column_stack((np.cos(theta), np.sin(theta)))
    u = snapshot_velocity(run, 1.02 * normal)
    assert np.abs((u * normal).sum(axis=1)).max() < 0.05
    assert cli.main(["plot", str(out), "--streamlines"]) == 0
