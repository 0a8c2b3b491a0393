"""The type stubs (proctex/_proctex.pyi) describe the native module as it
is: the same names, classes, methods and properties; and the public API has
docstrings and annotations for editors."""

from __future__ import annotations

import ast
import inspect
import pathlib

import proctex
import proctex.dask
import proctex.noise
from proctex import _proctex

STUB = pathlib.Path(proctex.__file__).with_name("_proctex.pyi")


def stub_names():
    tree = ast.parse(STUB.read_text())
    top, classes = set(), {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            top.add(node.name)
        elif isinstance(node, ast.AnnAssign):
            top.add(node.target.id)
        if isinstance(node, ast.ClassDef):
            members = set()
            for m in node.body:
                if isinstance(m, ast.FunctionDef):
                    members.add(m.name)
                elif isinstance(m, ast.AnnAssign):
                    members.add(m.target.id)
            classes[node.name] = members - {"__init__"}
    return top, classes


def test_the_stub_is_installed_with_py_typed():
    assert STUB.is_file() and STUB.with_name("py.typed").is_file()


def test_the_stub_lists_exactly_the_native_names():
    top, classes = stub_names()
    native = {n for n in dir(_proctex) if not n.startswith("_")}
    assert top == native


def test_the_stub_classes_list_exactly_their_members():
    _, classes = stub_names()
    for name, members in classes.items():
        cls = getattr(_proctex, name)
        if issubclass(cls, BaseException):
            # Attributes set on each instance when raised.
            e = None
            try:
                proctex.Texture.from_toml("version = 1\noutput = 3\n")
            except proctex.DescriptionError as err:
                e = err
            assert e is not None and all(hasattr(e, m) for m in members), members
            if name == "DescriptionError":
                assert members <= {"problems", "report", "file"}
                assert all(hasattr(e.problems[0], m) for m in classes["Problem"])
            continue
        own = {n for n in dir(cls) if not n.startswith("_")} - set(dir(object))
        assert own == members, (name, own ^ members)


def test_the_public_api_is_documented_and_annotated():
    for mod in (proctex, proctex.noise, proctex.dask):
        assert mod.__doc__
        for name in mod.__all__:
            obj = getattr(mod, name)
            if inspect.isfunction(obj) or inspect.isclass(obj):
                assert obj.__doc__, f"{mod.__name__}.{name} has no docstring"
            if inspect.isfunction(obj):
                sig = inspect.signature(obj)
                assert sig.return_annotation is not inspect.Signature.empty, f"{mod.__name__}.{name}"
    for name, member in vars(proctex.Texture).items():
        if not name.startswith("_") and callable(getattr(member, "__func__", member)):
            assert getattr(member, "__doc__", None), f"Texture.{name} has no docstring"
