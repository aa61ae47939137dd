#!/usr/bin/python3
"""Maps of one particle field of an ignis run in the x-y plane (the report's field figures).

Reproduces Fig. 6.2a (pressure at t = 0.1 us, 0 GPa black to 10 GPa or more yellow) and
Fig. 6.3a (burn fraction at t = 0.2 us, 0 black to 1 red), with the half domain mirrored
about y = 0 as in the report:

    plot_fields.py RUN_DIR --field pressure --time 0.1 --mirror
    plot_fields.py RUN_DIR --field burn_fraction --time 0.2 --mirror
    plot_fields.py RUN_3D --field pressure --time 0.1 --compare RUN_2D --label 3D --label 2D \\
        --layout split              # the second run mirrored below the axis
    plot_fields.py --self-test      # synthetic snapshots; exits non-zero on failure

Reads RUN_DIR/snapshots/NNNN.h5 (root attribute "time" in us; datasets "position" n x 3 in mm,
"velocity" n x 3 in km/s, "material", "smoothing_length" in mm and the scalar fields) and uses
the snapshot nearest --time.  x is the impact direction (impact surface at x = 0), y and z are
transverse; 2D runs have z = 0.  3D runs are cut by the slab |z - Z| < W/2, by default the
first particle layer and one particle spacing wide.

The particles are rasterised: each pixel takes the value of its nearest particle (found by a
numpy cell search, no scipy) and stays blank when none lies within one particle spacing,
smoothing_length / 1.5 (at least the median spacing, at most twice it).  Writes
RUN_DIR/<field>_<time>us.png at 150 dpi unless --out is given.
"""
import argparse
import glob
import os
import sys
import tempfile
import time as clock
from dataclasses import dataclass

import h5py
import matplotlib

matplotlib.use("Agg")  # no display on compute nodes
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import LinearSegmentedColormap, Normalize  # noqa: E402

H_OVER_DX = 1.5  # smoothing length over particle spacing (resolution.h_over_dx)
REACH = 1.0  # a pixel is blank beyond this many particle spacings from every particle
MAX_PIXELS = 1200  # raster size along the longer side of the view
DPI = 150

# field -> (colour-bar label, dataset, column of an n x 3 dataset or None)
FIELDS = {
    "pressure": ("pressure (GPa)", "pressure", None),
    "burn_fraction": ("burn fraction", "burn_fraction", None),
    "density": ("density (g/cm³)", "density", None),
    "velocity_x": ("x velocity (km/s)", "velocity", 0),
    "smoothing_length": ("smoothing length (mm)", "smoothing_length", None),
}


@dataclass
class Plane:
    """Particles of one snapshot projected on the x-y plane."""
    x: np.ndarray
    y: np.ndarray
    value: np.ndarray
    spacing: np.ndarray  # per-particle spacing, smoothing_length / 1.5 (mm)
    time: float
    note: str = ""  # e.g. the slab of a 3D run


@dataclass
class Panel:
    """One rasterised map: image[row, column] with rows along y, NaN where blank."""
    image: np.ndarray
    extent: tuple  # (x0, x1, y0, y1) in mm
    title: str


# --- snapshots ------------------------------------------------------------------------------

def snapshot_files(run_dir, series="snapshots"):
    """A run's snapshots, or (series "grid") its adaptive forest's, in order."""
    files = sorted(glob.glob(os.path.join(run_dir, series, "[0-9]*.h5")))
    if not files:
        sys.exit(f"no snapshots in {os.path.join(run_dir, series)}" +
                 (" (resolution.mode zoned, grid and ahead write them)" if series == "grid" else ""))
    return files


def snapshot_time(path):
    with h5py.File(path, "r") as h:
        return float(np.ravel(h.attrs["time"])[0])


def nearest_snapshot(run_dir, wanted, series="snapshots"):
    """(path, time) of the snapshot whose time is nearest `wanted` (us)."""
    files = snapshot_files(run_dir, series)
    times = np.array([snapshot_time(f) for f in files])
    i = int(np.argmin(np.abs(times - wanted)))
    return files[i], float(times[i])


