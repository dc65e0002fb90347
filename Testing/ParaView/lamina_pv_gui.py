"""Run inside ParaView's GUI (`paraview --script=lamina_pv_gui.py --exit`) by lamina_pv_test.py.

The GUI's own Python loads the plugin as Tools > Manage Plugins would, shows the wavelet, picks
"Slice Volume" from the representation types the GUI offers, renders in the GUI's view and
writes what it saw to the JSON file named by LAMINA_PV_GUI_OUT (the screenshot beside it).
"""
import json
import os

from paraview.simple import *  # noqa: F401,F403

out = os.environ["LAMINA_PV_GUI_OUT"]
LoadPlugin(os.environ["LAMINA_PV_PLUGIN"], remote=False, ns=globals())
wavelet = Wavelet()
view = GetActiveViewOrCreate("RenderView")
display = Show(wavelet, view)
ColorBy(display, ("POINTS", "RTData"))
display.SetRepresentationType("Slice Volume")
display.SliceBlendMode = "Maximum Intensity"
ResetCamera(view)
Render(view)
png = os.path.splitext(out)[0] + ".png"
SaveScreenshot(png, view, ImageResolution=[200, 200])

rep = display.GetClientSideObject().GetActiveRepresentation()
mapper = rep.GetActor().GetMapper()
from vtkmodules.vtkIOImage import vtkPNGReader  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402
reader = vtkPNGReader()
reader.SetFileName(png)
reader.Update()
pixels = vtk_to_numpy(reader.GetOutput().GetPointData().GetScalars())[:, :3].astype(int)
background = pixels[0]  # a corner: the GUI's background colour
changed = int((abs(pixels - background).max(axis=1) > 8).sum())
seen = {"types": [str(t) for t in display.GetProperty("Representation").Available],
        "representation": display.GetProperty("Representation").GetData(),
        "blend": display.GetProperty("SliceBlendMode").GetData(),
        "class": rep.GetClassName(),
        "mapper": mapper.GetClassName() if mapper else None,
        "pixels": int(len(pixels)), "changed_pixels": changed}
with open(out + ".part", "w") as f:
    json.dump(seen, f)
os.replace(out + ".part", out)  # the caller sees the whole file or none
Delete(display)
Delete(view)
Delete(wavelet)
