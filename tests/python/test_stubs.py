"""The type stubs (silo/__init__.pyi) and the docstrings describe the module as
it is: the same names, parameters, keyword-only markers and defaults."""

import ast
import inspect
import re
from pathlib import Path

import silo

STUB = Path(silo.__file__).with_name("__init__.pyi")


def parameters(function: ast.FunctionDef):
    """(name, keyword-only, default) of each parameter, self left out."""
    a = function.args
    positional = a.posonlyargs + a.args
    defaults = [None] * (len(positional) - len(a.defaults)) + a.defaults
    out = [(p.arg, False, d) for p, d in zip(positional, defaults)]
    out += [(p.arg, True, d) for p, d in zip(a.kwonlyargs, a.kw_defaults)]
    return [(name, kw, None if d is None else ast.literal_eval(d)) for name, kw, d in out if name != "self"]


def runtime_signature(obj):
    """The signature pybind11 writes on the first line of the docstring, parsed."""
    first = obj.__doc__.splitlines()[0]
    match = re.match(r"^(\w+)\((.*)\) -> .*$", first)
    assert match, first
    tree = ast.parse(f"def {match.group(1)}({match.group(2)}): pass")
    return parameters(tree.body[0])


def stub_tree():
    return ast.parse(STUB.read_text())


def test_the_stubs_name_every_public_name():
    tree = stub_tree()
    names = set()
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names.add(node.name)
        elif isinstance(node, ast.AnnAssign) and (node.target.id == "__version__" or node.target.id[0] != "_"):
            names.add(node.target.id)
    assert names == set(silo.__all__)
    assert Path(silo.__file__).with_name("py.typed").exists()


def test_function_signatures_match():
    checked = 0
    for node in stub_tree().body:
        if isinstance(node, ast.FunctionDef):
            assert parameters(node) == runtime_signature(getattr(silo, node.name)), node.name
            checked += 1
    assert checked == 11  # 9 calls of phase 1, load_scene and run


def test_packing_members_match():
    (cls,) = [n for n in stub_tree().body if isinstance(n, ast.ClassDef) and n.name == "Packing"]
    properties, methods = set(), {}
    for node in cls.body:
        if isinstance(node, ast.FunctionDef):
            decorators = {d.id for d in node.decorator_list if isinstance(d, ast.Name)}
            if "property" in decorators:
                properties.add(node.name)
            else:
                methods[node.name] = node
    runtime_properties = {name for name, v in vars(silo.Packing).items() if isinstance(v, property)}
    assert properties == runtime_properties
    for name, node in methods.items():
        if name.startswith("__"):
            assert hasattr(silo.Packing, name)
        else:
            assert parameters(node) == runtime_signature(getattr(silo.Packing, name)), name


def test_every_call_is_documented():
    for name in silo.__all__:
        obj = getattr(silo, name)
        if callable(obj):
            doc = inspect.getdoc(obj)
            assert doc and len(doc.splitlines()) > 2, name
    assert "Parameters" in silo.deposit.__doc__ and "radius_min" in silo.deposit.__doc__
    assert "KeyboardInterrupt" in silo.__doc__ or "KeyboardInterrupt" in silo._silo.__doc__
