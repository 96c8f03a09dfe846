"""The same inputs and seed give byte-identical output folders: in separate processes, from different
working directories and output paths, with different hash seeds and BLAS thread counts, with the
default planner's two starts forked or serial (GEN2PAC_JOBS=1), and in process. No timestamps,
absolute paths or hash-order dependence in the files."""

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

from gen2pac.cli import main
from gen2pac.resources import robots_dir

VS_ALL = ["--robot", "vs6556g", "--target", "all", "--generations", "8", "--population", "12", "-q"]
PLANAR = ["--robot", "planar3", "-q"]


def console_script() -> str:
    exe = Path(sys.executable).parent / ("gen2pac.exe" if os.name == "nt" else "gen2pac")
    return str(exe) if exe.exists() else shutil.which("gen2pac") or pytest.skip("gen2pac console script not found")


def tree(root: Path) -> dict[str, bytes]:
    return {str(p.relative_to(root)): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file()}


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Every job in its own process, all started at once; each twice with a different environment."""
    base = tmp_path_factory.mktemp("det")
    exe = console_script()
    jobs = {
        # name: (args, environment differences)
        "vs-a": (VS_ALL + ["--seed", "1"], {"OPENBLAS_NUM_THREADS": "1", "PYTHONHASHSEED": "1"}),
        "vs-b": (VS_ALL + ["--seed", "1"], {"OPENBLAS_NUM_THREADS": "2", "PYTHONHASHSEED": "2", "GEN2PAC_JOBS": "1"}),
        # within the command limits the default move's optimum is the straight line for any seed: the
        # seed's effect is shown on physics alone, where the path curves
        "vs-phys-seed1": (VS_ALL + ["--seed", "1", "--limits", "physics"], {}),
        "vs-phys-seed2": (VS_ALL + ["--seed", "2", "--limits", "physics"], {}),
        "planar-a": (PLANAR, {"PYTHONHASHSEED": "3", "OMP_NUM_THREADS": "1"}),
        "planar-b": (PLANAR, {"PYTHONHASHSEED": "4", "OPENBLAS_NUM_THREADS": "3", "GEN2PAC_JOBS": "1"}),
    }
    procs = {}
    for name, (args, env_extra) in jobs.items():
        cwd = base / f"cwd-{name}"  # a different working directory and output path per run
        cwd.mkdir()
        env = {k: v for k, v in os.environ.items() if k not in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS",
                                                                   "MKL_NUM_THREADS", "PYTHONHASHSEED",
                                                                   "GEN2PAC_JOBS")}
        env.update(env_extra)
        out = f"out-{name}" if name.endswith("a") else str(cwd / "nested" / f"out-{name}")  # relative / absolute
        procs[name] = (subprocess.Popen([exe, "plan", "--out", out, *args], cwd=cwd, env=env,
                                        stdout=subprocess.PIPE, stderr=subprocess.PIPE), cwd / out)
    result = {}
    for name, (p, out) in procs.items():
        so, se = p.communicate(timeout=600)
        assert p.returncode == 0, (name, so.decode(), se.decode())
        assert so == b"" and se == b"", (name, so, se)  # -q: nothing printed
        result[name] = out
    return base, result


@pytest.mark.parametrize("a, b", [("vs-a", "vs-b"), ("planar-a", "planar-b")])
def test_same_job_gives_byte_identical_folders(runs, a, b):
    _, out = runs
    ta, tb = tree(out[a]), tree(out[b])
    assert sorted(ta) == sorted(tb)
    for rel in ta:
        assert ta[rel] == tb[rel], f"{rel} differs between two runs of the same job"
    if a.startswith("vs"):
        assert {rel.split("/")[0] for rel in ta} == {".gen2pac-output", "plan.json", "trajectory.csv", "csv",
                                                      "denso-rc7", "denso-rc8", "kuka-krc4", "abb-irc5",
                                                      "report.html"}


def test_a_different_seed_gives_a_different_plan(runs):
    _, out = runs
    p1 = json.loads((out["vs-phys-seed1"] / "plan.json").read_text())
    p2 = json.loads((out["vs-phys-seed2"] / "plan.json").read_text())
    assert p1["seed"] == 1 and p2["seed"] == 2
    assert p1["moves"][0]["node_points_deg"] != p2["moves"][0]["node_points_deg"]
    assert (out["vs-phys-seed1"] / "plan.json").read_bytes() != (out["vs-phys-seed2"] / "plan.json").read_bytes()


def _leaks(files: dict[str, bytes], forbidden: list[str]) -> list[str]:
    bad = []
    for rel, data in files.items():
        text = data.decode("ascii")  # every output file is ASCII
        for f in forbidden:
            if f and f in text:
                bad.append(f"{rel}: {f}")
        if not rel.endswith(".csv"):
            if re.search(r"\b(19|20)\d\d-[01]\d-[0-3]\d\b", text) or re.search(r"\b[0-2]\d:[0-5]\d:[0-5]\d\b", text):
                bad.append(f"{rel}: a date or time of day")
    return bad


def _forbidden(*extra) -> list[str]:
    home = os.path.expanduser("~")
    return [str(robots_dir()), str(robots_dir().parent), os.getcwd(), sys.prefix,
            *(x for x in [home] if len(home) > 1), *map(str, extra)]


def test_no_absolute_paths_or_timestamps(runs):
    base, out = runs
    for name, folder in out.items():
        assert _leaks(tree(folder), _forbidden(base, folder)) == [], name
        plan = json.loads((folder / "plan.json").read_text())
        assert "compute_ms" not in json.dumps(plan)
        assert not re.search(r'"(date|time_stamp|timestamp|created|host|user|path|source_dir|urdf_path)"',
                             (folder / "plan.json").read_text())


@pytest.mark.slow
def test_user_urdf_job_writes_no_absolute_path(tmp_path):
    """A URDF without robot.toml: its provenance names the file, not where it lies."""
    src = tmp_path / "my robot" / "arm.urdf"
    src.parent.mkdir()
    shutil.copy(robots_dir() / "planar3" / "planar3.urdf", src)
    out = tmp_path / "out"
    r = CliRunner().invoke(main, ["plan", "--urdf", str(src), "--start", "0,0,0", "--goal", "60,30,10",
                                  "--out", str(out), "--generations", "8", "--population", "12", "-q"],
                           catch_exceptions=False)
    assert r.exit_code == 0, r.output
    files = tree(out)
    assert _leaks(files, _forbidden(tmp_path, src)) == []
    assert json.loads(files["plan.json"])["robot"]["provenance"] == {"source": "user URDF arm.urdf"}


@pytest.mark.slow
def test_in_process_run_matches_the_separate_processes(runs, tmp_path):
    """pytest has numpy loaded with its default thread count: the planner pins BLAS itself."""
    _, out = runs
    r = CliRunner().invoke(main, ["plan", "--out", str(tmp_path / "p"), *VS_ALL, "--seed", "1"],
                           catch_exceptions=False)
    assert r.exit_code == 0, r.output
    assert tree(tmp_path / "p") == tree(out["vs-a"])


def test_one_blas_thread_pins_and_restores():
    import scipy.linalg  # noqa: F401  (one_blas_thread loads scipy's OpenBLAS too: find it here as well)
    import scipy.optimize  # noqa: F401

    from gen2pac.planning.blas import _controls, one_blas_thread

    controls = _controls()
    if not controls:
        pytest.skip("no OpenBLAS found among the loaded libraries")
    before = [get() for get, _ in controls]
    try:
        for _, set_ in controls:
            set_(2)
        with one_blas_thread():
            assert [get() for get, _ in _controls()] == [1] * len(controls)
        assert [get() for get, _ in controls] == [2] * len(controls)
    finally:
        for (_, set_), n in zip(controls, before):
            set_(n)
