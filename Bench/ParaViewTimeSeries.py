"""Seconds per time step in ParaView: ours against ParaView's own Volume representation.

    pvbatch Bench/ParaViewTimeSeries.py PLUGIN MESH.vtu WORKDIR [--steps 10] [--size 512]
                                        [--mappers ours,Projected tetra,Bunyk ray cast,Z sweep]

MESH.vtu is the first step (for example `sq-generate-mesh mesh.vtu --kind mixed --cells
1000000`); the script writes --steps files with the same points and cells and the array
"ShockJet" shifted by 0.05 of its range per step (a time series as simulations write them),
then, for each representation in turn and in the same pvbatch, shows the series, renders
every step once (azimuth 30, elevation 20, the array's first-step range) and times each step
from setting the animation time to the end of Render(): reading the file, the
representation's data stage (ParaView's Volume representation tetrahedralizes, ours merges
blocks and keeps the cells), delivery and the frame. Prints a markdown table (seconds per
step: the first, the mean of the others, and the ratio of each mapper to ours) and the
statistics of our last frame. Figures in Bench/RESULTS.md.
"""
import json
import os
import sys
import time

from paraview.simple import (ColorBy, Delete, GetActiveViewOrCreate, GetAnimationScene, Hide,
                             LoadPlugin, Render, Show, XMLUnstructuredGridReader)


def write_series(mesh, directory, steps):
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader, vtkXMLUnstructuredGridWriter
    from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(mesh)
    reader.Update()
    grid = reader.GetOutput()
    base = vtk_to_numpy(grid.GetPointData().GetArray("ShockJet")).copy()
    span = float(base.max() - base.min())
    files = []
    for step in range(steps):
        array = numpy_to_vtk(base + 0.05 * span * step, deep=1)
        array.SetName("ShockJet")
        grid.GetPointData().RemoveArray("ShockJet")
        grid.GetPointData().AddArray(array)
        path = os.path.join(directory, "series_%02d.vtu" % step)
        writer = vtkXMLUnstructuredGridWriter()
        writer.SetFileName(path)
        writer.SetInputData(grid)
        writer.SetDataModeToAppended()
        writer.EncodeAppendedDataOff()
        writer.Write()
        files.append(path)
    return files, grid.GetNumberOfCells(), (float(base.min()), float(base.max()))


def time_series(files, view, mapper, limits):
    reader = XMLUnstructuredGridReader(FileName=files)
    display = Show(reader, view)
    if mapper == "ours":
        display.SetRepresentationType("Segment Query Volume")
    else:
        display.SetRepresentationType("Volume")
        display.SelectMapper = mapper
    ColorBy(display, ("POINTS", "ShockJet"))
    display.LookupTable.AutomaticRescaleRangeMode = "Never"
    display.LookupTable.RescaleTransferFunction(*limits)
    display.ScalarOpacityFunction.RescaleTransferFunction(*limits)
    view.ResetCamera()
    view.GetActiveCamera().Azimuth(30)
    view.GetActiveCamera().Elevation(20)
    scene = GetAnimationScene()
    scene.UpdateAnimationUsingDataTimeSteps()
    seconds = []
    for t in reader.TimestepValues:
        start = time.perf_counter()
        scene.AnimationTime = t
        Render(view)
        seconds.append(time.perf_counter() - start)
        print("  %s step %g: %.2f s" % (mapper, t, seconds[-1]), flush=True)
    stats = None
    if mapper == "ours":
        display.UpdatePropertyInformation()
        stats = json.loads(display.GetProperty("SegmentQueryStatistics").GetData())
    Hide(reader, view)
    Delete(display)
    Delete(reader)
    return seconds, stats


def main(argv):
    plugin, mesh, workdir = argv[1:4]
    options = dict(zip(argv[4::2], argv[5::2]))
    steps = int(options.get("--steps", "10"))
    size = int(options.get("--size", "512"))
    mappers = options.get("--mappers", "ours,Projected tetra,Bunyk ray cast,Z sweep").split(",")
    LoadPlugin(plugin, ns=globals())
    os.makedirs(workdir, exist_ok=True)
    files, cells, limits = write_series(mesh, workdir, steps)
    view = GetActiveViewOrCreate("RenderView")
    view.ViewSize = [size, size]
    view.OrientationAxesVisibility = 0
    results = {}
    for mapper in mappers:
        results[mapper] = time_series(files, view, mapper, limits)
    ours = results.get("ours")
    ours_mean = sum(ours[0][1:]) / (len(ours[0]) - 1) if ours and len(ours[0]) > 1 else None
    print("\n%d cells, %d steps, %dx%d\n" % (cells, steps, size, size))
    print("| representation | first step s | later steps, mean s | later steps vs ours |")
    print("|---|---|---|---|")
    for mapper, (seconds, _) in results.items():
        later = sum(seconds[1:]) / max(1, len(seconds) - 1)
        ratio = "%.2f" % (later / ours_mean) if ours_mean else ""
        name = "Segment Query Volume (ours)" if mapper == "ours" else "Volume, " + mapper
        print("| %s | %.2f | %.2f | %s |" % (name, seconds[0], later, ratio))
    if ours and ours[1]:
        keys = ("input_cells", "geometry_builds", "build_seconds", "render_seconds", "queries_per_ray_mean")
        print("\nours, last frame: " + ", ".join("%s %s" % (k, ours[1].get(k)) for k in keys))


if __name__ == "__main__":
    main(sys.argv)
