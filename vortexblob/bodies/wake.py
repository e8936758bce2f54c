"""The far-wake cut: blobs far downstream leave the run, their circulation and impulse
kept (and, with `flow.far_wake = "kept"`, their velocity too)."""

from __future__ import annotations

import numpy as np

from .forces import impulse
from .walls import sum_by_key


#: The far wake's lattice spacing in blob spacings (`flow.far_wake = "kept"`).
FAR_WAKE_SPACINGS = 8

#: The far wake's velocity at up to this many targets (the walls' quarter points) by the
#: direct sum, at more by its nodes' own lattice (`WakeCut.velocity`): measured by `python
#: -m verification.measurements.far_wake_velocity` (2 cores), at tolerance 1e-4 the
#: lattice the fastest of the three at every node count (500 to 8,000) from 5,000 targets
#: on, its time 0.06 to 0.89 of the direct sum's, and at 2,000 targets 0.22 to 1.10 (at
#: 1e-8 0.15 to 1.48, and 0.36 to 1.78).
MESH_TARGETS = 2000


class WakeCut:
    """The far-wake cut (`flow.wake_length`): blobs farther downstream than `length` past
    the bodies' rearmost point (along the free stream) leave the run at the end of a step.
    Their circulation and impulse are kept, so the impulse force has no jump when blobs
    leave. Without a far wake the impulse goes on as if the removed blobs moved with the
    free stream (far from the bodies they move with it): they add -d/dt of
    sum Omega (y, -x) with x moving at U, (0, U_x sum Omega) for a stream along x, and
    nothing to the drag; with one, as `apply` says.

    With a far wake (`cell` > 0) the removed circulation is gathered, by area weighting
    (which keeps its sum and its first moments, the impulse), onto a lattice of spacing
    `cell` that moves with the free stream: x = cell (i, j) + U t. Its nodes are blobs of
    core `core` that neither move with the flow nor diffuse, and their velocity
    (`velocity`) still acts on the blobs and the walls: without it the wake's vortices
    would vanish one by one at the cut, each leaving the body a velocity
    Gamma / (2 pi length) that swings with the shedding."""

    def __init__(self, shapes, freestream, length, cell=0.0, core=0.0, tolerance=1e-8):
        u = np.asarray(freestream, float)
        self.stream = u
        self.direction = u / np.hypot(*u)
        rear = max(float((b.nodes @ self.direction).max()) for b in shapes)
        self.limit = rear + float(length)
        self.cell, self.core, self.tolerance = float(cell), float(core), float(tolerance)
        self.removed = 0
        self.circulation = 0.0
        self.absolute = 0.0
        self.impulse = np.zeros(2)
        self.far_keys = np.zeros((0, 2), np.int64)
        self.far_circulation = np.zeros(0)

    def apply(self, positions, circulation, dt, t, moved=None):
        """(positions, circulation) of the blobs that stay, after the removed ones of the
        earlier steps moved on by dt; the ones removed now join the far wake as it stands
        at time t. The far wake's impulse moves on with the velocity at its nodes of the
        free stream and the blobs, as it would if the nodes moved with the flow: the force
        on the bodies is then minus the rate of change of the impulse, although the nodes
        move with the free stream alone (a node moving at U through fluid moving at u
        takes the force Gamma z x (U - u), which the impulse of nodes moving at U would
        count as the bodies'). The blobs' velocity at the nodes is taken with the nodes'
        core, the kernel the nodes act on the blobs with, so that the pair terms of
        sum Gamma u over blobs and nodes cancel; the nodes' own velocity adds nothing.

        `moved`: that change of the far wake's impulse over the step as the run's stages
        integrated it (`impulse_rate` at each stage's blobs, by the integrator's own rule);
        None: dt times the rate at `positions` and time t, the blobs at the step's end."""
        u = self.stream
        if len(self.far_circulation):
            if moved is None:
                w = self._flow_at_nodes(positions, circulation, t)
                far = self.far_circulation
                moved = dt * np.array([far @ w[:, 1], -(far @ w[:, 0])])
            self.impulse += moved
        else:
            self.impulse += self.circulation * dt * np.array([u[1], -u[0]])
        far = positions @ self.direction > self.limit
        if far.any():
            self.impulse += impulse(positions[far], circulation[far])
            self.circulation += float(circulation[far].sum())
            self.absolute += float(np.abs(circulation[far]).sum())
            self.removed += int(far.sum())
            if self.cell > 0:
                self._gather(positions[far] - u * t, circulation[far])
            positions, circulation = positions[~far], circulation[~far]
        return positions, circulation

    def _gather(self, frame_positions, circulation):
        """Area weighting of blobs (positions in the frame moving with U) onto the far
        wake's lattice, summed with the circulation already there."""
        scaled = frame_positions / self.cell
        base = np.floor(scaled).astype(np.int64)
        fx, fy = (scaled - base).T
        keys = [self.far_keys]
        values = [self.far_circulation]
        for di, dj, w in ((0, 0, (1 - fx) * (1 - fy)), (1, 0, fx * (1 - fy)),
                          (0, 1, (1 - fx) * fy), (1, 1, fx * fy)):
            keys.append(base + np.array([di, dj]))
            values.append(circulation * w)
        self.far_keys, self.far_circulation = sum_by_key(np.vstack(keys), np.concatenate(values))

    def impulse_rate(self, circulation, far_velocity) -> np.ndarray:
        """d/dt of the far wake's impulse, z x sum_n Gamma_n (U + u_blobs(x_n)), from
        `far_velocity`, the far wake's velocity (`velocity`) at the blobs of `circulation`:
        the kernel being odd and the blobs taken with the nodes' core,
        sum_n Gamma_n u_blobs(x_n) = -sum_b Omega_b u_far(x_b), a sum the step has."""
        s = self.far_circulation.sum() * self.stream - circulation @ far_velocity
        return np.array([s[1], -s[0]])

    def _flow_at_nodes(self, positions, circulation, t):
        """(F, 2) velocity of the free stream and the blobs at the far wake's nodes, the
        blobs taken with the nodes' core."""
        from .. import biot_savart

        nodes = self.far_positions(t)
        if len(positions) == 0:
            return np.broadcast_to(self.stream, nodes.shape)
        return self.stream + biot_savart.velocity(positions, circulation, self.core, nodes,
                                                  tolerance=self.tolerance)

    def far_positions(self, t) -> np.ndarray:
        """(F, 2) positions of the far wake's nodes at time t."""
        return self.far_keys * self.cell + self.stream * t

    def velocity(self, targets, t) -> np.ndarray:
        """(M, 2) velocity of the far wake at `targets` at time t (zeros without one): the
        direct sum at few targets (`MESH_TARGETS`), else the nodes' own lattice,
        on which they are blobs of one core: `biot_savart.velocity(method="mesh")` of the
        nodes at cell (i, j) at the targets taken back by U t, to `tolerance`."""
        from .. import biot_savart, mesh

        targets = np.asarray(targets, float)
        if len(self.far_circulation) == 0:
            return np.zeros_like(targets)
        method = "direct"
        if len(targets) > MESH_TARGETS and \
                self.tolerance >= biot_savart.MESH_TOLERANCE:
            nodes = self.far_keys * self.cell
            back = targets - self.stream * t
            if mesh.lattice_nodes(np.vstack((nodes, back)), self.cell) <= mesh.MAX_NODES:
                return biot_savart.velocity(nodes, self.far_circulation, self.core, back,
                                            method="mesh", tolerance=self.tolerance,
                                            spacing=self.cell)
            method = "auto"  # a lattice too large for the targets' spread: the FMM
        return biot_savart.velocity(self.far_positions(t), self.far_circulation, self.core,
                                    targets, method=method, tolerance=self.tolerance)

    def streamfunction(self, targets, t) -> np.ndarray:
        """(M,) psi of the far wake at `targets` at time t, the stream function of
        `velocity` (zeros without a far wake)."""
        from .. import biot_savart

        targets = np.asarray(targets, float)
        if len(self.far_circulation) == 0:
            return np.zeros(len(targets))
        return biot_savart.streamfunction(self.far_positions(t), self.far_circulation,
                                          self.core, targets)

    def state(self) -> dict:
        return {"removed": self.removed, "circulation": self.circulation,
                "absolute": self.absolute, "impulse": [float(c) for c in self.impulse],
                "far_wake_cell": self.cell}

    def arrays(self) -> dict:
        """The far wake for a checkpoint."""
        return {"far_wake_keys": self.far_keys, "far_wake_circulation": self.far_circulation}

    def restore(self, state: dict, arrays=None):
        self.removed = int(state["removed"])
        self.circulation = float(state["circulation"])
        self.absolute = float(state["absolute"])
        self.impulse = np.asarray(state["impulse"], float)
        self.far_keys, self.far_circulation = np.zeros((0, 2), np.int64), np.zeros(0)
        if arrays is None or "far_wake_keys" not in arrays or self.cell == 0:
            return
        keys = np.asarray(arrays["far_wake_keys"], np.int64).reshape(-1, 2)
        far = np.asarray(arrays["far_wake_circulation"], float)
        cell = float(state.get("far_wake_cell", self.cell))
        if cell == self.cell:
            self.far_keys, self.far_circulation = keys.copy(), far.copy()
        elif len(far):  # a continuation at another spacing: onto this run's lattice
            self._gather(keys * cell, far)

    def report(self) -> dict:
        """What summary.json says of the cut."""
        return {"x_limit_along_stream": self.limit, **self.state(),
                "far_wake": {"kept": self.cell > 0, "cell": self.cell, "core": self.core,
                             "nodes": int(len(self.far_circulation)),
                             "circulation": float(self.far_circulation.sum()),
                             "absolute": float(np.abs(self.far_circulation).sum())}}

