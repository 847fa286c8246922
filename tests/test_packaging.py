"""The explicit package list in pyproject.toml names every package folder, so a
regular (wheel) install has all of them."""

import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_every_package_folder_is_listed():
    listed = set(tomllib.loads((ROOT / "pyproject.toml").read_text())
                 ["tool"]["setuptools"]["packages"])
    found = {"drakeloop"}
    for init in ROOT.rglob("__init__.py"):
        relative = init.parent.relative_to(ROOT)
        if relative.parts and relative.parts[0] in ("tests", "build", "benchmarks") \
                or any(p.startswith(".") for p in relative.parts):
            continue
        if relative.parts:
            found.add(".".join(("drakeloop", *relative.parts)))
    assert found - listed == set(), f"not in pyproject.toml: {sorted(found - listed)}"


def test_the_cpp_sources_are_package_data():
    """The compiled QP step's sources are read from the installed package."""
    data = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"][
        "package-data"]
    for source in [*ROOT.rglob("*.cpp"), *ROOT.rglob("*.hpp")]:
        relative = source.relative_to(ROOT)
        if relative.parts[0] in ("build", ".venv"):
            continue
        package = ".".join(("drakeloop", *relative.parent.parts))
        assert any(source in source.parent.glob(pattern)
                   for pattern in data.get(package, [])), f"{relative} not in {package}'s"


def test_the_model_files_are_package_data():
    """Every file a model loads (URDFs, their meshes, scenarios) is installed;
    the README's pictures and the package's own module are not model files."""
    patterns = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"][
        "setuptools"]["package-data"]["drakeloop.assets"]
    assets = ROOT / "assets"
    for path in assets.rglob("*"):
        relative = path.relative_to(assets)
        if path.is_dir() or relative.parts[0] in ("readme", "__pycache__") \
                or path.suffix == ".py":
            continue
        assert any(path in assets.glob(p) for p in patterns), f"{relative} not listed"
