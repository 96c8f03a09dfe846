"""Plug-ins through entry points (groups gen2pac.targets and gen2pac.robots), in process: fake
installed distributions (a dist-info folder with entry_points.txt on sys.path) that work, and ones
that fail in every way the registries check; each failure is one line naming the package, and the
rest is untouched. The example package installed for real: tests/targets/test_plugin_example.py."""

from __future__ import annotations

import shutil
import textwrap

import pytest
from click.testing import CliRunner

from gen2pac.cli import main
from gen2pac.model import registry as robots_registry
from gen2pac.resources import robots_dir
from gen2pac.targets import registry as targets_registry


def _dist(root, name: str, version: str, entry_points: str) -> None:
    info = root / f"{name.replace('-', '_')}-{version}.dist-info"
    info.mkdir(parents=True)
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {name}\nVersion: {version}\n")
    (info / "entry_points.txt").write_text(textwrap.dedent(entry_points))


@pytest.fixture
def plugins(tmp_path, monkeypatch):
    """A site folder of fake distributions on sys.path; the registries reloaded before and after."""
    site = tmp_path / "site"
    site.mkdir()
    monkeypatch.syspath_prepend(str(site))
    targets_registry.registry.cache_clear()
    robots_registry.registry.cache_clear()
    yield site
    targets_registry.registry.cache_clear()
    robots_registry.registry.cache_clear()


GOOD_TARGET = '''
"""A target plug-in for the tests: one text file."""
from pathlib import Path
from gen2pac.targets.base import Target

TARGETS = (Target(name="toy-txt", folder="toy-txt", description="toy text target", files=(("p.txt.j2", "{name}.txt"),),
                  encoding="ascii", newline="\\n", decimals=2, name_pattern=r"[A-Z]+", name_max=8,
                  reserved=frozenset({"END"}), name_rule="capitals, at most 8",
                  templates=str(Path(__file__).parent / "toy_templates")),)
'''


def _target_plugins(site):
    (site / "toy_plugin.py").write_text(GOOD_TARGET)
    (site / "toy_templates" / "toy-txt").mkdir(parents=True)
    (site / "toy_templates" / "toy-txt" / "p.txt.j2").write_text(
        "{{ name }} {{ n_points }} points\n{% include '_shared/limit_use.txt.j2' %}")
    (site / "toy_bad.py").write_text(GOOD_TARGET.replace('name="toy-txt", folder="toy-txt"',
                                                         'name="denso-rc7", folder="toy2"')
                                     + "\nNOT_TARGETS = 1\nBROKEN = object()\n")
    (site / "toy_missing.py").write_text(GOOD_TARGET.replace('"p.txt.j2"', '"missing.j2"')
                                         .replace('"toy-txt"', '"toy-missing"'))
    _dist(site, "toy-targets", "1.2", """
        [gen2pac.targets]
        toy = toy_plugin
        """)
    _dist(site, "toy-broken", "0.3", """
        [gen2pac.targets]
        a_import = toy_no_such_module
        b_object = toy_bad:BROKEN
        c_clash = toy_bad
        d_template = toy_missing
        """)


def test_target_plugins_are_listed_and_broken_ones_are_one_line_each(plugins):
    _target_plugins(plugins)
    r = CliRunner().invoke(main, ["targets"])
    assert r.exit_code == 0, r.output
    lines = r.output.splitlines()
    assert [ln.split()[0] for ln in lines[:6]] == ["denso-rc7", "denso-rc8", "kuka-krc4", "abb-irc5", "csv", "toy-txt"]
    assert lines[5].endswith("[toy-targets 1.2 (plug-in)]") and lines[0].endswith("[gen2pac 0.1.0]")
    broken = lines[6:]
    assert len(broken) == 4 and all(ln.startswith("broken: plug-in '") and "of toy-broken 0.3" in ln for ln in broken)
    assert "'a_import'" in broken[0] and "cannot import toy_no_such_module: ModuleNotFoundError" in broken[0]
    assert "'b_object'" in broken[1] and "has no TARGETS" in broken[1]
    assert "'c_clash'" in broken[2] and "target name 'denso-rc7' is taken by gen2pac 0.1.0" in broken[2]
    assert "'d_template'" in broken[3] and "template toy-missing/missing.j2 not found" in broken[3]


