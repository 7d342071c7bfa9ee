"""Renders a mesh with vtkSegmentQueryVolumeMapper from Python and compares it with VTK's own
vtkUnstructuredGridVolumeRayCastMapper on the same scene.

    python3 compare_with_vtk.py MESH.vtu ARRAY [OUT_PREFIX]

Prints the frame statistics of ours and the difference of the two images; exits 1 when they
differ by more than the tolerance of the C++ test AgainstVtk.MatchesVtkUnstructuredGridVolume-
RayCastMapper (mean below 2/255, fewer than 2% of the pixels beyond 12/255: the two sample at
different positions and VTK's resamples its image when drawing it), or when the volume covers
less than a fifth of the image.
"""
import json
import sys

try:
    import numpy  # noqa: F401 (vtkmodules.util.numpy_support needs it)
except ImportError:
    sys.exit("compare_with_vtk: numpy is missing: install the Debian package python3-numpy")
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401 (the OpenGL render window)
import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: F401
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
from vtkmodules.vtkRenderingCore import (vtkColorTransferFunction, vtkRenderer, vtkRenderWindow,
                                         vtkVolume, vtkVolumeProperty, vtkWindowToImageFilter)
from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
from vtkmodules.vtkRenderingVolume import vtkUnstructuredGridVolumeRayCastMapper

from segmentquery import vtkSegmentQueryVolumeMapper


def render(mapper, grid, array, size=160):
    low, high = grid.GetPointData().GetArray(array).GetRange()
    color = vtkColorTransferFunction()
    color.AddRGBPoint(low, 0.23, 0.30, 0.75)
    color.AddRGBPoint(high, 0.71, 0.02, 0.15)
    opacity = vtkPiecewiseFunction()
    opacity.AddPoint(low, 0.0)
    opacity.AddPoint(high, 1.0)
    prop = vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    bounds = grid.GetBounds()
    diagonal = sum((bounds[2 * i + 1] - bounds[2 * i]) ** 2 for i in range(3)) ** 0.5
    prop.SetScalarOpacityUnitDistance(diagonal / 8.0)
    mapper.SetInputData(grid)
    volume = vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)
    renderer = vtkRenderer()
    renderer.AddVolume(volume)
    window = vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetMultiSamples(0)
    window.SetSize(size, size)
    window.AddRenderer(renderer)
    renderer.ResetCamera()
    renderer.GetActiveCamera().Azimuth(30)
    renderer.GetActiveCamera().Elevation(20)
    renderer.ResetCameraClippingRange()
    window.Render()
    capture = vtkWindowToImageFilter()
    capture.SetInput(window)
    capture.ReadFrontBufferOff()
    capture.Update()
    pixels = vtk_to_numpy(capture.GetOutput().GetPointData().GetScalars())[:, :3].astype(float)
    window.Finalize()
    return pixels


def main(argv):
    if len(argv) < 3:
        print(__doc__)
        return 1
    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(argv[1])
    reader.Update()
    grid = reader.GetOutput()
    grid.GetPointData().SetActiveScalars(argv[2])

    ours = vtkSegmentQueryVolumeMapper()
    ours.SetBackendToEmbree()
    ours.SetAutomaticSampleDistanceFactor(0.25)
    a = render(ours, grid, argv[2])
    if ours.GetLastErrorMessage():
        print("ours: " + ours.GetLastErrorMessage())
        return 1
    stats = json.loads(ours.GetLastRenderStatisticsJSON())
    print("ours: %s, %s query, %.1f queries per ray, %.4f s" % (
        stats["backend"], stats["method"], stats["queries_per_ray_mean"], stats["render_seconds"]))
    b = render(vtkUnstructuredGridVolumeRayCastMapper(), grid, argv[2])

    difference = abs(a - b).max(axis=1)
    mean = float(abs(a - b).mean())
    over = float((difference > 12).mean())
    lit = float((b.sum(axis=1) > 30).mean())
    print("vs vtkUnstructuredGridVolumeRayCastMapper: mean %.2f/255, %.2f%% of pixels beyond 12/255, "
          "volume on %.0f%% of the image" % (mean, 100 * over, 100 * lit))
    if mean >= 2.0 or over >= 0.02 or lit < 0.2:
        print("the images differ more than allowed")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
