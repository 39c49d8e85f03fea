// Docstrings of the Python module (help(silo.deposit), editors). Lengths are in
// disk diameters; the type stubs are python/silo/__init__.pyi.
#pragma once

namespace silo::python::doc {

inline constexpr const char* module = R"(silo: static packings of hard disks in a 2D silo.

The engine (deposition by pseudo-dynamics, tapping, discharge through an
aperture) and the analyses (checks, arches, packing fractions, density cells)
of the `silo` command line, from Python. The same seed gives the same bits as
the command line. Lengths are in disk diameters; gravity points along -y; the
base is y = 0 between walls x = 0 and x = width.

    >>> import silo
    >>> p = silo.deposit(300, 12.0, seed=3)
    >>> p.x[:3]            # read-only NumPy view of the engine's array
    >>> q = silo.tap(p, 1.5, taps=5)
    >>> after, report = silo.discharge(q, 2.5)
    >>> report["clogged"], report["removed"]

silo.run(scene, out) runs a whole study, as `silo run SCENE` (see help(silo.run)
and silo.Scene).

Long calls release the GIL, and Ctrl-C stops them with KeyboardInterrupt.
Bad input raises ValueError (OSError for files) with the message of the
command line.
)";

inline constexpr const char* packing = R"(A packing: disk centers, radii and supports in a container.

A Packing never changes: the commands return new ones. Its arrays are
read-only NumPy views of the engine's own memory (no copy), and each view keeps
its Packing alive.

Attributes
----------
x, y, r : numpy.ndarray of float64, shape (n,)
    Centers and radii (container coordinates: base y = 0, left wall x = 0).
s1, s2 : numpy.ndarray of int32, shape (n,)
    The two supports of each disk: a disk id, or SUPPORT_BASE, SUPPORT_LEFT,
    SUPPORT_RIGHT, SUPPORT_HOPPER_LEFT, SUPPORT_HOPPER_RIGHT, obstacle K as
    SUPPORT_OBSTACLE_0 - K, SUPPORT_NONE.
positions : numpy.ndarray of float64, shape (n, 2)
    A copy of the centers as (x, y) rows.
width, aperture, periodic : the container.
metadata : dict of str to str
    The free header keys of the packing file (seed, delta, amplitude, taps, ...).

Make one with silo.deposit, silo.read_packing or Packing.from_arrays.
Packings pickle (as the exact text of their packing file).
)";

inline constexpr const char* x = "Centers' x (read-only float64 view, shape (n,)).";
inline constexpr const char* y = "Centers' y above the base (read-only float64 view, shape (n,)).";
inline constexpr const char* r = "Radii (read-only float64 view, shape (n,)).";
inline constexpr const char* s1 =
    "First support of each disk (read-only int32 view, shape (n,)): a disk id or a SUPPORT_* code.";
inline constexpr const char* s2 =
    "Second support of each disk (read-only int32 view, shape (n,)): a disk id or a SUPPORT_* code.";
inline constexpr const char* positions = "The centers as an (n, 2) float64 array (a copy).";
inline constexpr const char* n = "Number of disks.";
inline constexpr const char* width = "Container width (diameters).";
inline constexpr const char* aperture = "Width of the centered opening in the base (0: closed).";
inline constexpr const char* periodic = "True if x wraps with period width (no walls).";
inline constexpr const char* wall_angle =
    "Hopper wall angle in degrees above the horizontal (0: the flat box; docs/containers.md).";
inline constexpr const char* hopper_outlet = "Width of the hopper's flat bottom (used when wall_angle > 0).";
inline constexpr const char* aperture_x = "x of the outlet's centre (width / 2 unless off-centre).";
inline constexpr const char* obstacles = "The fixed obstacle disks, as a list of (x, y, radius).";
inline constexpr const char* origin =
    "(base_x, base_y): where the container's base-left corner lies in the coordinates of the file it was read "
    "from; x and y are always relative to it.";
inline constexpr const char* metadata = "Header keys of the packing file besides the container (a copy).";

inline constexpr const char* write = R"(Write the packing file (text version 1) atomically.

