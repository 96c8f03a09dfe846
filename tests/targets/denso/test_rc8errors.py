"""The RC8 error table (targets/denso/bcap/rc8errors.py): every text is finished prose."""

from __future__ import annotations

import re

import pytest

from gen2pac.targets.denso.bcap import rc8errors

ENTRIES = [(f"0x{code:08X}", entry) for table in (rc8errors.CODES, rc8errors.AXIS_CODES)
           for code, entry in table.items()]


@pytest.mark.parametrize("code, entry", ENTRIES, ids=[c for c, _ in ENTRIES])
def test_no_text_of_the_table_holds_an_unformatted_placeholder(code, entry):
    for text in entry:
        assert not re.search(r"\{[^{}]*\}", text), f"{code}: {text!r}"


def test_the_auto_mode_code_names_the_clear_step_in_words():
    step = rc8errors.next_step(0x84201486)
    assert "{" not in step and rc8errors.CLEAR in step
