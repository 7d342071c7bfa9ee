"""ParaView's modes for multi-component arrays through the "Segment Query Volume" representation.

    pvbatch MultiComponentWithPlugin.py PLUGIN MESH OUT_PREFIX

Adds to MESH (bluntfin_tet.vtu) a two-component array "pair" (Density and an opacity from the
distance to the mesh's centre) and a four-component array "rgba" (a colour from the position,
the same opacity), shows them with the Volume representation's own properties as a ParaView
user sets them, and checks in the statistics (SegmentQueryStatistics: scalar_components) that
the mapper draws what ParaView asks for:
  - Map Scalars with Multiple Components Mapping, 2 components: value and opacity;
  - Map Scalars with Multiple Components Mapping, 4 components: RGB and opacity;
  - Map Scalars without it: the color map's magnitude (one function, as ParaView colours it);
  - a separate opacity array (Use Separate Opacity Array): the colour array and the opacity
    array as value and opacity (the representation appends the opacity as a second component).
Each image must show the volume (differ from the empty view's). Writes OUT_PREFIX_<mode>.png.
Exit 0 on success, 1 with a message on failure.
"""
import json
import os
import sys

from paraview.simple import (ColorBy, GetActiveViewOrCreate, ProgrammableFilter, Render, SaveScreenshot, Show,
                             XMLUnstructuredGridReader)

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from RenderWithPlugin import fail, load_plugin  # noqa: E402

ADD_ARRAYS = """
import numpy
from vtkmodules.util.numpy_support import numpy_to_vtk
grid = self.GetInputDataObject(0, 0)
out = self.GetOutputDataObject(0)
out.ShallowCopy(grid)
points = numpy.array([grid.GetPoint(i) for i in range(grid.GetNumberOfPoints())])
lower, upper = points.min(axis=0), points.max(axis=0)
unit = (points - lower) / (upper - lower)
density = numpy.array([grid.GetPointData().GetArray('Density').GetTuple1(i) for i in range(grid.GetNumberOfPoints())])
opacity = numpy.clip(1.0 - 1.6 * numpy.linalg.norm(unit - 0.5, axis=1), 0.0, 1.0)
pair = numpy_to_vtk(numpy.ascontiguousarray(numpy.stack([density, opacity], axis=1)), deep=1)
pair.SetName('pair')
out.GetPointData().AddArray(pair)
rgba = numpy_to_vtk(numpy.ascontiguousarray(numpy.concatenate([unit, opacity[:, None]], axis=1)), deep=1)
rgba.SetName('rgba')
out.GetPointData().AddArray(rgba)
"""


def statistics(display):
    display.UpdatePropertyInformation()
    return json.loads(display.GetProperty("SegmentQueryStatistics").GetData())


def pixels(path):
    from vtkmodules.vtkIOImage import vtkPNGReader
    from vtkmodules.util.numpy_support import vtk_to_numpy
    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    return vtk_to_numpy(reader.GetOutput().GetPointData().GetScalars())[:, :3].astype(float)


def covered_fraction(path, background):
    """The share of pixels that differ from the empty view's by more than 10 (8-bit units)."""
    return float((abs(pixels(path) - background).max(axis=1) > 10).mean())


def main(argv):
    if len(argv) < 4:
        fail(__doc__)
    load_plugin(argv[1])
    reader = XMLUnstructuredGridReader(FileName=[argv[2]])
    arrays = ProgrammableFilter(Input=reader, Script=ADD_ARRAYS)
    view = GetActiveViewOrCreate("RenderView")
    view.ViewSize = [160, 160]
    display = Show(arrays, view)
    display.SetRepresentationType("Segment Query Volume")
    Render(view)
    view.ResetCamera(False)
    display.Visibility = 0
    Render(view)
    SaveScreenshot(argv[3] + "_empty.png", view, ImageResolution=[160, 160])
    background = pixels(argv[3] + "_empty.png")
    display.Visibility = 1
    cases = [
        ("pair_mapped", "pair", dict(MapScalars=1, MultiComponentsMapping=1), "2 dependent components: value and opacity"),
        ("rgba_mapped", "rgba", dict(MapScalars=1, MultiComponentsMapping=1), "4 dependent components: RGB and opacity"),
        ("pair_colormap", "pair", dict(MapScalars=1, MultiComponentsMapping=0), "the magnitude of 2 components"),
        ("separate_opacity", "Density", dict(MapScalars=1, MultiComponentsMapping=0, UseSeparateOpacityArray=1),
         "2 dependent components: value and opacity"),
    ]
    for name, array, settings, expected in cases:
        ColorBy(display, ("POINTS", array))
        display.RescaleTransferFunctionToDataRange(True, False)
        for key, value in settings.items():
            setattr(display, key, value)
        if settings.get("UseSeparateOpacityArray"):
            display.OpacityArray = ["POINTS", "pair"]
            display.OpacityComponent = 1
        Render(view)
        stats = statistics(display)
        drawn = stats.get("scalar_components")
        image = "%s_%s.png" % (argv[3], name)
        SaveScreenshot(image, view, ImageResolution=[160, 160])
        lit = covered_fraction(image, background)
        print("MultiComponentWithPlugin: %s: %s, the volume on %.1f%% of the pixels" % (name, drawn, 100 * lit))
        if drawn != expected:
            fail("%s: drawn as %r, expected %r" % (name, drawn, expected))
        if lit < 0.05:
            fail("%s: the image %s shows no volume" % (name, image))


if __name__ == "__main__":
    # No sys.exit on success (RenderWithPlugin.py says why).
    main(sys.argv)