The bytes are those `silo` writes for the same packing; numbers read back
exactly. Raises OSError if the file cannot be written.
)";

inline constexpr const char* from_arrays = R"(A packing from arrays (copied) and a container.

Parameters
----------
x, y, r : array_like of real numbers, shape (n,)
    Centers and radii, in container coordinates (base y = 0, left wall x = 0).
width : float
    Container width.
aperture : float, default 0
    Width of the centered opening in the base, 0 <= aperture < width.
periodic : bool, default False
    x wraps with period width (no walls).
s1, s2 : array_like of int, shape (n,), optional
    Supports: disk ids or SUPPORT_* codes (default: none).
metadata : dict of str to str, optional
    Header keys of the packing file (no spaces, not width/aperture/periodic/n).

Raises ValueError for a wrong dtype or shape, non-finite values, radii <= 0,
supports that name no disk, disks crossing the base or a wall, or two disks
overlapping by more than 1e-9 diameters.
)";

inline constexpr const char* read_packing = R"(Read a packing file.

Raises OSError (FileNotFoundError, ...) if it cannot be read and ValueError,
naming the line, if it is malformed.
)";

inline constexpr const char* deposit = R"(Fill a box above the base with n random disks and deposit them.

The same as `silo deposit` with the same values: the same packing, bit for bit,
with header keys seed, delta and fill_fraction.

Parameters
----------
n : int
    Number of disks (1 to 10 000 000).
width : float
    Container width in diameters (must exceed the largest diameter unless periodic).
delta : float, default 0.0062
    Step length of falls and rolls (0 < delta <= 1).
seed : int, default 1
    Random seed (0 <= seed < 2**64).
distribution : {'mono', 'bidisperse', 'uniform', 'gaussian'}, optional
    Size distribution; default mono, or bidisperse when fraction2 > 0.
radius : float, default 0.5
    Radius (mono), first species (bidisperse), mean (gaussian).
radius2, fraction2 : float
    Radius and number fraction of the second species (bidisperse).
radius_min, radius_max : float
    Range of radii (uniform, gaussian).
sigma : float
    Standard deviation of the gaussian before truncation.
fill_fraction : float, default 0.3
    Packing fraction of the random initial filling (0 < phi <= 0.5).
wall_angle : float, default 0
    Hopper walls rising at this angle in degrees, [0, 90) (docs/containers.md); 0 is the box.
hopper_outlet : float, optional
    Width of the hopper's flat bottom, centred on the outlet (needed with wall_angle > 0).
aperture_x : float, optional
    The outlet's centre (default width / 2); the hopper is centred on it.
obstacles : sequence of (x, y, radius), optional
    Fixed disks the moving disks collide with, rest and roll on. As `silo deposit
    --wall-angle --hopper-outlet --aperture-x --obstacle X,Y,R`, validated the same way.
periodic : bool, default False
    Periodic lateral boundaries (x wraps with period width).
index : {'grid', 'delaunay'}, default 'grid'
    Spatial index of the engine (same results, different speed).
numeric : {'filtered', 'double', 'extended'}, default 'filtered'
    Numeric mode: filtered exact predicates, plain double, or long double.
eager : bool, default False
    Move every falling disk individually (no lock-step free fall; same result).

Returns
-------
Packing

Examples
--------
>>> import numpy as np, silo
>>> p = silo.deposit(np.int64(100), 8.0, seed=3)
>>> p.n, p.width, p.metadata["seed"]
(100, 8.0, '3')
>>> bool(np.all(p.y >= p.r))
True
)";

inline constexpr const char* tap = R"(Tap a deposit `taps` times; return the final deposit.

One tap (docs/protocol.md section 3): every y is multiplied by the amplitude, `mc_sweeps`
Monte Carlo sweeps shake the disks with steps up to amplitude - 1, then the
supports are cleared and the packing deposits again. The same as `silo tap`:
the same packing, bit for bit, with header keys amplitude, taps (added to the
input's), mc_sweeps, seed, delta and the chain (chain_seed, chain_taps,
chain_rng, chain_engine: docs/formats.md). The input is not changed.

