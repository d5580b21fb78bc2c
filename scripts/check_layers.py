#!/usr/bin/env python3
"""Check that dem/src includes only downward (docs/architecture.md, "Libraries").

Every folder of dem/src is one library (dem/CMakeLists.txt). A file of a
folder may include headers of its own folder and of the folders it depends
on (directly or through others), never one above it or beside it. Public
headers (dem/include/fiberdem/...) belong to the folder that implements them
(PUBLIC_OWNER below) and are checked the same way, both as includers and as
included. Also fails when an app, calibration/ or dem/python source includes
an internal header (a path under dem/src), or when a header or folder is not
in the tables (so that a new one is placed on purpose).

Usage: scripts/check_layers.py [SOURCE_ROOT]   (exit 0: clean, 1: violations)
"""
import pathlib
import re
import sys

# The library graph: each folder and the folders it may include directly.
DEPS = {
    "version": [],
    "contact": [],
    "neighbor": [],
    "model": ["contact", "neighbor"],
    "prescribe": ["model"],
    "engine": ["prescribe", "neighbor", "contact", "model"],
    "output": ["engine"],
    "io": ["output", "engine", "model", "version"],
    "observe": ["io", "output", "engine"],
    "verify": ["observe", "io", "engine"],
}

# Public headers that are not named after their folder: the folder that owns them.
PUBLIC_OWNER = {
    "fiberdem/simulation.hpp": "engine",
    "fiberdem/contact_records.hpp": "engine",  # engine/contact_records.cpp
    "fiberdem/runner.hpp": "observe",
    "fiberdem/observer.hpp": "observe",
    "fiberdem/io/output.hpp": "output",
    "fiberdem/resources.hpp": "output",
    "fiberdem/verify.hpp": "verify",
    "fiberdem/version.hpp": "version",
    # header-only analytic reference (Kirchhoff elastica), used by verify and fem_reference
    "fiberdem/elastica.hpp": "model",
}

INCLUDE = re.compile(r'^\s*#\s*include\s*"([^"]+)"', re.M)


def closure(folder):
    seen, stack = set(), [folder]
    while stack:
        f = stack.pop()
        if f in seen:
            continue
        seen.add(f)
        stack.extend(DEPS[f])
    return seen


def owner(header):
    """Folder that owns an include path, or None for a non-DEM header."""
    if header in PUBLIC_OWNER:
        return PUBLIC_OWNER[header]
    parts = header.split("/")
    if parts[0] == "fiberdem" and len(parts) >= 3:
        return parts[1] if parts[1] in DEPS else "?"
    if len(parts) >= 2 and parts[0] in DEPS:
        return parts[0]
    if parts[0] == "fiberdem":
        return "?"
    return None


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).parent.parent)
    src, inc = root / "dem" / "src", root / "dem" / "include"
    errors = []
    files = []
    for p in sorted(src.rglob("*.[ch]pp")):
        rel = p.relative_to(src)
        folder = rel.parts[0] if len(rel.parts) > 1 else "version"
        files.append((p, folder))
    for p in sorted(inc.rglob("*.hpp")):
        h = p.relative_to(inc).as_posix()
        if h.startswith("fiberdem/calibration/"):
            continue
        o = owner(h)
        if o in (None, "?"):
            errors.append(f"{p.relative_to(root)}: public header without an owning folder (add it to PUBLIC_OWNER)")
            continue
        files.append((p, o))
    for folder in {f for _, f in files}:
        if folder not in DEPS:
            errors.append(f"dem/src/{folder}: folder not in the library graph (add it to DEPS)")
    for p, folder in files:
        if folder not in DEPS:
            continue
        allowed = closure(folder)
        text = p.read_text(encoding="utf-8")
        for m in INCLUDE.finditer(text):
            h = m.group(1)
            o = owner(h)
            if o is None:
                continue
            line = text.count("\n", 0, m.start()) + 1
            if o == "?":
                errors.append(f"{p.relative_to(root)}:{line}: \"{h}\": header of no known folder")
            elif o not in allowed:
                errors.append(f"{p.relative_to(root)}:{line}: \"{h}\" ({o}) is not below {folder} "
                              f"(it may include: {', '.join(sorted(allowed))})")
    # The apps, calibration and the Python module use the public API only.
    for d in ("dem/app", "calibration", "dem/python/src"):
        for p in sorted((root / d).rglob("*.[ch]pp")):
            text = p.read_text(encoding="utf-8")
            for m in INCLUDE.finditer(text):
                h = m.group(1)
                if h.split("/")[0] in DEPS and (src / h).exists():
                    line = text.count("\n", 0, m.start()) + 1
                    errors.append(f"{p.relative_to(root)}:{line}: \"{h}\" is internal (dem/src); "
                                  f"use or add a header in dem/include")
    for e in errors:
        print(e)
    print(f"check_layers: {len(files)} files, {len(errors)} violation(s)")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
