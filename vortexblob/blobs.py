"""The particle state."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class Blobs:
    """Positions (N, 2), circulation Omega (N,), core sigma (N,), area dV (N,)."""

    positions: np.ndarray
    circulation: np.ndarray
    core_radius: np.ndarray
    area: np.ndarray

    @classmethod
    def on_lattice(cls, positions, circulation, core_radius, spacing) -> "Blobs":
        """Blobs of one core radius, each carrying the lattice cell's area spacing^2."""
        n = circulation.size
        return cls(positions, circulation, np.full(n, float(core_radius)),
                   np.full(n, spacing * spacing))

    def __len__(self) -> int:
        return self.circulation.size

    def copy(self) -> "Blobs":
        return Blobs(self.positions.copy(), self.circulation.copy(),
                     self.core_radius.copy(), self.area.copy())

    @property
    def vorticity(self) -> np.ndarray:
        """The particle values Omega_i / dV_i."""
        return self.circulation / self.area
