"""Bodies: closed contours of straight panels that carry a vortex sheet, the surface part
of Eq. 38, behind one component a time step calls (`Bodies`, or `NoBodies`).

Layers, each importing only those before it: `geometry` (shapes, panels), `sheet` (the
panel integrals and the no-slip sheet), `walls` (the blobs at the wall), `forces`,
`wake` (the far-wake cut), `motion` (prescribed rigid motion), `specs` (the case file's
`[[bodies]]` tables and the scene's checks), `component` (what a step asks of the
bodies). Nothing here imports the
simulation: the blob velocity reaches the component as a callable.
"""

from .component import Bodies, NoBodies
from .forces import (FORCE_COLUMNS, ForceLog, force_summary, impulse, settled, strouhal,
                     surface_forces, upward_crossings)
from .motion import KINEMATICS_COLUMNS, Kinematics, MotionSpec, Prescribed
from .geometry import (Body, Panels, bodies_overlap, circle, ellipse, naca4, panel_count,
                       polygon, self_intersection)
from .sheet import Sheet, SheetSolver, sheet_velocity
from .specs import BODY_TYPES, MAX_PANEL_SPACINGS, BodySpec, build_body, check_scene, wall_schemes
from .wake import FAR_WAKE_SPACINGS, WakeCut
from .walls import Wall, merge_nodes, sum_by_key

__all__ = [
    "BODY_TYPES", "FAR_WAKE_SPACINGS", "FORCE_COLUMNS", "KINEMATICS_COLUMNS", "Kinematics",
    "MAX_PANEL_SPACINGS", "MotionSpec", "Prescribed", "Bodies",
    "Body", "BodySpec", "ForceLog", "NoBodies", "Panels", "Sheet", "SheetSolver", "Wall",
    "WakeCut", "bodies_overlap", "build_body", "check_scene", "circle", "ellipse",
    "force_summary", "impulse", "merge_nodes", "naca4", "panel_count", "polygon",
    "self_intersection", "settled", "sheet_velocity", "strouhal", "sum_by_key",
    "surface_forces", "upward_crossings", "wall_schemes",
]
