"""Run by pvpython and pvbatch (lamina_pv_test.py python): Lamina's Python package in ParaView.

`import lamina` in ParaView's own Python (the plugin flavour's wrapping, against ParaView's
VTK), then the classes are used two ways: directly, a vtkTextureSliceVolumeMapper in a plain
VTK pipeline rendered offscreen in ParaView's VTK; and through the plugin, the "Slice Volume"
representation's mapper fetched from the client-side object, typed as Lamina's class, its
settings and render statistics read from Python. What it saw goes to the JSON file named by
LAMINA_PV_PYTHON_OUT (the caller checks it).
"""
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "Python"))

out = os.environ["LAMINA_PV_PYTHON_OUT"]
seen = {"executable": os.path.basename(os.environ.get("LAMINA_PV_EXECUTABLE", "?"))}

import lamina  # noqa: E402

seen["lamina_file"] = lamina.__file__
seen["classes"] = list(lamina.__all__)

# 1. A plain VTK pipeline in ParaView's VTK.
from vtkmodules.vtkImagingCore import vtkRTAnalyticSource  # noqa: E402
from vtkmodules.vtkRenderingCore import vtkRenderWindow, vtkRenderer, vtkVolume  # noqa: E402
import vtkmodules.vtkRenderingOpenGL2  # noqa: E402,F401
from lamina_test_support import ramp_property  # noqa: E402

source = vtkRTAnalyticSource()
source.SetWholeExtent(-15, 16, -15, 16, -15, 16)
prop = ramp_property()
mapper = lamina.vtkTextureSliceVolumeMapper()
mapper.SetInputConnection(source.GetOutputPort())
mapper.SetSlicesPerVoxel(2.0)
mapper.KeepFloatResultOn()
volume = vtkVolume()
volume.SetMapper(mapper)
volume.SetProperty(prop)
renderer = vtkRenderer()
renderer.AddVolume(volume)
window = vtkRenderWindow()  # ParaView's VTK: an X window, offscreen
window.SetOffScreenRendering(1)
window.SetSize(64, 64)
window.AddRenderer(renderer)
renderer.ResetCamera()
window.Render()
stats = mapper.GetLastRenderStatistics()
alpha = mapper.GetFloatResult().GetPointData().GetScalars().GetRange(3)
seen["vtk"] = {"rendered": bool(stats.GetRendered()), "slices": stats.GetSlicesDrawn(),
               "alpha_max": alpha[1]}
window.Finalize()
del window, renderer, volume, mapper

# 2. Through the plugin: the representation's mapper is Lamina's class in Python.
from paraview.simple import *  # noqa: E402,F401,F403

LoadPlugin(os.environ["LAMINA_PV_PLUGIN"], remote=False, ns=globals())
wavelet = Wavelet()
view = CreateRenderView()
view.ViewSize = [64, 64]
display = Show(wavelet, view)
ColorBy(display, ("POINTS", "RTData"))
display.SetRepresentationType("Slice Volume")
display.SlicesPerVoxel = 3.0
Render(view)
rep = display.GetClientSideObject().GetActiveRepresentation()
slice_mapper = rep.GetSliceMapper()
rep_stats = slice_mapper.GetLastRenderStatistics()
seen["plugin"] = {
    "representation": rep.GetClassName(),
    "python_type": type(slice_mapper).__name__,
    "is_lamina": isinstance(slice_mapper, lamina.vtkTextureSliceVolumeMapper),
    "slices_per_voxel": slice_mapper.GetSlicesPerVoxel(),
    "rendered": bool(rep_stats.GetRendered()),
    "slices": rep_stats.GetSlicesDrawn(),
}
with open(out + ".part", "w") as f:
    json.dump(seen, f, indent=1)
os.replace(out + ".part", out)  # the caller sees the whole file or none
Delete(display)
Delete(view)
Delete(wavelet)
