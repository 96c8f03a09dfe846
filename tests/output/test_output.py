"""Atomic output folders: a failure or an interrupt at any point leaves the old folder byte for byte
(or no folder when there was none) and no temporary folders beside it; a successful replace leaves
only the new folder. gen2pac never deletes a folder it did not write."""

import os
import re
import shutil
from pathlib import Path

import pytest
from click.testing import CliRunner

from gen2pac.cli import main
from gen2pac.errors import UserError
from gen2pac.output.folder import MARKER, MARKER_TEXT, check_destination, write_folder

FILES = {
    "plan.json": b'{"a": 1}\n',
    "trajectory.csv": b"time_s\n0.0\n",
    "denso-rc7/GAMOVE.pac": b"PROGRAM GAMOVE\r\nEND\r\n",
    "denso-rc7/jtable.csv": b"J10,0\r\n",
    "kuka-krc4/GAMOVE.src": b"DEF GAMOVE()\r\nEND\r\n",
    "abb-irc5/GAMOVE.mod": b"MODULE GAMOVE\nENDMODULE\n",
}
SMALL = ["--generations", "8", "--population", "12", "--intervals", "6", "-q"]


def tree(root: Path) -> dict[str, bytes]:
    return {str(p.relative_to(root)): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file()}


def strays(folder: Path) -> list[str]:
    return sorted(n for n in os.listdir(folder) if re.search(r"\.gen2pac-(tmp|old|probe)-", n))


@pytest.fixture
def old(tmp_path):
    """An existing gen2pac output folder."""
    out = tmp_path / "project"
    write_folder(out, {"plan.json": b"old plan\n", "denso-rc7/OLD.pac": b"OLD\r\n", "keep/deep/x.bin": bytes(range(256))},
                 force=False)
    return out, tree(out)


class Boom(Exception):
    pass


def fail_at(target: str, exc=Boom):
    def hook(rel):
        if rel == target:
            raise exc("injected")

    return hook


# ---------------------------------------------------------------------------- write_folder
def test_write_folder_writes_files_and_marker(tmp_path):
    out = tmp_path / "a" / "b" / "project"
    write_folder(out, FILES, force=False)
    got = tree(out)
    assert got.pop(MARKER) == MARKER_TEXT
    assert got == FILES
    assert strays(out.parent) == [] and strays(tmp_path) == []


@pytest.mark.parametrize("exc", [Boom, KeyboardInterrupt, OSError])
def test_failure_midway_leaves_no_folder_when_there_was_none(tmp_path, exc):
    out = tmp_path / "new" / "deeper" / "project"
    with pytest.raises((Boom, KeyboardInterrupt, OSError)):
        write_folder(out, FILES, force=False, hook=fail_at("denso-rc7/jtable.csv", exc))
    assert not out.exists()
    assert not (tmp_path / "new").exists()  # the parent folders it created are gone too
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("exc", [Boom, KeyboardInterrupt])
@pytest.mark.parametrize("at", sorted(FILES)[:1] + sorted(FILES)[-1:])
def test_failure_midway_leaves_the_old_folder_untouched(old, exc, at):
    out, before = old
    with pytest.raises((Boom, KeyboardInterrupt)):
        write_folder(out, FILES, force=True, hook=fail_at(at, exc))
    assert tree(out) == before
    assert strays(out.parent) == []


def test_write_error_is_a_user_error_and_leaves_the_old_folder(old, monkeypatch):
    out, before = old
    real = Path.write_bytes
    calls = []

    def disk_full(self, data):
        calls.append(self)
        if len(calls) == 3:
            raise OSError(28, "No space left on device")
        return real(self, data)

    monkeypatch.setattr(Path, "write_bytes", disk_full)
    with pytest.raises(UserError, match=r"cannot write .* \(No space left on device\); nothing was written"):
        write_folder(out, FILES, force=True)
    monkeypatch.undo()
    assert tree(out) == before
    assert strays(out.parent) == []


def test_mkdir_permission_error_is_a_user_error(tmp_path, monkeypatch):
    out = tmp_path / "project"

    def denied(self, *a, **k):
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(Path, "mkdir", denied)  # check_destination's probe passes, the real mkdir fails
    with pytest.raises(UserError, match=r"--out .*project.*cannot create a folder there \(Permission denied\)"):
        write_folder(out, FILES, force=False)
    monkeypatch.undo()
    assert os.listdir(tmp_path) == []


def _rename_spy(monkeypatch, fail_call: int, after: bool, exc=KeyboardInterrupt):
    """os.rename that raises ``exc`` on call number ``fail_call`` (1: old aside, 2: new into place),
    before doing it or, with ``after``, just after it was done."""
    real = os.rename
    n = [0]

    def spy(a, b, *args, **kw):
        n[0] += 1
        if n[0] == fail_call and not after:
            raise exc("injected")
        real(a, b, *args, **kw)
        if n[0] == fail_call and after:
            raise exc("injected")

    monkeypatch.setattr(os, "rename", spy)


