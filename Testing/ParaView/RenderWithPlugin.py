"""Renders a mesh with the "Segment Query Volume" representation in pvbatch or pvpython.

    pvbatch RenderWithPlugin.py PLUGIN MESH ARRAY OUT.png [--baseline B.png --tolerance T]
                                [--expect-ranks N] [--server HOST:PORT]

Loads the plugin as users do (LoadPlugin), checks that the representation type is offered for
the mesh, renders it at 300x300 with ParaView's default color map rescaled to the array's range,
and writes OUT.png. With --baseline the image must match B.png: the mean absolute difference
over RGB must stay below T (8-bit units) and fewer than 1% of the pixels may differ by more
than 4 T. With --expect-ranks, the run must have that many MPI ranks. With --server (pvpython),
it connects to a running pvserver and loads the plugin on both sides.
Exit 0 on success, 1 with a message on failure.
"""
import os
import sys

from paraview.simple import (ColorBy, Connect, GetActiveViewOrCreate, LoadPlugin, Render,
                             SaveScreenshot, Show, XMLUnstructuredGridReader, LegacyVTKReader)
from paraview import servermanager


def fail(message):
    print("RenderWithPlugin: " + message, file=sys.stderr)
    sys.exit(1)


def compare(image, baseline, tolerance):
    try:
        import numpy  # noqa: F401 (vtkmodules.util.numpy_support needs it)
    except ImportError:
        fail("numpy is missing: install the Debian package python3-numpy")
    from vtkmodules.vtkIOImage import vtkPNGReader
    from vtkmodules.util.numpy_support import vtk_to_numpy

    def pixels(path):
        reader = vtkPNGReader()
        reader.SetFileName(path)
        reader.Update()
        data = reader.GetOutput()
        dims = data.GetDimensions()
        array = vtk_to_numpy(data.GetPointData().GetScalars()).astype(float)
        return dims, array[:, :3]

    dims_a, a = pixels(image)
    dims_b, b = pixels(baseline)
    if dims_a != dims_b:
        fail("image is %s, baseline %s" % (dims_a, dims_b))
    difference = abs(a - b).max(axis=1)
    mean = float(abs(a - b).mean())
    far = float((difference > 4 * tolerance).mean())
    print("RenderWithPlugin: mean difference %.3f, %.4f of pixels beyond %g" % (mean, far, 4 * tolerance))
    if mean > tolerance or far > 0.01:
        fail("%s differs from %s: mean %.3f (allowed %g), %.2f%% of pixels beyond %g"
             % (image, baseline, mean, tolerance, 100 * far, 4 * tolerance))


def check_every_process_renders():
    """Fails at once when a process of the session cannot render with OpenGL.

    ParaView probes each rank's X display and OpenGL when the view is made; where one rank's
    probe fails, remote rendering is "not available" and the volume's ordered compositing then
    waits for a rank that renders nothing (a hang until the job is killed). The same probe run
    on every rendering process (pvbatch's ranks, or pvserver) and combined (a capability holds
    only if it holds on all of them) turns that into a message.
    """
    from paraview.modules.vtkRemotingCore import vtkPVSession
    from paraview.modules.vtkRemotingViews import vtkPVRenderingCapabilitiesInformation as Caps
    info = Caps()
    servermanager.ActiveConnection.Session.GatherInformation(vtkPVSession.RENDER_SERVER, info, 0)
    if not info.Supports(Caps.RENDERING) or not info.Supports(Caps.OPENGL):
        fail("a rendering process cannot render with OpenGL (capabilities %d; DISPLAY=%s): "
             "check the X server each process reaches" % (info.GetCapabilities(),
                                                          os.environ.get("DISPLAY", "")))


def load_plugin(plugin, server=None):
    """Loads the plugin as users do; with server (HOST:PORT), connects to that pvserver first."""
    if server:
        host, port = server.split(":")
        if not Connect(host, int(port)):
            fail("cannot connect to pvserver at " + server)
        # The representation lives on the client too (processes="client|renderserver|
        # dataserver"): loaded on both sides, the client first.
        LoadPlugin(plugin, remote=False, ns=globals())
        LoadPlugin(plugin, remote=True, ns=globals())
    else:
        LoadPlugin(plugin, ns=globals())


def main(argv):
    if len(argv) < 5:
        fail(__doc__)
    plugin, mesh, array, out = argv[1:5]
    options = dict(zip(argv[5::2], argv[6::2]))
    load_plugin(plugin, options.get("--server"))
    check_every_process_renders()
    reader = XMLUnstructuredGridReader(FileName=[mesh]) if mesh.endswith(".vtu") else LegacyVTKReader(FileNames=[mesh])
    view = GetActiveViewOrCreate("RenderView")
    view.ViewSize = [300, 300]
    view.OrientationAxesVisibility = 0
    display = Show(reader, view)
    available = display.GetProperty("Representation").Available
    if "Segment Query Volume" not in available:
        fail("'Segment Query Volume' is not among the representations: %s" % available)
    display.SetRepresentationType("Segment Query Volume")
    ColorBy(display, ("POINTS", array))
    display.RescaleTransferFunctionToDataRange(True)
    view.ResetCamera()
    camera = view.GetActiveCamera()
    camera.Azimuth(30)
    camera.Elevation(20)
    Render(view)
    SaveScreenshot(out, view, ImageResolution=[300, 300])

    if "--expect-ranks" in options:
        ranks = servermanager.vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()
        if ranks != int(options["--expect-ranks"]):
            fail("%d ranks, expected %s" % (ranks, options["--expect-ranks"]))
        print("RenderWithPlugin: %d ranks" % ranks)
    if "--baseline" in options:
        compare(out, options["--baseline"], float(options.get("--tolerance", "2")))


if __name__ == "__main__":
    # No sys.exit on success: leaving pvbatch through SystemExit skips ParaView's finalization
    # and the render window's X resources are then freed after the display (GLXBadContext).
    main(sys.argv)
