"""The ITK wrapping files (wrapping/*.wrap, wrapping/test/*.py) cannot be built here (Debian's ITK has no
wrapping); this keeps them in step with the C++ API: every wrapped class is declared in the header the wrapping
includes, with as many template arguments as the instantiations give, and every method the wrapping tests call
is declared by the module or its ITK base classes."""

import glob
import os
import re
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
# The headers of the module's two areas: the curvature library and the CT-colonography CAD.
INCLUDES = [os.path.join(ROOT, "include", area) for area in ("Core", "CAD")]
WRAPPING = os.path.join(ROOT, "wrapping")

# Methods the wrapping tests may call that come from ITK's own base classes (ProcessObject, ImageSource,
# Image, LightObject) rather than from this module's headers.
ITK_BASE_METHODS = {"New", "Update", "SetInput", "GetOutput", "SetOrigin", "SetSpacing", "SetDirection"}


def header_path(name):
    """Where the header `name` is among the areas' include folders (the first folder's name if nowhere)."""
    for folder in INCLUDES:
        if os.path.exists(os.path.join(folder, name)):
            return os.path.join(folder, name)
    return os.path.join(INCLUDES[0], name)


def header_text(name):
    with open(header_path(name)) as f:
        return f.read()


def class_declaration(text, name):
    """(is_template, number of template parameters, number without a default) of `class name` in text."""
    match = re.search(r"(?<![\\\w])class\s+(\w+_EXPORT\s+)?%s\b\s*[:{\n]" % name, text)
    if match is None:
        return None
    before = text[: match.start()].rstrip()
    if not before.endswith(">"):
        return False, 0, 0
    start = before.rindex("template")
    params = before[before.index("<", start) + 1 : -1]
    depth, parts, current = 0, [], ""
    for c in params:
        depth += c == "<"
        depth -= c == ">"
        if c == "," and depth == 0:
            parts.append(current)
            current = ""
        else:
            current += c
    parts.append(current)
    required = sum(1 for p in parts if "=" not in p)
    return True, len(parts), required


def top_level_arguments(text):
    depth, count = 0, 1
    for c in text:
        depth += c == "<"
        depth -= c == ">"
        count += c == "," and depth == 0
    return count


def declared_methods():
    names = set(ITK_BASE_METHODS)
    for path in [p for folder in INCLUDES for p in glob.glob(os.path.join(folder, "*.h"))]:
        text = header_text(os.path.basename(path))
        for macro, name in re.findall(r"itk(Set\w*|Get\w*|Boolean)Macro\(\s*(\w+)", text):
            if macro == "Boolean":
                names.update({name + "On", name + "Off"})
            else:
                names.add(("Set" if macro.startswith("Set") else "Get") + name)
        names.update(re.findall(r"^\s+(\w+)\(", text, flags=re.MULTILINE))
    return names


class WrappingFiles(unittest.TestCase):
    def test_classes_and_templates(self):
        checked = 0
        for wrap in sorted(glob.glob(os.path.join(WRAPPING, "*.wrap"))):
            with open(wrap) as f:
                text = f.read()
            auto_include = True
            includes = []
            # Walk the file in order: includes and the auto-include switch apply to the classes after them.
            for m in re.finditer(
                r'set\(WRAPPER_AUTO_INCLUDE_HEADERS (ON|OFF)\)|itk_wrap_include\("([\w.]+)"\)'
                r'|itk_wrap_(simple_)?class\("itk::(\w+)"[^)]*\)(?P<body>.*?itk_end_wrap_class\(\))?',
                text,
                flags=re.DOTALL,
            ):
                if m.group(1):
                    auto_include = m.group(1) == "ON"
                    continue
                if m.group(2):
                    includes.append(m.group(2))
                    continue
                simple, name = bool(m.group(3)), m.group(4)
                headers = includes + (["itk%s.h" % name] if auto_include else [])
                found = None
                for h in headers:
                    self.assertTrue(os.path.exists(header_path(h)), "%s: %s includes missing %s" % (wrap, name, h))
                    found = found or class_declaration(header_text(h), name)
                self.assertIsNotNone(found, "%s: class %s is not declared in %s" % (os.path.basename(wrap), name, headers))
                is_template, params, required = found
                self.assertEqual(simple, not is_template, "%s: %s wrapped as %s" % (wrap, name, "simple" if simple else "template"))
                for args in re.findall(r'itk_wrap_template\("[^"]*"\s+"([^"]*)"\)', m.group("body") or ""):
                    n = top_level_arguments(args)
                    self.assertTrue(required <= n <= params, "%s: %s<%s> has %d arguments, expected %d..%d" % (wrap, name, args, n, required, params))
                checked += 1
        self.assertGreaterEqual(checked, 9)

    def test_methods_called_by_the_wrapping_tests(self):
        methods = declared_methods()
        scripts = glob.glob(os.path.join(WRAPPING, "test", "*.py"))
        self.assertGreaterEqual(len(scripts), 3)
        for script in scripts:
            with open(script) as f:
                text = f.read()
            for name in re.findall(r"\.((?:Set|Get|Compute|Write)\w*)\(", text):
                self.assertTrue(name in methods, "%s calls %s, which no header declares" % (os.path.basename(script), name))
            for name in re.findall(r"New\([^)]*?(\w+)=", text):
                self.assertTrue("Set" + name in methods, "%s sets %s, which no header declares" % (os.path.basename(script), name))
        with open(os.path.join(WRAPPING, "test", "CMakeLists.txt")) as f:
            listed = set(re.findall(r"COMMAND (\w+\.py)", f.read()))
        self.assertEqual(listed, set(os.path.basename(s) for s in scripts))


if __name__ == "__main__":
    unittest.main()
