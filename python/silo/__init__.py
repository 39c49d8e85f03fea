"""silo: static packings of hard disks in a 2D silo, from Python.

The engine of the `silo` command line (deposition by pseudo-dynamics, tapping,
discharge through an aperture) and its analyses (checks, arches, packing
fractions, density cells). The same seed gives the same bits as the command
line. See help(silo.deposit) and docs/python.md.
"""

from ._silo import (
    SUPPORT_BASE,
    SUPPORT_LEFT,
    SUPPORT_NONE,
    SUPPORT_RIGHT,
    Packing,
    __version__,
    arches,
    bulk_window,
    check,
    density,
    deposit,
    discharge,
    packing_fraction,
    read_packing,
    tap,
)

__all__ = [
    "Packing",
    "SUPPORT_BASE",
    "SUPPORT_LEFT",
    "SUPPORT_NONE",
    "SUPPORT_RIGHT",
    "__version__",
    "arches",
    "bulk_window",
    "check",
    "density",
    "deposit",
    "discharge",
    "packing_fraction",
    "read_packing",
    "tap",
]