def read_snapshot(path, field):
    """Positions (n x 3), field values (n) and smoothing lengths (n) of one snapshot."""
    _, name, column = FIELDS[field]
    with h5py.File(path, "r") as h:
        if name not in h:
            sys.exit(f"{path}: no dataset '{name}'" +
                     (" (not a reactive run?)" if field == "burn_fraction" else ""))
        value = h[name][...]
        pos = h["position"][...]
        hsml = h["smoothing_length"][...]
    if column is not None:
        value = value[:, column]
    return pos, value.astype(float), hsml


# --- the plotting plane ---------------------------------------------------------------------

def to_plane(pos, value, hsml, t, slice_z=None, slab=None):
    """The x-y plane of a 2D snapshot, or the slab |z - Z| < W/2 of a 3D one."""
    if not np.any(pos[:, 1]) and not np.any(pos[:, 2]):
        sys.exit("a 1D run (y = z = 0 everywhere): use plot_profiles.py")
    spacing = hsml / H_OVER_DX
    if not np.any(pos[:, 2]) and slice_z is None:
        return Plane(pos[:, 0], pos[:, 1], value, spacing, t)
    z = pos[:, 2]
    Z = z[np.argmin(np.abs(z))] if slice_z is None else slice_z  # default: the first layer
    W = float(np.median(spacing)) if slab is None else slab
    keep = np.abs(z - Z) < 0.5 * W
    if not np.any(keep):
        sys.exit(f"no particles in the slab |z - {Z:g}| < {0.5 * W:g} mm")
    return Plane(pos[keep, 0], pos[keep, 1], value[keep], spacing[keep], t,
                 note=f"slab z = {Z:.4g} ± {0.5 * W:.3g} mm")


def subset(p, keep):
    return Plane(p.x[keep], p.y[keep], p.value[keep], p.spacing[keep], p.time, p.note)


def mirrored(p, lower_only=False):
    """Reflect y -> -y.  Whole width: the half domain plus its image; lower_only: the image."""
    if lower_only:
        q = subset(p, p.y >= 0)
        q.y = -q.y
        return q
    if np.any(p.y < 0):
        print("  the run already holds y < 0: not mirrored")
        return p
    return Plane(np.concatenate([p.x, p.x]), np.concatenate([p.y, -p.y]),
                 np.concatenate([p.value, p.value]), np.concatenate([p.spacing, p.spacing]),
                 p.time, p.note)


def merged(a, b):
    """Particles of two planes together (the split comparison: a above, b below y = 0)."""
    return Plane(np.concatenate([a.x, b.x]), np.concatenate([a.y, b.y]),
                 np.concatenate([a.value, b.value]), np.concatenate([a.spacing, b.spacing]),
                 a.time)


def view_extent(planes, xlim=None, ylim=None):
    """(x0, x1, y0, y1): the limits asked for, else all particles and one spacing around."""
    pad = max(float(np.median(p.spacing)) for p in planes)
    x0 = min(p.x.min() for p in planes) - pad
    x1 = max(p.x.max() for p in planes) + pad
    y0 = min(p.y.min() for p in planes) - pad
    y1 = max(p.y.max() for p in planes) + pad
    if xlim:
        x0, x1 = xlim
    if ylim:
        y0, y1 = ylim
    return (x0, x1, y0, y1)


# --- rasterising ----------------------------------------------------------------------------

