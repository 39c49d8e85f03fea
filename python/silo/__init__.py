"""silo: static packings of hard disks in a 2D silo, from Python.

The engine of the `silo` command line (deposition by pseudo-dynamics, tapping,
discharge through an aperture) and its analyses (checks, arches, packing
fractions, density cells). The same seed gives the same bits as the command
line. silo.run(scene, out) runs a whole study as `silo run` does (silo.Scene,
silo.Study). See help(silo.deposit), help(silo.run) and docs/python.md.
"""

from ._silo import (
    SUPPORT_BASE,
    SUPPORT_LEFT,
    SUPPORT_NONE,
    SUPPORT_RIGHT,
    Packing,
    Scene,
    Study,
    __version__,
    arches,
    bulk_window,
    check,
    density,
    deposit,
    discharge,
    load_scene,
    packing_fraction,
    read_packing,
    run,
    tap,
)
from . import _scene  # noqa: F401  (adds Scene.from_dict, Scene.to_dict, Scene.replace)

__all__ = [
    "Packing",
    "SUPPORT_BASE",
    "SUPPORT_LEFT",
    "SUPPORT_NONE",
    "SUPPORT_RIGHT",
    "Scene",
    "Study",
    "__version__",
    "arches",
    "bulk_window",
    "check",
    "density",
    "deposit",
    "discharge",
    "load_scene",
    "packing_fraction",
    "read_packing",
    "run",
    "tap",
]