@pytest.mark.parametrize("fail_call, after", [(1, False), (1, True), (2, False)])
def test_interrupt_around_the_renames_restores_the_old_folder(old, monkeypatch, fail_call, after):
    out, before = old
    _rename_spy(monkeypatch, fail_call, after)
    with pytest.raises(KeyboardInterrupt):
        write_folder(out, FILES, force=True)
    monkeypatch.undo()
    assert tree(out) == before
    assert strays(out.parent) == []


def test_interrupt_just_after_the_new_folder_is_in_place(old, monkeypatch):
    """Either the old folder or the complete new one: here the new one, and no old copy left over."""
    out, _ = old
    _rename_spy(monkeypatch, 2, after=True)
    with pytest.raises(KeyboardInterrupt):
        write_folder(out, FILES, force=True)
    monkeypatch.undo()
    got = tree(out)
    got.pop(MARKER)
    assert got == FILES
    assert strays(out.parent) == []


def test_rename_os_error_is_a_user_error(old, monkeypatch):
    out, before = old
    _rename_spy(monkeypatch, 2, after=False, exc=lambda msg: OSError(18, "Invalid cross-device link"))
    with pytest.raises(UserError, match="cannot move the new folder into place"):
        write_folder(out, FILES, force=True)
    monkeypatch.undo()
    assert tree(out) == before
    assert strays(out.parent) == []


def test_interrupt_while_deleting_the_old_folder(old, monkeypatch):
    out, _ = old
    real = shutil.rmtree
    n = [0]

    def rmtree(path, *a, **k):
        n[0] += 1
        if n[0] == 1 and "gen2pac-old" in str(path):
            raise KeyboardInterrupt
        return real(path, *a, **k)

    monkeypatch.setattr(shutil, "rmtree", rmtree)
    with pytest.raises(KeyboardInterrupt):
        write_folder(out, FILES, force=True)
    monkeypatch.undo()
    got = tree(out)
    got.pop(MARKER)
    assert got == FILES
    assert strays(out.parent) == []


def test_force_replace_leaves_only_the_new_folder(old):
    out, _ = old
    write_folder(out, FILES, force=True)
    got = tree(out)
    assert got.pop(MARKER) == MARKER_TEXT
    assert got == FILES  # nothing of the old folder survives
    assert sorted(os.listdir(out.parent)) == ["project"]


def test_replace_without_force_is_refused(old):
    out, before = old
    with pytest.raises(UserError, match="add --force"):
        write_folder(out, FILES, force=False)
    assert tree(out) == before


def test_empty_folder_may_be_replaced(tmp_path):
    out = tmp_path / "project"
    out.mkdir()
    write_folder(out, FILES, force=False)
    assert (out / MARKER).is_file() and sorted(os.listdir(tmp_path)) == ["project"]


@pytest.mark.parametrize("force", [False, True])
def test_foreign_folder_is_never_deleted(tmp_path, force):
    out = tmp_path / "project"
    (out / "src").mkdir(parents=True)
    (out / "src" / "main.c").write_bytes(b"int main(void) { return 0; }\n")
    (out / ".hidden").write_bytes(b"\x00\x01")
    before = tree(out)
    with pytest.raises(UserError, match="did not write"):
        write_folder(out, FILES, force=force)
    assert tree(out) == before
    assert sorted(os.listdir(tmp_path)) == ["project"]


def test_stray_temporary_folder_of_another_run_is_not_reused_or_deleted(tmp_path):
    out = tmp_path / "project"
    stray = tmp_path / f".project.gen2pac-tmp-{os.getpid()}"
    stray.mkdir()
    (stray / "x").write_bytes(b"x")
    write_folder(out, FILES, force=False)
    assert (stray / "x").read_bytes() == b"x"
    assert sorted(os.listdir(tmp_path)) == [stray.name, "project"]


def test_file_names_cannot_leave_the_folder(tmp_path):
    with pytest.raises(UserError, match="would leave the output folder"):
        write_folder(tmp_path / "project", {"../evil.txt": b"x"}, force=False)
    assert os.listdir(tmp_path) == []


def test_check_destination_probe_leaves_nothing(tmp_path):
    check_destination(tmp_path / "a" / "b", force=False)
    assert os.listdir(tmp_path) == []


# ---------------------------------------------------------------------------- through the CLI
def run(*args):
    return CliRunner().invoke(main, list(args), catch_exceptions=False)


@pytest.fixture(scope="module")
def cli_old(tmp_path_factory):
    """A real gen2pac output folder, written by the CLI."""
    out = tmp_path_factory.mktemp("cli") / "project"
    r = run("plan", "--robot", "vs6556g", "--out", str(out), "--target", "all", "--seed", "2", *SMALL)
    assert r.exit_code == 0, r.output
    return out


@pytest.fixture
def old_copy(cli_old, tmp_path):
    out = tmp_path / "project"
    shutil.copytree(cli_old, out)
    return out, tree(out)


def _render_failing_on_call(monkeypatch, k: int, exc):
    import gen2pac.workflow.plan
    import gen2pac.targets

    real = gen2pac.targets.render
    n = [0]

    def render(target, ctx):
        n[0] += 1
        if n[0] == k:
            raise exc("injected failure while rendering")
        return real(target, ctx)

    monkeypatch.setattr(gen2pac.targets, "render", render)
    monkeypatch.setattr(gen2pac.workflow.plan, "render_target", render)  # the name render_files calls
    return n