class CellIndex:
    """Particles binned in square cells of side `cell`: table[c] lists those of cell c."""

    def __init__(self, x, y, cell):
        self.x0, self.y0, self.cell = x.min(), y.min(), cell
        ix = ((x - self.x0) / cell).astype(np.int64)
        iy = ((y - self.y0) / cell).astype(np.int64)
        self.nx, self.ny = int(ix.max()) + 1, int(iy.max()) + 1
        key = iy * self.nx + ix
        counts = np.bincount(key, minlength=self.nx * self.ny)
        order = np.argsort(key, kind="stable")
        first = np.cumsum(counts) - counts
        rank = np.arange(len(x)) - first[key[order]]
        # Row nx*ny is the empty cell; index n is a particle at infinity.
        self.table = np.full((self.nx * self.ny + 1, counts.max()), len(x), dtype=np.int64)
        self.table[key[order], rank] = order
        self.occupied = (counts > 0).reshape(self.ny, self.nx)
        self.px = np.append(x, np.inf)
        self.py = np.append(y, np.inf)

    def cells_of(self, qx, qy):
        return (np.floor((qx - self.x0) / self.cell).astype(np.int64),
                np.floor((qy - self.y0) / self.cell).astype(np.int64))

    def near_occupied(self, cx, cy):
        """Whether any of the 3 x 3 cells around (cx, cy) holds a particle."""
        occupied = np.pad(self.occupied, 2)
        grown = np.zeros((self.ny + 2, self.nx + 2), dtype=bool)  # cells -1 .. n
        for dy in (-1, 0, 1):
            for dx in (-1, 0, 1):
                grown |= occupied[1 + dy:self.ny + 3 + dy, 1 + dx:self.nx + 3 + dx]
        inside = (cx >= -1) & (cx <= self.nx) & (cy >= -1) & (cy <= self.ny)
        out = np.zeros(cx.shape, dtype=bool)
        out[inside] = grown[cy[inside] + 1, cx[inside] + 1]
        return out

    def nearest(self, qx, qy):
        """Nearest particle to each query point within one cell (index, squared distance)."""
        cx, cy = self.cells_of(qx, qy)
        best = np.full(len(qx), np.inf)
        index = np.full(len(qx), len(self.px) - 1)
        rows = np.arange(len(qx))
        for dy in (-1, 0, 1):
            for dx in (-1, 0, 1):
                nx, ny = cx + dx, cy + dy
                valid = (nx >= 0) & (nx < self.nx) & (ny >= 0) & (ny < self.ny)
                cand = self.table[np.where(valid, ny * self.nx + nx, self.nx * self.ny)]
                d2 = (self.px[cand] - qx[:, None]) ** 2 + (self.py[cand] - qy[:, None]) ** 2
                j = np.argmin(d2, axis=1)
                d2j = d2[rows, j]
                better = d2j < best
                best[better] = d2j[better]
                index[better] = cand[rows, j][better]
        return index, best


def raster_shape(extent, spacing):
    """(ny, nx): MAX_PIXELS along the longer side, but pixels no finer than spacing / 4."""
    x0, x1, y0, y1 = extent
    pixel = max(max(x1 - x0, y1 - y0) / MAX_PIXELS, 0.25 * spacing)
    return max(1, int(round((y1 - y0) / pixel))), max(1, int(round((x1 - x0) / pixel)))


def rasterise(p, extent, chunk=1 << 19, spread=2.0):
    """Image of the nearest particle's value at each pixel centre, NaN where none is near.
    `spread`: the largest particle spacing over the median one that is taken as it is (2; an
    adaptive run's coarse particles are 2^levels apart: its run directory has grid/)."""
    x0, x1, y0, y1 = extent
    # No specks where h is below the local spacing; a stray huge h must not blow up the cells.
    typical = float(np.median(p.spacing))
    reach = REACH * np.clip(p.spacing, typical, spread * typical)
    ny, nx = raster_shape(extent, typical)
    image = np.full(ny * nx, np.nan)
    cell = reach.max()
    near = (p.x > x0 - cell) & (p.x < x1 + cell) & (p.y > y0 - cell) & (p.y < y1 + cell)
    if not np.any(near):
        return image.reshape(ny, nx)
    x, y, value, reach = p.x[near], p.y[near], p.value[near], reach[near]
    index = CellIndex(x, y, cell)
    qx = np.tile(x0 + (np.arange(nx) + 0.5) * (x1 - x0) / nx, ny)
    qy = np.repeat(y0 + (np.arange(ny) + 0.5) * (y1 - y0) / ny, nx)
    todo = np.flatnonzero(index.near_occupied(*index.cells_of(qx, qy)))
    for start in range(0, len(todo), chunk):
        pix = todo[start:start + chunk]
        j, d2 = index.nearest(qx[pix], qy[pix])
        hit = j < len(x)
        hit[hit] = d2[hit] <= reach[j[hit]] ** 2
        image[pix[hit]] = value[j[hit]]
    return image.reshape(ny, nx)


