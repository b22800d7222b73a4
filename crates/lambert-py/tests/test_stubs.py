"""The type stubs list exactly the extension module's public API (so editors complete what
exists, and nothing that does not)."""

import ast
import inspect
import pathlib

import lambert
import lambert._lambert as ext


def stub_tree():
    path = pathlib.Path(lambert.__file__).with_name("_lambert.pyi")
    assert pathlib.Path(lambert.__file__).with_name("py.typed").exists()
    return ast.parse(path.read_text())


def public(names):
    return {n for n in names if not n.startswith("__")}


def test_the_stubs_match_the_module():
    tree = stub_tree()
    top = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            top[node.name] = {n.name for n in node.body if isinstance(n, ast.FunctionDef)}
        elif isinstance(node, ast.FunctionDef):
            top[node.name] = None
        elif isinstance(node, ast.AnnAssign):
            top[node.target.id] = None
    runtime = public(vars(ext))
    assert public(top) == runtime
    for name, members in top.items():
        obj = getattr(ext, name)
        if inspect.isclass(obj):
            assert public(members) == public(vars(obj)), name


def test_the_package_stubs_list_its_exports():
    path = pathlib.Path(lambert.__file__).with_name("__init__.pyi")
    names = set()
    for node in ast.parse(path.read_text()).body:
        if isinstance(node, ast.ImportFrom) and node.module == "_lambert":
            names |= {a.asname for a in node.names if a.asname == a.name}
        elif isinstance(node, ast.FunctionDef):
            names.add(node.name)
    assert names == set(lambert.__all__)
