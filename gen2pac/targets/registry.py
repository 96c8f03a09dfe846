"""Where the targets come from: every controller family, gen2pac's own and other packages', is a
Python entry point of the group ``gen2pac.targets`` and goes through :func:`load_family`.

An entry point names an object (a module, usually the family's package) with:

- ``TARGETS``: a non-empty tuple of :class:`~gen2pac.targets.base.Target` rows: the ``--target``
  name, the output folder, the files and their templates, the naming rule and name checks
  (``name_pattern``, ``name_max``, ``reserved``, ``name_suffix_len``, ``name_rule``), the number
  format, ``extra`` (the template context the family adds), ``choose`` (its virtual controller's
  choice of program, optional), ``templates`` (the folder holding ``<folder>/<template>``; None:
  gen2pac's own ``templates/``, which a plug-in's templates may include from, e.g. ``_shared/``);
- optionally the reader interface ``gen2pac simulate`` (and ``calibrate --fit`` of program files)
  uses: ``SUFFIXES`` (program file suffixes, e.g. ``(".ls",)``, not taken by another family),
  ``read_program(path, **options)`` (its program reader, returning the family's program; keyword
  parameters it accepts beyond ``path`` are the reader options, e.g. DENSO's ``jtable``, KUKA's
  ``config_dat``), ``predict_program(program, robot, params, ext_speed=100.0)`` (its virtual
  controller on a program that was read: a Prediction), ``LANGUAGE`` (its name in messages) and
  ``is_main_program(path)`` (whether a file found in a folder is a program to time; default: every
  file with a suffix). (Not ``read``: a family's ``read.py`` submodule takes that name once it is
  imported.)
- optionally what ``gen2pac import`` needs besides the reader: ``import_steps(program, robot)``
  (the program read as ``targets.source`` motions, actions and settings), ``carry_lines(files,
  folder, name, placed, legs)`` (where lines kept verbatim go in the new program; without it they
  are listed as not carried over) and ``source_target(program, path)`` (the target a program read
  is re-emitted for; default: the family's target whose program files have the file's suffix).

gen2pac's families are the entry points of :data:`BUILTIN`, loaded by the same function before the
installed plug-ins (``importlib.metadata.entry_points(group="gen2pac.targets")``), so their table
order stays fixed; plug-ins follow, sorted by package and entry-point name. A plug-in that cannot
be imported, or whose object breaks a rule above (a target name or folder already taken, a missing
template, ...), becomes a :class:`Broken` record with one line saying which package and what
failed; it is left out and nothing else changes.
"""

from __future__ import annotations

import functools
import re
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path
from typing import Callable

from gen2pac import __version__
from gen2pac.resources import Broken, one_line, plugin_entry_points, templates_dir
from gen2pac.targets.base import Target

GROUP = "gen2pac.targets"
BUILTIN = (("denso", "gen2pac.targets.denso"), ("kuka", "gen2pac.targets.kuka"), ("abb", "gen2pac.targets.abb"),
           ("csv", "gen2pac.targets.csv"))


@dataclass(frozen=True)
class Family:
    """One loaded controller family: its entry point, the package that provides it, its targets
    and (optionally) its reader."""

    name: str
    package: str
    version: str
    targets: tuple[Target, ...]
    builtin: bool
    suffixes: tuple[str, ...] = ()
    read: Callable | None = None
    predict: Callable | None = None
    language: str = ""
    read_options: tuple[str, ...] = ()
    is_main: Callable | None = None
    import_steps: Callable | None = None
    carry: Callable | None = None
    source_target: Callable | None = None

    @property
    def source(self) -> str:
        return f"{self.package} {self.version}" + ("" if self.builtin else " (plug-in)")


class _Bad(Exception):
    pass


def _check_target(t, taken: dict[str, str], folders: dict[str, str]) -> None:
    if not isinstance(t, Target):
        raise _Bad(f"TARGETS holds {t!r}, not a gen2pac.targets.base.Target")
    if not re.fullmatch(r"[a-z][a-z0-9-]*", t.name):
        raise _Bad(f"target name {t.name!r}: use lower-case letters, digits and -")
    if t.name in taken:
        raise _Bad(f"target name {t.name!r} is taken by {taken[t.name]}")
    if t.folder in folders:
        raise _Bad(f"output folder {t.folder!r} of target {t.name!r} is taken by {folders[t.folder]}")
    if not t.files:
        raise _Bad(f"target {t.name!r} lists no files")
    try:
        re.compile(t.name_pattern)
    except re.error as exc:
        raise _Bad(f"target {t.name!r}: name_pattern {t.name_pattern!r} is not a regular expression ({exc})") from None
    for what in ("extra", "choose"):
        if getattr(t, what) is not None and not callable(getattr(t, what)):
            raise _Bad(f"target {t.name!r}: {what} is not callable")
    root = Path(t.templates) if t.templates is not None else templates_dir()
    for entry in t.files:
        if len(entry) not in (2, 3):
            raise _Bad(f"target {t.name!r}: a files entry is (template, file name[, context key]), got {entry!r}")
        if not (root / t.folder / entry[0]).is_file():
            raise _Bad(f"target {t.name!r}: template {t.folder}/{entry[0]} not found in {root}")


def _read_options(read: Callable) -> tuple[str, ...]:
    """The keyword options a reader accepts beyond the file (``read_program(path, jtable=None)``)."""
    import inspect

    try:
        params = list(inspect.signature(read).parameters.values())
    except (TypeError, ValueError):
        return ()
    return tuple(p.name for p in params[1:] if p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY))


