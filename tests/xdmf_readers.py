"""series.xmf is read as XDMF: parsed as XML (every DataItem names an existing dataset of
the right shape), by meshio's XDMF time-series reader, and every snapshot carries the
particle ids, unique, the same set in each (a particle can be followed) in standard SPH.
An adaptive run (resolution.mode = ahead) changes its particles: each snapshot's ids are
unique and its arrays as long as its own point count, and grid/series.xmf (the forest's
leaves as quadrilaterals, level and band per cell) reads as XML and with meshio.
Usage: xdmf_readers.py IGNIS_BINARY SOURCE_DIR"""
import os
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

import h5py
import meshio
import numpy as np

ignis, src = sys.argv[1], sys.argv[2]


def run_width_deck(run, d_over_dx, mode):
    """examples/2d/flyer_width.toml to 0.02 us, a snapshot every 0.01 us, into `run`."""
    subprocess.run([ignis, "run", os.path.join(src, "examples/2d/flyer_width.toml"), "--out", run,
                    "--set", f"resolution.d_over_dx={d_over_dx}", "--set", "time.end_us=0.02",
                    "--set", "output.snapshot_interval_us=0.01", "--set", f"resolution.mode={mode}"],
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


with tempfile.TemporaryDirectory() as work:
    run = os.path.join(work, "run")
    run_width_deck(run, 4, "standard")
    snap_dir = os.path.join(run, "snapshots")
    root = ET.parse(os.path.join(snap_dir, "series.xmf")).getroot()
    grids = [g for g in root.iter("Grid") if g.get("GridType") == "Uniform"]
    assert len(grids) >= 3, f"{len(grids)} snapshots"
    for g in grids:
        topo = g.find("Topology")
        n = int(topo.get("NumberOfElements"))
        assert topo.find("DataItem") is not None, "the topology has no connectivity"
        for item in g.iter("DataItem"):
            file, name = item.text.strip().split(":/")
            dims = tuple(int(d) for d in item.get("Dimensions").split())
            with h5py.File(os.path.join(snap_dir, file), "r") as h:
                shape = h[name].shape
            rows = n * int(topo.get("NodesPerElement", "1")) if name == "position" else n
            assert shape[0] == rows and int(np.prod(shape)) == int(np.prod(dims)), (file, name, shape, dims)

    ids = None
    with meshio.xdmf.TimeSeriesReader(os.path.join(snap_dir, "series.xmf")) as r:
        points, cells = r.read_points_cells()
        assert cells[0].type == "vertex" and len(cells[0].data) == len(points)
        for k in range(r.num_steps):
            t, point_data, _ = r.read_data(k)
            step_ids = np.sort(np.asarray(point_data["id"]).ravel())
            assert len(np.unique(step_ids)) == len(step_ids), f"ids repeat at t = {t}"
            if ids is None:
                ids = step_ids
            assert np.array_equal(ids, step_ids), f"the ids change at t = {t}"
        print(f"xdmf: {len(grids)} snapshots of {len(points)} particles read by meshio {meshio.__version__}")

    # ParaView's Xdmf3 reader, where ParaView is installed (python3-paraview gives pvpython).
    if os.path.exists("/usr/bin/pvpython"):
        script = (
            "import sys\nfrom paraview.simple import Xdmf3ReaderS\n"
            "r = Xdmf3ReaderS(FileName=[sys.argv[1]])\n"
            "r.UpdatePipeline(r.TimestepValues[-1])\n"
            "print(r.GetDataInformation().GetNumberOfPoints(), len(r.TimestepValues), "
            "'pressure' in r.PointData.keys())\n")
        out = subprocess.run(["/usr/bin/pvpython", "-c", script, os.path.join(snap_dir, "series.xmf")],
                             capture_output=True, text=True, timeout=300).stdout.split()
        assert out[-3:] == [str(len(points)), str(len(grids)), "True"], out
        print(f"xdmf: ParaView's Xdmf3 reader: {out[-3]} points, {out[-2]} times")
    else:
        print("xdmf: ParaView not installed here: its reader not checked")

# An adaptive run: particles created and removed, the forest beside them.
with tempfile.TemporaryDirectory() as work:
    run = os.path.join(work, "run")
    run_width_deck(run, 8, "ahead")
    for series, centre in (("snapshots", "Node"), ("grid", "Cell")):
        d = os.path.join(run, series)
        grids = [g for g in ET.parse(os.path.join(d, "series.xmf")).getroot().iter("Grid")
                 if g.get("GridType") == "Uniform"]
        assert len(grids) >= 3, f"{series}: {len(grids)} snapshots"
        counts = []
        for g in grids:
            topo = g.find("Topology")
            cells, per = int(topo.get("NumberOfElements")), int(topo.get("NodesPerElement"))
            counts.append(cells)
            with h5py.File(os.path.join(d, g.find("Topology/DataItem").text.strip().split(":/")[0]), "r") as h:
                assert h["connectivity"].shape[0] == cells
                nodes = h["position"].shape[0]
                for a in g.iter("Attribute"):
                    name = a.get("Name")
                    rows = nodes if a.get("Center") == "Node" else cells
                    assert h[name].shape[0] == rows, (series, name, h[name].shape, rows)
                    assert a.get("Center") in ("Node", centre), (series, name)
                if series == "snapshots":
                    ids = h["id"][...]
                    assert len(np.unique(ids)) == len(ids), "ids repeat"
                else:
                    assert h["connectivity"][...].max() < nodes and per == 4
                    assert set(np.unique(h["band"][...])) <= {0, 1}
        if series == "snapshots":
            assert len(set(counts)) > 1, f"the adaptive run kept its particle count {counts}"
        with meshio.xdmf.TimeSeriesReader(os.path.join(d, "series.xmf")) as r:
            points, cells = r.read_points_cells()
            if series == "grid":
                assert cells[0].type == "quad" and len(cells[0].data) == counts[0], (cells[0].type, counts[0])
                _, _, cell_data = r.read_data(0)
                assert len(np.asarray(cell_data["level"][0]).ravel()) == counts[0]
        print(f"xdmf: adaptive run, {series}: {len(grids)} snapshots of {counts[0]}..{counts[-1]} {'particles' if series == 'snapshots' else 'leaves'}")
        if os.path.exists("/usr/bin/pvpython"):
            script = (
                "import sys\nfrom paraview.simple import Xdmf3ReaderS\n"
                "r = Xdmf3ReaderS(FileName=[sys.argv[1]])\n"
                "r.UpdatePipeline(r.TimestepValues[-1])\n"
                "i = r.GetDataInformation()\n"
                "print(i.GetNumberOfCells() if sys.argv[2] == 'grid' else i.GetNumberOfPoints(), len(r.TimestepValues))\n")
            out = subprocess.run(["/usr/bin/pvpython", "-c", script, os.path.join(d, "series.xmf"), series],
                                 capture_output=True, text=True, timeout=300).stdout.split()
            assert out[-2:] == [str(counts[-1]), str(len(grids))], (series, out, counts[-1], len(grids))
            print(f"xdmf: ParaView reads the adaptive run's {series}: {out[-2]} at the end, {out[-1]} times")
