#!/usr/bin/python3
"""The Python twin of Examples/Embedding/lamina-embedding.cxx: vtkTextureSliceVolumeMapper where
a vtkGPUVolumeRayCastMapper would stand, in a headless window; the transfer function's table
from Lamina's adaptor, the picture written with Lamina's image I/O.

    PYTHONPATH=build/lib/python3/dist-packages /usr/bin/python3 \\
        Examples/Python/lamina_embedding.py [OUT.png]

Exit code 1 when nothing is rendered or written.
"""
import sys

from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
from vtkmodules.vtkImagingCore import vtkRTAnalyticSource
from vtkmodules.vtkRenderingCore import (vtkColorTransferFunction, vtkRenderer, vtkVolume,
                                         vtkVolumeProperty, vtkWindowToImageFilter)
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401  (the OpenGL implementations)

import lamina


def main(out):
    wavelet = vtkRTAnalyticSource()
    wavelet.SetWholeExtent(-15, 16, -15, 16, -15, 16)

    color = vtkColorTransferFunction()
    color.AddRGBPoint(40.0, 0.2, 0.3, 0.8)
    color.AddRGBPoint(280.0, 0.9, 0.2, 0.1)
    opacity = vtkPiecewiseFunction()
    opacity.AddPoint(40.0, 0.0)
    opacity.AddPoint(280.0, 0.3)
    prop = vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    prop.SetInterpolationTypeToLinear()

    # The table a slicing shader samples, accurate to 1e-4 of the functions.
    adaptor = lamina.vtkTransferFunctionAdaptor()
    adaptor.SetVolumeProperty(prop)
    if not adaptor.Update():
        return 1
    print(f"transfer function table: {adaptor.GetTableSize()} entries, "
          f"error {adaptor.GetMaximumError():.3g}")

    mapper = lamina.vtkTextureSliceVolumeMapper()
    mapper.SetInputConnection(wavelet.GetOutputPort())
    mapper.SetSlicingModeToViewAligned()
    mapper.SetSlicesPerVoxel(2.0)
    volume = vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)

    renderer = vtkRenderer()
    renderer.AddVolume(volume)
    window = lamina.create_render_window()
    window.SetSize(256, 256)
    window.AddRenderer(renderer)
    renderer.ResetCamera()
    window.Render()
    print("slices drawn:", mapper.GetLastRenderStatistics().GetSlicesDrawn())

    grab = vtkWindowToImageFilter()
    grab.SetInput(window)
    grab.Update()
    # Something must have been drawn: the wavelet covers the middle of the window.
    low, high = grab.GetOutput().GetPointData().GetScalars().GetRange(0)
    print(f"window: {lamina.vtkHeadlessRenderWindowFactory.DescribeRenderWindow(window)}, "
          f"red channel range {low:g} .. {high:g}")
    io = lamina.vtkLaminaImageIO()
    if not io.WriteImage(grab.GetOutput(), out) or high <= 0:
        print("lamina_embedding.py: nothing rendered or not written", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "lamina-embedding.png"))
