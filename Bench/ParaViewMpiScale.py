"""One mesh in ParaView on one process and on several MPI ranks: what each rank builds and keeps.

    pvbatch Bench/ParaViewMpiScale.py PLUGIN MESH.vtu OUT.png [--size 512] [--baseline ONE.png]
    mpiexec -n 2 /usr/bin/time -f "rank peak resident %M kB" pvbatch Bench/ParaViewMpiScale.py ...

Shows MESH.vtu (its point array "ShockJet", as `sq-generate-mesh` writes it) with the "Segment
Query Volume" representation at SIZE x SIZE (azimuth 30, elevation 20), times the first Render
(ParaView's redistribution of the cells across the ranks, each rank's face set and BVH of its
piece, the frame and the ordered compositing) and a second one (the frame alone), and prints
rank 0's statistics: its share of the cells, its build seconds and bytes per cell. Under
/usr/bin/time each rank prints its own peak resident memory. With --baseline (the one-process
image) it prints the mean absolute difference over RGB in 8-bit units. Figures in
Bench/RESULTS.md, "Scale".
"""
import json
import sys
import time

from paraview import servermanager
from paraview.simple import (ColorBy, GetActiveViewOrCreate, LoadPlugin, Render, SaveScreenshot,
                             Show, XMLUnstructuredGridReader)


def mean_difference(image, baseline):
    from vtkmodules.vtkIOImage import vtkPNGReader
    from vtkmodules.util.numpy_support import vtk_to_numpy

    def pixels(path):
        reader = vtkPNGReader()
        reader.SetFileName(path)
        reader.Update()
        return vtk_to_numpy(reader.GetOutput().GetPointData().GetScalars()).astype(float)[:, :3]

    return float(abs(pixels(image) - pixels(baseline)).mean())


def main(argv):
    plugin, mesh, out = argv[1:4]
    options = dict(zip(argv[4::2], argv[5::2]))
    size = int(options.get("--size", "512"))
    LoadPlugin(plugin, ns=globals())
    ranks = servermanager.vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()
    start = time.perf_counter()
    reader = XMLUnstructuredGridReader(FileName=[mesh])
    reader.UpdatePipeline()
    read_seconds = time.perf_counter() - start
    view = GetActiveViewOrCreate("RenderView")
    view.ViewSize = [size, size]
    view.OrientationAxesVisibility = 0
    display = Show(reader, view)
    display.SetRepresentationType("Segment Query Volume")
    ColorBy(display, ("POINTS", "ShockJet"))
    display.RescaleTransferFunctionToDataRange(True)
    view.ResetCamera()
    view.GetActiveCamera().Azimuth(30)
    view.GetActiveCamera().Elevation(20)
    seconds = []
    for _ in range(2):
        start = time.perf_counter()
        Render(view)
        seconds.append(time.perf_counter() - start)
    SaveScreenshot(out, view, ImageResolution=[size, size])
    display.UpdatePropertyInformation()
    stats = json.loads(display.GetProperty("SegmentQueryStatistics").GetData())
    keys = ("input_cells", "build_seconds", "render_seconds", "bytes_per_cell",
            "acceleration_structure_bytes", "lost_rays", "nan_pixels")
    print("%d rank(s): read %.1f s, first render %.1f s, second render %.1f s" % (
        ranks, read_seconds, seconds[0], seconds[1]))
    print("rank 0: " + ", ".join("%s %s" % (k, stats.get(k)) for k in keys))
    if "--baseline" in options:
        print("mean difference to %s: %.3f (8-bit units)" % (
            options["--baseline"], mean_difference(out, options["--baseline"])))


if __name__ == "__main__":
    main(sys.argv)
