"""aeroflutter: aeroelastic flutter analysis (typical sections, beam and lattice wings;
k, p-k and determinant solvers). The command line is :mod:`aeroflutter.cli`."""

from importlib.metadata import PackageNotFoundError, version

__all__ = ["__version__"]


def _source_tree_version() -> str:
    """The version in the source tree's pyproject.toml (a checkout run without
    installing, e.g. with PYTHONPATH=src), else "0+unknown"."""
    import tomllib
    from pathlib import Path

    pyproject = Path(__file__).resolve().parents[2] / "pyproject.toml"
    try:
        project = tomllib.loads(pyproject.read_text(encoding="utf-8"))["project"]
        return project["version"] if project["name"] == "aeroflutter" else "0+unknown"
    except (OSError, KeyError, TypeError, ValueError):
        return "0+unknown"


try:
    __version__ = version("aeroflutter")
except PackageNotFoundError:
    __version__ = _source_tree_version()
