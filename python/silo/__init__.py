"""silo: static packings of hard disks in a 2D silo, from Python.

The engine of the `silo` command line (deposition by pseudo-dynamics, tapping,
discharge through an aperture) and its analyses (checks, arches, packing
fractions, density cells). The same seed gives the same bits as the command
line. silo.run(scene, out) runs a whole study as `silo run` does (silo.Scene,
silo.Study). See help(silo.deposit), help(silo.run) and docs/python.md.
"""

from . import _silo
from ._silo import (
    CELL_TOP,
    SUPPORT_BASE,
    SUPPORT_HOPPER_LEFT,
    SUPPORT_HOPPER_RIGHT,
    SUPPORT_LEFT,
    SUPPORT_NONE,
    SUPPORT_OBSTACLE_0,
    SUPPORT_RIGHT,
    Packing,
    Scene,
    Study,
    Sweep,
    __version__,
    arches,
    avalanches,
    bulk_window,
    check,
    density,
    deposit,
    discharge,
    load_scene,
    packing_fraction,
    read_packing,
    run,
    structure,
    tap,
)
from . import _scene  # noqa: F401  (adds Scene.from_dict, Scene.to_dict, Scene.replace)
from ._gsd import write_gsd


# What pickles of Packing, Scene and Study name (functions of the compiled module cannot
# be pickled by reference): each rebuilds its object from the pickled text or state.
def _packing_from_text(text):
    return _silo._packing_from_text(text)


def _scene_from_toml(text):
    return _silo._scene_from_toml(text)


def _study_from_state(state):
    return _silo._study_from_state(state)


__all__ = [
    "CELL_TOP",
    "Packing",
    "SUPPORT_BASE",
    "SUPPORT_HOPPER_LEFT",
    "SUPPORT_HOPPER_RIGHT",
    "SUPPORT_LEFT",
    "SUPPORT_NONE",
    "SUPPORT_OBSTACLE_0",
    "SUPPORT_RIGHT",
    "Scene",
    "Study",
    "Sweep",
    "__version__",
    "arches",
    "avalanches",
    "bulk_window",
    "check",
    "density",
    "deposit",
    "discharge",
    "load_scene",
    "packing_fraction",
    "read_packing",
    "run",
    "structure",
    "tap",
    "write_gsd",
]
