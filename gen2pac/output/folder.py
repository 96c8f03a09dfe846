"""Write an output folder atomically, and the files common to every job (trajectory CSV, plan.json).

Everything is written into a temporary folder beside the target and renamed into place at the end:
a failure or an interrupt at any point leaves either the old folder untouched or the new one
complete. An existing folder is replaced only with ``force`` and only if gen2pac wrote it (it holds
the marker file :data:`MARKER`); an empty folder may be replaced; anything else is refused.
"""

from __future__ import annotations

import json
import os
import shutil
import sys
import tempfile
from pathlib import Path
from typing import Callable

import numpy as np

from gen2pac.errors import UserError

MARKER = ".gen2pac-output"
MARKER_TEXT = b"This folder was written by gen2pac; `gen2pac plan --force` may replace it.\n"


def check_destination(out: Path, force: bool) -> None:
    """Refuse an ``--out`` that must not be replaced, before any work is done."""
    out = Path(out)
    try:
        _check_destination(out, force)
    except (OSError, ValueError) as exc:  # a path the file system rejects (too long, NUL, no access)
        raise UserError(f"--out {str(out)!r}: {getattr(exc, 'strerror', None) or exc}; choose another folder") from None


def _check_destination(out: Path, force: bool) -> None:
    if out.name in ("", ".", ".."):
        raise UserError(f"--out {str(out)!r}: give the output folder by its name (e.g. ./project), not . or ..")
    if out.exists() or out.is_symlink():
        if out.is_symlink() or not out.is_dir():
            raise UserError(f"--out {str(out)!r} exists and is not a folder; choose a folder path")
        entries = list(out.iterdir())
        if entries:
            if not (out / MARKER).is_file():
                raise UserError(
                    f"--out {str(out)!r} is a non-empty folder that gen2pac did not write; "
                    "choose a new or empty folder (gen2pac never deletes folders it did not write)"
                )
            if not force:
                raise UserError(f"--out {str(out)!r} already holds a gen2pac output; add --force to replace it")
    parent = out.parent
    probe = parent
    while not probe.exists():
        probe = probe.parent
    if not probe.is_dir():
        raise UserError(f"--out {str(out)!r}: {str(probe)!r} is a file, not a folder")
    if not os.access(probe, os.W_OK | os.X_OK):
        raise UserError(f"--out {str(out)!r}: folder {str(probe)!r} is not writable")
    # os.access says yes to root everywhere (and to read-only mounts, /proc, ...): try it
    try:
        Path(tempfile.mkdtemp(prefix=f".{out.name}.gen2pac-probe-", dir=probe)).rmdir()
    except OSError as exc:
        raise UserError(
            f"--out {str(out)!r}: cannot create a folder in {str(probe)!r} ({exc.strerror or exc}); "
            "choose a writable place"
        ) from None


def _free(path: Path) -> Path:
    """``path``, or ``path-1``, ``path-2``... whichever does not exist (never reuse a stray folder)."""
    cand, k = path, 0
    while cand.exists() or cand.is_symlink():
        k += 1
        cand = path.with_name(f"{path.name}-{k}")
    return cand


def _drop_old(old: Path) -> str | None:
    """Remove the replaced folder: all of it if gen2pac wrote it, else only if it is (still) empty.
    Why it (or part of it) is still there, or None."""
    if not (old / MARKER).is_file():
        try:
            old.rmdir()
        except OSError:  # files appeared in it meanwhile: never delete what gen2pac did not write
            return "files appeared in it while the new one was written, and gen2pac deletes only what it wrote"
        return None
    failed: list[str] = []

    def note(path, exc) -> None:
        if not failed:
            failed.append(f"{os.path.relpath(path, old)}: {getattr(exc, 'strerror', None) or exc}")

    if sys.version_info >= (3, 12):
        shutil.rmtree(old, onexc=lambda func, path, exc: note(path, exc))
    else:
        shutil.rmtree(old, onerror=lambda func, path, info: note(path, info[1]))
    if not old.exists():
        return None
    return f"it could not be deleted entirely ({failed[0] if failed else 'it is still there'})"


