"""The example target plug-in (examples/gen2pac-fanuc, FANUC TP) installed into a temporary virtual
environment: it appears in `gen2pac targets` with its package and version, renders its golden file
(fixtures/golden/plugin-fanuc/), its reader and virtual controller agree with the emitter, and
gen2pac's own targets write the same files with it as without it.

Offline: the temporary environment sees this one's packages (a .pth file that adds its
site-packages), and the example is built with `pip --no-deps --no-build-isolation --no-index`
from a copy (the checkout is not written to). Regenerate the golden file with
GEN2PAC_UPDATE_GOLDEN=1, then read the diff."""

from __future__ import annotations

import json
import os
import shutil
import site
import subprocess
import sys
import venv

import pytest
from click.testing import CliRunner

from golden_compare import difference
from paths import REPO

pytestmark = pytest.mark.slow  # builds and installs a package, then plans the default move

EXAMPLE = REPO / "examples" / "gen2pac-fanuc"
GOLDEN = REPO / "fixtures" / "golden" / "plugin-fanuc"
DEFAULT = REPO / "fixtures" / "golden" / "vs6556g-default"
UPDATE = os.environ.get("GEN2PAC_UPDATE_GOLDEN") == "1"


@pytest.fixture(scope="module")
def env(tmp_path_factory):
    """A virtual environment with gen2pac (this one's, through a .pth file) and the example plug-in."""
    tmp = tmp_path_factory.mktemp("plugin")
    root = tmp / "venv"
    venv.EnvBuilder(with_pip=False).create(root)
    py = root / "bin" / "python"
    purelib = subprocess.run([str(py), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                             capture_output=True, text=True, check=True).stdout.strip()
    outer = [p for p in site.getsitepackages() if os.path.isdir(p)]
    with open(os.path.join(purelib, "gen2pac_outer.pth"), "w") as f:
        f.write("".join(f"import site; site.addsitedir({p!r})\n" for p in outer))
    src = tmp / "src"
    shutil.copytree(EXAMPLE, src, ignore=shutil.ignore_patterns("build", "*.egg-info", "__pycache__"))
    r = subprocess.run([sys.executable, "-m", "pip", "--python", str(py), "install", "-q", "--no-deps",
                        "--no-build-isolation", "--no-index", str(src)], capture_output=True, text=True)
    if r.returncode != 0:
        pytest.fail(f"installing the example plug-in failed:\n{r.stdout[-2000:]}\n{r.stderr[-3000:]}")
    return py, tmp


def _run(py, *args, cwd):
    return subprocess.run([str(py), "-m", "gen2pac.cli", *args], capture_output=True, text=True, cwd=cwd)


def test_the_plugin_appears_in_gen2pac_targets_with_its_package(env):
    py, tmp = env
    r = _run(py, "targets", cwd=tmp)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert lines[-1].startswith("fanuc-tp ") and lines[-1].endswith("[gen2pac-fanuc 0.1.0 (plug-in)]")
    assert [ln.split()[0] for ln in lines] == ["denso-rc7", "denso-rc8", "kuka-krc4", "abb-irc5", "csv", "fanuc-tp"]
    assert "broken" not in r.stdout


def test_the_plugin_renders_its_golden_file_and_changes_nothing_else(env):
    py, tmp = env
    out = tmp / "project"
    r = _run(py, "plan", "--robot", "vs6556g", "--target", "denso-rc7", "--target", "fanuc-tp", "--out", str(out),
             "-q", "--no-report", cwd=tmp)
    assert r.returncode == 0, r.stderr
    files = {p.name: p.read_bytes() for p in (out / "fanuc-tp").iterdir()}
    assert sorted(files) == ["GAMOVE.ls", "README.txt"]
    if UPDATE:
        shutil.rmtree(GOLDEN, ignore_errors=True)
        (GOLDEN / "fanuc-tp").mkdir(parents=True)
        for name, data in files.items():
            (GOLDEN / "fanuc-tp" / name).write_bytes(data)
    for name, data in files.items():
        assert data == (GOLDEN / "fanuc-tp" / name).read_bytes(), f"plugin-fanuc/fanuc-tp/{name} differs"
    for p in (DEFAULT / "denso-rc7").iterdir():  # gen2pac's own target, as without the plug-in
        why = difference(p.name, (out / "denso-rc7" / p.name).read_bytes(), p.read_bytes())
        assert why is None, f"{p.name}: {why}"
    plan = json.loads((out / "plan.json").read_text())
    assert plan["targets"] == ["denso-rc7", "fanuc-tp"]
    ex = plan["execution"]["fanuc-tp"]
    assert ex["program"] == "GAMOVE" and ex["predicted_s"] <= ex["naive_predicted_s"] + 1e-9
    assert ex["model"].startswith("FANUC J (plug-in example)")
    # its reader and virtual controller, found through the registry, time the file as the emitter did
    code = ("import sys; from gen2pac.targets.registry import family_of; from gen2pac.model.robot import load_robot; "
            "from gen2pac.execution.params import load_params; f = family_of('fanuc-tp'); r = load_robot('vs6556g'); "
            "p = f.read(sys.argv[1]); print(f.suffixes, f.package, f.version, len(p.moves), "
            "f.predict(p, r, load_params(r)).cycle_s)")
    r = subprocess.run([str(py), "-c", code, str(out / "fanuc-tp" / "GAMOVE.ls")], capture_output=True, text=True,
                       cwd=tmp)
    assert r.returncode == 0, r.stderr
    suffixes, package, version, moves, cycle = r.stdout.rsplit(" ", 4)
    assert (suffixes, package, version) == ("('.ls',)", "gen2pac-fanuc", "0.1.0")
    assert int(moves) == 2 and abs(float(cycle) - ex["predicted_s"]) <= 1e-6
    # gen2pac simulate on the folder: the plug-in's folder is read with gen2pac's own, by the same table
    r = _run(py, "simulate", str(out), cwd=tmp)
    assert r.returncode == 0, r.stderr
    assert f"GAMOVE.ls: predicted cycle {ex['predicted_s']:.3f} s" in r.stdout, r.stdout
    assert "GAMOVE.pac: predicted cycle" in r.stdout and "GAMOVE_PATH.pac: predicted cycle" in r.stdout
    # gen2pac import: a plug-in without import_steps is refused in one line; a program of gen2pac's
    # own language re-planned for the plug-in's target is read back by the plug-in's reader
    r = _run(py, "import", str(out / "fanuc-tp" / "GAMOVE.ls"), "--robot", "vs6556g", "--out", str(tmp / "imp1"),
             cwd=tmp)
    assert r.returncode == 2 and r.stderr.strip().count("\n") == 0, r.stderr
    assert "cannot re-plan FANUC TP programs (gen2pac-fanuc 0.1.0 (plug-in) reads and times them" in r.stderr
    assert not (tmp / "imp1").exists()
    r = _run(py, "import", str(out / "denso-rc7" / "GAMOVE.pac"), "--robot", "vs6556g", "--target", "fanuc-tp",
             "--out", str(tmp / "imp2"), "-q", cwd=tmp)
    assert r.returncode == 0, r.stderr
    cmp = json.loads((tmp / "imp2" / "plan.json").read_text())["import"]
    assert cmp["target"] == "fanuc-tp" and cmp["total"]["new_predicted_s"] == pytest.approx(ex["predicted_s"], abs=1e-6)


def test_a_bad_name_for_the_plugin_target_is_one_line(env):
    py, tmp = env
    r = _run(py, "plan", "--robot", "vs6556g", "--target", "fanuc-tp", "--name", "LONGNAME9", "--out",
             str(tmp / "x"), "-q", cwd=tmp)
    assert r.returncode == 2 and r.stderr.strip().count("\n") == 0
    assert "is not a valid fanuc-tp program name" in r.stderr and "at most 8 characters" in r.stderr


def test_without_the_plugin_there_is_no_fanuc_target():
    from gen2pac.cli import main

    r = CliRunner().invoke(main, ["targets"])
    assert r.exit_code == 0 and "fanuc-tp" not in r.output
    r = CliRunner().invoke(main, ["plan", "--robot", "vs6556g", "--target", "fanuc-tp", "--out", "never", "-q"])
    assert r.exit_code == 2 and "unknown target 'fanuc-tp'" in r.stderr
