"""The face-structure build's progress in ParaView's progress handler, and an abort.

    pvbatch BuildProgressWithPlugin.py PLUGIN [--server HOST:PORT]

Shows ParaView's Wavelet source (61^3 points), tetrahedralized by ParaView's Tetrahedralize
filter (1,080,000 tetrahedra), as "Segment Query Volume" and listens, as ParaView's progress
bar does (pqProgressManager), to the session's vtkPVProgressHandler:
  - the render that builds reports "Segment query: faces and BVH" with percentages that never
    go back; in-process all of them (the handler's interval set to 0) up to 99, in
    client-server those the server sends (one per second, its handler's interval: the build
    takes about 3 s here, so at least two);
  - a render with the same geometry and another ColorBy reports no build;
  - in-process: AbortExecute set on the representation from the progress observer stops the
    build: the frame takes no samples, geometry_builds does not count it, and the next render
    builds and renders.
Exit 0 on success, 1 with a message on failure.
"""
import json
import os
import sys

from paraview.simple import ColorBy, GetActiveViewOrCreate, Render, Show, Tetrahedralize, Wavelet
from paraview import servermanager

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from RenderWithPlugin import fail, load_plugin  # noqa: E402

BUILD_TEXT = "Segment query: faces and BVH"


def statistics(display):
    display.UpdatePropertyInformation()
    return json.loads(display.GetProperty("SegmentQueryStatistics").GetData())


def main(argv):
    if len(argv) < 2:
        fail(__doc__)
    options = dict(zip(argv[2::2], argv[3::2]))
    remote = "--server" in options
    load_plugin(argv[1], options.get("--server"))
    handler = servermanager.ActiveConnection.Session.GetProgressHandler()
    if not remote:
        handler.SetProgressInterval(0.0)  # every report (client-server: the server's interval)
    reports = []
    on_report = []

    def observe(caller, event):
        if caller.GetLastProgressText() == BUILD_TEXT:
            reports.append(caller.GetLastProgress())
            for action in on_report:
                action()
    handler.AddObserver("ProgressEvent", observe)

    wavelet = Wavelet(WholeExtent=[-30, 30, -30, 30, -30, 30])
    tetrahedra = Tetrahedralize(Input=wavelet)
    view = GetActiveViewOrCreate("RenderView")
    view.ViewSize = [200, 200]
    display = Show(tetrahedra, view)
    display.SetRepresentationType("Segment Query Volume")
    ColorBy(display, ("POINTS", "RTData"))
    Render(view)
    expected = 1 if remote else 10
    if len(reports) < expected or reports != sorted(reports) or not all(0 <= r <= 100 for r in reports):
        fail("the build reported %s (expected at least %d non-decreasing percentages)" % (reports, expected))
    # The mapper's last report is 1.0; ParaView 5.11's handler passes on the reports before it
    # (up to 99%) and closes the bar itself when the render ends.
    if not remote and reports[-1] < 95:
        fail("the build's reports end at %d%%: %s" % (reports[-1], reports))
    print("BuildProgressWithPlugin: the build reported %s" % reports)
    if statistics(display).get("geometry_builds") != 1:
        fail("geometry_builds %s after one build" % statistics(display).get("geometry_builds"))

    del reports[:]
    ColorBy(display, ("POINTS", "RTData"))
    display.SegmentQuerySampleDistance = 0.5
    Render(view)
    if reports:
        fail("a render of the same geometry reported a build: %s" % reports)
    if remote:
        return

    # Abort: a moved wavelet is new geometry; stop its build at the first report.
    representation = display.GetClientSideObject().GetActiveRepresentation()
    if representation.GetClassName() != "vtkSegmentQueryVolumeRepresentation":
        fail("the active representation is a %s" % representation.GetClassName())
    on_report.append(lambda: representation.SetAbortExecute(1))
    wavelet.WholeExtent = [-30, 30, -30, 30, -29, 31]
    Render(view)
    stats = statistics(display)
    if stats.get("geometry_builds") != 1 or stats.get("samples_total", 0) != 0:
        fail("after an aborted build: geometry_builds %s (expected 1), samples_total %s (expected 0)"
             % (stats.get("geometry_builds"), stats.get("samples_total")))
    del on_report[:]
    view.GetActiveCamera().Azimuth(10)  # a view that changed: ParaView renders again
    Render(view)
    stats = statistics(display)
    if stats.get("geometry_builds") != 2 or not stats.get("samples_total", 0) > 0:
        fail("after the aborted build, the next render: geometry_builds %s (expected 2), samples_total %s"
             % (stats.get("geometry_builds"), stats.get("samples_total")))
    print("BuildProgressWithPlugin: an aborted build drew nothing; the next one rendered")


if __name__ == "__main__":
    main(sys.argv)