def sample(panel, x, y):
    """The image value at the pixel holding the point (x, y)."""
    x0, x1, y0, y1 = panel.extent
    ny, nx = panel.image.shape
    i = min(int((y - y0) / (y1 - y0) * ny), ny - 1)
    j = min(int((x - x0) / (x1 - x0) * nx), nx - 1)
    return panel.image[i, j]


# --- drawing --------------------------------------------------------------------------------

def colour_scale(field, panels, vmin=None, vmax=None):
    """(colour map, norm, colour-bar extension) shared by all panels."""
    shown = np.concatenate([q.image[np.isfinite(q.image)] for q in panels])
    if shown.size == 0:  # nothing in view
        shown = np.zeros(1)
    if field == "pressure":
        cmap, lo, hi = plt.get_cmap("inferno"), 0.0, 10.0
    elif field == "burn_fraction":
        cmap, lo, hi = LinearSegmentedColormap.from_list("burn", ["black", "red"]), 0.0, 1.0
    else:
        cmap, lo, hi = plt.get_cmap("viridis"), float(shown.min()), float(shown.max())
    lo = lo if vmin is None else vmin
    hi = hi if vmax is None else vmax
    if hi <= lo:
        hi = lo + (abs(lo) if lo else 1.0) * 1e-6
    below, above = shown.min() < lo, shown.max() > hi
    extend = {(False, False): "neither", (True, False): "min",
              (False, True): "max", (True, True): "both"}[(bool(below), bool(above))]
    cmap = cmap.copy()
    cmap.set_bad(alpha=0.0)  # blank pixels show the white axes
    return cmap, Normalize(lo, hi), extend


def figure_for(extent, n_panels):
    """Figure and axes; a wide view stacks the panels, a tall one puts them side by side."""
    x0, x1, y0, y1 = extent
    scale = min(6.6 / (x1 - x0), 7.0 / (y1 - y0))  # inches per mm of one panel
    w, h = scale * (x1 - x0), scale * (y1 - y0)
    rows = n_panels if (x1 - x0) >= (y1 - y0) else 1
    cols = n_panels // rows
    fig, axes = plt.subplots(rows, cols, squeeze=False, constrained_layout=True,
                             figsize=(cols * w + 1.8, rows * (h + 0.8) + 0.4))
    return fig, list(axes.ravel())


def draw(panels, field, vmin=None, vmax=None, labels=None):
    """Figure of the panels on one colour scale; labels annotate the split layout."""
    cmap, norm, extend = colour_scale(field, panels, vmin, vmax)
    fig, axes = figure_for(panels[0].extent, len(panels))
    for ax, q in zip(axes, panels):
        im = ax.imshow(q.image, origin="lower", extent=q.extent, cmap=cmap, norm=norm,
                       interpolation="nearest", aspect="equal")
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("y (mm)")
        ax.set_title(q.title, fontsize="medium")
    if labels:  # split layout: one run above y = 0, the other below
        ax = axes[0]
        style = dict(transform=ax.transAxes, color="grey", fontsize="medium", ha="left")
        ax.text(0.01, 0.97, labels[0], va="top", **style)
        ax.text(0.01, 0.03, labels[1], va="bottom", **style)
        ax.axhline(0.0, color="grey", lw=0.5)
    fig.colorbar(im, ax=axes, extend=extend, label=FIELDS[field][0],
                 shrink=1.0 if len(axes) > 1 else 0.9)
    return fig


def draw_leaves(ax, run, t, mirror):
    """The 2D forest's leaves of RUN_DIR/grid nearest t as outlines (band white, others grey)."""
    path, _ = nearest_snapshot(run, t, "grid")
    with h5py.File(path, "r") as h:
        xyz, cells, band = h["position"][...], h["connectivity"][...], h["band"][...]
    from matplotlib.collections import PolyCollection
    for flip in ([1, -1] if mirror else [1]):
        quads = xyz[cells][:, :, :2] * np.array([1, flip])
        for selected, colour, width in ((band == 0, "0.55", 0.3), (band != 0, "white", 0.3)):
            ax.add_collection(PolyCollection(quads[selected], facecolors="none", edgecolors=colour,
                                             linewidths=width))


