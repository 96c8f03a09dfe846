"""Where the data folders live: ``templates/`` and ``robots/``, and where plug-ins come from.

In a source checkout (and an editable install) they sit at the top of the repository, beside the
``gen2pac`` package. A normal ``pip install .`` copies them into the installed package as
``gen2pac/templates`` and ``gen2pac/robots`` (see ``[tool.setuptools.package-dir]`` in
pyproject.toml). Both layouts are tried, installed copy first.

Plug-ins are Python entry points (groups ``gen2pac.targets`` and ``gen2pac.robots``, read by
``targets/registry.py`` and ``model/registry.py``); :func:`plugin_entry_points` lists the installed
ones with their package and version, :class:`Broken` is one that could not be used.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent


def data_dir(name: str) -> Path:
    """Return the folder ``name`` ("templates" or "robots")."""
    for candidate in (_PACKAGE / name, _PACKAGE.parent / name):
        if candidate.is_dir():
            return candidate
    raise FileNotFoundError(
        f"gen2pac data folder {name!r} not found beside {_PACKAGE} (broken installation?)"
    )


def templates_dir() -> Path:
    return data_dir("templates")


def robots_dir() -> Path:
    return data_dir("robots")


@dataclass(frozen=True)
class Broken:
    """A plug-in that could not be used: its entry point, package, version, group and what failed."""

    name: str
    package: str
    version: str
    group: str
    error: str

    @property
    def line(self) -> str:
        """One line: which package, what failed."""
        return f"plug-in {self.name!r} of {self.package} {self.version} ({self.group}): {self.error}"


def one_line(exc: BaseException) -> str:
    """An exception as one line: its type and message."""
    text = " ".join(str(exc).split())
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


def plugin_entry_points(group: str) -> list[tuple[object, str, str]]:
    """(entry point, package, version) of every installed plug-in of ``group``, sorted by package
    and entry-point name; gen2pac's own distribution is left out (its parts are built in)."""
    from importlib import metadata

    out = []
    for ep in metadata.entry_points(group=group):
        dist = getattr(ep, "dist", None)
        package = dist.metadata["Name"] if dist is not None else "unknown package"
        version = dist.version if dist is not None else "?"
        if package == "gen2pac":
            continue
        out.append((ep, package, version))
    return sorted(out, key=lambda x: (x[1].lower(), x[0].name))
