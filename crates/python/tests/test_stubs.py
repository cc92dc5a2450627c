"""The type stubs name every public name of the package and of each class, and every public
name has a docstring."""

import ast
import pathlib

import sslplan

STUBS = pathlib.Path(sslplan.__file__).with_name("_native.pyi")


def stub_names():
    tree = ast.parse(STUBS.read_text())
    top, members = set(), {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            top.add(node.name)
            members[node.name] = {n.name for n in node.body if isinstance(n, ast.FunctionDef)} | {
                n.target.id for n in node.body if isinstance(n, ast.AnnAssign)
            }
        elif isinstance(node, ast.FunctionDef):
            top.add(node.name)
        elif isinstance(node, ast.AnnAssign):
            top.add(node.target.id)
    return top, members


def test_every_public_name_has_a_stub():
    top, members = stub_names()
    assert set(sslplan.__all__) <= top
    for name in sslplan.__all__:
        obj = getattr(sslplan, name)
        if isinstance(obj, type):
            public = {m for m in dir(obj) if not m.startswith("_")}
            assert public <= members[name], f"{name}: no stub for {public - members[name]}"
            assert obj.__doc__, name
        elif callable(obj):
            assert obj.__doc__, name


def test_the_stubs_are_shipped():
    assert STUBS.exists()
    assert STUBS.with_name("py.typed").exists()


def test_every_team_model_field_has_a_stub():
    _, members = stub_names()
    fields = set(sslplan.TeamModel().to_dict())
    assert fields <= members["TeamModel"], fields - members["TeamModel"]
    text = STUBS.read_text()
    for group in ("opponent", "ball", "planner"):
        for key in getattr(sslplan.TeamModel(), group):
            assert f"``{key}``" in text, f"{group}.{key} is not documented"


def test_the_build_is_named():
    # The benchmark warns when it measures an unoptimized build (scripts/test-python.sh's).
    assert sslplan.__build__ in ("release", "debug")
    assert sslplan._native.__build__ == sslplan.__build__