# --- the command ----------------------------------------------------------------------------

def parse_args(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run", metavar="RUN_DIR", nargs="?")
    ap.add_argument("--field", choices=list(FIELDS), default="pressure")
    ap.add_argument("--time", type=float, metavar="T", help="time (us); the nearest snapshot")
    ap.add_argument("--out", metavar="PNG",
                    help="output (default RUN_DIR/<field>_<time>us.png, "
                         "RUN_DIR/<field>_<time>us_compare.png with --compare)")
    ap.add_argument("--vmin", type=float, metavar="A")
    ap.add_argument("--vmax", type=float, metavar="B")
    ap.add_argument("--mirror", action="store_true", help="reflect y -> -y: the full width")
    ap.add_argument("--xlim", type=float, nargs=2, metavar=("a", "b"))
    ap.add_argument("--ylim", type=float, nargs=2, metavar=("a", "b"))
    ap.add_argument("--slice-z", type=float, metavar="Z",
                    help="3D: centre of the slab (mm; default the first particle layer)")
    ap.add_argument("--slab", type=float, metavar="W",
                    help="3D: slab width (mm; default one particle spacing)")
    ap.add_argument("--compare", metavar="RUN_DIR2", help="a second run on the same scale")
    ap.add_argument("--label", action="append", help="run label (once per run)")
    ap.add_argument("--layout", choices=["side", "split"], default="side",
                    help="--compare: two panels, or split: RUN_DIR above y = 0 and "
                         "RUN_DIR2 mirrored below (the report's 3D figures)")
    ap.add_argument("--grid", action="store_true",
                    help="outline the adaptive forest's leaves (RUN_DIR/grid, the snapshot nearest "
                         "--time): band leaves white, the others grey")
    ap.add_argument("--self-test", action="store_true", help="check on synthetic snapshots")
    args = ap.parse_args(argv)
    if not args.self_test and (args.run is None or args.time is None):
        ap.error("RUN_DIR and --time are required (or --self-test)")
    if args.label and len(args.label) != (2 if args.compare else 1):
        ap.error("give --label once per run")
    return args


def load_plane(run_dir, label, args):
    path, t = nearest_snapshot(run_dir, args.time)
    print(f"{label}: {os.path.relpath(path, run_dir)} at t = {t:.6g} us "
          f"(nearest to {args.time:g} us)")
    plane = to_plane(*read_snapshot(path, args.field), t, args.slice_z, args.slab)
    if plane.note:
        print(f"  {plane.note}")
    return plane


def title_of(label, field, plane):
    extra = f", {plane.note}" if plane.note else ""
    return f"{label}: {field.replace('_', ' ')} at t = {plane.time:.4g} µs{extra}"


def build_panels(args):
    """The rasterised panels and, for the split layout, the labels of its halves."""
    runs = [args.run] + ([args.compare] if args.compare else [])
    spread = 16.0 if any(os.path.isdir(os.path.join(r, "grid")) for r in runs) else 2.0
    labels = args.label or [os.path.basename(os.path.normpath(r)) for r in runs]
    planes = [load_plane(r, lab, args) for r, lab in zip(runs, labels)]
    if args.compare and args.layout == "split":
        upper = subset(planes[0], planes[0].y >= 0)
        both = merged(upper, mirrored(planes[1], lower_only=True))
        extent = view_extent([both], args.xlim, args.ylim)
        title = " | ".join(f"{lab} t = {p.time:.4g} µs" for lab, p in zip(labels, planes))
        return [Panel(rasterise(both, extent, spread=spread), extent,
                      f"{args.field.replace('_', ' ')}: {title}")], [
            f"{labels[0]} (above)", f"{labels[1]} (below, mirrored)"]
    if args.mirror:
        planes = [mirrored(p) for p in planes]
    extent = view_extent(planes, args.xlim, args.ylim)
    return [Panel(rasterise(p, extent, spread=spread), extent, title_of(lab, args.field, p))
            for p, lab in zip(planes, labels)], None


def default_out(args):
    suffix = "_compare" if args.compare else ""
    return os.path.join(args.run, f"{args.field}_{args.time:g}us{suffix}.png")


def render(args):
    """Build, draw and write the figure; returns the panels (for the self-test)."""
    panels, split_labels = build_panels(args)
    fig = draw(panels, args.field, args.vmin, args.vmax, split_labels)
    if args.grid:
        draw_leaves(fig.axes[0], args.run, args.time, args.mirror)
    out = args.out or default_out(args)
    fig.savefig(out, dpi=DPI)
    plt.close(fig)
    print(f"wrote {out}")
    return panels


# --- self-test ------------------------------------------------------------------------------

def write_snapshot(path, t, pos, fields, material):
    """One snapshot in ignis's layout (root attribute time, datasets at the root)."""
    with h5py.File(path, "w") as h:
        h.attrs["time"] = np.array([t])
        h["position"] = pos
        h["velocity"] = np.zeros_like(pos)
        h["material"] = material.astype(np.int32)
        for name, v in fields.items():
            h[name] = np.asarray(v, dtype=float)


def write_run(run_dir, snapshots):
    """snapshots: list of (time, position, fields, material); also a minimal series.xmf."""
    os.makedirs(os.path.join(run_dir, "snapshots"))
    grids = []
    for k, (t, pos, fields, material) in enumerate(snapshots):
        write_snapshot(os.path.join(run_dir, "snapshots", f"{k:04d}.h5"), t, pos, fields,
                       material)
        grids.append(f'<Grid Name="{k:04d}.h5"><Time Value="{t:.9g}"/></Grid>')
    with open(os.path.join(run_dir, "snapshots", "series.xmf"), "w") as f:
        f.write('<?xml version="1.0" ?>\n<Xdmf Version="3.0"><Domain><Grid Name="particles" '
                'GridType="Collection" CollectionType="Temporal">\n' + "\n".join(grids) +
                "\n</Grid></Domain></Xdmf>\n")


def lattice(nx, ny, nz, d):
    """Half-domain lattice: flyer x < 0 and pellet x > 0, y > 0 (and z > 0 when nz > 1)."""
    i, j, k = np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz), indexing="ij")
    pos = np.stack([(i - nx / 2 + 0.5) * d, (j + 0.5) * d,
                    (k + 0.5) * d if nz > 1 else 0.0 * k], axis=-1).reshape(-1, 3)
    return pos, (pos[:, 0] > 0).astype(np.int32)