@pytest.mark.slow
def test_cli_render_failure_midway_keeps_the_old_folder(old_copy, monkeypatch):
    out, before = old_copy
    n = _render_failing_on_call(monkeypatch, 3, RuntimeError)
    r = run("plan", "--robot", "vs6556g", "--out", str(out), "--target", "all", "--seed", "3", "--force", *SMALL)
    assert n[0] == 3  # it failed midway: two targets were rendered
    assert r.exit_code == 3 and "Traceback" not in r.output
    assert r.stderr.strip() == "error: internal error (RuntimeError: injected failure while rendering); " \
                               "rerun with --debug and report it"
    assert tree(out) == before
    assert strays(out.parent) == []


@pytest.mark.slow
def test_cli_render_failure_midway_writes_nothing_new(tmp_path, monkeypatch):
    out = tmp_path / "fresh" / "project"
    _render_failing_on_call(monkeypatch, 2, UserError)
    r = run("plan", "--robot", "vs6556g", "--out", str(out), "--target", "all", *SMALL)
    assert r.exit_code == 2 and r.stderr.strip() == "error: injected failure while rendering"
    assert os.listdir(tmp_path) == []


@pytest.mark.slow
def test_cli_interrupt_while_writing_keeps_the_old_folder(old_copy, monkeypatch):
    out, before = old_copy
    real = Path.write_bytes
    n = [0]

    def write_bytes(self, data):
        n[0] += 1
        if n[0] == 4:
            raise KeyboardInterrupt
        return real(self, data)

    monkeypatch.setattr(Path, "write_bytes", write_bytes)
    r = run("plan", "--robot", "vs6556g", "--out", str(out), "--target", "all", "--seed", "3", "--force", *SMALL)
    monkeypatch.undo()
    assert r.exit_code == 130 and "Traceback" not in r.output
    assert r.stderr.strip() == "error: interrupted; nothing was written"
    assert tree(out) == before
    assert strays(out.parent) == []


@pytest.mark.slow
def test_cli_force_replaces_a_gen2pac_folder_and_leaves_nothing_else(old_copy):
    out, before = old_copy
    r = run("plan", "--robot", "vs6556g", "--out", str(out), "--seed", "3", "--force", *SMALL)
    assert r.exit_code == 0, r.output
    after = tree(out)
    assert after != before
    assert sorted({p.split("/")[0] for p in after}) == [MARKER, "denso-rc7", "plan.json", "report.html", "trajectory.csv"]
    assert sorted(os.listdir(out.parent)) == ["project"]


def _unlink_refused(monkeypatch, name: str):
    """os.unlink refuses ``name`` (as for a file on a read-only mount or one held open on Windows)."""
    real = os.unlink

    def unlink(path, *a, **k):
        if os.path.basename(path) == name:
            raise PermissionError(13, "Permission denied")
        return real(path, *a, **k)

    monkeypatch.setattr(os, "unlink", unlink)


def test_an_old_folder_that_cannot_be_deleted_is_named_in_one_warning(old, monkeypatch):
    """Issue 24: --force that could not delete the old folder left .project.gen2pac-old-<pid> silently."""
    out, _ = old
    _unlink_refused(monkeypatch, "x.bin")
    warnings = write_folder(out, FILES, force=True)
    monkeypatch.undo()
    got = tree(out)
    got.pop(MARKER)
    assert got == FILES  # the new folder is in place
    left = strays(out.parent)
    assert len(left) == 1 and len(warnings) == 1, (left, warnings)
    w = warnings[0]
    assert w.startswith("warning: ") and left[0] in w and "keep/deep/x.bin" in w and "Permission denied" in w
    assert "delete it by hand" in w
    shutil.rmtree(out.parent / left[0])


def test_the_cli_prints_the_warning_of_an_old_folder_left_behind(tmp_path, monkeypatch):
    prog = Path(__file__).resolve().parents[1] / "fixtures" / "programs" / "denso" / "PICKP.pac"
    jt = prog.with_name("PICKP_JT.pac")
    args = ["simulate", str(prog), "--jtable", str(jt), "--robot", "vs6556g", "--out", str(tmp_path / "sim")]
    first = CliRunner().invoke(main, args, catch_exceptions=False)
    assert first.exit_code == 0, first.output
    _unlink_refused(monkeypatch, "plan.json" if (tmp_path / "sim" / "plan.json").exists() else MARKER)
    r = CliRunner().invoke(main, [*args, "--force"], catch_exceptions=False)
    monkeypatch.undo()
    assert r.exit_code == 0, r.output
    lines = [ln for ln in r.stderr.splitlines() if "gen2pac-old" in ln]
    assert len(lines) == 1 and lines[0].startswith("warning: --out") and "Permission denied" in lines[0], r.stderr
    left = strays(tmp_path)
    assert len(left) == 1 and left[0] in lines[0]
    shutil.rmtree(tmp_path / left[0])
