"""The golden comparison itself (tests/golden_compare.py): what it lets through and what it catches."""

from golden_compare import ABS_TOL, difference

ROW = "time_s,move,q1_rad\n0.000000,1,0.48707327\n0.008000,1,0.50000000\n"


def test_a_programs_last_digit_is_a_difference():
    assert difference("GAMOVE.pac", b"J10 = (1.000)\n", b"J10 = (1.001)\n") is not None
    assert difference("README.txt", b"a\n", b"a\n") is None


def test_a_tables_last_digit_is_not():
    got = ROW.replace("0.48707327", "0.48707326").encode()
    assert difference("csv/trajectory.csv", got, ROW.encode()) is None


def test_a_table_beyond_the_tolerance_is_named_by_line_and_cell():
    got = ROW.replace("0.50000000", f"{0.5 + 3 * ABS_TOL:.8f}").encode()
    why = difference("csv/trajectory.csv", got, ROW.encode())
    assert why is not None and "line 3, cell 3" in why


def test_a_table_with_other_rows_or_text_differs():
    assert difference("t.csv", ROW.encode() + b"0.016000,1,0.5\n", ROW.encode()) is not None
    assert difference("t.csv", ROW.replace("q1_rad", "q1_deg").encode(), ROW.encode()) is not None
    assert difference("t.csv", ROW.replace("0.000000,1,", "0.000000,2,").encode(), ROW.encode()) is not None
    assert difference("t.csv", ROW.replace("0.000000,1,", "0.000000,1.0,").encode(), ROW.encode()) is None


def test_plan_json_numbers_within_the_tolerance_and_everything_else_exactly():
    golden = b'{"duration_s": 1.368001, "program": "GAMOVE", "moves": [{"n": 21, "ok": true}]}'
    assert difference("plan.json", b'{"duration_s": 1.3680011, "program": "GAMOVE", "moves": [{"n": 21, "ok": true}]}',
                      golden) is None
    assert "duration_s" in difference("plan.json", golden.replace(b"1.368001", b"1.369"), golden)
    assert "moves[0].n" in difference("plan.json", golden.replace(b"21", b"22"), golden)
    assert "moves[0].ok" in difference("plan.json", golden.replace(b"true", b"false"), golden)
    assert "program" in difference("plan.json", golden.replace(b"GAMOVE", b"GAMOVE2"), golden)
    assert difference("plan.json", golden.replace(b', "ok": true', b""), golden) is not None
