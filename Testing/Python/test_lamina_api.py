"""The wrapped names against the C++ headers, one to one.

Every public class of Lamina::VolumeSlicing (the headers Module/CMakeLists.txt lists) is in the
`lamina` package; in each, the public methods its header declares (written out or made by VTK's
Set/Get/Boolean/Clamp/Vector/String/Object/Type macros) and the enumerators and named enums are
the class's own Python attributes, and nothing else is. What VTK's wrapper generator cannot
take (and so leaves out) is listed in NOT_WRAPPABLE with the reason; a name listed there that
appears in Python fails the test too. Run by ctest with LAMINA_SOURCE_DIR set.
"""
import os
import re
import unittest

import lamina

SOURCE = os.environ.get("LAMINA_SOURCE_DIR",
                        os.path.join(os.path.dirname(__file__), os.pardir, os.pardir))

# (class, name): why VTK's Python wrapper (9.1/9.2) leaves it out.
NOT_WRAPPABLE = {
    ("*", "New"): "the wrapper makes the constructor from it; New itself is not an attribute",
    ("*", "PrintSelf"): "takes an ostream& (Python has Print() from vtkObjectBase)",
    ("vtkHeadlessRenderWindowFactory", "CreateRenderWindow"):
        "returns a vtkSmartPointer (VTK_WRAPEXCLUDE); Python has NewRenderWindow",
    ("vtkHeadlessRenderWindowFactory", "CaptureRGBA"):
        "returns a vtkSmartPointer (VTK_WRAPEXCLUDE); Python has CaptureRGBAInto",
    ("vtkLaminaImageIO", "ReadImage"):
        "returns a vtkSmartPointer (VTK_WRAPEXCLUDE); Python has ReadImageInto",
    ("vtkScalarTextureEncoder", "GetTexels"): "returns a std::vector<std::uint8_t>&",
    ("vtkTextureSliceBrickCache", "SetSource"): "takes an array of encoder pointers",
    ("vtkVolumeBrickLayout", "GetBrickBox"): "returns the nested struct Box",
    ("vtkVolumeBrickLayout", "GetBlockBox"): "returns the nested struct Box",
    ("vtkVolumeBrickLayout", "GetOrderedRegions"): "fills a std::vector of the nested Region",
    ("vtkVolumeBrickLayout", "Classify"): "takes a std::function predicate",
}


def header_classes():
    """The public headers, from the module's own list."""
    with open(os.path.join(SOURCE, "Module", "CMakeLists.txt")) as f:
        text = f.read()
    classes = {}
    for folder, var in (("Filters", "lamina_filters_classes"),
                        ("Rendering", "lamina_rendering_classes")):
        body = re.search(r"set\(%s\s+([^)]*)\)" % var, text).group(1)
        for name in body.split():
            classes[name] = os.path.join(SOURCE, folder, name + ".h")
    return classes


def strip_comments(text):
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    text = re.sub(r"//[^\n]*", " ", text)
    return re.sub(r'"(?:\\.|[^"\\])*"', '""', text)


MACROS = {
    "vtkSetMacro": ["Set{}"], "vtkGetMacro": ["Get{}"],
    "vtkSetClampMacro": ["Set{}", "Get{}MinValue", "Get{}MaxValue"],
    "vtkBooleanMacro": ["{}On", "{}Off"],
    "vtkSetStringMacro": ["Set{}"], "vtkGetStringMacro": ["Get{}"],
    "vtkSetObjectMacro": ["Set{}"], "vtkGetObjectMacro": ["Get{}"],
    "vtkSetSmartPointerMacro": ["Set{}"], "vtkGetSmartPointerMacro": ["Get{}"],
    "vtkSetVector2Macro": ["Set{}"], "vtkGetVector2Macro": ["Get{}"],
    "vtkSetVector3Macro": ["Set{}"], "vtkGetVector3Macro": ["Get{}"],
    "vtkSetVector4Macro": ["Set{}"], "vtkGetVector4Macro": ["Get{}"],
    "vtkSetVector6Macro": ["Set{}"], "vtkGetVector6Macro": ["Get{}"],
    "vtkGetVectorMacro": ["Get{}"],
}
TYPE_MACRO = ["IsTypeOf", "IsA", "SafeDownCast", "NewInstance", "GetNumberOfGenerationsFromBase",
              "GetNumberOfGenerationsFromBaseType"]
KEYWORDS = {"if", "for", "while", "return", "switch", "sizeof", "static_cast", "operator",
            "decltype", "const_cast", "reinterpret_cast", "dynamic_cast"}