A chain continues: with seed=None the taps go on from the packing's chain (a
packing returned by tap, or read from a file `silo tap` wrote), with its seed,
random stream and settings, so k calls of one tap equal one call of k taps,
byte for byte (as `silo tap --continue`). A packing without a chain is then
a ValueError; so is an amplitude, mc_sweeps or engine setting given that
differs from the chain's (those left at None are the chain's). A seed starts
a new chain from the packing, as the command line does.

Parameters
----------
packing : Packing
    A deposit with a closed base, no overlaps, inside the walls.
amplitude : float
    Tap amplitude A > 1.
taps : int
    Number of taps (>= 0; any integer, NumPy's too, not bool).
mc_sweeps : int, optional
    Monte Carlo sweeps per tap (>= 0); None: 20, or the chain's when continuing.
seed : int or None, default 1
    Seed of a new chain (0 <= seed < 2**64); None: continue the packing's chain.
delta, index, numeric, eager : optional
    Engine settings, as for deposit; None: deposit's defaults, or the chain's.
report : bool, default False
    Also return {"phi_bulk": array, "mc_acceptance": array}, one value per tap
    (phi_bulk as packing_fraction(..., margin=bulk_margin), the acceptance of
    that tap's Monte Carlo moves).
callback : callable, optional
    Called after each tap with a dict: tap (1, 2, ... in this call),
    chain_taps, phi_bulk, mc_acceptance. An exception it raises stops the call.
bulk_margin : float, default 2.0
    Margin of the bulk window of the report's phi_bulk (as --bulk-margin).

Returns
-------
Packing, or (Packing, dict) with report=True

Examples
--------
>>> import silo
>>> p = silo.deposit(60, 6.0, seed=2)
>>> q, rep = silo.tap(p, 1.5, 3, seed=9, report=True)
>>> len(rep["phi_bulk"]), q.metadata["chain_taps"]
(3, '3')
>>> r = silo.tap(silo.tap(p, 1.5, 2, seed=9), 1.5, 1, seed=None)
>>> r == q
True
)";

inline constexpr const char* structure = R"(The structure of one packing, as `silo structure` computes it.

Power (radical Voronoi) cells clipped to [0, width] x [0, y_top], local
packing fractions, contacts, bond order and fabric (docs/structure.md). The
arrays equal the columns of the command's CSVs, the summaries its
structure.json.

Parameters
----------
packing : Packing
    No overlaps, inside the walls.
psi6 : {'cell-edges', 'cell-neighbors', 'contacts'}, default 'cell-edges'
    Weights of the neighbours in psi6.
y_top : float, optional
    Top of the tessellated region (default: the highest disk top).
contact_tolerance : float, default 1e-9
    Largest surface gap counted as a contact (d).
wall_band : float, default 2.0
    Width of the near-wall regions (d).
bulk_margin : float, default 2.0
    Margin of the bulk window (d).

Returns
-------
dict
    Per disk (arrays of shape (n,), disks.csv's columns): cell_area,
    local_phi, free_surface (bool), coordination, wall_contacts,
    base_contacts (int32), psi6 (complex128: psi6_i itself), psi6_abs
    (disks.csv's psi6, |psi6_i| as C++ rounds it), arch (int32, -1: none), bulk, cone, walls (bool: the
    center lies in that region).
    contacts: dict of arrays, one entry per row of contacts.csv: i, j (a disk
    id, or a SUPPORT_* code: walls, base, hopper walls, obstacles), shift_x, nx, ny (unit
    normal from i), px, py (contact point), gap.
    cells: dict, the polygons of cells.csv as flat arrays: the vertices of
    cell k are x[offset[k]:offset[k + 1]], y[...] (counter-clockwise), and
    bound[v] says what bounds the edge from vertex v to the next: a disk id,
    SUPPORT_LEFT, SUPPORT_RIGHT, SUPPORT_BASE (the bottom), SUPPORT_HOPPER_LEFT,
    SUPPORT_HOPPER_RIGHT (along a hopper wall) or CELL_TOP (a value no support
    code takes).
    regions: {"all", "bulk", "cone", "walls"}: the region aggregates of
    structure.json (disks, mean_coordination, psi6_mean, mean_local_phi,
    phi, fabric, ...).
    summary: structure.json itself (without "file").

Examples
--------
>>> import numpy as np, silo
>>> s = silo.structure(silo.deposit(100, 8.0, seed=3))
>>> bool(np.isclose(s["cell_area"].sum(), s["summary"]["cell_area_sum"]))
True
>>> len(s["cells"]["offset"]) == 100 + 1
True
)";

inline constexpr const char* discharge = R"(Open a centered aperture under a deposit and drain it.

Disks whose center is over the aperture fall through; the engine runs until
every remaining disk is stable (docs/protocol.md section 4). The same as `silo discharge`.
The input is not changed.

Parameters
----------
packing : Packing
    A stored deposit (no overlaps, inside the walls).
aperture : float
    Width D of the opening, 0 < D < width.
seed : int, default 1
delta, index, numeric, eager :
    Engine settings, as for deposit.
aperture_x : float, optional
    The outlet's centre (default: the packing's, width / 2 for a box); a hopper's outlet
    stays centred on its bottom. As `silo discharge --aperture-x`.

