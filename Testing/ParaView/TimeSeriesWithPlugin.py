"""A time series of native (non-tetrahedral) cells through the "Segment Query Volume" representation.

    pvbatch TimeSeriesWithPlugin.py PLUGIN hex|mixed WORKDIR [--server HOST:PORT] [--expect-ranks N]

Writes a 3-step series with vtkXMLUnstructuredGridWriter (the same points and cells in every
step, two point arrays) into WORKDIR: hexahedra of a sheared 18 x 17 x 16 block, or ("mixed")
the same block with every other column of hexahedra split into two wedges. Reads it back with
ParaView's XML reader, shows it with the representation and checks, after every step, a ColorBy
change and a Segment Query property edit, the statistics property SegmentQueryStatistics
(and that jittering is on by default and off through SegmentQueryJittering):
  - input_cells is the series' cell count (the grid reached the mapper untetrahedralized; with
    MPI ranks, rank 0's share: more than none, fewer than all),
  - geometry_builds stays 1 (one face structure for the whole series),
  (in client-server as well: the property comes from the server, which renders),
and that each image equals the image of the same step tetrahedralized by ParaView's
Tetrahedralize filter and rendered by the same representation: both fields are linear in
space, which trilinear hexahedra, wedges and linear tetrahedra all interpolate exactly, and the
block's faces are planar, so both grids describe the same volume (tolerance: mean 1 8-bit unit,
1% of pixels beyond 4; measured below 0.1 here).
Exit 0 on success, 1 with a message on failure.
"""
import json
import os
import sys

from paraview.simple import (ColorBy, GetActiveViewOrCreate, GetAnimationScene, Hide, Render,
                             SaveScreenshot, Show, Tetrahedralize, XMLUnstructuredGridReader)
from paraview import servermanager

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from RenderWithPlugin import check_every_process_renders, compare, fail, load_plugin  # noqa: E402

STEPS = 3
DIMS = (19, 18, 17)  # points per axis: 18 x 17 x 16 = 4896 hexahedra


def block(kind):
    """The sheared block as a vtkUnstructuredGrid of hexahedra, or hexahedra and wedges."""
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import (VTK_HEXAHEDRON, VTK_WEDGE, vtkUnstructuredGrid)
    nx, ny, nz = DIMS
    points = vtkPoints()
    for k in range(nz):
        for j in range(ny):
            for i in range(nx):
                # An affine shear keeps every face planar and no face axis-aligned.
                x, y, z = i / (nx - 1.0), j / (ny - 1.0), k / (nz - 1.0)
                points.InsertNextPoint(x + 0.3 * y, y + 0.2 * z, z + 0.1 * x)
    grid = vtkUnstructuredGrid()
    grid.SetPoints(points)
    pid = lambda i, j, k: (k * ny + j) * nx + i  # noqa: E731
    for k in range(nz - 1):
        for j in range(ny - 1):
            for i in range(nx - 1):
                h = [pid(i, j, k), pid(i + 1, j, k), pid(i + 1, j + 1, k), pid(i, j + 1, k),
                     pid(i, j, k + 1), pid(i + 1, j, k + 1), pid(i + 1, j + 1, k + 1), pid(i, j + 1, k + 1)]
                if kind == "mixed" and (i + j) % 2 == 1:
                    # A column of wedges: the split plane through edges 0-4 and 2-6 runs through
                    # the whole column, so the mesh stays conforming.
                    grid.InsertNextCell(VTK_WEDGE, 6, [h[0], h[1], h[2], h[4], h[5], h[6]])
                    grid.InsertNextCell(VTK_WEDGE, 6, [h[0], h[2], h[3], h[4], h[6], h[7]])
                else:
                    grid.InsertNextCell(VTK_HEXAHEDRON, 8, h)
    return grid


def write_series(kind, directory):
    """Three files, the same grid with two linear point arrays that change with the step."""
    from vtkmodules.vtkCommonCore import vtkFloatArray
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridWriter
    grid = block(kind)
    names = []
    for step in range(STEPS):
        for name, f in (("rising", lambda x, y, z: x + 0.5 * y + 0.25 * z + 0.1 * step),
                        ("falling", lambda x, y, z: 2.0 - x - 0.2 * z - 0.05 * step)):
            array = vtkFloatArray()
            array.SetName(name)
            for p in range(grid.GetNumberOfPoints()):
                array.InsertNextValue(f(*grid.GetPoint(p)))
            grid.GetPointData().AddArray(array)
        path = os.path.join(directory, "%s_%d.vtu" % (kind, step))
        writer = vtkXMLUnstructuredGridWriter()
        writer.SetFileName(path)
        writer.SetInputData(grid)
        if not writer.Write():
            fail("cannot write " + path)
        names.append(path)
    return names, grid.GetNumberOfCells()


def statistics(display):
    display.UpdatePropertyInformation()
    text = display.GetProperty("SegmentQueryStatistics").GetData()
    try:
        return json.loads(text)
    except ValueError:
        fail("SegmentQueryStatistics is not JSON: %r" % text)