def test_a_target_plugin_renders_with_its_own_templates_and_gen2pacs_shared_ones(plugins, tmp_path):
    _target_plugins(plugins)
    from gen2pac.errors import UserError
    from gen2pac.targets import TARGETS, check_name, render, resolve_targets  # the table is built here

    tg = TARGETS["toy-txt"]
    assert resolve_targets(("all",), "denso-rc7")[-1] is tg
    check_name(tg, "ABC")
    with pytest.raises(UserError, match="not a valid toy-txt program name: use capitals, at most 8"):
        check_name(tg, "abc")
    ctx = {"name": "ABC", "n_points": "3", "limit_use": [{"joint": "J1", "torque": "1 %", "velocity": "2 %",
                                                           "acceleration": "-"}], "check_period": "2.0 ms"}
    text = render(tg, ctx)["ABC.txt"].decode()
    assert text.startswith("ABC 3 points\n") and "J1" in text and "torque" in text  # _shared/ from gen2pac
    with pytest.raises(UserError, match=r"unknown target 'nope'.*not loaded: plug-in 'a_import' of toy-broken 0\.3"):
        resolve_targets(("nope",), "denso-rc7")


def test_without_plugins_the_table_is_gen2pacs_own(plugins):
    import gen2pac.targets.denso.read  # noqa: F401  (a family's read.py must not clash with its entry point)
    from gen2pac.targets import TARGETS

    assert list(TARGETS) == ["denso-rc7", "denso-rc8", "kuka-krc4", "abb-irc5", "csv"]
    assert targets_registry.broken() == ()
    assert all(f.builtin and f.package == "gen2pac" for f in targets_registry.registry()[0])


READER = GOOD_TARGET + '''
SUFFIXES = (".toy",)
LANGUAGE = "toy"


class Prog:
    def __init__(self, name, seconds):
        self.name, self.seconds, self.skipped, self.notes = name, seconds, (), ("read by the toy reader",)


def read_program(path):
    text = Path(path).read_text()
    return Prog(Path(path).stem, float(text.split()[1]))


def predict_program(program, robot, params, ext_speed=100.0):
    from gen2pac.execution.engine import Prediction
    import numpy as np
    return Prediction(cycle_s=program.seconds * 100.0 / ext_speed, motions=(), q0=np.zeros(robot.dof),
                      model="toy: the seconds in the file")
'''


def _reader_plugins(site):
    _target_plugins(site)
    for folder in ("toy-read", "toy-clash"):
        shutil.copytree(site / "toy_templates" / "toy-txt", site / "toy_templates" / folder)
    (site / "toy_reader.py").write_text(READER.replace('"toy-txt"', '"toy-read"'))
    (site / "toy_clash.py").write_text(READER.replace('"toy-txt"', '"toy-clash"').replace('(".toy",)', '(".PAC",)'))
    _dist(site, "toy-reader", "2.0", """
        [gen2pac.targets]
        reader = toy_reader
        suffix_clash = toy_clash
        """)


def test_simulate_reads_a_plugin_program_through_its_reader_and_controller(plugins, tmp_path):
    """Issue 19 part 3: a plug-in's reader and virtual controller are what simulate uses for its
    suffix, by the same table as gen2pac's own (a clashing suffix is a broken plug-in)."""
    _reader_plugins(plugins)
    prog = tmp_path / "CELL.toy"
    prog.write_text("CELL 2.5\n")
    r = CliRunner().invoke(main, ["simulate", str(prog), "--robot", "vs6556g", "--ext-speed", "50"])
    assert r.exit_code == 0, r.output
    assert "CELL.toy: predicted cycle 5.000 s" in r.output and "read by the toy reader" in r.output
    r = CliRunner().invoke(main, ["simulate", str(prog), "--robot", "vs6556g", "--jtable", str(prog)])
    assert r.exit_code == 2 and "--jtable" in r.stderr and "CELL.toy is a toy program" in r.stderr, r.output
    r = CliRunner().invoke(main, ["targets"])
    clash = [ln for ln in r.output.splitlines() if "'suffix_clash'" in ln]
    assert len(clash) == 1 and "program suffix '.pac' is read by gen2pac 0.1.0" in clash[0], r.output
    r = CliRunner().invoke(main, ["import", str(prog), "--robot", "vs6556g", "--out", str(tmp_path / "imp")])
    assert r.exit_code == 2 and "gen2pac import cannot re-plan toy programs" in r.stderr, r.output
    assert not (tmp_path / "imp").exists()
    bad = tmp_path / "x.nope"
    bad.write_text("")
    r = CliRunner().invoke(main, ["simulate", str(bad), "--robot", "vs6556g"])
    assert r.exit_code == 2 and ".toy" in r.stderr and ".pac" in r.stderr, r.output


