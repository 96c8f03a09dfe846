"""Golden files: the emitted files of fixed jobs (see tests/golden_jobs.py): programs and texts byte for
byte, numeric tables value by value within a stated tolerance (tests/golden_compare.py)."""

import os

import pytest

from golden_compare import difference
from golden_jobs import GOLDEN, JOBS, job_files

UPDATE = os.environ.get("GEN2PAC_UPDATE_GOLDEN") == "1"


@pytest.mark.parametrize("job", sorted(JOBS))
def test_emitted_programs_match_golden_files(job):
    files = job_files(job)
    root = GOLDEN / job
    if UPDATE:
        for old in sorted(root.rglob("*"), reverse=True):
            old.unlink() if old.is_file() else old.rmdir()
        for rel, data in files.items():
            (root / rel).parent.mkdir(parents=True, exist_ok=True)
            (root / rel).write_bytes(data)
    on_disk = {str(p.relative_to(root)): p.read_bytes() for p in root.rglob("*") if p.is_file()}
    assert sorted(on_disk) == sorted(files), "the set of emitted files changed"
    for rel in sorted(files):
        why = difference(rel, files[rel], on_disk[rel])
        assert why is None, f"{job}/{rel} differs from its golden file: {why}"


def test_golden_set_covers_every_target():
    from gen2pac.targets import TARGETS

    for job in JOBS:
        folders = {p.name for p in (GOLDEN / job).iterdir() if p.is_dir()}
        assert folders == {t.folder for t in TARGETS.values()}, job
