#!/usr/bin/env python3
"""The ParaView flavour's tests, run by ctest with Debian's /usr/bin/python3 (standard library only).

  standalone  pvbatch (one process) renders the wavelet with the "Slice Volume" representation;
              the standalone flavour's lamina-render (VTK 9.1, no ParaView) draws the same scene
              from the same wavelet.vti and tf.json; the two pictures must agree.
  mpi         the same scene under `mpiexec -n N pvbatch --symmetric` against the one-process
              picture; every rank must have rendered its own piece (extents logged and checked:
              N different pieces that tile the whole extent) and the composited picture must
              agree with the one-process picture.
  gui         ParaView's GUI (`paraview --script --exit` under Xvfb): its Python loads the plugin,
              the GUI offers "Slice Volume" among image data's representations, and the view
              draws the wavelet with it (the mapper checked, the picture not blank).
  pvserver    `mpiexec -n N pvserver` and a pvpython client that connects, loads the plugin on
              both sides and renders remotely: the client's picture against the one-process one.
  python      pvpython and pvbatch import Lamina's Python package (the plugin flavour's
              wrapping): a plain VTK pipeline with the mapper renders, and the "Slice Volume"
              representation's mapper is Lamina's Python class, its settings and statistics read.

Each test starts its own Xvfb (Debian's ParaView renders through GLX; -displayfd picks a free
display, so tests can run in parallel) and prints the numbers it asserts.
"""
import argparse
import json
import os
import signal
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
RENDER_SCRIPT = os.path.join(HERE, "lamina_pv_render.py")