def test_the_builtin_families_read_through_the_same_interface(plugins):
    fams = {f.name: f for f in targets_registry.registry()[0]}
    assert {x for f in fams.values() for x in f.suffixes} == {".pac", ".pcs", ".src", ".mod"}
    assert fams["denso"].read_options == ("jtable",) and fams["kuka"].read_options == ("config_dat",)
    assert fams["abb"].read_options == () and fams["csv"].read is None
    for name in ("denso", "kuka", "abb"):  # what gen2pac import uses, through the same table
        assert fams[name].import_steps is not None and fams[name].carry is not None, name
    assert fams["denso"].source_target is not None and fams["csv"].import_steps is None
    assert targets_registry.reader_folders() == {"denso-rc7": ".pac", "denso-rc8": ".pcs", "kuka-krc4": ".src",
                                                 "abb-irc5": ".mod"}


def test_robot_plugins_add_robots_and_broken_ones_are_one_line_each(plugins):
    from gen2pac.model.robot import known_robots, load_robot

    shutil.copytree(robots_dir() / "planar3", plugins / "toy_robots_data" / "toyarm")
    shutil.copytree(robots_dir() / "planar3", plugins / "toy_misnamed" / "other")  # robot.toml: name = "planar3"
    toml = plugins / "toy_robots_data" / "toyarm" / "robot.toml"
    toml.write_text(toml.read_text().replace('name = "planar3"', 'name = "toyarm"', 1))
    shutil.copytree(robots_dir() / "planar3", plugins / "toy_clash" / "vs6556g")
    toml = plugins / "toy_clash" / "vs6556g" / "robot.toml"
    toml.write_text(toml.read_text().replace('name = "planar3"', 'name = "vs6556g"', 1))
    (plugins / "toy_robots.py").write_text(
        '"""Robots for the tests."""\nfrom pathlib import Path\nHERE = Path(__file__).parent\n'
        'def folders():\n    return [HERE / "toy_robots_data"]\n'
        'def clash():\n    return HERE / "toy_clash"\n'
        'NOT_A_FOLDER = 42\nEMPTY = HERE / "toy_empty"\nMISNAMED = str(HERE / "toy_misnamed")\n')
    (plugins / "toy_empty").mkdir()
    _dist(plugins, "toy-robots", "2.0", """
        [gen2pac.robots]
        arms = toy_robots:folders
        clash = toy_robots:clash
        number = toy_robots:NOT_A_FOLDER
        empty = toy_robots:EMPTY
        missing = toy_no_such_robots:x
        misnamed = toy_robots:MISNAMED
        """)
    assert "toyarm" in known_robots() and "vs6556g" in known_robots()
    assert robots_registry.robot_sources()["vs6556g"].builtin  # a clash keeps gen2pac's own robot
    r = load_robot("toyarm")
    assert r.name == "toyarm" and r.dof == 3
    out = CliRunner().invoke(main, ["robots"])
    assert out.exit_code == 0, out.output
    assert "(toy-robots 2.0 (plug-in))" in next(ln for ln in out.output.splitlines() if ln.startswith("toyarm:"))
    broken = [ln for ln in out.output.splitlines() if ln.startswith("broken:")]
    assert len(broken) == 5 and all("of toy-robots 2.0 (gen2pac.robots)" in ln for ln in broken)
    text = "\n".join(broken)
    assert "robot 'vs6556g' is provided by gen2pac 0.1.0 already; kept that one" in text
    assert "names 42, not a folder" in text and "provides no robot" in text
    assert "cannot import toy_no_such_robots:x: ModuleNotFoundError" in text
    assert "names the robot 'planar3', its folder 'other'" in text and "other" not in known_robots()
    from gen2pac.errors import UserError

    with pytest.raises(UserError, match="unknown robot 'nope'; known robots: .*toyarm.*; not loaded: plug-in"):
        load_robot("nope")