def gaussian(x, y, x0):
    return 10.0 * np.exp(-((x - x0) ** 2 + y ** 2) / 0.01)


def scalar_fields(pos, pressure, material, d):
    n = len(pos)
    return {"density": np.where(material == 1, 1.7, 1.42), "pressure": pressure,
            "energy": np.zeros(n), "sound_speed": np.full(n, 2.0), "alpha": np.ones(n),
            "lambda": np.ones(n), "smoothing_length": np.full(n, H_OVER_DX * d),
            "mass": np.full(n, 1e-6),
            "burn_fraction": np.clip(pos[:, 0] / 0.5, 0.0, 1.0)}


class Checks:
    def __init__(self):
        self.failures = 0

    def __call__(self, ok, what):
        print(f"  [{'ok' if ok else 'FAIL'}] {what}")
        self.failures += not ok

    def close(self, got, want, what, rel=0.05, floor=0.5):
        """Within rel of want, or of `floor` where the field is near zero."""
        self(np.isfinite(got) and abs(got - want) <= rel * max(abs(want), floor),
             f"{what}: {got:.4g} vs {want:.4g}")


def test_2d(tmp, check):
    """300,000-particle 2D lattice: nearest snapshot, mirror, field at pixels, blank outside."""
    d = 0.002
    pos, mat = lattice(600, 500, 1, d)  # x in (-0.6, 0.6), y in (0, 1) mm
    x, y = pos[:, 0], pos[:, 1]
    run = os.path.join(tmp, "run2d")
    write_run(run, [(t, pos, scalar_fields(pos, gaussian(x, y, x0), mat, d), mat)
                    for t, x0 in ((0.1, 0.05), (0.3, 0.4))])
    out = os.path.join(tmp, "p.png")
    start = clock.perf_counter()
    (panel,) = render(parse_args([run, "--time", "0.18", "--mirror", "--out", out,
                                  "--xlim", "-0.7", "0.7", "--ylim", "-1", "1"]))
    seconds = clock.perf_counter() - start
    print(f"  read, rasterise ({panel.image.shape[1]} x {panel.image.shape[0]} px) and write "
          f"the PNG of {len(pos)} particles (mirrored: {2 * len(pos)}): {seconds:.2f} s")
    check("t = 0.1" in panel.title, f"nearest snapshot to 0.18 us is t = 0.1: '{panel.title}'")
    for px, py in [(0.05, 0.0), (0.05, 0.03), (0.1, -0.05), (0.0, 0.08), (-0.03, -0.06),
                   (0.12, 0.02), (0.4, 0.0), (-0.5, 0.9)]:
        check.close(sample(panel, px, py), gaussian(px, py, 0.05), f"pressure at ({px}, {py})")
    check(np.isnan(sample(panel, 0.65, 0.5)), "blank beyond the particles (x = 0.65)")
    check(os.path.getsize(out) > 0, "PNG written")
    args = parse_args([run, "--time", "0.25", "--field", "burn_fraction", "--out", out])
    (panel,) = render(args)
    check("t = 0.3" in panel.title, "nearest snapshot to 0.25 us is t = 0.3")
    check.close(sample(panel, 0.25, 0.5), 0.5, "burn fraction at x = 0.25", floor=1.0)
    return seconds