def write_folder(out: Path, files: dict[str, bytes], force: bool,
                 hook: Callable[[str], None] | None = None) -> list[str]:
    """Write ``files`` ({relative path: bytes}) as the folder ``out``, atomically.

    The files go into a temporary folder beside ``out``; then an existing ``out`` is renamed aside,
    the temporary folder renamed to ``out`` and the old one deleted. On any failure or interrupt the
    temporary folder (and any parent folder this call created) is removed and an old ``out`` that
    was already renamed aside is put back; what happened is read from the file system, so an
    interrupt between two steps is handled too.

    ``hook(relpath)`` is called before each file is written (tests use it to inject failures).
    Returns the warnings to show: the replaced folder, or what is left of it, where it could not
    be deleted (the new folder is in place), with where it is and why."""
    out = Path(out)
    check_destination(out, force)
    created: list[Path] = []
    p = out.parent
    while not p.exists():
        created.append(p)
        p = p.parent
    tmp = _free(out.parent / f".{out.name}.gen2pac-tmp-{os.getpid()}")
    old = _free(out.parent / f".{out.name}.gen2pac-old-{os.getpid()}")
    try:
        try:
            out.parent.mkdir(parents=True, exist_ok=True)
            tmp.mkdir()
        except OSError as exc:
            raise UserError(f"--out {str(out)!r}: cannot create a folder there ({exc.strerror or exc})") from None
        for rel in sorted(files):
            if hook is not None:
                hook(rel)
            dest = tmp / rel
            if dest.resolve().parent != tmp.resolve() and tmp.resolve() not in dest.resolve().parents:
                raise UserError(f"output file name {rel!r} would leave the output folder")
            try:
                dest.parent.mkdir(parents=True, exist_ok=True)
                dest.write_bytes(files[rel])
            except OSError as exc:
                raise UserError(
                    f"--out {str(out)!r}: cannot write {rel} ({exc.strerror or exc}); nothing was written"
                ) from None
        try:
            (tmp / MARKER).write_bytes(MARKER_TEXT)
            if out.exists():
                os.rename(out, old)
            os.rename(tmp, out)
        except OSError as exc:
            raise UserError(
                f"--out {str(out)!r}: cannot move the new folder into place ({exc.strerror or exc})"
            ) from None
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        if old.exists() and not out.exists():
            os.rename(old, out)  # interrupted between the two renames: the old folder goes back
        for c in created:
            try:
                c.rmdir()
            except OSError:
                pass
        if old.exists():  # the new folder made it into place before the interrupt
            _drop_old(old)
        raise
    why = None
    if old.exists():
        try:
            why = _drop_old(old)
        except BaseException:
            _drop_old(old)  # an interrupt while deleting: finish, the new folder is in place
            raise
    if why is None:
        return []
    return [f"warning: --out {str(out)!r}: the new folder is in place; the folder it replaced is left as "
            f"{str(old)!r}: {why}; delete it by hand"]


# ---------------------------------------------------------------------------- common files
def _f(x: float, d: int) -> str:
    s = f"{x:.{d}f}"
    return s[1:] if s.startswith("-") and float(s) == 0.0 else s


def trajectory_csv(traj, robot=None, degrees: bool = False) -> bytes:
    """A job's cycle (cycle.Cycle) or one trajectory as CSV, one row per sample, LF line ends:
    ``time_s,move,q1_rad..qN_rad,qd1_rad_s..,qdd1_rad_s2..,tau1_Nm..`` in URDF joint order and
    units; with ``degrees``, in the controller's joint angles (the ones the teach pendant and the
    programs show: ``robot``'s sign and offset applied), ``J1_ctrl_deg.., J1_ctrl_deg_s..,
    J1_ctrl_deg_s2.., J1_ctrl_Nm..`` with the controller's joint names."""
    move = getattr(traj, "move", None)
    if move is None:
        move = np.ones(len(traj.t), dtype=int)
    if not degrees:
        return motion_csv(traj.t, traj.q, traj.qd, traj.qdd, traj.tau, move=move)
    if robot is None:
        raise ValueError("trajectory_csv(degrees=True) needs the robot (its controller angle convention)")
    sign = robot.controller_sign
    names = [str(n) for n in robot.controller_names]
    return motion_csv(traj.t, robot.to_controller_deg(traj.q), sign * np.degrees(traj.qd), sign * np.degrees(traj.qdd),
                      sign * traj.tau, move=move, names=names)


def motion_csv(t, q, qd, qdd, tau=None, move=None, names=None) -> bytes:
    """The trajectory.csv layout for any sampled motion; without ``tau`` no torque columns (a
    predicted controller motion: gen2pac simulate), without ``move`` no move column. ``names``:
    controller joint names, the values then in controller degrees (else URDF radians)."""
    n = q.shape[1]
    if names is None:
        head = [f"q{j + 1}_rad" for j in range(n)] + [f"qd{j + 1}_rad_s" for j in range(n)]
        head += [f"qdd{j + 1}_rad_s2" for j in range(n)] + ([f"tau{j + 1}_Nm" for j in range(n)] if tau is not None else [])
        d = 8
    else:
        head = [f"{m}_ctrl_deg" for m in names] + [f"{m}_ctrl_deg_s" for m in names]
        head += [f"{m}_ctrl_deg_s2" for m in names] + ([f"{m}_ctrl_Nm" for m in names] if tau is not None else [])
        d = 6
    head = ["time_s"] + (["move"] if move is not None else []) + head
    rows = [",".join(head)]
    for k in range(len(t)):
        vals = [_f(t[k], 6)] + ([str(int(move[k]))] if move is not None else [])
        vals += [_f(x, d) for x in q[k]]
        vals += [_f(x, d) for x in qd[k]]
        vals += [_f(x, d) for x in qdd[k]]
        if tau is not None:
            vals += [_f(x, 6) for x in tau[k]]
        rows.append(",".join(vals))
    return ("\n".join(rows) + "\n").encode("ascii")


def _clean(obj):
    """JSON-ready: numpy -> Python, floats rounded to 9 significant decimals for stable text."""
    if isinstance(obj, dict):
        return {str(k): _clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _clean(obj.tolist())
    if isinstance(obj, (np.floating, float)):
        v = float(obj)
        v = float(f"{v:.9g}")
        return 0.0 if v == 0.0 else v
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, Path):
        return str(obj)
    return obj


def plan_json(plan: dict) -> bytes:
    return (json.dumps(_clean(plan), indent=2, sort_keys=True) + "\n").encode("ascii")
