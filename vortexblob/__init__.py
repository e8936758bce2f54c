"""vortexblob: 2D viscous vortex blob simulation and the SPH / MPS operators behind it."""

from .version import __version__  # noqa: E402

from . import cpu as _cpu  # noqa: E402

_cpu.configure()

from .scene import Scene, SceneError, load_case  # noqa: E402
from .simulation import NumericalFailure, Simulation  # noqa: E402


def run_case(path, out=None, overrides=None, progress=False):
    """Load a case file, run it and return its summary."""
    return Simulation(load_case(path, overrides)).run(out=out, progress=progress)


__all__ = ["Scene", "SceneError", "Simulation", "NumericalFailure", "load_case", "run_case",
           "__version__"]
