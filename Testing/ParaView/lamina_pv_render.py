"""Renders VTK's wavelet with Lamina's "Slice Volume" representation in pvbatch.

Run by lamina_pv_test.py, in one process, under ``mpiexec -n N pvbatch --symmetric`` (every
rank runs this script; ParaView splits the wavelet into one piece per rank and composites the
ranks' pictures in visibility order), or in pvpython as the client of ``mpiexec -n N pvserver``
(--connect). Each rank prints one line

    LAMINA-RANK {"rank": r, "ranks": n, "extent": [...], "mapper": "..."}

with the extent of the image its representation's mapper renders, so the caller can see the data
really was distributed. Rank 0 writes the screenshot and, with --json, a summary (and, with
--compare, the RMSE and largest difference against another PNG, in [0,1] units over RGB).
With --scene-dir, the wavelet (wavelet.vti) and the transfer functions (tf.json, ParaView's
colour-map JSON) are written for lamina-render to draw the same scene standalone.
"""
import argparse
import json
import os
import sys

from paraview.simple import *  # noqa: F401,F403 (pvbatch's scripting API)
from paraview import servermanager

# The scene: the wavelet over [-R, R-1]^3 (64^3 by default) and a colour/opacity map over its
# range, absolute values, so lamina-render can read the same map.
RGB_POINTS = [37.35, 0.0, 0.0, 1.0,
              120.0, 0.0, 1.0, 1.0,
              180.0, 0.0, 1.0, 0.0,
              276.8, 1.0, 0.0, 0.0]
OPACITY_POINTS = [37.35, 0.0, 0.5, 0.0,
                  130.0, 0.02, 0.5, 0.0,
                  200.0, 0.15, 0.5, 0.0,
                  276.8, 0.4, 0.5, 0.0]
BLENDS = {"composite": "Composite", "mip": "Maximum Intensity", "minip": "Minimum Intensity"}
MODES = {"view": "View-aligned 3D", "axis": "Axis-aligned 2D"}


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--plugin", required=True, help="LaminaSlicing.so")
    parser.add_argument("--out", required=True, help="screenshot (.png)")
    parser.add_argument("--mode", choices=sorted(MODES), default="view")
    parser.add_argument("--blend", choices=sorted(BLENDS), default="composite")
    parser.add_argument("--preintegration", action="store_true", help="PreIntegration on")
    parser.add_argument("--size", type=int, default=256)
    parser.add_argument("--half-width", type=int, default=32, help="wavelet extent [-R, R-1]")
    parser.add_argument("--azimuth", type=float, default=30.0)
    parser.add_argument("--elevation", type=float, default=20.0)
    parser.add_argument("--scene-dir", help="write wavelet.vti and tf.json here")
    parser.add_argument("--compare", help="PNG to compare the screenshot with (rank 0)")
    parser.add_argument("--json", help="summary JSON (rank 0)")
    parser.add_argument("--log-dir", help="each rank writes rank-<r>.json (what it rendered) here")
    parser.add_argument("--connect", metavar="HOST:PORT",
                        help="run as a pvpython client of a pvserver (its ranks render)")
    parser.add_argument("--region", help="a region of interest (.vtp or .vtu) for the "
                        "representation's RegionOfInterest input")
    parser.add_argument("--representation", default="Slice Volume",
                        help="'Volume' draws ParaView's own volume representation instead")
    args = parser.parse_args()

    if args.connect:
        # Client of a pvserver: the plugin is loaded on both sides (the client needs its XML,
        # the server ranks its classes); the data and the rendering stay on the server's ranks.
        host, port = args.connect.rsplit(":", 1)
        Connect(host, int(port))
        LoadPlugin(args.plugin, remote=False, ns=globals())
        LoadPlugin(args.plugin, remote=True, ns=globals())
        rank, ranks = 0, servermanager.ActiveConnection.GetNumberOfDataPartitions()
    else:
        pm = servermanager.vtkProcessModule.GetProcessModule()
        rank, ranks = pm.GetPartitionId(), pm.GetNumberOfLocalPartitions()
        LoadPlugin(args.plugin, remote=False, ns=globals())

    r = args.half_width
    wavelet = Wavelet()
    wavelet.WholeExtent = [-r, r - 1, -r, r - 1, -r, r - 1]

    view = CreateView("RenderView")
    view.ViewSize = [args.size, args.size]
    view.OrientationAxesVisibility = 0
    view.UseColorPaletteForBackground = 0
    view.Background = [0.0, 0.0, 0.0]

    display = Show(wavelet, view)
    ColorBy(display, ("POINTS", "RTData"))
    display.SetRepresentationType(args.representation)
    if args.representation == "Slice Volume":
        display.SlicingMode = MODES[args.mode]
        display.SliceBlendMode = BLENDS[args.blend]
        display.PreIntegration = 1 if args.preintegration else 0
    region = None
    if args.region:
        # A reader in the pipeline, the representation's second input: under MPI each rank reads
        # its piece of the file (here rank 0 all of it) and the representation gathers them.
        reader = XMLPolyDataReader if args.region.endswith(".vtp") else XMLUnstructuredGridReader
        region = reader(FileName=[args.region])
        display.RegionOfInterest = region
    display.SlicesPerVoxel = 1.0
    display.ScalarOpacityUnitDistance = 1.0
    display.InterpolationType = "Linear"

    lut = GetColorTransferFunction("RTData")
    lut.ColorSpace = "RGB"
    lut.Discretize = 0
    lut.AutomaticRescaleRangeMode = "Never"
    lut.RGBPoints = RGB_POINTS
    pwf = GetOpacityTransferFunction("RTData")
    pwf.AllowDuplicateScalars = 1
    pwf.Points = OPACITY_POINTS

    view.ResetCamera(False)
    camera = GetActiveCamera()
    camera.Azimuth(args.azimuth)
    camera.Elevation(args.elevation)
    camera.OrthogonalizeViewUp()
    Render(view)

    # What this rank's mapper drew: the representation is the composite representation's
    # active one ("Slice Volume"); its actor's mapper holds the piece this rank renders. (A
    # client has no data: the server's ranks hold it.)
    if not args.connect:
        log_rank(args, display, rank, ranks)

    SaveScreenshot(args.out, view, ImageResolution=[args.size, args.size],
                   TransparentBackground=0)

    if rank == 0 and args.scene_dir:
        os.makedirs(args.scene_dir, exist_ok=True)
        SaveData(os.path.join(args.scene_dir, "wavelet.vti"), proxy=wavelet)
        with open(os.path.join(args.scene_dir, "tf.json"), "w") as f:
            json.dump([{"Name": "lamina-pv-test", "ColorSpace": "RGB",
                        "RGBPoints": RGB_POINTS, "Points": OPACITY_POINTS}], f)

    if rank == 0:
        summary = {"ranks": ranks, "image": args.out, "mode": args.mode, "blend": args.blend}
        if args.compare:
            summary["compare"] = compare_png(args.out, args.compare)
        if args.json:
            with open(args.json, "w") as f:
                json.dump(summary, f)
        print("LAMINA-SUMMARY " + json.dumps(summary), flush=True)

    # Proxies made inside a function outlive the session at interpreter exit unless deleted
    # here, and the render view's destructor then makes a dead GLX context current (an X error
    # that exits pvbatch with 1).
    Delete(display)
    Delete(view)
    if region is not None:
        Delete(region)
    Delete(wavelet)
    if args.connect:
        Disconnect()


