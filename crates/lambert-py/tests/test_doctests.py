"""The docstring examples of the package, of every class, method and function of the
extension module and of the package's Python functions (``lambert.turntable``), run as
doctests (pytest's --doctest-modules does not look inside extension modules)."""

import doctest
import inspect

import lambert
import lambert._lambert as ext


def docstrings():
    yield "lambert", lambert.__doc__
    for name, obj in vars(ext).items():
        if name.startswith("__"):
            continue
        yield name, getattr(obj, "__doc__", None)
        if inspect.isclass(obj):
            for member, value in vars(obj).items():
                yield f"{name}.{member}", getattr(getattr(obj, member), "__doc__", None)
    # The functions written in Python, exported beside the extension module's.
    for name in lambert.__all__:
        if not hasattr(ext, name):
            yield name, getattr(lambert, name).__doc__


def test_docstring_examples_run():
    parser, runner = doctest.DocTestParser(), doctest.DocTestRunner(
        optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    ran = []
    for name, doc in docstrings():
        if not doc or ">>>" not in doc:
            continue
        test = parser.get_doctest(doc, {"lambert": lambert}, name, None, 0)
        runner.run(test)
        ran.append(name)
    failed, attempted = runner.summarize(verbose=False)
    assert failed == 0, f"{failed} of {attempted} doctest examples failed"
    # The examples that must exist (a docstring that lost its example fails here).
    for name in ["lambert", "Scene", "Scene.from_dict", "Scene.add_material", "Scene.add_light",
                 "Scene.add_camera", "render", "Camera", "Camera.from_K", "settings",
                 "turntable"]:
        assert name in ran, f"no doctest in {name}"
