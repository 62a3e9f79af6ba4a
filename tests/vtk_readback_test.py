"""Reads back the VTK output of short runs as ParaView would: every dataset a
run.pvd lists exists and is well-formed PolyData whose cell-data arrays hold
one value per cell, with the documented names; the fragments in the VTK files
are those of the snapshot's fragments.csv.

Usage: /usr/bin/python3 tests/vtk_readback_test.py PATH_TO_ROCKCREEP
"""
import csv
import subprocess
import sys
import tempfile
import unittest
import xml.etree.ElementTree as ET
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
ROCKCREEP = None  # set from argv


def run(scenario, out, *sets):
    args = [ROCKCREEP, "run", str(ROOT / "scenarios" / scenario), "--out", str(out), "--quiet"]
    for s in sets:
        args += ["--set", s]
    subprocess.run(args, check=True)


def read_polydata(path):
    """(points, cells, arrays) of an ASCII .vtp; cells as lists of point ids."""
    piece = ET.parse(path).getroot().find("PolyData/Piece")
    n_points = int(piece.get("NumberOfPoints"))
    kind = "Polys" if piece.find("Polys") is not None else "Lines"
    n_cells = int(piece.get("NumberOf" + kind))
    coords = [float(v) for v in piece.find("Points/DataArray").text.split()]
    assert len(coords) == 3 * n_points, path
    topology = {a.get("Name"): [int(v) for v in (a.text or "").split()]
                for a in piece.find(kind)}
    offsets, connectivity = topology["offsets"], topology["connectivity"]
    assert len(offsets) == n_cells, path
    cells, start = [], 0
    for end in offsets:
        cells.append(connectivity[start:end])
        start = end
    assert start == len(connectivity) and all(0 <= p < n_points for p in connectivity), path
    arrays = {a.get("Name"): [float(v) for v in (a.text or "").split()]
              for a in piece.find("CellData")}
    for name, values in arrays.items():
        assert len(values) == n_cells, f"{path}: {name} has {len(values)} values, {n_cells} cells"
    return kind, cells, arrays


def pvd_datasets(path):
    root = ET.parse(path).getroot()
    return [(float(d.get("timestep")), int(d.get("part")), path.parent / d.get("file"))
            for d in root.iter("DataSet")]


class VtkReadBack(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = Path(self.tmp.name)

    def tearDown(self):
        self.tmp.cleanup()

    def test_oedometer_collection(self):
        out = self.dir / "creep"
        run("oedometer_small.toml", out, "sample.width_m=0.035", "sample.height_m=0.035",
            "test.max_events=6", "output.vtk_every_events=3")
        datasets = pvd_datasets(out / "vtk" / "run.pvd")
        steps = [step for step, _, _ in datasets]
        self.assertEqual(steps, sorted(steps))
        names = {f.stem for _, _, f in datasets}
        for expected in ("initial", "prepared", "loaded", "final", "loaded_bonds",
                         "final_contacts"):
            self.assertIn(expected, names)
        # Every 3 failures a snapshot (a cascade can pass several at once).
        self.assertTrue(any(n.startswith("event_") for n in names), names)
        for _, part, file in datasets:
            kind, cells, arrays = read_polydata(file)
            expected_arrays = {
                0: {"fragment_id", "particle_id", "cell_id", "fragment_cells"},
                1: {"Ke_over_Kc", "state", "sigma_n_Pa", "particle_id"},
                2: {"normal_force_N_per_m", "tangent_force_N_per_m"},
            }[part]
            self.assertEqual(set(arrays), expected_arrays, file)
            self.assertEqual(kind, "Polys" if part == 0 else "Lines", file)
            if part == 0:
                # The VTK fragments are those of the snapshot's table, cell for cell.
                with open(out / "snapshots" / file.stem / "fragments.csv") as f:
                    table = {int(r["fragment"]): int(r["cells"]) for r in csv.DictReader(f)}
                counted = {}
                for fragment in arrays["fragment_id"]:
                    counted[int(fragment)] = counted.get(int(fragment), 0) + 1
                self.assertEqual(counted, table, file)
                for fragment, cells_in in zip(arrays["fragment_id"], arrays["fragment_cells"]):
                    self.assertEqual(table[int(fragment)], int(cells_in))
            else:
                self.assertTrue(all(len(c) == 2 for c in cells), file)

    def test_crushing_collection(self):
        out = self.dir / "crush"
        run("single_particle_crush.toml", out, "test.particles=3")
        datasets = pvd_datasets(out / "vtk" / "run.pvd")
        self.assertEqual(len(datasets), 6)  # initial and final of each particle
        self.assertEqual({part for _, part, _ in datasets}, {0, 1, 2})
        for _, _, file in datasets:
            _, cells, arrays = read_polydata(file)
            self.assertEqual(len(cells), len(arrays["cell_id"]))


if __name__ == "__main__":
    ROCKCREEP = sys.argv.pop(1)
    unittest.main()
