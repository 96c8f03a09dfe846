"""Where the named robots come from: gen2pac's own ``robots/`` folder and other packages', every one
a Python entry point of the group ``gen2pac.robots``, loaded by :func:`load_source`.

An entry point names a folder: a path (``str`` / ``Path``), or a function returning one or a list
of them (e.g. ``mypkg.robots:folder``). A folder that holds a ``robot.toml`` is one robot, named
after the folder; any other folder holds robots, one sub-folder each (``<name>/robot.toml`` and its
URDF, as gen2pac's own ``robots/``; docs/robot-toml.md lists the keys; a ``[robot] name`` must be
the folder's name). gen2pac's folder is the
entry point of :data:`BUILTIN`, loaded by the same function before the installed plug-ins (sorted
by package and entry-point name). A robot name that is taken already keeps its first owner; a
plug-in that cannot be imported, names no folder, or provides no robot is a
:class:`~gen2pac.resources.Broken` record of one line, and nothing else changes.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path

from gen2pac import __version__
from gen2pac.resources import Broken, one_line, plugin_entry_points

GROUP = "gen2pac.robots"
BUILTIN = (("gen2pac", "gen2pac.resources:robots_dir"),)


@dataclass(frozen=True)
class RobotSource:
    """One named robot: its folder (robot.toml and URDF) and the package that provides it."""

    name: str
    folder: Path
    package: str
    version: str
    builtin: bool

    @property
    def source(self) -> str:
        return f"{self.package} {self.version}" + ("" if self.builtin else " (plug-in)")


class _Bad(Exception):
    pass


def _folders(obj) -> list[Path]:
    if callable(obj):
        obj = obj()
    if isinstance(obj, (str, Path)):
        return [Path(obj)]
    try:
        items = list(obj)
    except TypeError:
        raise _Bad(f"names {obj!r}, not a folder or a function returning folders") from None
    if not items or not all(isinstance(x, (str, Path)) for x in items):
        raise _Bad(f"names {obj!r}, not a folder or a list of folders")
    return [Path(x) for x in items]


def _toml_name(path: Path) -> str | None:
    import tomllib

    try:
        name = tomllib.loads(path.read_text(encoding="utf-8")).get("robot", {}).get("name")
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
        raise _Bad(f"cannot read {path}: {one_line(exc)}") from None
    return None if name is None else str(name)


def load_source(ep: metadata.EntryPoint, package: str, version: str, builtin: bool) -> list[RobotSource] | Broken:
    """The robots of one entry point (module docstring), or what failed."""
    try:
        obj = ep.load()
    except Exception as exc:  # a plug-in may fail in any way: report it, keep the rest
        return Broken(ep.name, package, version, GROUP, f"cannot import {ep.value}: {one_line(exc)}")
    try:
        out = []
        for folder in _folders(obj):
            if not folder.is_dir():
                raise _Bad(f"{ep.value} names {str(folder)!r}, which is not a folder")
            subs = [folder] if (folder / "robot.toml").is_file() else \
                sorted(p for p in folder.iterdir() if (p / "robot.toml").is_file())
            for p in subs:
                named = _toml_name(p / "robot.toml")
                if named not in (None, p.name):
                    raise _Bad(f"{p / 'robot.toml'} names the robot {named!r}, its folder {p.name!r}: a named robot's "
                               "[robot] name is its folder's name")
                out.append(RobotSource(p.name, p, package, version, builtin))
        if not out:
            raise _Bad(f"{ep.value} provides no robot (a folder with robot.toml and its URDF)")
        return out
    except _Bad as exc:
        return Broken(ep.name, package, version, GROUP, str(exc))
    except Exception as exc:
        return Broken(ep.name, package, version, GROUP, f"calling {ep.value}: {one_line(exc)}")


@functools.cache
def registry() -> tuple[dict[str, RobotSource], tuple[Broken, ...]]:
    """Every named robot (gen2pac's first) and every broken plug-in (loaded once per process)."""
    robots: dict[str, RobotSource] = {}
    broken = []
    sources = [(metadata.EntryPoint(n, v, GROUP), "gen2pac", __version__, True) for n, v in BUILTIN]
    sources += [(ep, pkg, ver, False) for ep, pkg, ver in plugin_entry_points(GROUP)]
    for ep, package, version, builtin in sources:
        got = load_source(ep, package, version, builtin)
        if isinstance(got, Broken):
            broken.append(got)
            continue
        for r in got:
            if r.name in robots:
                broken.append(Broken(ep.name, package, version, GROUP, f"robot {r.name!r} is provided by "
                                     f"{robots[r.name].source} already; kept that one"))
            else:
                robots[r.name] = r
    return robots, tuple(broken)


def robot_sources() -> dict[str, RobotSource]:
    return registry()[0]


def broken() -> tuple[Broken, ...]:
    return registry()[1]
