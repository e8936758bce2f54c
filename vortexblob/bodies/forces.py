"""Forces and moments on the bodies: the rows of forces.csv, their summary and the
Strouhal number.

Two estimates of each step's force and moment, rho = 1 and per unit span. The impulse
estimate is the total on all bodies: with I = sum Omega (y, -x) and S = (1/2) sum Omega
|x|^2 over the blobs (and the blobs the wake cut removed) plus each moving body's own
vorticity 2 W over its area A (2 W A (y_c, -x_c) and W J_O, J_O = int_B |x|^2 dA), and
the momentum P_B = A U_c and angular momentum L_B = int_B x x u_b dA of the fluid the
bodies displace,

    F = -dI/dt + dP_B/dt,        M_O = dS/dt + dL_B/dt,     M_p = M_O - x_p x F

(Wu 1981, AIAA J. 19, 432-441: minus the rate of change of the momentum of the fluid
outside the bodies, the velocity field's linear and angular impulse over the whole plane
less the part inside the bodies, which moves with them). For bodies at rest P_B = L_B = 0
and F is minus the rate of change of the blobs' impulse. The wall estimate is body by
body, from its pressure and shear (`surface_forces`). The coefficients divide by
(1/2) U^2 L (and (1/2) U^2 L^2 for the moment), L the body's reference length, U its
reference speed (the first body's for the total).
"""

from __future__ import annotations

import numpy as np

#: The columns of forces.csv (docs/design.md section 5.4): the force and its coefficients,
#: the drag's pressure and friction parts from the wall itself (the cross-check of the
#: impulse estimate), the source of fx, fy: "impulse" (body "0", or "all" for the total
#: on several bodies) or "wall" (pressure and shear on one body's wall: a row per body
#: and step when there are several), and the moment about the body's pivot,
#: counter-clockwise positive, with its coefficient.
FORCE_COLUMNS = ("t", "step", "body", "fx", "fy", "cd", "cl", "cd_pressure", "cd_friction",
                 "source", "mz", "cm")

#: The Strouhal number is reported when cl crosses its mean upward at least this many
#: times in the second half of the run, swinging by more than STROUHAL_SWING.
STROUHAL_CROSSINGS = 3
STROUHAL_SWING = 0.01


def impulse(positions, circulation) -> np.ndarray:
    """(sum Omega y, -sum Omega x): the linear impulse about the origin (rho = 1)."""
    return np.array([np.dot(circulation, positions[:, 1]),
                     -np.dot(circulation, positions[:, 0])])


def second_moment(positions, circulation) -> float:
    """(1/2) sum Omega |x|^2 about the origin: the angular impulse's (minus) counterpart."""
    return 0.5 * float(np.dot(circulation, (positions * positions).sum(axis=1)))


def _cross(a, b):
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def body_impulses(shape, state) -> np.ndarray:
    """[I_x, I_y, S, P_x, P_y, L] of one body (`forces` module docstring) at the
    kinematics `state`: the impulse and second moment of its vorticity 2 W of solid
    rotation, and the momentum and angular momentum of the fluid it displaces."""
    x, y = shape.nodes.T
    x1, y1 = np.roll(x, -1), np.roll(y, -1)
    cross = x * y1 - x1 * y
    area, centroid = shape.area, shape.centroid
    polar = ((x * x + x * x1 + x1 * x1 + y * y + y * y1 + y1 * y1) * cross).sum() / 12.0
    w = state.rotation_rate
    uc = state.wall_velocity(centroid[None, :])[0]
    angular = area * _cross(centroid, state.velocity) + w * (
        polar - area * float(np.dot(centroid, state.pivot)))
    return np.array([2 * w * area * centroid[1], -2 * w * area * centroid[0], w * polar,
                     area * uc[0], area * uc[1], angular])