def load_family(ep: metadata.EntryPoint, package: str, version: str, builtin: bool,
                taken: dict[str, str], folders: dict[str, str], readers: dict[str, str] | None = None) -> Family | Broken:
    """Load and check one entry point (module docstring); on success its target names, folders and
    program suffixes are added to ``taken`` / ``folders`` / ``readers``."""
    readers = {} if readers is None else readers
    try:
        obj = ep.load()
    except Exception as exc:  # a plug-in may fail in any way: report it, keep the rest
        return Broken(ep.name, package, version, GROUP, f"cannot import {ep.value}: {one_line(exc)}")
    owner = f"{package} {version}"
    try:
        targets = getattr(obj, "TARGETS", None)
        if not isinstance(targets, (tuple, list)) or not targets:
            raise _Bad(f"{ep.value} has no TARGETS (a non-empty tuple of Target rows)")
        new_names: dict[str, str] = {}
        new_folders: dict[str, str] = {}
        for t in targets:
            _check_target(t, {**taken, **new_names}, {**folders, **new_folders})
            new_names[t.name] = owner
            new_folders[t.folder] = owner
        suffixes = tuple(x.lower() for x in (getattr(obj, "SUFFIXES", ()) or ()) if isinstance(x, str))
        read, predict = getattr(obj, "read_program", None), getattr(obj, "predict_program", None)
        is_main = getattr(obj, "is_main_program", None)
        hooks = {k: getattr(obj, k, None) for k in ("import_steps", "carry_lines", "source_target")}
        for what, fn in (("read_program", read), ("predict_program", predict), ("is_main_program", is_main),
                         *hooks.items()):
            if fn is not None and not callable(fn):
                raise _Bad(f"{ep.value}.{what} is not callable")
        if len(suffixes) != len(tuple(getattr(obj, "SUFFIXES", ()) or ())) or not all(
                x.startswith(".") and len(x) > 1 for x in suffixes):
            raise _Bad(f"{ep.value}: SUFFIXES must be file suffixes such as '.ls', got {getattr(obj, 'SUFFIXES')!r}")
        if suffixes and (read is None or predict is None):
            raise _Bad(f"{ep.value} names SUFFIXES {suffixes} but has no "
                       f"{'read_program(path)' if read is None else 'predict_program(program, robot, params)'}")
        for x in suffixes:
            if x in readers:
                raise _Bad(f"program suffix {x!r} is read by {readers[x]}")
        options = _read_options(read) if read is not None else ()
        if hooks["import_steps"] is not None and read is None:
            raise _Bad(f"{ep.value} has import_steps but no read_program(path)")
    except _Bad as exc:
        return Broken(ep.name, package, version, GROUP, str(exc))
    except Exception as exc:
        return Broken(ep.name, package, version, GROUP, f"checking {ep.value}: {one_line(exc)}")
    taken.update(new_names)
    folders.update(new_folders)
    readers.update({x: owner for x in suffixes})
    language = str(getattr(obj, "LANGUAGE", "") or ep.name)
    return Family(ep.name, package, version, tuple(targets), builtin, suffixes, read, predict, language, options,
                  is_main, hooks["import_steps"], hooks["carry_lines"], hooks["source_target"])


@functools.cache
def registry() -> tuple[tuple[Family, ...], tuple[Broken, ...]]:
    """Every family, gen2pac's first, and every broken plug-in (loaded once per process)."""
    taken: dict[str, str] = {}
    folders: dict[str, str] = {}
    readers: dict[str, str] = {}
    families, broken = [], []
    sources = [(metadata.EntryPoint(n, v, GROUP), "gen2pac", __version__, True) for n, v in BUILTIN]
    sources += [(ep, pkg, ver, False) for ep, pkg, ver in plugin_entry_points(GROUP)]
    for ep, package, version, builtin in sources:
        got = load_family(ep, package, version, builtin, taken, folders, readers)
        (families if isinstance(got, Family) else broken).append(got)
    return tuple(families), tuple(broken)


def targets_table() -> dict[str, Target]:
    """Every target by name, in table order."""
    return {t.name: t for fam in registry()[0] for t in fam.targets}


def family_of(target: str) -> Family:
    return next(f for f in registry()[0] if any(t.name == target for t in f.targets))


def family_named(name: str) -> Family:
    return next(f for f in registry()[0] if f.name == name)


def broken() -> tuple[Broken, ...]:
    return registry()[1]


def readers() -> dict[str, Family]:
    """The families that read programs back, by program file suffix (lower case), in table order."""
    return {x: fam for fam in registry()[0] for x in fam.suffixes}


def program_suffix(target: Target) -> str | None:
    """The suffix of ``target``'s program files that its family reads (e.g. ``.pac`` for
    denso-rc7), or None (a target without a reader, such as csv)."""
    fam = family_of(target.name)
    for entry in target.files:
        suffix = "." + entry[1].rsplit(".", 1)[-1].lower() if "." in entry[1] else ""
        if suffix in fam.suffixes:
            return suffix
    return None


def source_target(fam: Family, program, path) -> str:
    """The target a program ``fam`` read from ``path`` is re-emitted for (module docstring)."""
    if fam.source_target is not None:
        return fam.source_target(program, path)
    suffix = Path(path).suffix.lower()
    return next((t.name for t in fam.targets if program_suffix(t) == suffix), fam.targets[0].name)


def reader_folders() -> dict[str, str]:
    """The output folder of every target that has a reader, and the suffix of its programs."""
    out = {}
    for fam in registry()[0]:
        for t in fam.targets:
            suffix = program_suffix(t) if fam.suffixes else None
            if suffix is not None:
                out[t.folder] = suffix
    return out
