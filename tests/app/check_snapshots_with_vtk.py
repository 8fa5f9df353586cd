#!/usr/bin/env python3
"""Opens a run's particle snapshots with VTK's own XML reader (the one ParaView uses) and checks them
against the run: every .pvd entry exists and reads, the first holds initial_particles.csv, times match.
Usage: check_snapshots_with_vtk.py COHESIM SCRATCH_DIR"""
import csv
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

import vtk
from vtk.util.numpy_support import vtk_to_numpy

cohesim, scratch = sys.argv[1], sys.argv[2]
os.makedirs(scratch, exist_ok=True)
case = os.path.join(scratch, "small.toml")
with open(case, "w") as f:
    f.write('gravity = [0.0, 0.0, -1.761]\n[fluid]\nenabled = false\n[particles]\ncount = 300\nblob_diameter = 0.004\nblob_height = 0.004\n'
            '[dem]\nlinear_drag = 6.04e-6\n[run]\nduration = 0.02\n[output]\nsnapshot_every = 0.004\n')
run = os.path.join(scratch, "run")
subprocess.run([cohesim, "run", case, "--out", run, "--force", "--quiet"], check=True, stdout=subprocess.DEVNULL)

entries = ET.parse(os.path.join(run, "particles.pvd")).getroot().find("Collection").findall("DataSet")
assert len(entries) == 6, f"expected 6 snapshots (t = 0 ... 0.02 s every 0.004 s), found {len(entries)}"
with open(os.path.join(run, "initial_particles.csv")) as f:
    initial = [row for row in csv.DictReader(line for line in f if not line.startswith("#"))]
for k, entry in enumerate(entries):
    assert abs(float(entry.get("timestep")) - 0.004 * k) < 1e-12, entry.get("timestep")
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(os.path.join(run, entry.get("file")))
    reader.Update()
    grid = reader.GetOutput()
    assert grid.GetNumberOfPoints() == 300, grid.GetNumberOfPoints()
    assert grid.GetNumberOfCells() == 300, grid.GetNumberOfCells()
    data = grid.GetPointData()
    for name, comps in [("id", 1), ("radius", 1), ("velocity", 3), ("angular_velocity", 3), ("force", 3), ("contacts", 1)]:
        array = data.GetArray(name)
        assert array is not None, f"no point array {name}"
        assert array.GetNumberOfComponents() == comps, name
    if k == 0:
        points = vtk_to_numpy(grid.GetPoints().GetData())
        radius = vtk_to_numpy(data.GetArray("radius"))
        for i, row in enumerate(initial):
            assert points[i][2] == float(row["z_m"]) and radius[i] == float(row["radius_m"]), i
print("VTK read", len(entries), "snapshots of 300 particles")
