"""The type stubs (ala/__init__.pyi, ala/framework.pyi) declare what the module has: every public
name and every method, no more, no less; and every public function and class has a docstring."""

import ast
import pathlib

import pytest

import ala
import ala.framework


def declared(stub):
    """{name: set of member names (None for a function)} of a stub file's top level."""
    tree = ast.parse(pathlib.Path(stub).read_text())
    out = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            out[node.name] = {n.name for n in node.body if isinstance(n, ast.FunctionDef)}
        elif isinstance(node, ast.FunctionDef):
            out[node.name] = None
    return out


def public(obj):
    return {n for n in dir(obj) if not n.startswith("_")}


@pytest.mark.parametrize("module", [ala, ala.framework])
def test_the_stubs_declare_what_the_module_has(module):
    stubs = declared(pathlib.Path(module.__file__).with_suffix(".pyi"))
    exported = set(module.__all__) - {"framework"}
    assert set(stubs) == exported
    for name, members in stubs.items():
        thing = getattr(module, name)
        assert thing.__doc__, f"{name} has no docstring"
        if members is None or issubclass(thing, BaseException):
            continue
        assert public(thing) == {m for m in members if not m.startswith("_")}, name
