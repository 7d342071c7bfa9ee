"""Run by ParaView's GUI (paraview --script=...) for the README's screenshot
(Scripts/paraview-screenshot.sh): loads the plugin named by $SQ_PLUGIN, shows bluntfin_tet as
"Segment Query Volume" colored by Density, and leaves the reader selected so the Properties panel
shows the representation's properties."""
import os

from paraview.simple import (ColorBy, GetActiveViewOrCreate, LoadPlugin, Render, SetActiveSource,
                             Show, XMLUnstructuredGridReader)

LoadPlugin(os.environ["SQ_PLUGIN"], ns=globals())
reader = XMLUnstructuredGridReader(registrationName="bluntfin_tet.vtu", FileName=[os.environ["SQ_MESH"]])
view = GetActiveViewOrCreate("RenderView")
display = Show(reader, view)
display.SetRepresentationType("Segment Query Volume")
ColorBy(display, ("POINTS", "Density"))
display.RescaleTransferFunctionToDataRange(True)
display.SegmentQuerySampling = "Adaptive"
SetActiveSource(reader)
view.ResetCamera()
camera = view.GetActiveCamera()
camera.Azimuth(30)
camera.Elevation(20)
view.ResetCamera()
Render()