Returns
-------
(Packing, dict)
    The final arrangement (with header keys removed, clogged, initial,
    discharge_seed) and the JSON object of `silo discharge` as a dict:
    aperture, initial, removed, clogged, remaining, over_aperture, sweeps,
    moves, seconds.
)";

inline constexpr const char* avalanches = R"(A sequence of avalanches from one deposit (as `silo avalanches`).

Opens the outlet, lets the bed flow until an arch clogs it, unclogs it (unclog
"tap": a tap of the whole bed with the outlet open; "local": the same shake of
the disks within unclog_radius of the outlet's centre), and so on, until
max_avalanches clogs or the silo empties (docs/clogging.md). The same arguments
give the same results as the command line. The input is not changed.

Parameters
----------
packing : Packing
    A stored deposit (no overlaps, inside the walls).
aperture : float
    Width D of the outlet, 0 < D < width.
unclog : str, default "tap"
    "tap" or "local".
unclog_amplitude : float, default 1.5
    Shake amplitude A > 1 (expansion by A, Monte Carlo steps up to A - 1).
unclog_radius : float, optional
    local only: shake the disks within it of the outlet's centre (default D + 1).
unclog_sweeps : int, default 20
    Monte Carlo sweeps per unclogging attempt.
max_avalanches : int, default 100
    The sequence ends at this clog.
max_attempts : int, default 100
    Unclogging attempts without a disk out before giving up (end "stuck").
seed : int, default 1
save_states : bool, default False
    Return (and with `out` write) the bed after every clog.
out : path, optional
    A new folder: avalanches.csv, sequence.json and, with save_states, the
    state_NNNN.packing files, as `silo avalanches --out` writes them.
delta, index, numeric, eager :
    Engine settings, as for deposit.

Returns
-------
dict
    summary: the JSON summary of `silo avalanches` (its sequence.json: counts,
    end, statistics, arches) with "in" = "packing"; avalanches: the columns
    of avalanches.csv as NumPy arrays (empty cells NaN); states: the Packing
    after every clog (empty without save_states); packing: the bed at the end.
)";

inline constexpr const char* check = R"(Validate a packing with robust predicates (as `silo check`).

Returns the JSON object of `silo check` as a dict: valid, disks, tolerance,
max_overlap, max_support_gap, unstable (a count), unstable_disks (the first 20),
worst_overlap (when an overlap was measured), packing_fraction. An invalid
packing is reported (valid is False), not raised.

Parameters
----------
packing : Packing
tolerance : float, default 1e-9
    Largest overlap or support gap accepted, in [0, 0.001].
)";

inline constexpr const char* arches = R"(The arches of a packing: chains of mutually stable disks.

Returns the JSON object of `silo arches` as a dict: n_disks, n_arches, arches
(lists of disk ids, left to right, lowest arch first), fraction_in_arches,
sizes, spans, heights, lowest_centers, aperture, blocking_arch (index into
arches or None), plus labels: an int32 array of shape (n,) giving the index of
each disk's arch in arches, -1 for disks in no arch.
)";