def surface_forces(panels, gamma, dt, wall_vorticity, viscosity, states=None):
    """((K, 2) pressure forces, (K, 2) shear forces, (K,) moments about each body's pivot)
    on each of the K bodies from the wall itself, rho = 1. On the wall the fluid moves with
    it, so the momentum equation along the wall (s counter-clockwise, n into the fluid)
    reads dp/ds = -a_b . t + nu d omega / dn; the sheet gamma that left the wall over the
    step is the flux -nu d omega / dn dt, so dp/ds = -gamma / dt - a_b . t: p at the
    midpoints by the midpoint rule on each half panel, F_p = -sum p n L (the constant
    drops out of a closed body). The shear traction is nu (omega - 2 W) t (the vorticity
    relative to the wall's rigid rotation; omega the blob field at the midpoints).
    `states`: each body's `motion.Kinematics` (None: all at rest, pivots at the origin)."""
    first = -0.5 * gamma * panels.length / dt
    second = first.copy()
    spin = np.zeros(len(panels))
    pivot = np.zeros((len(panels), 2))
    if states is not None:
        tangent = np.column_stack((panels.tx, panels.ty))
        for k, state in enumerate(states):
            mine = panels.owner == k
            pivot[mine] = state.pivot
            spin[mine] = 2.0 * state.rotation_rate
            if state.moving or np.any(state.acceleration) or state.angular_acceleration:
                half = 0.5 * panels.length[mine]
                for part, where in ((first, 0.25), (second, 0.75)):
                    a = state.wall_acceleration(panels.at(where)[mine])
                    part[mine] -= half * (a * tangent[mine]).sum(axis=1)
    pressure = panels.along_wall(first, second)
    length = panels.length[:, None]
    per_panel_p = -pressure[:, None] * panels.normals * length
    tangents = np.column_stack((panels.tx, panels.ty))
    per_panel_s = viscosity * (wall_vorticity - spin)[:, None] * tangents * length
    arm = panels.midpoints - pivot
    moment = _cross(arm, per_panel_p + per_panel_s)
    k = int(panels.owner.max()) + 1
    return (_per_body(panels.owner, per_panel_p), _per_body(panels.owner, per_panel_s),
            np.bincount(panels.owner, weights=moment, minlength=k))


def _per_body(owner, per_panel):
    """(K, 2) sums of the panels' (P, 2) values by the body that owns them."""
    k = int(owner.max()) + 1
    return np.column_stack([np.bincount(owner, weights=per_panel[:, i], minlength=k)
                            for i in range(2)])


class ForceLog:
    """The rows of forces.csv and the impulses of the step before, for bodies of the
    given reference lengths and speeds (`speeds[k]`; None: |freestream|, or 1 without a
    free stream) in the free stream `freestream` ((0, 0): none)."""

    def __init__(self, reference_lengths, freestream, initial_impulse, speeds=None):
        u = np.asarray(freestream, float)
        self.lengths = [float(length) for length in reference_lengths]
        self.speed = float(np.hypot(*u))
        #: (1/2) U^2 of each body, U = |U_inf| (1 where there is no free stream) by default
        default = 0.5 * (float(np.dot(u, u)) or 1.0)
        self.dynamics = [default if not s else 0.5 * s * s
                         for s in (speeds or [0.0] * len(self.lengths))]
        self.dynamic = self.dynamics[0]
        self.rows = []
        #: [I_x, I_y, S, P_x, P_y, L] of the step before (`body_impulses`)
        self.last = np.zeros(6)
        self.last[:2] = initial_impulse

    @property
    def last_impulse(self) -> np.ndarray:
        return self.last[:2]

    @last_impulse.setter
    def last_impulse(self, value):
        self.last = self.last.copy()
        self.last[:2] = value

    @property
    def label(self) -> str:
        """The body the impulse force belongs to: "0" for one body, "all" for several (the
        impulse gives only the total force on all of them)."""
        return "0" if len(self.lengths) == 1 else "all"

    def record(self, t, step, dt, impulses, pressure, shear, moments, pivot):
        """Add the step's rows: the impulse force and moment (about `pivot`, the first
        body's) from the change of `impulses` ([I_x, I_y, S, P_x, P_y, L] of the blobs and
        the bodies) over dt, and with several bodies each body's force and moment from its
        wall (`pressure`, `shear`: (K, 2), `moments`: (K,), `surface_forces`)."""
        change = (np.asarray(impulses, float) - self.last) / dt
        self.last = np.asarray(impulses, float).copy()
        fx, fy = change[3:5] - change[:2]
        mz = change[2] + change[5] - (pivot[0] * fy - pivot[1] * fx)
        scale = self.dynamic * self.lengths[0]
        self.rows.append({"t": t, "step": step, "body": self.label,
                          "fx": fx, "fy": fy, "cd": fx / scale, "cl": fy / scale,
                          "cd_pressure": pressure[:, 0].sum() / scale,
                          "cd_friction": shear[:, 0].sum() / scale, "source": "impulse",
                          "mz": mz, "cm": mz / (scale * self.lengths[0])})
        if len(self.lengths) > 1:  # each body's own force, from its wall alone
            for k, length in enumerate(self.lengths):
                own = self.dynamics[k] * length
                f = pressure[k] + shear[k]
                self.rows.append({"t": t, "step": step, "body": str(k),
                                  "fx": f[0], "fy": f[1], "cd": f[0] / own, "cl": f[1] / own,
                                  "cd_pressure": pressure[k, 0] / own,
                                  "cd_friction": shear[k, 0] / own, "source": "wall",
                                  "mz": moments[k], "cm": moments[k] / (own * length)})

    def summary(self) -> dict:
        """summary.json's "forces" (`force_summary`)."""
        return force_summary(self.rows, self.speed, self.lengths[0],
                             {str(k): length for k, length in enumerate(self.lengths)})