def log_rank(args, display, rank, ranks):
    rep = display.GetClientSideObject().GetActiveRepresentation()
    mapper = rep.GetActor().GetMapper()
    piece = mapper.GetInputDataObject(0, 0) if mapper is not None else None
    line = {"rank": rank, "ranks": ranks,
            "extent": list(piece.GetExtent()) if piece is not None else None,
            "bounds": list(piece.GetBounds()) if piece is not None else None,
            "mapper": mapper.GetClassName() if mapper is not None else None,
            "representation": rep.GetClassName()}
    print("LAMINA-RANK " + json.dumps(line), flush=True)
    if args.log_dir:
        # One file per rank: the ranks' stdout lines may interleave.
        with open(os.path.join(args.log_dir, "rank-%d.json" % rank), "w") as f:
            json.dump(line, f)


def compare_png(path_a, path_b):
    """RMSE and largest difference of two RGB(A) PNGs over RGB, in [0,1] units."""
    from vtkmodules.vtkIOImage import vtkPNGReader
    from vtkmodules.util.numpy_support import vtk_to_numpy

    def read(path):
        reader = vtkPNGReader()
        reader.SetFileName(path)
        reader.Update()
        image = reader.GetOutput()
        pixels = vtk_to_numpy(image.GetPointData().GetScalars()).astype("float64") / 255.0
        return image.GetDimensions(), pixels[:, :3]

    dims_a, a = read(path_a)
    dims_b, b = read(path_b)
    if dims_a != dims_b:
        return {"error": "sizes differ: %s and %s" % (dims_a, dims_b)}
    diff = a - b
    return {"rmse": float((diff ** 2).mean() ** 0.5), "max_abs_error": float(abs(diff).max()),
            "lit_pixels": int((a.max(axis=1) > 0.02).sum())}


if __name__ == "__main__":
    # Not sys.exit(): under `pvbatch --symmetric` that ends a rank without MPI_Finalize and
    # mpiexec reports the job as failed. A failure raises, which pvbatch reports as exit code 1.
    main()