inline constexpr const char* density = R"(Density of disk centers in exact sampling cells, averaged over packings.

The same as `silo analyze`: returns the columns of its CSV as arrays, one entry
per cell: family (str), index (int32), r_in, r_out, theta_lo, theta_hi, x_lo,
x_hi, y_lo, y_hi, area (float64), n_configs (int64), density, density_sem, phi,
phi_area, phi_area_sem, phi_coverage, phi_coverage_sem, r_mean, r_mean_sem
(float64; docs/density.md: the disks' area per cell by their centres, the area
they cover, the mean radius). Lengths in `unit`. The columns a family does not
bound hold the whole range: sectors have r_in = 0 and r_out = inf (a sector runs
out to the walls and the sampling height, which y_hi gives), rings theta 0 to 360.

Parameters
----------
packings : Packing or sequence of Packing
    The ensemble (one container width).
family : {'rings', 'sectors', 'cone-rings', 'semicircle-sectors', 'column'}
rho : float, optional
    Ring thickness or column cell height (default 1 diameter).
dtheta : float, optional
    Sector opening in degrees, dividing 180 (default 10).
aperture : float, optional
    Column width (default: the first packing's aperture).
height : float, optional
    Sampling height H (default: the lowest of the packings' tops).
unit : {'d', 'au'}, default 'd'
    Length unit of the parameters and of the result (1 d = 1.61 au).
)";

inline constexpr const char* packing_fraction = R"(Packing fraction: the exact disk area in a window over its area.

Parameters
----------
packing : Packing
window : 'bulk', 'global' or (x0, x1, y0, y1), default 'bulk'
    'bulk': the bulk window, `margin` away from the base, the walls and the
    free surface (a ValueError when the bed is too small for one; the
    phi_bulk of `silo tap`, which writes NaN then); 'global': disk area / (width * highest top) (phi_global);
    a tuple: that rectangle.
margin : float, default 2.0
    Margin of the bulk window, in diameters.
)";

inline constexpr const char* bulk_window = R"(The bulk window (x0, x1, y0, y1) of a packing (see packing_fraction).

`margin` away from the walls (not in a periodic container), the base and the
lowest column top. A margin that leaves no window (x0 >= x1 or y0 >= y1) is a
ValueError, as for packing_fraction(packing, "bulk", margin).

Examples
--------
>>> import silo
>>> silo.bulk_window(silo.deposit(200, 10.0, seed=7))[:3]
(2.0, 8.0, 2.0)
)";

// ----- scenes and silo.run (study_bindings.cpp) -----

inline constexpr const char* scene = R"(A scene: everything `silo run` needs to reproduce a study.

The container (width, apertures), the particles, the deposition, the tapping
protocol, the density analysis, the run settings and the figures, with the keys
and defaults of the scene file (docs/run.md). Make one with silo.load_scene(path),
Scene.from_toml(text) or Scene.from_dict(dict); scene.replace(changes) gives a
changed copy. Every way goes through the scene file's loader, so a Scene is
always valid and its errors (ValueError) name the key. Scenes compare with ==
and pickle.
)";

inline constexpr const char* scene_from_toml = R"(A scene from the text of a scene file.

`source` names the text in error messages ("<scene>:3: ...").
)";

inline constexpr const char* scene_to_toml = R"(The scene as a complete scene file, every key written out.

`silo run` records this text as scene.toml in its output folder;
Scene.from_toml reads it back to an equal scene.
)";

inline constexpr const char* scene_name = "The run's name (run.name; load_scene defaults it to the file's stem).";

inline constexpr const char* load_scene = R"(Read and validate a scene file (TOML), as `silo run SCENE` does.

An absent run.name defaults to the file's stem. Raises ValueError naming the
file, line or key, OSError if the file cannot be read.
)";

inline constexpr const char* study = R"(The results of silo.run: the study in its output folder.

Attributes
----------
scene : Scene
out : pathlib.Path
    The output folder (layout in docs/run.md).
