"""What the Python tests share (Testing/Python and the pvpython script in Testing/ParaView)."""
from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
from vtkmodules.vtkRenderingCore import vtkColorTransferFunction, vtkVolumeProperty


def ramp_property(low=40.0, high=280.0, opacity_at_high=0.3):
    """A volume property: colour blue to red and opacity 0 to `opacity_at_high` over [low, high]
    (the wavelet's range by default), linear interpolation, unit distance 1."""
    color = vtkColorTransferFunction()
    color.AddRGBPoint(low, 0.2, 0.3, 0.8)
    color.AddRGBPoint(high, 0.9, 0.2, 0.1)
    opacity = vtkPiecewiseFunction()
    opacity.AddPoint(low, 0.0)
    opacity.AddPoint(high, opacity_at_high)
    prop = vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    prop.SetInterpolationTypeToLinear()
    prop.SetScalarOpacityUnitDistance(1.0)
    return prop


def on_llvmpipe(window):
    """Whether `window` (rendered once) draws through Mesa's llvmpipe, where the suite's bounds
    were measured; on any other renderer the tests take the earlier, generic bounds."""
    return "llvmpipe" in window.ReportCapabilities()


def bound(window, llvmpipe, other):
    """`llvmpipe` (a stated factor over what llvmpipe measures) there, `other` elsewhere."""
    return llvmpipe if on_llvmpipe(window) else other
