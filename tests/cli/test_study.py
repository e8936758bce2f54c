"""Studies on Dask: a real scheduler and worker on 127.0.0.1, and the local cluster."""

import csv
import socket
import subprocess
import sys
import time

import pytest

from tests.helpers import CASES, ROOT, STUDY_FILES, vortexblob

STUDY = """
schema = 1
name = "four"
case = "{case}"
[axes]
"diffusion.scheme" = ["sph", "pse"]
"discretization.spacing" = [0.08, 0.06]
"time.end" = [1.1]
"""


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for_port(port, proc, timeout=60):
    """Wait until something accepts connections on 127.0.0.1:port."""
    t0 = time.time()
    while True:
        assert proc.poll() is None, "the scheduler exited"
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                return
        assert time.time() - t0 < timeout, "the scheduler did not start listening"
        time.sleep(0.05)


def read(path):
    with open(path) as fh:
        return list(csv.DictReader(fh))


@pytest.fixture
def study_file(tmp_path):
    path = tmp_path / "four.toml"
    path.write_text(STUDY.format(case=(CASES / "lamb_oseen.toml").as_posix()))
    return path


def check(rows):
    assert len(rows) == 4
    assert {r["status"] for r in rows} == {"ok"}
    assert [(r["diffusion.scheme"], float(r["discretization.spacing"])) for r in rows] == [
        ("sph", 0.08), ("sph", 0.06), ("pse", 0.08), ("pse", 0.06)]
    for scheme in ("sph", "pse"):
        coarse, fine = (float(r["error_l2"]) for r in rows if r["scheme"] == scheme)
        assert fine < coarse  # refining the spacing helps both schemes


@pytest.mark.slow
def test_study_through_a_running_scheduler_and_worker(tmp_path, study_file):
    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    procs = [subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler",
                               "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"],
                              cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    try:
        wait_for_port(port, procs[0])
        procs.append(subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker",
                                       address, "--nthreads", "1", "--no-dashboard"],
                                      cwd=ROOT, stdout=subprocess.DEVNULL,
                                      stderr=subprocess.DEVNULL))
        result = vortexblob("study", study_file, "--scheduler", address, "--out",
                            tmp_path / "out", timeout=300)
        assert result.returncode == 0, result.stderr
        check(read(tmp_path / "out" / "results.csv"))
        for name in ("pareto.png", "convergence.png", "stability.png"):
            assert (tmp_path / "out" / name).stat().st_size > 0
    finally:
        for p in reversed(procs):
            p.terminate()
            p.wait(timeout=30)


@pytest.mark.slow
def test_study_on_the_default_local_cluster_and_plot_only(tmp_path, study_file):
    result = vortexblob("study", study_file, "--out", tmp_path / "out", timeout=300)
    assert result.returncode == 0, result.stderr
    check(read(tmp_path / "out" / "results.csv"))
    (tmp_path / "out" / "pareto.png").unlink()
    assert vortexblob("study", study_file, "--out", tmp_path / "out",
                      "--plot-only").returncode == 0
    assert (tmp_path / "out" / "pareto.png").exists()


def test_a_bad_point_is_bad_input(tmp_path, study_file):
    study_file.write_text(study_file.read_text().replace('"pse"]', '"magic"]'))
    result = vortexblob("study", study_file, "--out", tmp_path / "out")
    assert result.returncode == 2 and "not a valid case" in result.stderr


@pytest.mark.parametrize("axis, values, why", [
    ("time.dt", "[0.05, 1e-12]", "steps"),
    ("vortices.0.circulation", "[1.0, 0.0]", "nothing to simulate"),
])
def test_a_point_that_would_fail_midway_is_refused_before_any_point_runs(
        tmp_path, study_file, axis, values, why):
    study_file.write_text(study_file.read_text() + f'"{axis}" = {values}\n')
    result = vortexblob("study", study_file, "--out", tmp_path / "out")
    assert result.returncode == 2, result.stderr
    assert "not a valid case" in result.stderr and why in result.stderr
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("path", STUDY_FILES, ids=[p.stem for p in STUDY_FILES])
def test_shipped_studies_are_valid(path):
    from vortexblob.study import load_study

    assert len(load_study(path).points()) >= 4


@pytest.mark.parametrize("statuses, code", [(("ok", "unstable", "refused"), 0),
                                            (("ok", "failed"), 1)])
def test_a_crashed_point_makes_the_study_exit_1(tmp_path, study_file, monkeypatch, statuses,
                                                code):
    """Unstable and refused points are results; a point that crashed is a bug (exit 1)."""
    from vortexblob import cli, study as st

    monkeypatch.setattr(st, "run", lambda *a, **k: [{"status": s} for s in statuses])
    monkeypatch.setattr(st, "plot", lambda out: None)
    assert cli.main(["study", str(study_file), "--out", str(tmp_path / "s")]) == code
