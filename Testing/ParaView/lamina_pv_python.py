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

# 3. Every property of the representation set away from its default: each must reach the
# mapper (or the volume's vtkVolumeProperty), and the frame must be drawn with it. A property
# the representation drops would otherwise go unseen: the pictures of the other tests leave
# most of them at their defaults. Each entry: the display property, the value set, and what the
# client-side object reports after the render, against what it must report.
settings = [
    ("SlicingMode", 0),  # axis-aligned (default view-aligned)
    ("SlicesPerVoxel", 1.5),
    ("SliceBlendMode", "Maximum Intensity"),
    ("PreIntegration", 1),
    ("StackBlendBand", 7.5),
    ("MaxTextureMemoryMB", 64),
    ("EmptySpaceSkipping", 0),
    ("EarlyTermination", 0),
    ("AutoAdjustSlices", 0),
    ("Shade", 1),
    ("Ambient", 0.25),
    ("Diffuse", 0.6),
    ("Specular", 0.35),
    ("SpecularPower", 17.0),
    ("ScalarOpacityUnitDistance", 2.5),
    ("InterpolationType", "Nearest"),
]
for name, value in settings:
    setattr(display, name, value)
Render(view)
volume_property = rep.GetActor().GetProperty()  # the representation's vtkVolume
M = lamina.vtkTextureSliceVolumeMapper
reached = {
    "SlicingMode": (slice_mapper.GetSlicingMode(), M.AXIS_ALIGNED),
    "SlicesPerVoxel": (slice_mapper.GetSlicesPerVoxel(), 1.5),
    "SliceBlendMode": (slice_mapper.GetBlendMode(), M.MAXIMUM_INTENSITY_BLEND),
    "PreIntegration": (int(slice_mapper.GetPreIntegration()), 1),
    "StackBlendBand": (slice_mapper.GetStackBlendBand(), 7.5),
    "MaxTextureMemoryMB": (slice_mapper.GetMaxMemoryInBytes(), 64 << 20),
    "EmptySpaceSkipping": (int(slice_mapper.GetEmptySpaceSkipping()), 0),
    "EarlyTermination": (int(slice_mapper.GetEarlyTermination()), 0),
    "AutoAdjustSlices": (int(slice_mapper.GetAutoAdjustSlices()), 0),
    "Shade": (volume_property.GetShade(), 1),
    "Ambient": (volume_property.GetAmbient(), 0.25),
    "Diffuse": (volume_property.GetDiffuse(), 0.6),
    "Specular": (volume_property.GetSpecular(), 0.35),
    "SpecularPower": (volume_property.GetSpecularPower(), 17.0),
    "ScalarOpacityUnitDistance": (volume_property.GetScalarOpacityUnitDistance(), 2.5),
    "InterpolationType": (volume_property.GetInterpolationType(), 0),  # VTK_NEAREST_INTERPOLATION
}
rep_stats = slice_mapper.GetLastRenderStatistics()
seen["settings"] = {
    "set": [name for name, _ in settings],
    "reached": {name: {"seen": got, "expected": want} for name, (got, want) in reached.items()},
    # The frame drawn with them: axis-aligned stacks, no skipping, every slice (no reduction).
    "rendered": bool(rep_stats.GetRendered()),
    "stacks_drawn": rep_stats.GetStacksDrawn(),
    "slice_reduction": rep_stats.GetSliceReduction(),
}
# 4. ParaView's 2D transfer function (UseTransfer2D, shared with the Volume representation):
# the representation's superclass hands it to the volume property as TF_2D, which the mapper
# draws in composite blending (AgainstVTK.TransferFunction2D measures that picture).
display.SliceBlendMode = "Composite"
display.SlicingMode = 1
tf2d = GetTransferFunction2D("RTData")
tf2d.Boxes = [40.0, 0.0, 230.0, 60.0, 1.0, 0.6, 0.2, 0.7]  # x, y, width, height, RGBA
display.TransferFunction2D = tf2d
display.UseTransfer2D = 1
Render(view)
image2d = volume_property.GetTransferFunction2D()
rep_stats = slice_mapper.GetLastRenderStatistics()
seen["transfer2d"] = {
    "mode": volume_property.GetTransferFunctionMode(),
    "image": image2d is not None and image2d.GetNumberOfPoints() > 0,
    "rendered": bool(rep_stats.GetRendered()),
    "slices": rep_stats.GetSlicesDrawn(),
}
# Over a second array instead of the gradient: not drawn so, and said so.
from vtkmodules.util.misc import calldata_type  # noqa: E402
from vtkmodules.util.vtkConstants import VTK_STRING  # noqa: E402
from vtkmodules.vtkCommonCore import vtkCommand  # noqa: E402
warnings = []


@calldata_type(VTK_STRING)
def on_warning(obj, event, data):
    warnings.append(str(data))


rep.AddObserver(vtkCommand.WarningEvent, on_warning)
display.UseGradientForTransfer2D = 0
Render(view)
seen["transfer2d"]["second_array_warning"] = " ".join(w for w in warnings if w)
display.UseGradientForTransfer2D = 1
display.UseTransfer2D = 0
Render(view)
seen["transfer2d"]["mode_after_off"] = volume_property.GetTransferFunctionMode()
with open(out + ".part", "w") as f:
    json.dump(seen, f, indent=1)
os.replace(out + ".part", out)  # the caller sees the whole file or none
Delete(display)
Delete(view)
Delete(wavelet)
