"""The type stubs (__init__.pyi) and the docstrings agree with the module."""
import ast
import inspect
import os

import skyplan


def stub_tree():
    path = os.path.join(os.path.dirname(skyplan.__file__), "__init__.pyi")
    with open(path) as f:
        return ast.parse(f.read())


def public(names):
    return {n for n in names if not n.startswith("_")}


def stub_names():
    """{top-level name: set of member names (classes) or None}."""
    out = {}
    for node in stub_tree().body:
        if isinstance(node, ast.ClassDef):
            members = set()
            for b in node.body:
                if isinstance(b, (ast.FunctionDef, ast.AsyncFunctionDef)):
                    members.add(b.name)
                elif isinstance(b, ast.AnnAssign):
                    members.add(b.target.id)
            out[node.name] = members
        elif isinstance(node, ast.FunctionDef):
            out[node.name] = None
        elif isinstance(node, ast.AnnAssign) and node.target.id.isupper() and \
                node.target.id not in ("Point", "ArrayLike"):
            out[node.target.id] = None
    return out


def test_every_stub_name_exists():
    for name, members in stub_names().items():
        assert hasattr(skyplan, name), name
        obj = getattr(skyplan, name)
        if isinstance(obj, type) and issubclass(obj, BaseException):
            continue  # their stub attributes (ConfigError.file, ...) are set per instance
        for member in members or ():
            assert hasattr(obj, member), "%s.%s" % (name, member)


def test_every_public_name_has_a_stub():
    stubs = stub_names()
    assert public(skyplan.__all__) == public(stubs)
    for name, members in stubs.items():
        obj = getattr(skyplan, name)
        if members is None or issubclass(obj, BaseException):
            continue
        own = public(k for k in vars(obj) if k not in ("__init__",))
        assert own <= members, "%s lacks stubs for %s" % (name, sorted(own - members))


def test_docstrings():
    assert skyplan.__doc__
    for name in skyplan.__all__:
        obj = getattr(skyplan, name)
        if inspect.isclass(obj) or callable(obj):
            assert obj.__doc__, name
        if inspect.isclass(obj) and not issubclass(obj, BaseException):
            for k, v in vars(obj).items():
                if not k.startswith("_") and callable(getattr(v, "__func__", v)):
                    assert getattr(obj, k).__doc__, "%s.%s" % (name, k)