def test_3d(tmp, check):
    """Small 3D quarter domain: the default slab is the first layer, the slab option, compare."""
    d = 0.01
    pos, mat = lattice(80, 40, 4, d)
    x, y, z = pos.T
    pressure = gaussian(x, y, 0.0) + 200.0 * (z - 0.5 * d)  # other layers are off by >= 2 GPa
    run = os.path.join(tmp, "run3d")
    write_run(run, [(0.1, pos, scalar_fields(pos, pressure, mat, d), mat)])
    out = os.path.join(tmp, "c.png")
    panels = render(parse_args([run, "--time", "0.1", "--compare", run, "--layout", "split",
                                "--label", "A", "--label", "B", "--out", out]))
    check(len(panels) == 1, "split compare draws one panel")
    for py in (0.045, -0.045):  # lattice sites, the lower one mirrored
        check.close(sample(panels[0], 0.015, py), gaussian(0.015, py, 0.0),
                    f"first-layer pressure at (0.015, {py})")
    check(all(np.isfinite(sample(panels[0], px, py)) for px, py in
              [(-0.398, 0.1), (0.398, 0.1), (0.1, -0.398), (0.1, 0.398)]),
          "edges covered on all four sides (0.3 spacing beyond the last particles)")
    panels = render(parse_args([run, "--time", "0.1", "--compare", run, "--out", out]))
    check(len(panels) == 2 and panels[0].extent == panels[1].extent,
          "side-by-side compare draws two panels over the same view")
    panels = render(parse_args([run, "--time", "0.1", "--slice-z", str(2.5 * d), "--out", out]))
    check.close(sample(panels[0], 0.015, 0.045), gaussian(0.015, 0.045, 0.0) + 400 * d,
                "pressure in the slab z = 0.025")


def self_test():
    failures = 0
    with tempfile.TemporaryDirectory() as tmp:
        for test in (test_2d, test_3d):
            print(f"{test.__name__}: {test.__doc__}")
            check = Checks()
            test(tmp, check)
            failures += check.failures
    print("self-test " + ("passed" if failures == 0 else f"FAILED ({failures} checks)"))
    return 1 if failures else 0


def main(argv=None):
    args = parse_args(argv)
    if args.self_test:
        return self_test()
    render(args)
    return 0


if __name__ == "__main__":
    sys.exit(main())
