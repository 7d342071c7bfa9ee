"""The CPU core's thread count under ParaView follows VTK's setting, as ParaView's filters do.

    pvbatch ThreadsWithPlugin.py PLUGIN

Shows a tetrahedralized Wavelet (21^3 points) as "Segment Query Volume" on the CPU core and reads
the frame's worker threads from the statistics (SegmentQueryStatistics: threads):
  - under VTK's Sequential SMP backend (ParaView 5.11 as Debian builds it), every thread the
    process may run on (its CPU affinity) while VTK_SMP_MAX_THREADS is unset, 1 once it is 1;
  - under a threaded backend, vtkSMPTools' count (capped at the process's threads);
  - the representation's CPU Threads property wins over both.
Exit 0 on success, 1 with a message on failure.
"""
import json
import os
import sys

from paraview.simple import ColorBy, GetActiveViewOrCreate, Render, Show, Tetrahedralize, Wavelet
from vtkmodules.vtkCommonCore import vtkSMPTools

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from RenderWithPlugin import fail, load_plugin  # noqa: E402


def frame_threads(display, view):
    view.GetActiveCamera().Azimuth(5)  # a changed view: ParaView renders again
    Render(view)
    display.UpdatePropertyInformation()
    return json.loads(display.GetProperty("SegmentQueryStatistics").GetData())["threads"]


def main(argv):
    if len(argv) < 2:
        fail(__doc__)
    os.environ.pop("VTK_SMP_MAX_THREADS", None)
    load_plugin(argv[1])
    available = len(os.sched_getaffinity(0))
    view = GetActiveViewOrCreate("RenderView")
    view.ViewSize = [64, 64]
    display = Show(Tetrahedralize(Input=Wavelet(WholeExtent=[-10, 10, -10, 10, -10, 10])), view)
    display.SetRepresentationType("Segment Query Volume")
    ColorBy(display, ("POINTS", "RTData"))
    backend = vtkSMPTools.GetBackend()
    sequential = backend == "Sequential"
    expected = available if sequential else min(vtkSMPTools.GetEstimatedNumberOfThreads(), available)
    threads = frame_threads(display, view)
    if threads != expected:
        fail("VTK's %s backend, VTK_SMP_MAX_THREADS unset: %d threads (expected %d)" % (backend, threads, expected))
    if sequential:
        os.environ["VTK_SMP_MAX_THREADS"] = "1"
        threads = frame_threads(display, view)
        if threads != 1:
            fail("VTK_SMP_MAX_THREADS=1 under the Sequential backend: %d threads (expected 1)" % threads)
    display.SegmentQueryThreads = 3
    threads = frame_threads(display, view)
    if threads != 3:
        fail("CPU Threads 3: %d threads" % threads)
    print("ThreadsWithPlugin: VTK's %s backend; %d threads by default, the property's 3 when set"
          % (backend, expected))


if __name__ == "__main__":
    main(sys.argv)
