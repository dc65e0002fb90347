"""Lamina: texture-slicing direct volume rendering for VTK.

The classes of the C++ module Lamina::VolumeSlicing, wrapped by VTK's own Python wrapper
generator, with the same names, constants and methods as in C++::

    from lamina import vtkTextureSliceVolumeMapper, vtkTransferFunctionAdaptor

Import it in the Python that the VTK it was built against belongs to: Debian's
``/usr/bin/python3`` with ``python3-vtk9`` (the standalone flavour), or ParaView's ``pvpython`` /
``pvbatch`` (the plugin flavour). The wrapped module imports the ``vtkmodules`` it derives from.
"""

from .LaminaVolumeSlicing import *  # noqa: F401,F403  (every wrapped class)
from . import LaminaVolumeSlicing as _wrapped

__all__ = sorted(name for name in dir(_wrapped) if name.startswith("vtk"))

try:  # the plugin flavour: the "Slice Volume" representation (needs ParaView's Python)
    from .LaminaSliceRepresentation import *  # noqa: F401,F403
    from . import LaminaSliceRepresentation as _representation
    __all__ += sorted(name for name in dir(_representation) if name.startswith("vtk"))
except ImportError as error:
    if "LaminaSliceRepresentation" not in str(error):
        raise  # it is there but cannot load: say why
__version__ = "@LAMINA_VERSION@"


def create_render_window():
    """An offscreen render window that works here: X if a display answers, else EGL.

    vtkHeadlessRenderWindowFactory.NewRenderWindow() (C++'s CreateRenderWindow(), whose
    vtkSmartPointer VTK's wrappers cannot return); raises RuntimeError (with VTK's message
    printed) when none can be made.
    """
    window = vtkHeadlessRenderWindowFactory.NewRenderWindow()  # noqa: F405
    if window is None:
        raise RuntimeError("lamina: no render window could be made (see VTK's error above)")
    return window
