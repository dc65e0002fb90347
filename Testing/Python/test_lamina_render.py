"""Lamina from Python: a scene in each slicing mode, rendered offscreen, compared with VTK's
vtkGPUVolumeRayCastMapper in the same window and with the fp64 reference integrator, and the
render statistics read back. Run by ctest (``python3 -m unittest``) with the build's package on
PYTHONPATH; LAMINA_TEST_OUTPUT names where the pictures go.
"""
import os
import unittest

from vtkmodules.vtkImagingCore import vtkRTAnalyticSource
from vtkmodules.vtkRenderingCore import vtkRenderer, vtkVolume
from vtkmodules.vtkRenderingVolume import vtkGPUVolumeRayCastMapper, vtkVolumeMapper
import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: F401  (the GPU ray caster's implementation)
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401
from vtkmodules.util.misc import calldata_type
from vtkmodules.util.vtkConstants import VTK_STRING

import lamina
from lamina_test_support import bound, ramp_property

SIZE = 96
OUTPUT = os.environ.get("LAMINA_TEST_OUTPUT", ".")


class Scene:
    """The wavelet 32^3, an absolute colour/opacity map, a 96^2 window over transparent black."""

    def __init__(self):
        source = vtkRTAnalyticSource()
        source.SetWholeExtent(-15, 16, -15, 16, -15, 16)
        source.Update()
        self.image = source.GetOutput()
        self.prop = ramp_property()

        self.mapper = lamina.vtkTextureSliceVolumeMapper()
        self.mapper.SetInputData(self.image)
        self.mapper.KeepFloatResultOn()
        self.volume = vtkVolume()
        self.volume.SetMapper(self.mapper)
        self.volume.SetProperty(self.prop)
        self.renderer = vtkRenderer()
        self.renderer.SetBackground(0.0, 0.0, 0.0)
        self.renderer.SetBackgroundAlpha(0.0)
        self.renderer.AddVolume(self.volume)
        self.window = lamina.create_render_window()
        self.window.SetSize(SIZE, SIZE)
        self.window.SetMultiSamples(0)
        self.window.SetAlphaBitPlanes(1)
        self.window.AddRenderer(self.renderer)
        camera = self.renderer.GetActiveCamera()
        self.renderer.ResetCamera()
        camera.Azimuth(30.0)
        camera.Elevation(20.0)
        camera.OrthogonalizeViewUp()
        self.renderer.ResetCameraClippingRange()

    def render_ours(self):
        """Our float result (premultiplied RGBA), a copy."""
        self.volume.SetMapper(self.mapper)
        self.window.Render()
        result = self.mapper.GetFloatResult()
        copy = type(result)()
        copy.DeepCopy(result)
        return copy

    def render_vtk(self):
        """VTK's GPU ray caster at 2 samples per voxel, no jitter, read back from the window."""
        gpu = vtkGPUVolumeRayCastMapper()
        gpu.SetInputData(self.image)
        gpu.SetAutoAdjustSampleDistances(0)
        gpu.SetUseJittering(0)
        gpu.SetSampleDistance(0.5)
        gpu.SetBlendMode(self.mapper.GetBlendMode())
        self.volume.SetMapper(gpu)
        self.window.Render()
        picture = type(self.image)()
        assert lamina.vtkHeadlessRenderWindowFactory.CaptureRGBAInto(self.window, picture)
        self.volume.SetMapper(self.mapper)
        return picture

    def reference(self):
        ref = lamina.vtkVolumeReferenceIntegrator()
        ref.SetInputData(self.image)
        ref.SetVolumeProperty(self.prop)
        ref.SetCamera(self.renderer.GetActiveCamera())
        ref.SetImageSize(SIZE, SIZE)
        ref.SetBlendMode(self.mapper.GetBlendMode())
        ref.SetVolumeMatrix(self.volume.GetMatrix())
        if ref.Render() != 1:
            raise AssertionError("the reference integrator failed")
        out = type(ref.GetOutput())()
        out.DeepCopy(ref.GetOutput())
        return out


def rmse(a, b):
    compare = lamina.vtkLaminaImageCompare()
    if not compare.Compare(a, b):
        raise AssertionError("the images cannot be compared")
    return compare.GetRMSE()


class RenderTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.scene = Scene()

    def check_mode(self, name, set_mode):
        scene = self.scene
        measured = {"view-aligned": (5.96e-5, 4.26e-3), "axis-aligned": (1.15e-4, 4.24e-3)}
        set_mode(scene.mapper)
        scene.mapper.SetSlicesPerVoxel(2.0)
        scene.mapper.SetBlendModeToComposite()
        ours = scene.render_ours()
        stats = scene.mapper.GetLastRenderStatistics()
        self.assertTrue(stats.GetRendered(), name)
        self.assertGreater(stats.GetSlicesDrawn(), 32, name)
        self.assertEqual(stats.GetSlicesPerVoxel(), 2.0, name)
        low, high = ours.GetPointData().GetScalars().GetRange(3)
        self.assertGreater(high, 0.2, f"{name}: the wavelet should be visible")
        vtk_picture = scene.render_vtk()
        reference = scene.reference()
        e_vtk = rmse(ours, vtk_picture)
        e_ours = rmse(ours, reference)
        e_theirs = rmse(vtk_picture, reference)
        print(f"{name}: RMSE against vtkGPUVolumeRayCastMapper {e_vtk:.3g}; against the "
              f"reference: ours {e_ours:.3g}, VTK's {e_theirs:.3g}; "
              f"{stats.GetSlicesDrawn()} slices")
        # Measured on llvmpipe: ours against the reference 5.96e-5 (view-aligned) / 1.15e-4
        # (axis-aligned), against VTK's 8-bit picture 4.26e-3 / 4.24e-3: 1.1x each there (a rerun
        # is bit-identical). Elsewhere the C++ suite's bound against VTK's picture
        # (TestAgainstVTK), and ours the nearer to the exact integral.
        measured_ours, measured_vtk = measured[name]
        self.assertLessEqual(e_ours, bound(scene.window, 1.1 * measured_ours, e_theirs), name)
        self.assertLessEqual(e_vtk, bound(scene.window, 1.1 * measured_vtk, 4.0 / 255), name)
        io = lamina.vtkLaminaImageIO()
        self.assertTrue(io.WriteImage(ours, os.path.join(OUTPUT, f"python-{name}.png")))
        return stats

    def test_view_aligned(self):
        stats = self.check_mode("view-aligned", lambda m: m.SetSlicingModeToViewAligned())
        self.assertEqual(self.scene.mapper.GetSlicingMode(),
                         lamina.vtkTextureSliceVolumeMapper.VIEW_ALIGNED)
        self.assertEqual(stats.GetMajorAxis(), -1)

    def test_axis_aligned(self):
        stats = self.check_mode("axis-aligned", lambda m: m.SetSlicingModeToAxisAligned())
        self.assertEqual(self.scene.mapper.GetSlicingMode(),
                         lamina.vtkTextureSliceVolumeMapper.AXIS_ALIGNED)
        self.assertIn(stats.GetMajorAxis(), (0, 1, 2))
        self.assertGreater(stats.GetStacksDrawn(), 0)

    def test_automatic_slice_count(self):
        scene = self.scene
        scene.mapper.SetSlicingModeToViewAligned()
        scene.mapper.SetBlendModeToComposite()
        scene.mapper.SetSlicesPerVoxel(0.0)
        scene.mapper.SetTargetError(2e-3)
        ours = scene.render_ours()
        stats = scene.mapper.GetLastRenderStatistics()
        self.assertTrue(stats.GetSlicesChosen())
        self.assertGreater(stats.GetSlicesPerVoxel(), 0.0)
        self.assertLessEqual(stats.GetEstimatedError(), 2e-3)
        self.assertEqual(stats.GetAccumulationBits(), 32)
        e = rmse(ours, scene.reference())
        print(f"automatic: {stats.GetSlicesPerVoxel()} slices per voxel, estimate "
              f"{stats.GetEstimatedError():.3g}, RMSE against the reference {e:.3g}")
        # The target met within the estimator's accuracy (TestPreIntegration: 1.25x); measured
        # 9.52e-4 on llvmpipe (1.1x there).
        self.assertLess(e, bound(scene.window, 1.1 * 9.52e-4, 1.25 * 2e-3))
        scene.mapper.SetSlicesPerVoxel(1.0)

    def test_maximum_intensity(self):
        scene = self.scene
        scene.mapper.SetSlicingModeToViewAligned()
        scene.mapper.SetSlicesPerVoxel(2.0)
        scene.mapper.SetBlendMode(vtkVolumeMapper.MAXIMUM_INTENSITY_BLEND)
        try:
            ours = scene.render_ours()
            e = rmse(ours, scene.reference())
        finally:
            scene.mapper.SetBlendModeToComposite()
        print(f"maximum intensity: RMSE against the reference {e:.3g}")
        # Measured 4.95e-5 on llvmpipe (1.1x there); elsewhere the earlier 4e-3.
        self.assertLess(e, bound(scene.window, 1.1 * 4.95e-5, 4e-3))

    def test_bad_input_is_reported(self):
        """An input without scalars: an error naming it, nothing drawn, the next frame fine."""
        scene = self.scene
        errors = []
        mapper = lamina.vtkTextureSliceVolumeMapper()
        # An observer takes the error instead of VTK's output window; the message is kept.
        @calldata_type(VTK_STRING)
        def on_error(caller, event, message):
            errors.append(message)

        mapper.AddObserver("ErrorEvent", on_error)
        empty = type(scene.image)()
        empty.SetDimensions(4, 4, 4)
        mapper.SetInputData(empty)
        scene.volume.SetMapper(mapper)
        scene.window.Render()
        scene.volume.SetMapper(scene.mapper)
        print("reported:", errors)
        self.assertTrue(errors, "the mapper must report the input without scalars")
        self.assertIn("scalar", errors[0].lower())
        self.assertFalse(mapper.GetLastRenderStatistics().GetRendered())
        scene.mapper.SetSlicesPerVoxel(1.0)
        scene.render_ours()
        self.assertTrue(scene.mapper.GetLastRenderStatistics().GetRendered())

if __name__ == "__main__":
    unittest.main()