def settled(rows, body=None, source=None) -> list:
    """The rows of one body label (and source; None: any) after that label's first, whose
    force is the impulsive start's added-mass impulse. Works on forces.csv as read back
    (strings) and on the run's own rows alike."""
    mine = [r for r in rows if (body is None or str(r["body"]) == str(body))
            and (source is None or r.get("source", "impulse") == source)]
    return mine[1:]


def upward_crossings(t, values) -> np.ndarray:
    """Times where `values` crosses its mean upward, by linear interpolation."""
    t = np.asarray(t, float)
    c = np.asarray(values, float) - np.mean(values)
    up = np.flatnonzero((c[:-1] < 0) & (c[1:] >= 0))
    return t[up] - c[up] * (t[up + 1] - t[up]) / (c[up + 1] - c[up])


def strouhal(t, cl, length, speed):
    """f L / |U| of cl from its upward mean crossings in the second half of the record,
    or None where cl does not oscillate (fewer than STROUHAL_CROSSINGS crossings, or a
    swing below STROUHAL_SWING) or there is no free stream."""
    t, cl = np.asarray(t, float), np.asarray(cl, float)
    if t.size < 2 or speed <= 0:
        return None
    late = t >= t[0] + 0.5 * (t[-1] - t[0])
    ups = upward_crossings(t[late], cl[late])
    if ups.size < STROUHAL_CROSSINGS or np.ptp(cl[late]) <= STROUHAL_SWING:
        return None
    frequency = (ups.size - 1) / (ups[-1] - ups[0])
    return float(frequency * length / speed)


def force_summary(rows, speed, length, lengths=None) -> dict:
    """Per body label of forces.csv: mean, min and max of cd, cl and cm after the first row
    (`settled`), the source of the force, and the Strouhal number f L / |U| of cl
    (`strouhal`), L `lengths[label]` where given, else `length`."""
    out = {}
    for label in sorted({r["body"] for r in rows}):
        mine = settled(rows, label)
        own = (lengths or {}).get(label, length)
        if not mine:
            continue
        entry = {}
        for name in ("cd", "cl", "cm"):
            if name not in mine[0]:
                continue
            v = np.array([r[name] for r in mine], float)
            entry[name] = {"mean": float(v.mean()), "min": float(v.min()), "max": float(v.max())}
        entry["strouhal"] = strouhal([r["t"] for r in mine], [r["cl"] for r in mine], own,
                                     speed)
        entry["source"] = mine[0].get("source", "impulse")
        out[label] = entry
    return out
