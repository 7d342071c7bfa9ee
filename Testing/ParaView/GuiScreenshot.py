"""Run by ParaView's GUI (paraview --script=...) for the README's screenshots
(Scripts/paraview-screenshot.sh): loads the plugin named by $SQ_PLUGIN and shows, as "Segment
Query Volume", either $SQ_MESH (bluntfin_tet colored by Density) or, with SQ_MESH=wavelet:H,
ParaView's Wavelet source of extent [-H, H]^3 tetrahedralized by ParaView's Tetrahedralize filter
(H = 63: 10,001,880 tetrahedra) colored by RTData, whose face-structure build the progress bar
then shows. The representation keeps its defaults (hybrid method, fixed sampling, jittering) and
ParaView's own colour and opacity maps. The source stays selected so the Properties panel shows
the representation's properties."""
import os

from paraview.simple import (ColorBy, GetActiveViewOrCreate, LoadPlugin, Render, SetActiveSource,
                             Show, Tetrahedralize, Wavelet, XMLUnstructuredGridReader)

LoadPlugin(os.environ["SQ_PLUGIN"], ns=globals())
mesh = os.environ["SQ_MESH"]
if mesh.startswith("wavelet:"):
    half = int(mesh.split(":")[1])
    source = Tetrahedralize(registrationName="Tetrahedralize1",
                            Input=Wavelet(WholeExtent=[-half, half] * 3))
    array = "RTData"
else:
    source = XMLUnstructuredGridReader(registrationName=os.path.basename(mesh), FileName=[mesh])
    array = "Density"
view = GetActiveViewOrCreate("RenderView")
display = Show(source, view)
display.SetRepresentationType("Segment Query Volume")
ColorBy(display, ("POINTS", array))
display.RescaleTransferFunctionToDataRange(True)
SetActiveSource(source)
view.ResetCamera()
camera = view.GetActiveCamera()
camera.Azimuth(30)
camera.Elevation(20)
view.ResetCamera()
if not mesh.startswith("wavelet:"):
    Render()
# The 10M-cell grid is built when the GUI first paints the view, so that the window (and its
# progress bar) is on screen during the build.
