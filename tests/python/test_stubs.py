# SPDX-License-Identifier: MIT
"""The type stubs shipped with the package (slosh/*.pyi, python/stubgen.py) declare exactly the
module's public names: every name they declare (module level and class members) imports, and
every public name of the module is declared. When a binding is added, regenerate them:
PYTHONPATH=build/release/python python3 python/stubgen.py (issue #29)."""

import ast
import pathlib

import pytest

import slosh

PACKAGE = pathlib.Path(slosh.__file__).resolve().parent
STUBS = {"slosh": "__init__.pyi", "slosh.presets": "presets.pyi", "slosh.tanks": "tanks.pyi",
         "slosh.excitation": "excitation.pyi", "slosh.spatial": "spatial.pyi"}
if hasattr(slosh, "campaign"):
    STUBS["slosh.campaign"] = "campaign.pyi"
REGENERATE = "regenerate the stubs: PYTHONPATH=build/release/python python3 python/stubgen.py"


def module_of(name):
    return slosh if name == "slosh" else getattr(slosh, name.split(".", 1)[1])


def declared(tree):
    """{name: [member names]} of a stub's module-level classes, functions and variables."""
    out = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            members = set()
            for item in node.body:
                if isinstance(item, (ast.FunctionDef, ast.AsyncFunctionDef)):
                    members.add(item.name)
                elif isinstance(item, ast.AnnAssign) and isinstance(item.target, ast.Name):
                    members.add(item.target.id)
            out[node.name] = sorted(members)
        elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            out[node.name] = []
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            out[node.target.id] = []
        elif isinstance(node, ast.Assign):
            for t in node.targets:
                if isinstance(t, ast.Name):
                    out[t.id] = []
        elif isinstance(node, ast.ImportFrom) and node.module is None:  # from . import tanks
            for a in node.names:
                out[a.asname or a.name] = []
    return out


@pytest.mark.parametrize("module_name", sorted(STUBS))
def test_stubs_are_shipped_valid_and_every_declared_name_imports(module_name):
    path = PACKAGE / STUBS[module_name]
    assert path.exists(), f"{path} is not in the package"
    assert (PACKAGE / "py.typed").exists()
    tree = ast.parse(path.read_text(), filename=str(path))
    module = module_of(module_name)
    missing = []
    for name, members in declared(tree).items():
        if name == "campaign" and "campaign" not in STUBS:
            continue  # a module built without nlohmann-json has no slosh.campaign
        if not hasattr(module, name):
            missing.append(f"{module_name}.{name}")
            continue
        owner = getattr(module, name)
        missing += [f"{module_name}.{name}.{m}" for m in members if not hasattr(owner, m)]
    assert not missing, f"declared in {path.name} but not in the module: {missing}; {REGENERATE}"


@pytest.mark.parametrize("module_name", sorted(STUBS))
def test_every_public_name_of_the_module_is_in_the_stubs(module_name):
    tree = ast.parse((PACKAGE / STUBS[module_name]).read_text())
    names = declared(tree)
    module = module_of(module_name)
    public = [n for n in dir(module) if not n.startswith("_")]
    undeclared = [n for n in public if n not in names]
    assert not undeclared, f"{module_name} has names its stub lacks: {undeclared}; {REGENERATE}"
    # and the public methods and properties of every class
    lacking = []
    for n in public:
        cls = getattr(module, n)
        if not isinstance(cls, type) or cls.__name__ != n:
            continue
        own = [a for a in vars(cls) if not a.startswith("_")]
        if hasattr(cls, "__members__"):  # an enum: its values are declared as ClassVars
            own = [a for a in own if a not in ("name", "value")]
        lacking += [f"{n}.{a}" for a in own if a not in names.get(n, [])]
    assert not lacking, f"members the stub lacks: {lacking}; {REGENERATE}"
