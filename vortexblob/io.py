"""Run outputs: VTU snapshots with a .pvd index, CSV, JSON, checkpoints.

Every file is written to a temporary name in its folder and renamed into place, so
that a crash never leaves a half-written file behind.
"""

from __future__ import annotations

import csv
import io as _io
import json
import os
import tempfile
from contextlib import contextmanager
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np

DIAGNOSTIC_COLUMNS = ("t", "step", "n_blobs", "circulation", "impulse_x", "impulse_y",
                      "angular_impulse", "enstrophy", "error_l2", "error_linf", "wall_seconds")


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextmanager
def atomic_path(path):
    """Yield a temporary path beside `path`; rename it onto `path` if the block succeeds."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=path.suffix)
    os.close(fd)
    try:
        yield Path(tmp)
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; give the file the user's mode
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_text(path, text: str):
    with atomic_path(path) as tmp:
        tmp.write_text(text)


def write_json(path, data):
    write_text(path, json.dumps(data, indent=2, allow_nan=True) + "\n")


def write_csv(path, rows, columns=DIAGNOSTIC_COLUMNS):
    buffer = _io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=list(columns), lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: ("" if row.get(k) is None else row.get(k)) for k in columns})
    write_text(path, buffer.getvalue())


def read_csv(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def write_vtu(path, positions, point_data: dict):
    """Blobs as VTK vertex cells, written with meshio."""
    import meshio

    n = positions.shape[0]
    points = np.column_stack((positions, np.zeros(n)))
    mesh = meshio.Mesh(points, [("vertex", np.arange(n).reshape(-1, 1))],
                       point_data={k: np.ascontiguousarray(v) for k, v in point_data.items()})
    with atomic_path(path) as tmp:
        meshio.write(tmp, mesh, file_format="vtu")


def write_pvd(path, entries):
    """ParaView collection of (time, relative file name) entries."""
    lines = ['<?xml version="1.0"?>',
             '<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">',
             "  <Collection>"]
    for t, name in entries:
        lines.append(f'    <DataSet timestep="{t!r}" group="" part="0" file={quoteattr(name)}/>')
    lines += ["  </Collection>", "</VTKFile>", ""]
    write_text(path, "\n".join(lines))


def write_checkpoint(path, **arrays):
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as fh:
            np.savez(fh, **arrays)


def read_checkpoint(path) -> dict:
    with np.load(path, allow_pickle=False) as data:
        return {k: data[k] for k in data.files}


def read_pvd(path) -> list:
    """The (time, relative file name) entries of a .pvd collection."""
    import xml.etree.ElementTree as ET

    root = ET.parse(path).getroot()
    return [(float(d.get("timestep")), d.get("file")) for d in root.iter("DataSet")]


def read_vtu(path):
    """(positions (N, 2), point data) of a VTU snapshot written by `write_vtu`."""
    import meshio

    if 'NumberOfPoints="0"' in Path(path).read_text(errors="replace")[:4096]:
        # a run with bodies starts from no blobs; meshio cannot read an empty point set
        return np.zeros((0, 2)), {name: np.zeros(0) for name in ("circulation", "core_radius",
                                                                  "vorticity")}
    mesh = meshio.read(path)
    return np.ascontiguousarray(mesh.points[:, :2], dtype=float), dict(mesh.point_data)
