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
    """The signature inspect.signature() reads from the module (pybind11's text signatures,
    python/glue.h add_text_signatures), self left out."""
    out = []
    for p in inspect.signature(obj).parameters.values():
        if p.name == "self":
            continue
        default = None if p.default is inspect.Parameter.empty else p.default
        out.append((p.name, p.kind is inspect.Parameter.KEYWORD_ONLY, default))
    return out


def is_overload(node):
    return any(isinstance(d, ast.Name) and d.id == "overload" for d in node.decorator_list)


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
        if isinstance(node, ast.FunctionDef) and not is_overload(node):
            assert parameters(node) == runtime_signature(getattr(silo, node.name)), node.name
            checked += 1
    assert checked == 14  # 9 calls of phase 1, load_scene, run, structure, write_gsd, avalanches


def test_every_signature_is_introspectable():
    """inspect.signature works on every function and method, as on Python functions."""
    sig = inspect.signature(silo.deposit)
    assert list(sig.parameters)[:4] == ["n", "width", "delta", "seed"]
    assert sig.parameters["seed"].default == 1
    assert sig.parameters["eager"].kind is inspect.Parameter.KEYWORD_ONLY
    assert str(inspect.signature(silo.tap)).startswith("(packing, amplitude, taps, mc_sweeps=None, seed=1, *,")
    assert list(inspect.signature(silo.Packing.write).parameters) == ["self", "path"]
    assert list(inspect.signature(silo.deposit(20, 4.0).write).parameters) == ["path"]
    assert "x" in inspect.signature(silo.Packing.from_arrays).parameters
    for name in silo.__all__:
        obj = getattr(silo, name)
        if callable(obj) and not isinstance(obj, type):
            inspect.signature(obj)
    # The docstring no longer starts with pybind11's signature line, but with the text.
    assert silo.deposit.__doc__.startswith("Fill a box")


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