def check(display, cells, ranks, when):
    stats = statistics(display)
    if not stats.get("samples_total", 0) > 0:
        fail("%s: the frame took no samples (nothing of the volume rendered): %s" % (when, stats))
    if stats.get("geometry_builds") != 1:
        fail("%s: geometry_builds %s, expected 1 (the series has one geometry)"
             % (when, stats.get("geometry_builds")))
    inputs = stats.get("input_cells")
    if ranks == 1 and inputs != cells:
        fail("%s: input_cells %s, expected the series' %d cells" % (when, inputs, cells))
    if ranks > 1 and not 0 < inputs < cells:
        fail("%s: rank 0 has %s input cells of %d" % (when, inputs, cells))
    print("TimeSeriesWithPlugin: %s: input_cells %d, geometry_builds 1" % (when, inputs))


def show(source, view, array, limits, method="Segment Query"):
    display = Show(source, view)
    display.SetRepresentationType("Segment Query Volume")
    ColorBy(display, ("POINTS", array))
    # One color map for every image: fixed range, never rescaled by the time steps.
    display.LookupTable.AutomaticRescaleRangeMode = "Never"
    display.LookupTable.RescaleTransferFunction(*limits)
    display.ScalarOpacityFunction.RescaleTransferFunction(*limits)
    # The same step on both grids: the automatic one follows each grid's mean cell size, and
    # the tetrahedralized grid's cells are smaller.
    display.SegmentQuerySampleDistance = 0.01
    # ParaView derives the default unit distance from the cell count (smaller for the
    # tetrahedra, which would make them more opaque).
    display.ScalarOpacityUnitDistance = 0.1
    display.SegmentQueryMethod = method
    return display


def main(argv):
    if len(argv) < 4:
        fail(__doc__)
    plugin, kind, workdir = argv[1:4]
    options = dict(zip(argv[4::2], argv[5::2]))
    load_plugin(plugin, options.get("--server"))
    check_every_process_renders()
    # In client-server too: the property is fetched from the render server
    # (vtkSMSegmentQueryVolumeRepresentationProxy).
    with_statistics = True
    ranks = int(options.get("--expect-ranks", "1"))
    os.makedirs(workdir, exist_ok=True)
    files, cells = write_series(kind, workdir)

    reader = XMLUnstructuredGridReader(FileName=files)
    tetrahedra = Tetrahedralize(Input=reader)
    view = GetActiveViewOrCreate("RenderView")
    view.ViewSize = [240, 240]
    view.OrientationAxesVisibility = 0
    limits = (0.0, 2.0)  # both arrays lie in [0, 2] in every step: one color map for all images
    display = show(reader, view, "rising", limits)
    view.ResetCamera()
    view.GetActiveCamera().Azimuth(30)
    view.GetActiveCamera().Elevation(20)
    scene = GetAnimationScene()
    scene.UpdateAnimationUsingDataTimeSteps()

    def images(step, tag, method="Segment Query"):
        scene.AnimationTime = reader.TimestepValues[step]
        native = os.path.join(workdir, "%s_%s_%d.png" % (kind, tag, step))
        Render(view)
        SaveScreenshot(native, view, ImageResolution=[240, 240])
        if with_statistics:
            check(display, cells, ranks, "%s step %d (%s)" % (kind, step, tag))
        Hide(reader, view)
        reference = show(tetrahedra, view, display.ColorArrayName[1], limits, method)
        tetra = os.path.join(workdir, "%s_%s_%d_tetrahedra.png" % (kind, tag, step))
        Render(view)
        SaveScreenshot(tetra, view, ImageResolution=[240, 240])
        # The reference did go through ParaView's tetrahedralization: more cells than the series.
        reference_cells = statistics(reference).get("input_cells", 0) if with_statistics else 0
        if with_statistics and ranks == 1 and not reference_cells > cells:
            fail("the tetrahedralized reference has %d cells, the series %d" % (reference_cells, cells))
        Hide(tetrahedra, view)
        display.Visibility = 1
        compare(native, tetra, 1.0)

    for step in range(STEPS):
        images(step, "rising")
    # A ColorBy change and a Segment Query property edit: new scalars and a new method, the
    # same geometry.
    show(reader, view, "falling", limits)
    images(STEPS - 1, "falling")
    display.SegmentQueryMethod = "Point Query"
    images(0, "point_query", "Point Query")
    # Jittering: on by default, and the property reaches the mapper (its statistics say so).
    if with_statistics:
        Render(view)
        if statistics(display).get("jittered") is not True:
            fail("the default frame was not jittered: %s" % statistics(display))
        display.SegmentQueryJittering = 0
        Render(view)
        if statistics(display).get("jittered") is not False:
            fail("SegmentQueryJittering = 0 still jittered: %s" % statistics(display))
        print("TimeSeriesWithPlugin: jittering on by default, off through SegmentQueryJittering")


if __name__ == "__main__":
    main(sys.argv)