summary : dict
    summary.json, as written.
figures : list of pathlib.Path
    The PNG figures, in the report's order (each with an SVG next to it).
results : list of dict
    One dict per amplitude:
    amplitude, deposit_files, and per stored deposit (NumPy arrays) phi_bulk,
    phi_global, fraction_in_arches; `apertures`, one dict per aperture of the
    scene with aperture, clogging_fraction, and per deposit removed (int64),
    clogged (bool), fraction_in_arches_after, blocking_arch_size (0: none),
    and `density`, {CSV stem: {"before": columns, "after": columns}} over the
    clogged runs, the columns of the density CSV as arrays (as silo.density);
    `density` of the amplitude itself when the scene has no aperture.

Methods deposits(amplitude) and discharged(amplitude, aperture) return the
packings themselves.
)";

inline constexpr const char* study_scene = "The scene of the run.";
inline constexpr const char* study_out = "The output folder.";
inline constexpr const char* study_summary = "summary.json of the output folder, as a dict.";
inline constexpr const char* study_figures = "The PNG figures (pathlib.Path), in the report's order.";
inline constexpr const char* study_results =
    "Per amplitude: packing fractions, arches, discharges and density maps as NumPy arrays (see help(silo.Study)).";
inline constexpr const char* study_deposits =
    "The stored deposits of amplitude number `amplitude` (an index into results), as Packings.";
inline constexpr const char* study_discharged =
    "The discharged states of those deposits through aperture number `aperture` of the scene, as Packings.";

inline constexpr const char* sweep = R"(The results of silo.run for a scene file with [[sweep]] tables.

Every point of the sweep is a study of its own in out/points/<label>/
(docs/run.md "Sweeps"); sweep.json compares them.

Attributes
----------
name : str
    The base scene's run.name.
out : pathlib.Path
summary : dict
    sweep.json, as written.
axes : list of dict
    One per [[sweep]] table: key and values, or (a points table) keys, values
    (the points' labels) and points (each point's keys to values).
points : list of dict
    One per point, in order: label, values (every key the point sets, key to
    value), folder (pathlib.Path), results (sweep.json's comparison values per
    amplitude and aperture) and study (the point's silo.Study).
figures : list of pathlib.Path
    The comparison figures (PNG, each with an SVG next to it).

len(sweep) is the number of points.
)";

inline constexpr const char* sweep_name = "The base scene's run.name.";
inline constexpr const char* sweep_summary = "sweep.json of the output folder, as a dict.";
inline constexpr const char* sweep_axes = "The [[sweep]] tables as sweep.json lists them (key/keys and values).";
inline constexpr const char* sweep_points =
    "Per point: label, values (key to value), folder, results and study (a silo.Study).";
inline constexpr const char* sweep_figures = "The comparison figures (PNG paths), sorted by name.";

inline constexpr const char* run = R"(Run the whole study of a scene, as `silo run SCENE --out OUT`.

The same stages, the same files byte for byte, whatever `threads`: tapping
ensembles, discharges, arches, density maps, figures, summary.json and
index.html in `out` (docs/run.md).

Parameters
----------
scene : Scene or path
    A Scene, or the path of a scene file (as silo.load_scene). A scene file
    with [[sweep]] tables runs every point of the sweep (docs/run.md
    "Sweeps") and returns a silo.Sweep.
out : path, optional
    The output folder; default out/<run.name>, as the command line. A folder
    that holds a run of another scene is refused (ValueError).
progress : callable, optional
    Called with one dict per progress event: kind ("start", "advance",
    "finish", "cancel"), task, unit, done, total, note. It runs in the
    calling thread, one event at a time.
threads : int
    0: the scene's run.threads (0 there: all cores).

Returns
-------
Study or Sweep
    The results as arrays and dicts, and the files (a Sweep lists its points,
    each with its key values and its Study).

Every stage is resumable: Ctrl-C (KeyboardInterrupt), or an exception raised
by `progress`, stops the run at its next safe point (the units of work in
flight finish first); finished work stays in `out`, and the same call again
resumes where it stopped.
)";

}  // namespace silo::python::doc