def public_names(path, cls):
    """The names `cls`'s public section declares."""
    with open(path) as f:
        text = strip_comments(f.read())
    start = re.search(r"class\s+\w+\s+%s\s*(?::[^{]*)?\{" % cls, text)
    assert start, f"{path}: class {cls} not found"
    i, depth, access = start.end(), 1, "private"
    statement, names = "", set()

    def take(stmt, body=None):
        nonlocal access
        parts = re.split(r"\b(public|protected|private)\s*:(?!:)", stmt)
        for k, part in enumerate(parts):
            if part in ("public", "protected", "private") and k % 2 == 1:
                access = part
                continue
            if access != "public" or not part.strip():
                continue
            s = " ".join(part.split())
            m = re.match(r"(vtk\w+Macro)\s*\(\s*(\w+)", s)
            if m:
                if m.group(1) == "vtkTypeMacro":
                    names.update(TYPE_MACRO)
                elif m.group(1) in MACROS:
                    names.update(f.format(m.group(2)) for f in MACROS[m.group(1)])
                continue
            m = re.match(r"enum\s+(?:class\s+)?(\w+)?", s)
            if m and body is not None:
                if m.group(1):
                    names.add(m.group(1))
                for item in body.split(","):
                    item = item.strip()
                    if item:
                        names.add(re.match(r"(\w+)", item).group(1))
                continue
            if s.startswith(("using ", "typedef ", "friend ", "struct ", "class ", "template")):
                continue
            m = re.search(r"(~?\w+)\s*\(", s)
            if m and m.group(1) not in KEYWORDS and not m.group(1).startswith("~") \
                    and m.group(1) != cls and "operator" not in s.split("(")[0]:
                names.add(m.group(1))

    while i < len(text) and depth > 0:
        c = text[i]
        if c == "{":
            # A body: of a function (declaration head in `statement`) or of an enum/struct.
            j, d = i + 1, 1
            while d > 0:
                d += {"{": 1, "}": -1}.get(text[j], 0)
                j += 1
            take(statement, text[i + 1:j - 1])
            statement = ""
            i = j
            continue
        if c == "}":
            depth -= 1
        elif c == ";":
            if statement.strip():
                take(statement)
            statement = ""
        else:
            statement += c
        i += 1
    return names


def python_names(cls):
    return {n for n in vars(cls) if not n.startswith("__")}


class ApiTest(unittest.TestCase):
    def test_every_class_is_wrapped(self):
        classes = header_classes()
        self.assertGreaterEqual(len(classes), 15)
        for name in classes:
            self.assertTrue(hasattr(lamina, name), f"lamina.{name} is missing")
            self.assertIn(name, lamina.__all__)
        extra = {n for n in lamina.__all__ if n not in classes}
        self.assertFalse(extra, f"wrapped classes the headers do not list: {sorted(extra)}")

    def test_names_match_the_headers(self):
        for name, path in sorted(header_classes().items()):
            cls = getattr(lamina, name)
            declared = public_names(path, name)
            skipped = {n for (c, n) in NOT_WRAPPABLE if c in ("*", name)}
            wrapped = python_names(cls)
            with self.subTest(cls=name):
                self.assertFalse(declared - skipped - wrapped,
                                 f"{name}: declared in the header, not in Python")
                self.assertFalse(wrapped - declared,
                                 f"{name}: in Python, not declared in the header")
                self.assertFalse((skipped & declared) & wrapped,
                                 f"{name}: listed as not wrappable, yet wrapped")
            print(f"{name}: {len(wrapped)} names, {len(declared & skipped)} not wrappable")

    def test_constants_are_the_cpp_values(self):
        m = lamina.vtkTextureSliceVolumeMapper
        self.assertEqual((m.AXIS_ALIGNED, m.VIEW_ALIGNED), (0, 1))
        r = lamina.vtkHeadlessRenderWindowFactory
        self.assertEqual((r.ROUTE_AUTO, r.ROUTE_X, r.ROUTE_EGL), (0, 1, 2))
        self.assertEqual(r.GetRouteName(r.ROUTE_EGL), "egl")

    def test_set_get_round_trip(self):
        mapper = lamina.vtkTextureSliceVolumeMapper()
        mapper.SetSlicesPerVoxel(3.5)
        self.assertEqual(mapper.GetSlicesPerVoxel(), 3.5)
        mapper.SetTargetError(1e-3)
        self.assertAlmostEqual(mapper.GetTargetError(), 1e-3)
        mapper.PreIntegrationOn()
        self.assertTrue(mapper.GetPreIntegration())
        adaptor = lamina.vtkTransferFunctionAdaptor()
        adaptor.SetPreIntegrationTableSize(1)  # clamped, as in C++
        self.assertEqual(adaptor.GetPreIntegrationTableSize(),
                         adaptor.GetPreIntegrationTableSizeMinValue())
        from vtkmodules.vtkRenderingVolume import vtkVolumeMapper
        self.assertIsInstance(mapper, vtkVolumeMapper)

    def test_arrays_come_back_whole(self):
        """Pointer returns carry their sizes (VTK_SIZEHINT): tuples of the C++ lengths."""
        from lamina_test_support import ramp_property
        prop = ramp_property(0.0, 1.0, 0.5)
        adaptor = lamina.vtkTransferFunctionAdaptor()
        adaptor.SetVolumeProperty(prop)
        adaptor.SetPreIntegration(True)
        adaptor.SetPreIntegrationTableSize(16)
        self.assertTrue(adaptor.Update())
        table = adaptor.GetTable()
        self.assertEqual(len(table), 4 * adaptor.GetTableSize())
        self.assertEqual(table[:4], (0.0, 0.0, 0.0, 0.0))  # opacity 0 at the first node
        rgba = [0.0] * 4
        adaptor.MapScalar(1.0, rgba)
        self.assertAlmostEqual(table[-1], rgba[3], places=6)  # the last node
        pre = adaptor.GetPreIntegratedTable()
        self.assertEqual(len(pre), 4 * 16 * 16)
        # The diagonal entry (i, i) is the opacity-corrected sample of node i.
        self.assertAlmostEqual(pre[4 * (15 * 16 + 15) + 3], table[-1], places=3)


if __name__ == "__main__":
    unittest.main()
