"""The examples of the docstrings (help(silo.tap), ...) run as doctests: every >>> line
gives what the docstring says."""

import doctest

import pytest

import silo


def documented():
    """Every public call and Packing method whose docstring has examples."""
    objects = [(name, getattr(silo, name)) for name in silo.__all__]
    objects += [(f"Packing.{name}", getattr(silo.Packing, name)) for name in dir(silo.Packing)
                if not name.startswith("_")]
    return [(name, obj) for name, obj in objects if isinstance(getattr(obj, "__doc__", None), str)
            and ">>>" in obj.__doc__]


def test_the_examples_are_there():
    names = {name for name, _ in documented()}
    assert {"deposit", "tap", "structure", "bulk_window", "write_gsd"} <= names


@pytest.mark.parametrize("name,obj", documented(), ids=[name for name, _ in documented()])
def test_docstring_examples(name, obj):
    test = doctest.DocTestParser().get_doctest(obj.__doc__, {}, name, None, 0)
    assert test.examples
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    runner.run(test)
    result = runner.summarize(verbose=False)
    assert result.failed == 0 and result.attempted == len(test.examples), name
