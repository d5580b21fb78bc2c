# Every binding and every public name of the package has a docstring
# (issue 20, "docstrings on every binding"): the test walks the C++
# extension (_fiberdem, underscored names included: they are bindings too)
# and the package's public API, classes and their members.
import inspect

import fiberdem
from fiberdem import _fiberdem


def _text(doc):
    """The docstring without pybind11's signature lines (a binding without a
    docstring still has `name(args) -> type`)."""
    if not doc:
        return ""
    lines = [ln for ln in doc.strip().splitlines()]
    body = [ln for ln in lines if not ("(" in ln and ") ->" in ln and not ln.startswith(" "))]
    return "\n".join(body).replace("Overloaded function.", "").strip()


def _members(cls, include_private):
    for name, value in vars(cls).items():
        if name.startswith("__") or (name.startswith("_") and not include_private):
            continue
        if isinstance(value, (classmethod, staticmethod)):
            value = value.__func__
        if callable(value) or isinstance(value, property) or type(value).__name__ == "property":
            yield name, value


def _missing():
    missing = []
    # The extension: every function, class, method and property.
    for name, obj in vars(_fiberdem).items():
        if name.startswith("__") or not (callable(obj) or inspect.isclass(obj)):
            continue
        if not _text(obj.__doc__):
            missing.append(f"_fiberdem.{name}")
        if inspect.isclass(obj) and not issubclass(obj, BaseException):
            for m, v in _members(obj, include_private=True):
                if not _text(v.__doc__):
                    missing.append(f"_fiberdem.{name}.{m}")
    # The package: its public names and the public members of its classes.
    for mod in (fiberdem, fiberdem.calibrate, fiberdem.elastica):
        if not _text(mod.__doc__):
            missing.append(mod.__name__)
        names = getattr(mod, "__all__", None) or [n for n in vars(mod) if not n.startswith("_")]
        for name in names:
            obj = getattr(mod, name)
            if inspect.ismodule(obj) or not (callable(obj) or inspect.isclass(obj)):
                continue
            if getattr(obj, "__module__", mod.__name__).split(".")[0] != "fiberdem":
                continue  # imported helpers (typing, ...)
            if not _text(obj.__doc__):
                missing.append(f"{mod.__name__}.{name}")
            if inspect.isclass(obj) and not issubclass(obj, BaseException):
                for m, v in _members(obj, include_private=False):
                    if not _text(v.__doc__):
                        missing.append(f"{mod.__name__}.{name}.{m}")
    return missing


def test_every_binding_and_public_name_has_a_docstring():
    assert _missing() == []


def test_the_walk_sees_a_missing_docstring():
    # The check can fail: a class without docstrings is reported.
    class Bare:
        def method(self):
            pass

    fiberdem.Bare = Bare
    fiberdem.__all__.append("Bare")
    Bare.__module__ = "fiberdem"
    try:
        assert {"fiberdem.Bare", "fiberdem.Bare.method"} <= set(_missing())
    finally:
        fiberdem.__all__.remove("Bare")
        del fiberdem.Bare
    assert _text("f(x: int) -> int\n") == ""
    assert _text("f(x: int) -> int\n\nDoes f.\n") == "Does f."
