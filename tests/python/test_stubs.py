"""Every public name of the openmla modules, and every public member of their classes, has a
type stub in the module's .pyi file (next to the module in the package)."""
import ast
import inspect
import os

import pytest

import openmla
from openmla import campaign, kin, otg, plan, predict, sea, sim

MODULES = (otg, sea, kin, predict, plan, sim)


def stub_names(module):
    path = os.path.splitext(module.__file__)[0] + ".pyi"
    assert os.path.exists(path), f"no stub file {path}"
    tree = ast.parse(open(path, encoding="utf-8").read(), path)
    top, classes = set(), {}

    def names_of(body):
        out = set()
        for node in body:
            if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
                out.add(node.name)
            elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
                out.add(node.target.id)
            elif isinstance(node, ast.Assign):
                out.update(t.id for t in node.targets if isinstance(t, ast.Name))
        return out

    bases = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            classes[node.name] = names_of(node.body)
            bases[node.name] = [b.id for b in node.bases if isinstance(b, ast.Name)]
    top = names_of(tree.body)

    def members(name):
        out = set(classes.get(name, ()))
        for b in bases.get(name, ()):
            out |= members(b)
        return out

    return top, members


@pytest.mark.parametrize("module", MODULES, ids=lambda m: m.__name__)
def test_every_public_name_has_a_stub(module):
    top, members = stub_names(module)
    missing = [n for n in module.__all__ if n not in top]
    assert not missing, f"{module.__name__}: no stub for {missing}"
    for name in module.__all__:
        obj = getattr(module, name)
        if inspect.isclass(obj) and not issubclass(obj, BaseException):
            public = {m for m in dir(obj) if not m.startswith("_")}
            if issubclass(obj, tuple):  # NamedTuple: its fields
                public = set(obj._fields)
            gaps = sorted(public - members(name))
            assert not gaps, f"{module.__name__}.{name}: no stub for {gaps}"


def test_no_stub_for_a_name_that_does_not_exist():
    for module in MODULES:
        top, _ = stub_names(module)
        extra = [n for n in top if not n.startswith("_") and not hasattr(module, n)
                 and n not in ("StateT", "LimitsT")]
        assert not extra, f"{module.__name__}: stubs without a name: {extra}"


def test_typed_marker_and_campaign_api():
    assert os.path.exists(os.path.join(os.path.dirname(openmla.__file__), "py.typed"))
    for name in campaign.__all__:
        assert getattr(campaign, name).__doc__, name