class Xvfb:
    """An Xvfb server on a display of its own choosing, for the duration of a with-block."""

    def __enter__(self):
        read_fd, write_fd = os.pipe()
        self.process = subprocess.Popen(
            ["Xvfb", "-displayfd", str(write_fd), "-screen", "0", "1024x768x24", "-nolisten", "tcp",
             # without -noreset the server resets when its last client leaves, and a client
             # that connects during the reset is refused
             "-noreset"],
            pass_fds=(write_fd,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        os.close(write_fd)
        with os.fdopen(read_fd) as f:
            number = f.readline().strip()
        if not number:
            raise RuntimeError("Xvfb did not report a display")
        self.display = ":" + number
        return self

    def __exit__(self, *exc):
        self.process.send_signal(signal.SIGTERM)
        self.process.wait(timeout=30)


def run(cmd, env, timeout=300):
    print("+ " + " ".join(cmd), flush=True)
    proc = subprocess.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True, timeout=timeout)
    return proc.returncode, proc.stdout


def pvbatch(args, ranks, out, extra, env):
    """Runs the render script in pvbatch on `ranks` processes; returns (rank lines, summary)."""
    cmd = [args.pvbatch]
    if ranks > 1:
        cmd = [args.mpiexec, "-n", str(ranks), "--oversubscribe", args.pvbatch, "--symmetric"]
    log_dir = tempfile.mkdtemp(prefix="ranks-", dir=os.path.dirname(out))
    summary_file = os.path.join(log_dir, "summary.json")
    cmd += [RENDER_SCRIPT, "--plugin", args.plugin, "--out", out, "--mode", args.mode,
            "--blend", args.blend, "--log-dir", log_dir, "--json", summary_file] + extra
    if args.preintegration:
        cmd.append("--preintegration")
    code, output = run(cmd, env)
    pvbatch.last_output = output
    rank_lines, summary = [], None
    for name in sorted(os.listdir(log_dir)):
        with open(os.path.join(log_dir, name)) as f:
            if name == "summary.json":
                summary = json.load(f)
            else:
                rank_lines.append(json.load(f))
    if code != 0 or summary is None:
        print(output)
        raise SystemExit("pvbatch on %d rank(s) failed (exit code %d)" % (ranks, code))
    for line in sorted(rank_lines, key=lambda r: r["rank"]):
        print("rank %d of %d renders extent %s with %s in %s" % (
            line["rank"], line["ranks"], line["extent"], line["mapper"], line["representation"]))
    return rank_lines, summary


def check(name, value, bound, failures):
    ok = value <= bound
    print("%-34s %.6g (bound %.6g) %s" % (name, value, bound, "ok" if ok else "FAILED"))
    if not ok:
        failures.append(name)


def check_pictures(title, compare, args, failures):
    """The RMSE and largest difference of two pictures (compare), against the test's bounds."""
    if "error" in compare:
        raise SystemExit(compare["error"])
    print(title)
    check("RMSE", compare["rmse"], args.rmse, failures)
    check("largest difference", compare["max_abs_error"], args.max, failures)
    return failures


def check_mapper(rank_lines, ranks, failures):
    if len(rank_lines) != ranks:
        failures.append("expected %d rank lines, got %d" % (ranks, len(rank_lines)))
    for line in rank_lines:
        if line["mapper"] != "vtkTextureSliceVolumeMapper" or \
                line["representation"] != "vtkTextureSliceVolumeRepresentation":
            failures.append("rank %d rendered with %s / %s" % (
                line["rank"], line["representation"], line["mapper"]))


def write_region(work):
    """An octahedron (a closed surface, outward triangles) inside the wavelet, as ASCII .vtp."""
    c, r = (4.0, -3.0, 2.0), 22.0
    points = [(c[0] + r, c[1], c[2]), (c[0] - r, c[1], c[2]), (c[0], c[1] + r, c[2]),
              (c[0], c[1] - r, c[2]), (c[0], c[1], c[2] + r), (c[0], c[1], c[2] - r)]
    faces = [(0, 2, 4), (2, 1, 4), (1, 3, 4), (3, 0, 4), (2, 0, 5), (1, 2, 5), (3, 1, 5),
             (0, 3, 5)]
    path = os.path.join(work, "region-octahedron.vtp")
    with open(path, "w") as f:
        f.write('<?xml version="1.0"?>\n<VTKFile type="PolyData" version="0.1" '
                'byte_order="LittleEndian">\n<PolyData>\n<Piece NumberOfPoints="6" '
                'NumberOfVerts="0" NumberOfLines="0" NumberOfStrips="0" NumberOfPolys="8">\n'
                '<Points><DataArray type="Float64" NumberOfComponents="3" format="ascii">\n')
        f.write(" ".join("%g %g %g" % p for p in points))
        f.write('\n</DataArray></Points>\n<Polys>\n<DataArray type="Int64" '
                'Name="connectivity" format="ascii">\n')
        f.write(" ".join("%d %d %d" % t for t in faces))
        f.write('\n</DataArray>\n<DataArray type="Int64" Name="offsets" format="ascii">\n')
        f.write(" ".join(str(3 * (i + 1)) for i in range(len(faces))))
        f.write("\n</DataArray>\n</Polys>\n</Piece>\n</PolyData>\n</VTKFile>\n")
    return path


def region_args(args, work):
    """pvbatch's (and lamina-render's) --region FILE when the test asks for a region."""
    return ["--region", write_region(work)] if args.region else []


def test_standalone(args, env, work):
    failures = []
    pv_png = os.path.join(work, "pvbatch-1.png")
    scene = os.path.join(work, "scene")
    region = region_args(args, work)
    rank_lines, _ = pvbatch(args, 1, pv_png, ["--scene-dir", scene] + region, env)
    check_mapper(rank_lines, 1, failures)
    mapper = {"view": "slice3d", "axis": "slice2d"}[args.mode]
    blend = {"composite": "composite", "mip": "mip", "minip": "minip"}[args.blend]
    cmd = [args.lamina_render, os.path.join(scene, "wavelet.vti"), "-o",
           os.path.join(work, "standalone.png"), "--mapper", mapper, "--blend", blend,
           "--size", "256x256", "--azimuth", "30", "--elevation", "20",
           "--tf", os.path.join(scene, "tf.json"), "--opacity-unit-distance", "1",
           "--compare", pv_png, "--stats"] + (["--preintegration"] if args.preintegration else []) + \
        region
    # lamina-render through Lamina's own headless route (EGL, no X server).
    egl_env = {k: v for k, v in env.items() if k != "DISPLAY"}
    egl_env["LAMINA_WINDOW"] = "egl"
    code, output = run(cmd, egl_env)
    if code != 0:
        print(output)
        raise SystemExit("lamina-render failed (exit code %d)" % code)
    stats = json.loads(output[output.index("{"):])
    return check_pictures("standalone lamina-render (VTK 9.1) against pvbatch's Slice Volume "
                          "(ParaView 5.11, VTK 9.2):", stats["compare"], args, failures)


def test_mpi(args, env, work):
    failures = []
    one = os.path.join(work, "pvbatch-1.png")
    many = os.path.join(work, "pvbatch-%d.png" % args.ranks)
    region = region_args(args, work)
    lines_one, _ = pvbatch(args, 1, one, region, env)
    check_mapper(lines_one, 1, failures)
    lines, summary = pvbatch(args, args.ranks, many, ["--compare", one] + region, env)
    check_mapper(lines, args.ranks, failures)
    # The pieces: as many different extents as ranks, none of them the whole extent, together
    # covering every point of it (pieces share their boundary points).
    whole = lines_one[0]["extent"]
    extents = [tuple(l["extent"]) for l in lines if l["extent"] is not None]
    if len(set(extents)) != args.ranks or tuple(whole) in extents:
        failures.append("the volume was not split across the ranks: %s" % extents)
    count = lambda e: (e[1] - e[0] + 1) * (e[3] - e[2] + 1) * (e[5] - e[4] + 1)
    covered = set()
    for e in extents:
        for k in range(e[4], e[5] + 1):
            for j in range(e[2], e[3] + 1):
                covered.update((i, j, k) for i in range(e[0], e[1] + 1))
    if len(covered) != count(whole):
        failures.append("the pieces cover %d of the %d points" % (len(covered), count(whole)))
    print("pieces: %s; together %d of the whole extent's %d points" % (
        extents, len(covered), count(whole)))
    if args.expect_warning:
        # A blend mode OVER-compositing cannot give across ranks: the warning, not the picture.
        warned = args.expect_warning in pvbatch.last_output
        print("warning '%s' printed: %s" % (args.expect_warning, "yes" if warned else "NO"))
        if not warned:
            failures.append("no warning '%s'" % args.expect_warning)
        return failures
    return check_pictures("%d ranks against one process (%d lit pixels):" % (
        args.ranks, summary["compare"].get("lit_pixels", 0)), summary["compare"], args, failures)


def test_pvserver(args, env, work):
    import threading
    failures = []
    one = os.path.join(work, "pvbatch-1.png")
    lines_one, _ = pvbatch(args, 1, one, [], env)
    check_mapper(lines_one, 1, failures)
    # Port 0: pvserver binds a free port itself and keeps it bound until the client comes
    # ("Accepting connection(s): host:port" names it), so no other process can take it between
    # a choice made here and pvserver's bind.
    server_cmd = [args.mpiexec, "-n", str(args.ranks), "--oversubscribe", args.pvserver,
                  "--server-port=0"]
    print("+ " + " ".join(server_cmd), flush=True)
    server = subprocess.Popen(server_cmd, env=env, stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, text=True)
    server_output, ready, bound = [], threading.Event(), []

    def read_server():
        for line in server.stdout:
            server_output.append(line)
            if "Accepting connection" in line:
                bound.append(int(line.strip().rsplit(":", 1)[1]))
                ready.set()
        ready.set()
    threading.Thread(target=read_server, daemon=True).start()
    try:
        if not ready.wait(120) or server.poll() is not None or not bound:
            print("".join(server_output))
            raise SystemExit("pvserver did not start")
        port = bound[0]
        client_png = os.path.join(work, "pvserver-%d.png" % args.ranks)
        summary_file = os.path.join(work, "client-summary.json")
        cmd = [args.pvpython, RENDER_SCRIPT, "--connect", "localhost:%d" % port, "--plugin",
               args.plugin, "--out", client_png, "--mode", args.mode, "--blend", args.blend,
               "--compare", one, "--json", summary_file]
        code, output = run(cmd, env)
        if code != 0 or not os.path.exists(summary_file):
            print(output)
            raise SystemExit("the pvpython client failed (exit code %d)" % code)
        with open(summary_file) as f:
            summary = json.load(f)
    finally:
        try:
            server.wait(timeout=60)  # a pvserver without --multi-clients exits with its client
        except subprocess.TimeoutExpired:
            server.kill()
    if summary["ranks"] != args.ranks:
        failures.append("the server reports %d data partitions, not %d" % (summary["ranks"], args.ranks))
    return check_pictures("pvserver on %d ranks (%d data partitions) + pvpython client against "
                          "one pvbatch process:" % (args.ranks, summary["ranks"]),
                          summary["compare"], args, failures)


def test_gui(args, env, work):
    failures = []
    out = os.path.join(work, "gui.json")
    if os.path.exists(out):
        os.remove(out)
    # A home of its own and --dr: no user settings, no crash-recovery or welcome dialog that
    # would wait for a click.
    home = tempfile.mkdtemp(prefix="gui-home-", dir=work)
    gui_env = dict(env, LAMINA_PV_GUI_OUT=out, LAMINA_PV_PLUGIN=args.plugin, HOME=home,
                   XDG_CONFIG_HOME=os.path.join(home, ".config"), XDG_RUNTIME_DIR=home)
    try:
        code, output = run([args.paraview, "--dr", "--script=" +
                            os.path.join(HERE, "lamina_pv_gui.py"), "--exit"], gui_env,
                           timeout=180)
    except subprocess.TimeoutExpired:
        raise SystemExit("the GUI did not exit within 180 s")
    if not os.path.exists(out):
        print(output)
        raise SystemExit("the GUI did not run the script (exit code %d)" % code)
    with open(out) as f:
        seen = json.load(f)
    print("the GUI offers: %s" % ", ".join(seen["types"]))
    print("drawn with %s / %s, blend %s; %d of %d pixels differ from the background" % (
        seen["class"], seen["mapper"], seen["blend"], seen["changed_pixels"], seen["pixels"]))
    if "Slice Volume" not in seen["types"] or seen["representation"] != "Slice Volume":
        failures.append("the GUI does not offer Slice Volume")
    if seen["class"] != "vtkTextureSliceVolumeRepresentation" or \
            seen["mapper"] != "vtkTextureSliceVolumeMapper":
        failures.append("drawn with %s / %s" % (seen["class"], seen["mapper"]))
    if seen["changed_pixels"] < seen["pixels"] // 10:
        failures.append("the view shows almost nothing")
    return failures


def test_python(args, env, work):
    failures = []
    if not args.python_site:
        raise SystemExit("the python test needs --python-site")
    for tool in (args.pvpython, args.pvbatch):
        name = os.path.basename(tool)
        out = os.path.join(work, name + ".json")
        if os.path.exists(out):
            os.remove(out)
        py_env = dict(env, LAMINA_PV_PYTHON_OUT=out, LAMINA_PV_PLUGIN=args.plugin,
                      LAMINA_PV_EXECUTABLE=tool,
                      PYTHONPATH=os.pathsep.join([args.python_site, env.get("PYTHONPATH", "")]))
        code, output = run([tool, os.path.join(HERE, "lamina_pv_python.py")], py_env, timeout=180)
        if not os.path.exists(out):
            print(output)
            failures.append("%s did not finish the script (exit code %d)" % (name, code))
            continue
        with open(out) as f:
            seen = json.load(f)
        print("%s: lamina from %s, %d classes" % (name, seen["lamina_file"], len(seen["classes"])))
        print("  VTK pipeline: rendered %s, %d slices, largest alpha %.3f" % (
            seen["vtk"]["rendered"], seen["vtk"]["slices"], seen["vtk"]["alpha_max"]))
        plugin = seen["plugin"]
        print("  Slice Volume: %s, mapper as Python type %s, %g slices per voxel, rendered %s, "
              "%d slices" % (plugin["representation"], plugin["python_type"],
                             plugin["slices_per_voxel"], plugin["rendered"], plugin["slices"]))
        if not seen["lamina_file"].startswith(os.path.abspath(args.python_site)):
            failures.append("%s imported lamina from %s" % (name, seen["lamina_file"]))
        for cls in ("vtkTextureSliceVolumeMapper", "vtkTransferFunctionAdaptor",
                    "vtkTextureSliceRenderStatistics"):
            if cls not in seen["classes"]:
                failures.append("%s: lamina lacks %s" % (name, cls))
        if not seen["vtk"]["rendered"] or seen["vtk"]["slices"] < 32 or \
                seen["vtk"]["alpha_max"] < 0.2:
            failures.append("%s: the VTK pipeline drew nothing" % name)
        if not plugin["is_lamina"] or plugin["python_type"] != "vtkTextureSliceVolumeMapper":
            failures.append("%s: the representation's mapper is %s in Python" % (
                name, plugin["python_type"]))
        if plugin["slices_per_voxel"] != 3.0 or not plugin["rendered"] or plugin["slices"] < 32:
            failures.append("%s: the representation's settings or statistics are wrong" % name)
        settings = seen.get("settings")
        if not settings:
            failures.append("%s: the settings check did not run" % name)
            continue
        missing = set(settings["set"]) - set(settings["reached"])
        if missing:
            failures.append("%s: no check of %s" % (name, ", ".join(sorted(missing))))
        for prop, r in sorted(settings["reached"].items()):
            ok = abs(r["seen"] - r["expected"]) <= 1e-9 * max(1.0, abs(r["expected"]))
            print("  %s: %s %s (set %s)" % (prop, "reached" if ok else "LOST", r["seen"],
                                            r["expected"]))
            if not ok:
                failures.append("%s: %s did not reach the mapper (%s, not %s)" % (
                    name, prop, r["seen"], r["expected"]))
        if not settings["rendered"] or settings["stacks_drawn"] < 1 or \
                settings["slice_reduction"] != 1.0:
            failures.append("%s: the frame with every setting changed was not drawn with them "
                            "(rendered %s, %d stacks, slice reduction %g)" % (
                                name, settings["rendered"], settings["stacks_drawn"],
                                settings["slice_reduction"]))
        t2 = seen.get("transfer2d")
        print("  UseTransfer2D: %s" % t2)
        if not t2 or t2["mode"] != 1 or not t2["image"] or not t2["rendered"] or \
                t2["slices"] < 1 or t2["mode_after_off"] != 0 or \
                "UseGradientForTransfer2D off" not in t2["second_array_warning"]:
            failures.append("%s: UseTransfer2D did not reach the mapper's property as a 2D "
                            "transfer function drawn, and back off (%s)" % (name, t2))
    return failures


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("test", choices=["standalone", "mpi", "pvserver", "gui", "python"])
    parser.add_argument("--pvbatch", required=True)
    parser.add_argument("--mpiexec", default="mpiexec")
    parser.add_argument("--pvserver", help="pvserver (the pvserver test)")
    parser.add_argument("--pvpython", help="pvpython (the pvserver test's client)")
    parser.add_argument("--paraview", help="the GUI (the gui test)")
    parser.add_argument("--plugin", required=True)
    parser.add_argument("--lamina-render", help="the standalone flavour's lamina-render")
    parser.add_argument("--mode", choices=["view", "axis"], default="view")
    parser.add_argument("--blend", choices=["composite", "mip", "minip"], default="composite")
    parser.add_argument("--preintegration", action="store_true",
                        help="pre-integrated transfer function on both sides")
    parser.add_argument("--region", action="store_true",
                        help="standalone, mpi: an octahedron as the region of interest")
    parser.add_argument("--ranks", type=int, default=2)
    parser.add_argument("--rmse", type=float, default=0.0, help="bound on the RMSE")
    parser.add_argument("--max", type=float, default=0.0, help="bound on the largest difference")
    parser.add_argument("--expect-warning", metavar="TEXT",
                        help="mpi: expect this warning instead of comparing the pictures")
    parser.add_argument("--python-site", help="where the plugin flavour's lamina package is")
    parser.add_argument("--work", help="folder for the images (default: a temporary one)")
    args = parser.parse_args()

    env = dict(os.environ)
    # Open MPI refuses to start as root unless told; CI machines run as root.
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    work = args.work or tempfile.mkdtemp(prefix="lamina-pv-")
    os.makedirs(work, exist_ok=True)
    with Xvfb() as x:
        env["DISPLAY"] = x.display
        test = {"standalone": test_standalone, "mpi": test_mpi, "pvserver": test_pvserver,
                "gui": test_gui, "python": test_python}
        failures = test[args.test](args, env, work)
    print("images in " + work)
    if failures:
        print("FAILED: " + "; ".join(failures))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
