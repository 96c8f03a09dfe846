"""b-CAP slave-mode streaming (issue 11): the codec byte for byte, the client, time scaling and the
limits check, and whole sessions against a fake RC8 on 127.0.0.1 with injected faults.

Everything binds and connects to 127.0.0.1 only. Fault tests use a short synthetic trajectory and a
fast fake clock; the full-length default job at the honest 8 ms period is marked slow.
"""

from __future__ import annotations

import csv
import json
import math
import os
import re
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from bcap_server import LOCALHOST, FakeRC8, Faults
from gen2pac.targets.denso import bcap, stream
from gen2pac.targets.denso.bcap import (
    E_BUF_FULL,
    S_EXECUTING,
    VT_BOOL,
    VT_BSTR,
    VT_I2,
    VT_I4,
    VT_R4,
    VT_R8,
    VT_UI1,
    BCapClient,
    BCapFailure,
    BCapProtocolError,
    BCapTimeout,
    Packet,
    Variant,
    decode_packet,
    decode_variant,
    describe_request,
    encode_packet,
    encode_variant,
)
from gen2pac.cli import main
from gen2pac.errors import InfeasibleError
from gen2pac.model.robot import load_robot

FAST = settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
NESTED = settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])
START_DEG = [-90.0, -90.0, 0.0, 0.0, 0.0, 0.0]


def run(*args, input=None):
    return CliRunner().invoke(main, [str(a) for a in args], input=input, catch_exceptions=False)


# ============================================================================ the codec, by hand

# Expected bytes written out from the packet layout (SOH, uint32 length, uint16 serial, uint16
# reserved, uint32 function ID, uint16 argc, per argument uint32 length + VARIANT, EOT), all
# little-endian; UTF-16LE text and IEEE doubles spelled out byte by byte.

SERVICE_START = bytes.fromhex(
    "01"  # SOH
    "1e000000"  # length 30 = 15 (header) + 4 + 10 (argument) + 1 (EOT)
    "0100"  # serial 1
    "0000"  # reserved: 0 on TCP
    "01000000"  # function 1: Service_Start
    "0100"  # one argument
    "0a000000"  # argument 1 is 10 bytes:
    "0800"  # VT_BSTR
    "01000000"  # one element
    "00000000"  # a BSTR of 0 bytes: ""
    "04"  # EOT
)

CONTROLLER_CONNECT = bytes.fromhex(
    "01"
    "82000000"  # length 130 = 15 + (4 + 16) + (4 + 44) + (4 + 28) + (4 + 10) + 1
    "0200" "0000"  # serial 2, reserved 0
    "03000000"  # function 3: Controller_Connect
    "0400"  # four arguments
    "10000000" "0800" "01000000" "06000000" "520043003800"  # 16 bytes: BSTR "RC8" (6 bytes)
    "2c000000" "0800" "01000000" "22000000"  # 44 bytes: BSTR of 34 bytes:
    "430061006f00500072006f0076002e00"  # "CaoProv."
    "440045004e0053004f002e00"  # "DENSO."
    "560052004300"  # "VRC"
    "1c000000" "0800" "01000000" "12000000"  # 28 bytes: BSTR of 18 bytes:
    "6c006f00630061006c0068006f0073007400"  # "localhost"
    "0a000000" "0800" "01000000" "00000000"  # 10 bytes: BSTR ""
    "04"
)

SLVMOVE = bytes.fromhex(
    "01"
    "84000000"  # length 132 = 15 + (4 + 10) + (4 + 24) + (4 + 70) + 1
    "0a00" "0000"  # serial 10, reserved 0
    "40000000"  # function 64: Robot_Execute
    "0300"  # three arguments
    "0a000000" "0300" "01000000" "02000000"  # 10 bytes: VT_I4 2 (the robot handle)
    "18000000" "0800" "01000000" "0e000000"  # 24 bytes: BSTR of 14 bytes:
    "73006c0076004d006f0076006500"  # "slvMove"
    "46000000"  # 70 bytes:
    "0520"  # VT_R8 | VT_ARRAY
    "08000000"  # 8 elements
    "00000000008056c0"  # -90.0 (0xC056800000000000)
    "000000000000f83f"  # 1.5 (0x3FF8000000000000)
    + "0000000000000000" * 6  # six times 0.0
    + "04"
)


def test_service_start_bytes():
    assert encode_packet(1, bcap.SERVICE_START, [Variant.bstr("")]) == SERVICE_START


def test_controller_connect_bytes_four_bstrs():
    args = [Variant.bstr(s) for s in ("RC8", "CaoProv.DENSO.VRC", "localhost", "")]
    assert encode_packet(2, bcap.CONTROLLER_CONNECT, args) == CONTROLLER_CONNECT


def test_robot_execute_slvmove_bytes_joint_array():
    args = [Variant.i4(2), Variant.bstr("slvMove"), Variant.array(VT_R8, [-90.0, 1.5, 0, 0, 0, 0, 0, 0])]
    assert encode_packet(10, bcap.ROBOT_EXECUTE, args) == SLVMOVE


def test_take_arm_and_change_mode_arguments_bytes():
    # I4 array [0, 1]: VT_I4 | VT_ARRAY, 2 elements, 0, 1
    assert encode_variant(Variant.array(VT_I4, [0, 1])) == bytes.fromhex("0320" "02000000" "00000000" "01000000")
    # slvChangeMode 0x202 as VT_I4
    assert encode_variant(Variant.i4(0x202)) == bytes.fromhex("0300" "01000000" "02020000")
    # VT_EMPTY (CurJnt's and GiveArm's parameter): type 0, count 1, no data
    assert encode_variant(Variant.empty()) == bytes.fromhex("0000" "01000000")
    # BOOL true is -1; a VARIANT array holds whole VARIANTs without length prefixes
    v = Variant.variants([Variant.i4(1), Variant.bstr("J"), Variant.boolean(True)])
    assert encode_variant(v) == bytes.fromhex(
        "0c20" "03000000"  # VT_VARIANT | VT_ARRAY, 3 elements
        "0300" "01000000" "01000000"  # I4 1
        "0800" "01000000" "02000000" "4a00"  # BSTR "J"
        "0b00" "01000000" "ffff"  # BOOL true
    )


def test_decode_hand_made_replies():
    # reply to Controller_Connect: serial 2, S_OK, the handle as VT_I4 11
    r = decode_packet(bytes.fromhex("01" "1e000000" "0200" "0000" "00000000" "0100"
                                    "0a000000" "0300" "01000000" "0b000000" "04"))
    assert r == Packet(2, 0, bcap.S_OK, (Variant.i4(11),))
    # CurJnt reply: an R8 array of two angles, 90.0 and -0.5
    r = decode_packet(bytes.fromhex("01" "2a000000" "0400" "0000" "00000000" "0100" "16000000"
                                    "0520" "02000000" "0000000000805640" "000000000000e0bf" "04"))
    assert r.value == Variant.array(VT_R8, [90.0, -0.5])
    # an error HRESULT, E_BUF_FULL = 0x83201483, no arguments
    r = decode_packet(bytes.fromhex("01" "10000000" "0a00" "0000" "83142083" "0000" "04"))
    assert r.code == E_BUF_FULL and bcap.failed(r.code) and r.args == ()
    assert "E_BUF_FULL" in bcap.describe_reply(r)
    # E_FAIL 0x80004005 and S_EXECUTING 0x00000900
    r = decode_packet(bytes.fromhex("01" "10000000" "0500" "0000" "05400080" "0000" "04"))
    assert r.code == 0x80004005 and "E_FAIL (0x80004005: unspecified failure)" == bcap.hresult_text(r.code)
    r = decode_packet(bytes.fromhex("01" "10000000" "0600" "0000" "00090000" "0000" "04"))
    assert r.code == S_EXECUTING and not bcap.failed(r.code)


@pytest.mark.parametrize("raw, message", [
    ("0110000000010000000000000000", "shorter than the 16-byte minimum"),
    ("0210000000010000000000000000" "0004", "not SOH"),
    ("0111000000010000000000000000" "0004", "length field says 17 bytes, the packet has 16"),
    ("0110000000010000000000000000" "0005", "not EOT"),
    # one argument announced, none there
    ("0110000000010000000000000001" "0004", "argument 1 of 1"),
    # a BSTR of 3 bytes (odd)
    ("011e00000001000000000000000100" "0a000000" "0800" "01000000" "03000000" "04", "odd number of bytes"),
    # VARTYPE 0x0040 is not a type gen2pac knows
    ("011a00000001000000000000000100" "06000000" "4000" "01000000" "04", "unsupported VARTYPE 0x0040"),
    # argument length 12 but the VARIANT (I4) is 10 bytes
    ("012000000001000000000000000100" "0c000000" "0300" "01000000" "05000000" "0000" "04", "beyond its VARIANT"),
    # an R8 array claiming 1000 elements
    ("011a00000001000000000000000100" "06000000" "0520" "e8030000" "04", "packet ends inside"),
])
def test_malformed_packets_are_clear_errors(raw, message):
    with pytest.raises(BCapProtocolError, match=message):
        decode_packet(bytes.fromhex(raw))


# ============================================================================ the codec, properties


def _scalar_variants():
    return st.one_of(
        st.integers(-(2 ** 15), 2 ** 15 - 1).map(Variant.i2),
        st.integers(-(2 ** 31), 2 ** 31 - 1).map(Variant.i4),
        st.floats(width=32, allow_nan=False).map(Variant.r4),
        st.floats(allow_nan=False).map(Variant.r8),
        st.text(max_size=20).map(Variant.bstr),
        st.booleans().map(Variant.boolean),
        st.just(Variant.empty()),
    )


def _array_variants():
    return st.one_of(
        st.lists(st.integers(-(2 ** 15), 2 ** 15 - 1), max_size=8).map(lambda v: Variant.array(VT_I2, v)),
        st.lists(st.integers(-(2 ** 31), 2 ** 31 - 1), max_size=8).map(lambda v: Variant.array(VT_I4, v)),
        st.lists(st.floats(width=32, allow_nan=False), max_size=8).map(lambda v: Variant.array(VT_R4, v)),
        st.lists(st.floats(allow_nan=False), max_size=9).map(lambda v: Variant.array(VT_R8, v)),
        st.lists(st.text(max_size=8), max_size=5).map(lambda v: Variant.array(VT_BSTR, v)),
        st.lists(st.booleans(), max_size=8).map(lambda v: Variant.array(VT_BOOL, v)),
        st.binary(max_size=16).map(lambda v: Variant.array(VT_UI1, v)),
    )


VARIANTS = st.recursive(
    st.one_of(_scalar_variants(), _array_variants()),
    lambda inner: st.lists(inner, max_size=4).map(Variant.variants),
    max_leaves=8,
)


@NESTED
@given(VARIANTS)
def test_variant_roundtrip(v):
    assert decode_variant(encode_variant(v)) == v


@NESTED
@given(st.integers(0, 0xFFFF), st.integers(0, 0xFFFF), st.integers(0, 0xFFFFFFFF), st.lists(VARIANTS, max_size=4))
def test_packet_roundtrip(serial, reserved, code, args):
    p = Packet(serial, reserved, code, tuple(args))
    assert decode_packet(encode_packet(serial, code, args, reserved)) == p


def _decode_or_clear_error(data: bytes) -> None:
    try:
        p = decode_packet(data)
    except BCapProtocolError as exc:
        assert str(exc)
    else:
        assert isinstance(p, Packet)


@FAST
@given(st.binary(max_size=200))
def test_random_bytes_never_crash_the_decoder(data):
    _decode_or_clear_error(data)


@FAST
@given(st.binary(max_size=120), st.integers(0, 5))
def test_random_bodies_in_valid_framing_never_crash(body, argc):
    # SOH, a right length and EOT, so decoding reaches the arguments
    n = 16 + len(body)
    _decode_or_clear_error(bytes([1]) + n.to_bytes(4, "little") + b"\x01\x00\x00\x00\x40\x00\x00\x00"
                           + argc.to_bytes(2, "little") + body + bytes([4]))


@NESTED
@given(st.lists(VARIANTS, min_size=1, max_size=3), st.data())
def test_corrupted_packets_never_crash(args, data):
    raw = bytearray(encode_packet(5, bcap.ROBOT_EXECUTE, args))
    i = data.draw(st.integers(0, len(raw) - 1))
    raw[i] = data.draw(st.integers(0, 255))
    _decode_or_clear_error(bytes(raw))


# ============================================================================ the client


class Loopback:
    """A transport whose replies a function makes (in memory, no socket)."""

    kind = "TCP"

    def __init__(self, answer):
        self.answer = answer
        self.sent: list[bytes] = []
        self.queue: list[bytes] = []

    def send(self, data, timeout=0):
        self.sent.append(data)
        self.queue += self.answer(decode_packet(data))

    def recv_packet(self, deadline, resync=False, interrupt=None):
        if not self.queue:
            raise BCapTimeout("timeout")
        return self.queue.pop(0)

    def close(self):
        pass


def test_serial_numbers_wrap_to_one_never_zero():
    t = Loopback(lambda p: [encode_packet(p.serial, 0)])
    c = BCapClient(t)
    c._serial = 65534
    for _ in range(4):
        c.service_stop()
    assert [decode_packet(d).serial for d in t.sent] == [65534, 65535, 1, 2]


def test_executing_and_stale_replies_are_read_past():
    def answer(p):
        return [encode_packet(p.serial - 1, 0, [Variant.i4(99)]),  # stale: another request's serial
                encode_packet(p.serial, S_EXECUTING),  # still working
                encode_packet(p.serial, S_EXECUTING),
                encode_packet(p.serial, 0, [Variant.i4(7)])]

    c = BCapClient(Loopback(answer))
    c._serial = 5
    assert c.controller_get_robot(1).value == 7


def test_failure_hresult_and_timeout_raise_readable_errors():
    c = BCapClient(Loopback(lambda p: [encode_packet(p.serial, 0x80004005)]))
    with pytest.raises(BCapFailure, match=r"E_FAIL \(0x80004005: unspecified failure\) to Robot_Execute 'Motor'") as e:
        c.robot_execute(2, "Motor", Variant.i4(1))
    assert e.value.hresult == 0x80004005 and e.value.exit_code == 4
    c = BCapClient(Loopback(lambda p: []))
    with pytest.raises(BCapTimeout, match="no reply to Service_Stop within 20 ms"):
        c.service_stop(timeout=0.02)


def test_udp_puts_the_serial_in_the_reserved_field():
    t = Loopback(lambda p: [encode_packet(p.serial, 0, (), p.reserved)])
    t.kind = "UDP"
    c = BCapClient(t)
    c._serial = 300
    c.service_start()
    assert decode_packet(t.sent[0]).reserved == 300
    t2 = Loopback(lambda p: [encode_packet(p.serial, 0)])
    BCapClient(t2).service_start()
    assert decode_packet(t2.sent[0]).reserved == 0


def test_tcp_framing_split_joined_and_resync():
    a, b = socket.socketpair()
    try:
        t = object.__new__(bcap.TcpTransport)
        t.sock, t.peer, t._buf = a, "pair", bytearray()
        p1, p2 = encode_packet(1, 0, [Variant.i4(1)]), encode_packet(2, 0, [Variant.bstr("two")])
        b.sendall(p1[:3])
        b.sendall(p1[3:] + p2)  # the rest of one and a whole second packet in one write
        deadline = time.monotonic() + 2
        assert t.recv_packet(deadline) == p1 and t.recv_packet(deadline) == p2
        b.sendall(b"\x99\x98" + p1)  # junk before SOH: an error, unless re-synchronising
        with pytest.raises(BCapProtocolError, match="does not start with SOH"):
            t.recv_packet(deadline)
        b.sendall(b"\x99\x01\xff\xff\xff\xff" + p2)  # junk with a false SOH and an impossible length
        assert t.recv_packet(deadline, resync=True) == p2
        with pytest.raises(BCapTimeout):
            t.recv_packet(time.monotonic() + 0.05)
        b.close()
        with pytest.raises(bcap.BCapConnectionLost, match="closed"):
            t.recv_packet(time.monotonic() + 1)
    finally:
        a.close()
        b.close()


# ============================================================================ trajectories


def quintic(T, d):
    """A rest-to-rest quintic over T seconds moving by d (arrays): q(t), qd, qdd functions."""
    d = np.asarray(d, dtype=float)

    def f(t, order=0):
        u = np.asarray(t)[:, None] / T
        if order == 0:
            return d * (10 * u ** 3 - 15 * u ** 4 + 6 * u ** 5)
        if order == 1:
            return d * (30 * u ** 2 - 60 * u ** 3 + 30 * u ** 4) / T
        return d * (60 * u - 180 * u ** 2 + 120 * u ** 3) / T ** 2

    return f


def write_folder(folder: Path, moves, *, shuffle=False, move_column=False, plan_extra=None, name="SHORT"):
    """A plan folder for vs6556g: ``moves`` is a list of (T, start_deg, delta_deg); rows every 8 ms
    and at each move's end."""
    robot = load_robot("vs6556g")
    folder.mkdir(parents=True, exist_ok=True)
    n = robot.dof
    head = (["time_s"] + [f"q{j + 1}_rad" for j in range(n)] + [f"qd{j + 1}_rad_s" for j in range(n)]
            + [f"qdd{j + 1}_rad_s2" for j in range(n)] + [f"tau{j + 1}_Nm" for j in range(n)])
    rows, t_off = [], 0.0
    for m, (T, start, delta) in enumerate(moves):
        t = np.arange(int(T / 0.008 + 1e-9) + 1) * 0.008
        if T - t[-1] > 1e-9:
            t = np.append(t, T)
        f = quintic(T, np.radians(delta))
        q0 = robot.from_controller_deg(np.array(start, dtype=float))
        q, qd, qdd = q0 + f(t), f(t, 1), f(t, 2)
        for k in range(len(t)):
            row = [f"{t[k] + (t_off if not move_column else 0):.6f}"] + [f"{x:.8f}" for x in (*q[k], *qd[k], *qdd[k])]
            row += ["0.0"] * n
            rows.append((row, str(m + 1)))
        t_off += T
    if move_column:
        head = head + ["move"]
        rows = [(r + [mv], mv) for r, mv in rows]
    order = list(range(len(head)))
    if shuffle:
        order = order[::-1]
    with (folder / "trajectory.csv").open("w", newline="") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow([head[i] for i in order])
        for r, _ in rows:
            w.writerow([r[i] for i in order])
    plan = {"robot": {"name": "vs6556g", "payload": {"mass_kg": 0.0}}, "program": {"name": name},
            "duration_s": t_off, "limits": robot.limits_table()}
    plan.update(plan_extra or {})
    (folder / "plan.json").write_text(json.dumps(plan))
    return folder


SHORT_T = 0.2037  # s: 26 rows every 8 ms and a final row 3.7 ms after the last
SHORT_DELTA = [3.0, 2.0, -1.0, 0.0, 1.5, 0.0]


@pytest.fixture
def short(tmp_path):
    return write_folder(tmp_path / "short", [(SHORT_T, START_DEG, SHORT_DELTA)])


@pytest.fixture(scope="session")
def planned(default_project):
    """The default job, planned once per test run (conftest): every target, denso-rc8 among them."""
    return default_project


def csv_columns(folder: Path):
    with (folder / "trajectory.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    t = np.array([float(r["time_s"]) for r in rows])
    q = np.array([[float(r[f"q{j}_rad"]) for j in range(1, 7)] for r in rows])
    return t, q


def test_hermite_is_exact_for_quintics_and_at_rows():
    T = 0.3
    f = quintic(T, [1.0, -2.0])
    t = np.array([0.0, 0.07, 0.15, 0.3])
    tau = np.linspace(0, T, 41)
    q, qd, qdd = stream.hermite5(t, f(t), f(t, 1), f(t, 2), tau)
    assert np.allclose(q, f(tau), atol=1e-13) and np.allclose(qd, f(tau, 1), atol=1e-11)
    assert np.allclose(qdd, f(tau, 2), atol=1e-9)
    q, _, _ = stream.hermite5(t, f(t), f(t, 1), f(t, 2), t)
    assert np.array_equal(q, f(t))


def test_short_job_resampled_on_an_exact_grid(short):
    job = stream.load_job(short)
    t, q = csv_columns(short)
    sp = stream.resample(job, 100)
    assert sp.count == len(t) and sp.dt == 0.008  # 26 grid rows + the final position one period on
    assert np.array_equal(sp.q[:-1], q[:-1]) and np.array_equal(sp.q[-1], q[-1])
    assert np.array_equal(sp.deg, job.robot.to_controller_deg(sp.q))
    # at 37 % the setpoints are the (quintic) trajectory at t = k * 8 ms * 0.37, exactly the analytic curve
    sp = stream.resample(job, 37)
    k = np.arange(sp.count - 1)
    f = quintic(SHORT_T, np.radians(SHORT_DELTA))
    assert np.allclose(sp.q[:-1], q[0] + f(k * 0.008 * 0.37), atol=2e-8)  # the CSV's 8 decimals
    assert np.allclose(sp.qd[:-1], 0.37 * f(k * 0.008 * 0.37, 1), atol=1e-6)
    assert np.array_equal(sp.q[-1], q[-1]) and sp.count - 1 == math.ceil(SHORT_T / (0.008 * 0.37))


def test_columns_are_found_by_header_name(tmp_path, short):
    other = write_folder(tmp_path / "shuffled", [(SHORT_T, START_DEG, SHORT_DELTA)], shuffle=True)
    a, b = stream.resample(stream.load_job(short), 60), stream.resample(stream.load_job(other), 60)
    assert np.array_equal(a.q, b.q)


def test_move_column_streams_all_moves_in_order(tmp_path):
    back = [x + d for x, d in zip(START_DEG, SHORT_DELTA)]
    folder = write_folder(tmp_path / "cycle", [(SHORT_T, START_DEG, SHORT_DELTA), (0.1, back, [-d for d in SHORT_DELTA])],
                          move_column=True)
    job = stream.load_job(folder)
    assert len(job.moves) == 2
    sp = stream.resample(job, 100)
    one = stream.resample(stream.load_job(write_folder(tmp_path / "one", [(SHORT_T, START_DEG, SHORT_DELTA)])), 100)
    assert np.array_equal(sp.q[: one.count], one.q)  # the first move, then the second from its second row
    assert sp.count == one.count + 14 - 1  # 0.1 s: grid 0, 8, .., 96 ms and the end; the shared point once
    assert np.allclose(sp.deg[-1], START_DEG, atol=1e-6)
    stream.check_setpoints(job, sp)


def test_payload_and_limits_come_from_plan_json(short):
    plain = stream.load_job(short)
    plan = json.loads((short / "plan.json").read_text())
    plan["robot"]["payload"] = {"mass_kg": 7.0, "com_m": [0, 0, 0.05], "inertia_kgm2": [0.01, 0, 0, 0, 0.01, 0, 0, 0, 0.01]}
    plan["limits"][1]["max_torque_Nm"] = 120.0  # stricter than the robot's 157
    (short / "plan.json").write_text(json.dumps(plan))
    job = stream.load_job(short)
    assert job.robot.payload.mass == 7.0 and job.tau_max[1] == 120.0 and plain.tau_max[1] == 157.0
    sp = stream.resample(job, 100)
    with pytest.raises(InfeasibleError, match=r"needs 12\d.\d N m on J2 .* over the limit 120.0 N m"):
        stream.check_setpoints(job, sp)
    job.tau_max = plain.tau_max
    with_payload = stream.check_setpoints(job, sp)["torque"] * job.tau_max
    without = stream.check_setpoints(plain, sp)["torque"] * plain.tau_max
    assert with_payload[1] > without[1] + 20  # 7 kg on the arm: J2 needs tens of N m more


def test_bad_folders_are_refused_with_one_line(tmp_path, short):
    plan = json.loads((short / "plan.json").read_text())
    r = run("stream", tmp_path / "nowhere", "--dry-run", tmp_path / "x.log")
    assert r.exit_code == 2 and "is not a folder" in r.output
    (short / "plan.json").write_text(json.dumps({**plan, "actions": [{"type": "io", "out": 3}]}))
    r = run("stream", short, "--dry-run", tmp_path / "x.log")
    assert r.exit_code == 2 and "streaming covers motion only" in r.output and "1 action" in r.output
    (short / "plan.json").write_text(json.dumps({**plan, "robot": {"name": "my_arm"}}))
    r = run("stream", short, "--dry-run", tmp_path / "x.log")
    assert r.exit_code == 2 and "'my_arm', which is not a shipped robot" in r.output and "--urdf" in r.output
    r = run("stream", short, "--robot", "vs6556g", "--dry-run", tmp_path / "x.log")  # named: fine
    assert r.exit_code == 0, r.output
    r = run("stream", short, "--robot", "planar3", "--dry-run", tmp_path / "x.log")
    assert r.exit_code == 2 and "6 joint columns" in r.output and "3 joints" in r.output
    (short / "plan.json").write_text(json.dumps(plan))
    for speed in ("0", "150", "nan"):
        r = run("stream", short, "--speed", speed, "--dry-run", tmp_path / "x.log")
        assert r.exit_code == 2 and f"--speed {speed}" in r.output and "from 1 to 100" in r.output
    r = run("stream", short)
    assert r.exit_code == 2 and "--host" in r.output and "--dry-run" in r.output
    text = (short / "trajectory.csv").read_text().splitlines()
    (short / "trajectory.csv").write_text("\n".join(text[:5] + [text[3]] + text[5:]) + "\n")  # a time going back
    r = run("stream", short, "--dry-run", tmp_path / "x.log")
    assert r.exit_code == 2 and "line 6: time_s 0.016 is not after the previous row's 0.024" in r.output


# ============================================================================ the limits check


@pytest.mark.slow
def test_limits_check_refuses_what_breaks_a_limit_and_scaling_restores_it(short):
    job = stream.load_job(short)
    sp = stream.resample(job, 100)
    peaks = stream.check_setpoints(job, sp)
    v = peaks["velocity"].max()
    job.v_max = job.v_max * v * 0.9  # now 11 % too fast at full speed...
    with pytest.raises(InfeasibleError, match=r"at --speed 100 .* deg/s .*not streamed"):
        stream.check_setpoints(job, sp)
    stream.check_setpoints(job, stream.resample(job, 85))  # ...and fine at 85 %
    job = stream.load_job(short)
    job.hi_deg = job.hi_deg.copy()
    job.hi_deg[0] = -88.0  # J1 goes to -87
    with pytest.raises(InfeasibleError, match=r"takes J1 to -87.000 deg .*outside its range"):
        stream.check_setpoints(job, sp)


@pytest.mark.slow
@pytest.mark.parametrize("speed", [100, 60, 25, 10, 1])
def test_slower_time_scaling_of_the_default_job_stays_feasible(planned, speed):
    """Velocities scale with s, the dynamic torques with s^2 around gravity + friction: the check,
    recomputed with pinocchio on the re-sampled setpoints, passes at every speed."""
    job = stream.load_job(planned)
    full = stream.check_setpoints(job, stream.resample(job, 100))
    sp = stream.resample(job, speed)
    peaks = stream.check_setpoints(job, sp)
    assert np.all(peaks["torque"] <= 1.005) and np.all(peaks["velocity"] <= 1.005)
    moving = full["velocity"] > 0.1  # J2, J3, J5; the others move by rounding noise only
    assert np.all(peaks["velocity"][moving] <= speed / 100 * full["velocity"][moving] * 1.01)
    assert abs(sp.duration - math.ceil(job.duration / (0.008 * speed / 100) - 1e-9) * 0.008) < 1e-12


@pytest.mark.slow
def test_torque_check_is_independent_and_can_fail(physics_project):
    job = stream.load_job(physics_project)
    job.tau_max = job.tau_max * 0.8  # the planned J2 peak is at its limit
    with pytest.raises(InfeasibleError, match=r"at --speed 100 the re-sampled trajectory needs 157.\d N m on J2"):
        stream.check_setpoints(job, stream.resample(job, 100))
    stream.check_setpoints(job, stream.resample(job, 50))  # the dynamic part drops by 4


@pytest.mark.slow
def test_default_job_resampled_rows_are_the_csv_rows(planned):
    job = stream.load_job(planned)
    t, q = csv_columns(planned)
    sp = stream.resample(job, 100)
    assert sp.count == len(t) and t[-1] - t[-2] < 0.008  # the last planned row is less than 8 ms after the previous
    assert np.array_equal(sp.q[:-1], q[:-1]) and np.array_equal(sp.q[-1], q[-1])
    sp = stream.resample(job, 50)  # every second setpoint falls on a row
    assert np.array_equal(sp.q[:-1:2], q[:-1]) and np.array_equal(sp.q[-1], q[-1])


# ============================================================================ sessions against the fake RC8

SEQUENCE_HEAD = ["Service_Start", "Controller_Connect", "Controller_GetRobot", "Robot_Execute:CurJnt",
                 "Robot_Execute:TakeArm", "Robot_Execute:Motor", "Robot_Move", "Robot_Execute:CurJnt",
                 "Robot_Execute:slvSendFormat", "Robot_Execute:slvRecvFormat", "Robot_Execute:slvChangeMode"]
SHUTDOWN = ["Robot_Execute:slvChangeMode", "Robot_Execute:GiveArm", "Robot_Release", "Controller_Disconnect",
            "Service_Stop"]
RAMP_OK = "setpoints to rest within the command limits) ok, slvChangeMode 0 ok, GiveArm ok"
SHUTDOWN_OK = ("shutdown: slvChangeMode 0 ok, GiveArm ok, Robot_Release ok, Controller_Disconnect ok, "
               "Service_Stop ok")


def expected_points(folder: Path, speed=100):
    """What is sent: the start copies, the re-sampled trajectory, the end repeats (8 angles)."""
    job = stream.load_job(folder)
    sp = stream.resample(job, speed)
    measured = [float(f"{x:.6f}") for x in sp.deg[0]]  # the fake stands where the "@E J(...)" text put it
    return [list(p) + [0.0, 0.0] for p in stream.framed(sp.deg.tolist(), start=measured)]


def stream_to(srv: FakeRC8, folder, *args, input=None):
    """Run the command against ``srv``; a reply timeout of 1 s unless given (the fake answers at
    once; a loaded test machine should not make a test fail by the product's 50 ms default)."""
    if "--timeout" not in args:
        args = args + ("--timeout", "1000")
    r = run("stream", folder, "--host", LOCALHOST, "--port", srv.port, *args, input=input)
    srv.wait_idle()
    return r


def shutdown_after_last_setpoint(srv):
    calls = srv.calls()
    last = max(i for i, c in enumerate(calls) if c == "Robot_Execute:slvMove")
    tail = srv.requests[last + 1:]
    assert tail[0].args[2] == Variant.i4(0)  # slvChangeMode 0
    return calls[last + 1:]


@pytest.mark.slow
def test_full_stream_of_a_short_job(short):
    with FakeRC8(START_DEG, period=0.0005) as srv:
        r = stream_to(srv, short, "--yes")
    assert r.exit_code == 0, r.output
    pts = expected_points(short)
    assert [v for _, v in srv.taken] == pts and [v for _, v in srv.slv_received] == pts  # each once, in order
    assert srv.calls_compact() == SEQUENCE_HEAD + [f"slvMove*{len(pts)}"] + SHUTDOWN
    assert srv.requests[10].args[2] == Variant.i4(0x202) and srv.requests[4].args[2] == Variant.array(VT_I4, [0, 1])
    assert srv.moves == [("@E J(-90.000000, -90.000000, 0.000000, 0.000000, 0.000000, 0.000000)", "Speed=10")]
    assert srv.errors == [] and not srv.arm and srv.mode == 0
    assert f"streamed {len(pts)} setpoints" in r.output and SHUTDOWN_OK in r.output


@pytest.mark.slow
def test_full_length_default_job_at_the_real_8ms_period(planned, tmp_path):
    """The done-criterion: every setpoint of the default job received once, in order, at the
    trajectory's values (trajectory.csv's rows in controller degrees), on an 8 ms clock."""
    t, q = csv_columns(planned)
    robot = load_robot("vs6556g")
    rows_deg = robot.to_controller_deg(q)
    limits = stream.load_job(planned).command
    with FakeRC8(START_DEG, period=0.008, command_speed=list(limits.speed), command_accel=list(limits.accel),
                 underflow_s=0.25) as srv:
        r = stream_to(srv, planned, "--yes", "--log", tmp_path / "run.log")
    assert r.exit_code == 0, r.output
    assert srv.controller_errors == [] and srv.errors == []  # within the command limits, no underflow
    got = np.array([v for _, v in srv.taken])
    c, e = stream.START_COPIES, stream.END_REPEATS
    n = len(t) + c + e
    assert len(srv.slv_received) == len(got) == n
    assert np.allclose(got[:c, :6], rows_deg[0], atol=5e-7)  # copies of the measured start
    assert np.array_equal(got[c:n - e, :6], rows_deg) and np.all(got[:, 6:] == 0)  # the last row: the final position
    assert np.array_equal(got[-e - 1:], [got[-1]] * (e + 1))  # the final point sent 1 + END_REPEATS times
    v, a = srv.command_use()
    assert 0.9 < v <= 1.0 and 0.9 < a <= 1.0  # the plan uses its command limits, and stays within them
    # the controller's 8 ms clock paces the run: never two points in one tick, and the points span
    # at least n - 1 periods (how many ticks a loaded PC misses is a timing figure, not asserted here)
    ticks = np.array(srv.ticks)
    assert len(ticks) == n and np.all(np.diff(ticks) >= 1) and ticks[-1] - ticks[0] >= n - 1
    assert srv.calls_compact() == SEQUENCE_HEAD + [f"slvMove*{n}"] + SHUTDOWN
    assert f"streamed {n} setpoints" in r.output and "GAMOVE" in r.output


@pytest.mark.slow
def test_buf_full_waits_one_period_and_resends_the_same_point(short):
    with FakeRC8(START_DEG, period=0.0005, faults=Faults(buf_full_at=5, buf_full_times=2)) as srv:
        r = stream_to(srv, short, "--yes")
    assert r.exit_code == 0, r.output
    pts = expected_points(short)
    assert [v for _, v in srv.taken] == pts  # every point taken once, in order
    sent = [v for _, v in srv.slv_received]
    assert sent == pts[:4] + [pts[4]] * 3 + pts[5:]  # point 5 three times: refused twice
    t5 = [tk for tk, v in srv.slv_received if v == pts[4]]
    assert np.all(np.diff(t5) >= 0.008 - 0.0005)
    assert "2 E_BUF_FULL resends" in r.output and SHUTDOWN_OK in r.output


@pytest.mark.slow
def test_success_code_other_than_s_ok_waits_one_period(short):
    with FakeRC8(START_DEG, period=0.0005, faults=Faults(success_code_at=6)) as srv:
        r = stream_to(srv, short, "--yes")
    assert r.exit_code == 0, r.output
    assert [v for _, v in srv.taken] == expected_points(short)  # point 6 taken once, not re-sent
    assert srv.slv_received[6][0] - srv.taken[5][0] >= 0.008 - 0.0005  # the wait after S_BUF_FULL
    assert srv.slv_received[5][0] - srv.taken[4][0] < 0.005  # elsewhere the next point follows at once


@pytest.mark.slow
def test_buffer_full_for_ever_stops_after_25_resends(short):
    with FakeRC8(START_DEG, period=0.0005, faults=Faults(buf_full_at=3, buf_full_times=1000)) as srv:
        r = stream_to(srv, short, "--yes")
    assert r.exit_code == 4
    assert "stopped at setpoint 3 of 33 (2 confirmed): the controller's buffer stayed full (E_BUF_FULL 26" in r.output
    assert len(srv.slv_received) == 2 + 26 and SHUTDOWN_OK in r.output
    assert shutdown_after_last_setpoint(srv) == SHUTDOWN


@pytest.mark.slow
def test_error_reply_at_setpoint_k_leaves_slave_mode(short):
    with FakeRC8(START_DEG, period=0.0005, faults=Faults(error_at=11)) as srv:
        r = stream_to(srv, short, "--yes")
    assert r.exit_code == 4
    line = r.output.strip()
    assert "\n" not in line and "Traceback" not in line
    assert line.startswith("error: stopped at setpoint 11 of 33 (10 confirmed): controller replied E_FAIL "
                           "(0x80004005: unspecified failure) to Robot_Execute 'slvMove'")
    assert line.endswith(SHUTDOWN_OK)
    assert len(srv.taken) == 10 and len(srv.slv_received) == 11  # nothing after the refused point
    assert shutdown_after_last_setpoint(srv) == SHUTDOWN and not srv.arm and srv.mode == 0


@pytest.mark.slow
def test_controller_error_code_is_named_by_number(short):
    with FakeRC8(START_DEG, period=0.0005, faults=Faults(error_at=2, error_code=0x83204071)) as srv:
        r = stream_to(srv, short, "--yes")
    assert r.exit_code == 4
    assert ("controller replied controller error 0x83204071 (Joint angle over the software limit on axis 1: a setpoint lies "
            "outside the axis's software motion range; source J) to Robot_Execute 'slvMove'") in r.output
    assert "next: clear the error on the teach pendant" in r.output and srv.descriptions == [0x83204071]


@pytest.mark.slow
def test_dropped_connection(short):
    with FakeRC8(START_DEG, period=0.0005, faults=Faults(drop_at=7)) as srv:
        r = stream_to(srv, short, "--yes")
    assert r.exit_code == 4
    assert "stopped at setpoint 7 of 33 (6 confirmed): connection closed by 127.0.0.1" in r.output
    assert "slvChangeMode 0 not sent (connection lost), GiveArm not sent (connection lost)" in r.output
    assert len(srv.taken) == 6 and srv.calls()[-1] == "Robot_Execute:slvMove"  # nothing could follow


@pytest.mark.slow
def test_late_reply(short):
    with FakeRC8(START_DEG, period=0.0005, faults=Faults(late_at=9, late_by=0.25)) as srv:
        r = stream_to(srv, short, "--yes", "--timeout", "30")
    assert r.exit_code == 4
    assert "stopped at setpoint 9 of 33 (8 confirmed): no reply to Robot_Execute 'slvMove' within 30 ms" in r.output
    assert RAMP_OK in r.output  # the late reply (old serial) was skipped, the ramp and the shutdown answered
    assert len(srv.slv_received) > 9 and shutdown_after_last_setpoint(srv) == SHUTDOWN
    ramp = [v for _, v in srv.slv_received[8:]]
    assert ramp[-1] == ramp[-2] == ramp[-3]  # ends at rest, the rest point repeated


@pytest.mark.slow
@pytest.mark.parametrize("fake, message", [
    (dict(faults=Faults(malformed_at=4)), "stopped at setpoint 4 of 33 (3 confirmed): malformed reply to Robot_Execute "
                                          "'slvMove': packet ends with 0x05, not EOT 0x04"),
    # asked for slvRecvFormat 258, the fake answers in the layout of 2
    (dict(answer_format=2), "stopped at setpoint 1 of 33 (1 confirmed): the slvMove reply holds R8[8] (-90.0, -90.0, "
                            "0.0, 0.0, 0.0, 0.0, 0.0, 0.0); slvRecvFormat 258 gives [8 angles (R8), the Mini I/O word (I4)]"),
], ids=["malformed", "another-layout"])
def test_a_reply_the_session_cannot_read_stops_with_the_ramp(short, fake, message):
    with FakeRC8(START_DEG, period=0.0005, **fake) as srv:
        r = stream_to(srv, short, "--yes")
    assert r.exit_code == 4
    assert message in r.output
    assert RAMP_OK in r.output and shutdown_after_last_setpoint(srv) == SHUTDOWN


@pytest.mark.slow
def test_start_one_degree_away_is_refused_before_anything_moves(short):
    with FakeRC8([-90.0, -89.0, 0, 0, 0, 0], period=0.0005) as srv:
        r = stream_to(srv, short, "--yes")
    assert r.exit_code == 4
    assert ("stopped before streaming (during the start-position check, the robot did not move): the robot is not "
            "at the trajectory's start: J2 is at -89.000 deg, the trajectory starts at -90.000 deg") in r.output
    assert "--move-to-start" in r.output
    assert srv.calls() == ["Service_Start", "Controller_Connect", "Controller_GetRobot", "Robot_Execute:CurJnt",
                           "Robot_Release", "Controller_Disconnect", "Service_Stop"]
    assert "shutdown: Robot_Release ok, Controller_Disconnect ok, Service_Stop ok" in r.output


@pytest.mark.slow
def test_move_to_start_moves_there_first_then_streams(short):
    with FakeRC8([-90.0, -89.0, 0, 0, 0, 0], period=0.0005, faults=Faults(executing_replies=3)) as srv:
        r = stream_to(srv, short, "--yes", "--move-to-start")
    assert r.exit_code == 0, r.output
    assert srv.moves == [("@E J(-90.000000, -90.000000, 0.000000, 0.000000, 0.000000, 0.000000)", "Speed=10")]
    assert [v for _, v in srv.taken] == expected_points(short)


@pytest.mark.slow
def test_position_still_off_after_the_move_is_refused(short, monkeypatch):
    with FakeRC8([-90.0, -89.0, 0, 0, 0, 0], period=0.0005) as srv:
        monkeypatch.setattr(srv, "_move", lambda p, reply: [reply()])  # a controller that does not move
        r = stream_to(srv, short, "--yes", "--move-to-start")
    assert r.exit_code == 4
    assert "after the move to the start J2 is at -89.000 deg" in r.output and srv.taken == []
    assert "shutdown: GiveArm ok, Robot_Release ok" in r.output  # slave mode was never entered


@pytest.mark.slow
def test_confirmation_is_asked_and_no_means_nothing_sent(short):
    with FakeRC8(START_DEG, period=0.0005) as srv:
        r = stream_to(srv, short, input="n\n")
        assert r.exit_code == 1 and "cancelled: nothing was sent" in r.output and srv.connections == 0
        for text in ("SHORT", "DENSO VS-6556G", "33 setpoints", "0.208 s at 100 %", "The robot will move"):
            assert text in r.output
        r = stream_to(srv, short, "--speed", "50", input="y\n")
        assert r.exit_code == 0, r.output
        assert "at 50 %" in r.output and srv.connections == 1
        assert len(srv.taken) == len(expected_points(short, 50))


@pytest.mark.slow
def test_dry_run_writes_exactly_what_a_run_sends(short, tmp_path, monkeypatch):
    with FakeRC8(START_DEG, period=0.0005) as srv:
        r = stream_to(srv, short, "--yes", "--speed", "40")
        assert r.exit_code == 0, r.output
    real = [rq.raw for rq in srv.requests]

    def no_network(*a, **k):
        raise AssertionError("the dry run opened a socket")

    monkeypatch.setattr(socket, "socket", no_network)
    monkeypatch.setattr(socket, "create_connection", no_network)
    r = run("stream", short, "--dry-run", tmp_path / "packets.log", "--speed", "40")
    assert r.exit_code == 0, r.output
    lines = (tmp_path / "packets.log").read_text().splitlines()
    assert f"wrote {len(lines)} packets" in r.output
    dry = []
    for ln in lines:
        hexpart, text = ln.split("\t")
        dry.append(bytes.fromhex(hexpart))
        assert text == describe_request(decode_packet(dry[-1]))
    assert dry == real  # byte for byte (the fake hands out the dry run's stand-in handles)
    # vs6556g: slvSendFormat 0, each slvMove the 9 values alone (robot.toml [controller]: no output written)
    assert lines[-1].endswith("Service_Stop()") and "'slvMove', R8[9] (" in lines[22]
    assert lines[22].endswith(", 4194367.0))")


@pytest.mark.slow
def test_dry_run_of_the_default_job_carries_the_trajectory(planned, tmp_path):
    r = run("stream", planned, "--dry-run", tmp_path / "p.log")
    assert r.exit_code == 0, r.output
    pkts = [decode_packet(bytes.fromhex(ln.split("\t")[0])) for ln in (tmp_path / "p.log").read_text().splitlines()]
    # slvSendFormat 0 (vs6556g): each slvMove is the 9 values
    slv = [p.args[2].value for p in pkts if len(p.args) > 1 and p.args[1].value == "slvMove"]
    _, q = csv_columns(planned)
    c, e = stream.START_COPIES, stream.END_REPEATS
    assert np.array_equal(np.array(slv)[c:-e, :6], load_robot("vs6556g").to_controller_deg(q))
    assert all(len(x) == 9 and x[8] == 0x400000 | 0x3F for x in slv)  # DENSO's option word: 6 axes


@pytest.mark.slow
def test_log_records_every_packet_with_timestamps(short, tmp_path):
    with FakeRC8(START_DEG, period=0.0005, faults=Faults(executing_replies=2)) as srv:
        r = stream_to(srv, short, "--yes", "--log", tmp_path / "run.log")
    assert r.exit_code == 0, r.output
    lines = (tmp_path / "run.log").read_text().splitlines()
    assert lines[0].startswith("# gen2pac stream log, started ")
    recs = [ln.split("\t") for ln in lines[1:]]
    assert all(len(x) == 4 for x in recs)
    stamps = [float(x[0]) for x in recs]
    assert stamps == sorted(stamps)
    sent = [bytes.fromhex(x[2]) for x in recs if x[1] == "send"]
    recv = [decode_packet(bytes.fromhex(x[2])) for x in recs if x[1] == "recv"]
    assert sent == [rq.raw for rq in srv.requests]
    assert len(recv) == len(sent) + 2  # two S_EXECUTING before the answer to Robot_Move
    assert sum(p.code == S_EXECUTING for p in recv) == 2
    assert recs[1][3] == "serial 1: S_OK" and "Controller_Connect(BSTR 'RC8'" in recs[2][3]


@pytest.mark.slow
def test_udp_transport(short):
    with FakeRC8(START_DEG, period=0.0005, udp=True) as srv:
        r = stream_to(srv, short, "--yes", "--udp")
    assert r.exit_code == 0, r.output
    assert [v for _, v in srv.taken] == expected_points(short) and "(UDP)" in r.output
    assert all(rq.reserved == rq.serial for rq in srv.requests)


def test_connection_refused_is_one_line(short):
    s = socket.socket()
    s.bind((LOCALHOST, 0))
    port = s.getsockname()[1]
    s.close()  # nothing listens there now
    r = run("stream", short, "--host", LOCALHOST, "--port", port, "--yes")
    assert r.exit_code == 4
    assert f"stopped before streaming (during connect, the robot did not move): cannot connect to 127.0.0.1:{port} " \
           "over TCP" in r.output


@pytest.mark.parametrize("host, why", [
    ("not..a..host", "an empty label"),
    ("-rc8.local", "label '-rc8'"),
    ("rc8 cell", "label 'rc8 cell'"),
    ("a" * 64 + ".local", "is not 1 to 63"),
])
def test_malformed_host_is_bad_input_in_one_line(short, monkeypatch, host, why):
    looked_up = []
    monkeypatch.setattr(socket, "getaddrinfo", lambda *a, **k: looked_up.append(a) or [])
    r = CliRunner().invoke(main, ["stream", str(short), "--host", host, "--yes"])
    assert r.exit_code == 2, r.output
    line = r.output.strip()
    assert "\n" not in line and line.startswith(f"error: --host {host[:80]!r} is not an IP address or a host name")
    assert why in line and "192.168.0.1" in line and looked_up == []  # refused before any look-up


@pytest.mark.parametrize("udp", [False, True])
def test_unresolvable_host_is_a_connection_failure_naming_it(short, monkeypatch, udp):
    """The name service is not asked (tests use 127.0.0.1 only): getaddrinfo fails as it does for
    a name nobody knows."""
    def unknown(host, *a, **k):
        raise socket.gaierror(socket.EAI_NONAME, "Name or service not known")

    monkeypatch.setattr(socket, "getaddrinfo", unknown)
    r = CliRunner().invoke(main, ["stream", str(short), "--host", "rc8.invalid", "--yes"] + (["--udp"] if udp else []))
    assert r.exit_code == 4, r.output
    line = r.output.strip()
    assert "\n" not in line and "internal error" not in line
    assert ("during connect, the robot did not move): cannot resolve the host name 'rc8.invalid' (Name or service "
            "not known); check --host, or give the controller's IP address") in line


@pytest.mark.slow
def test_limits_failure_refuses_before_connecting(short):
    plan = json.loads((short / "plan.json").read_text())
    for row in plan["limits"]:
        row["max_speed_deg_s"] = 10.0
    (short / "plan.json").write_text(json.dumps(plan))
    with FakeRC8(START_DEG, period=0.0005) as srv:
        r = stream_to(srv, short, "--yes")
        assert r.exit_code == 1 and "over the limit 10.0 deg/s" in r.output and "not streamed" in r.output
        assert srv.connections == 0
        r = stream_to(srv, short, "--yes", "--speed", "30")  # slow enough
        assert r.exit_code == 0, r.output


@pytest.mark.slow
def test_ctrl_c_mid_stream_decelerates_within_the_limits_then_leaves_slave_mode(planned):
    """SIGINT to the real command line process in the middle of the default plan, at full speed:
    it ramps down to rest within the command limits (the fake, enforcing them, raises no error),
    sends the rest point again, leaves slave mode, gives the arm back."""
    limits = stream.load_job(planned).command
    with FakeRC8(START_DEG, period=0.008, command_speed=list(limits.speed), command_accel=list(limits.accel)) as srv:
        proc = subprocess.Popen(
            [sys.executable, "-m", "gen2pac.cli", "stream", str(planned), "--host", LOCALHOST, "--port", str(srv.port),
             "--yes", "--timeout", "1000"],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
            env={**os.environ, "PYTHONUNBUFFERED": "1"},
        )
        try:
            t_end = time.monotonic() + 60
            while len(srv.taken) < 70 and time.monotonic() < t_end and proc.poll() is None:
                time.sleep(0.002)
            assert len(srv.taken) >= 70, "the stream did not start"
            proc.send_signal(signal.SIGINT)
            out, err = proc.communicate(timeout=30)
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.communicate()
        srv.wait_idle()
    total = len(expected_points(planned))
    assert proc.returncode == 130, err
    line = err.strip()
    assert line.startswith("error: stopped at setpoint ") and "interrupted (Ctrl-C); shutdown: stop ramp (" in line
    k = int(line.split("stopped at setpoint ")[1].split(" ")[0])
    assert 70 <= k < total - 20  # stopped mid-motion
    assert line.endswith(RAMP_OK + ", Robot_Release ok, Controller_Disconnect ok, Service_Stop ok")
    assert srv.controller_errors == [] and srv.errors == []
    pts = np.array([v for _, v in srv.taken])[:, :6]
    v_before = np.abs(pts[k - 2] - pts[k - 3]).max() / 0.008
    assert v_before > 20  # it was moving when stopped (deg/s)...
    assert np.array_equal(pts[-1], pts[-2]) and np.array_equal(pts[-2], pts[-3])  # ...and ends at rest, repeated
    vel, acc = srv.command_use()
    assert vel <= 1.0 and acc <= 1.0
    assert shutdown_after_last_setpoint(srv) == SHUTDOWN


def test_stream_is_registered_and_cheap_to_import():
    r = run("--help")
    assert "stream" in r.output
    code = ("import sys; import gen2pac.targets.denso.stream, gen2pac.targets.denso.bcap; "
            "print([m for m in ('numpy', 'scipy', 'toppra', 'pinocchio') if m in sys.modules])")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
    r = run("stream", "--help")
    assert r.exit_code == 0
    for opt in ("--host", "--port", "--udp", "--speed", "--move-to-start", "--yes", "--timeout", "--max-late", "--log",
                "--dry-run",
                "--robot", "--urdf"):
        assert opt in r.output
    assert "[default: 5007" in r.output and "[default: 100.0]" in r.output and "[default: 50;" in r.output
    assert "[default: 5;" in r.output or "[default: 5]" in r.output


def test_each_move_is_checked_with_the_payload_it_carries(tmp_path):
    """A job whose second move carries 7 kg (plan.json moves[1].payload): that move's setpoints are
    checked with it, although the top-level payload (the first move's) is none."""
    back = [x + d for x, d in zip(START_DEG, SHORT_DELTA)]
    legs = [(SHORT_T, START_DEG, SHORT_DELTA), (SHORT_T, back, SHORT_DELTA)]  # the same motion twice
    heavy = {"mass_kg": 7.0, "com_m": [0, 0, 0.05], "inertia_kgm2": [0.01, 0, 0, 0, 0.01, 0, 0, 0, 0.01]}
    folder = write_folder(tmp_path / "cycle", legs, move_column=True,
                          plan_extra={"moves": [{"payload": {"mass_kg": 0.0}}, {"payload": heavy}]})
    plan = json.loads((folder / "plan.json").read_text())
    plan["limits"][1]["max_torque_Nm"] = 120.0  # between the J2 torque without and with 7 kg
    (folder / "plan.json").write_text(json.dumps(plan))
    job = stream.load_job(folder)
    assert job.moves[0].robot.payload.mass == 0.0 and job.moves[1].robot.payload.mass == 7.0
    sp = stream.resample(job, 100)
    first = sp.segments[1][0]
    with pytest.raises(InfeasibleError, match=r"on J2 \(t = [\d.]+ s, setpoint (\d+) of") as err:
        stream.check_setpoints(job, sp)
    k = int(err.value.args[0].split("setpoint ")[1].split(" ")[0])
    assert k > first  # in the second move
    light = write_folder(tmp_path / "light", legs, move_column=True)  # no payload anywhere: within 120 N m
    plan = json.loads((light / "plan.json").read_text())
    plan["limits"][1]["max_torque_Nm"] = 120.0
    (light / "plan.json").write_text(json.dumps(plan))
    job = stream.load_job(light)
    stream.check_setpoints(job, stream.resample(job, 100))


# ============================================================================ issue 18 / 20: the controller's view


@pytest.mark.slow
def test_physics_only_plan_is_refused_before_anything_is_written_or_sent(physics_project, tmp_path):
    log = tmp_path / "x.log"
    r = run("stream", physics_project, "--dry-run", log)
    assert r.exit_code == 1 and not log.exists()  # no packet written, not even Service_Start
    line = r.output.strip()
    assert "\n" not in line and "command acceleration" in line and "not streamed" in line
    assert "(plan.json command_limits, from vs6556g robot.toml, ESTIMATED)" in line
    best = float(line.split("the largest --speed that passes is ")[1].split(";")[0])
    job = stream.load_job(physics_project)
    assert stream.largest_passing_speed(job, 100) == best
    stream.check_command(job, stream.resample(job, best))  # it passes...
    with pytest.raises(InfeasibleError, match="command"):  # ...and 0.1 % more does not
        stream.check_command(job, stream.resample(job, best + 0.1))
    with FakeRC8(START_DEG, period=0.0005) as srv:
        r = stream_to(srv, physics_project, "--yes")
        assert r.exit_code == 1 and srv.connections == 0  # before TakeArm: never connected
        r = stream_to(srv, physics_project, "--yes", "--speed", str(best))
        assert r.exit_code == 0, r.output


def test_command_check_sees_the_start_copies_and_the_end_repeats(short):
    """The check runs on the points as sent: a limit the trajectory alone keeps can be broken by
    the step from the last copy into the trajectory or by the stop into the repeated end."""
    job = stream.load_job(short)
    sp = stream.resample(job, 100)
    pts = stream.framed(sp.deg.tolist())
    assert len(pts) == sp.count + stream.START_COPIES + stream.END_REPEATS
    assert pts[:stream.START_COPIES] == [pts[stream.START_COPIES]] * stream.START_COPIES
    use = stream.check_command(job, sp)
    lim = job.command
    # the short job's final row is 3.7 ms after the previous: held on the 8 ms grid, its stop is abrupt
    a_end = max(abs(pts[-3][j] - 2 * pts[-4][j] + pts[-5][j]) / 0.008 ** 2 / lim.accel[j] for j in range(6))
    assert use["acceleration"][0] >= a_end > 0
    job.command = stream.CommandLimits(lim.speed, tuple(x * a_end * 0.9 / use["acceleration"][0] for x in lim.accel),
                                       lim.period, "test")
    with pytest.raises(InfeasibleError, match=r"command acceleration of [\d.]+ deg/s\^2 on J\d \(setpoint \d+ of 33"):
        stream.check_command(job, sp)


@pytest.mark.slow
def test_fake_with_tighter_limits_raises_the_error_and_it_is_reported_in_words(short):
    job = stream.load_job(short)
    speed = [x / 10 for x in job.command.speed]  # ten times tighter than gen2pac was told: it cannot know
    with FakeRC8(START_DEG, period=0.0005, command_speed=speed, command_accel=list(job.command.accel)) as srv:
        r = stream_to(srv, short, "--yes")
    assert r.exit_code == 4
    line = r.output.strip()
    assert "controller replied controller error 0x842040" in line and "(Excessive command speed on axis " in line
    assert "the controller says: 'Excessive command speed'" in line
    assert "next: clear the error on the teach pendant" in line and "setting 153" in line
    assert len(srv.controller_errors) == 1 and srv.descriptions == srv.controller_errors  # asked once
    # no ramp after the controller's own stop; its text asked for once slave mode is left
    assert shutdown_after_last_setpoint(srv) == SHUTDOWN[:1] + ["Controller_Execute"] + SHUTDOWN[1:]
    assert "ClearError" not in [c.split(":")[-1] for c in srv.calls()]  # never cleared automatically


def test_fake_raises_underflow_while_moving_not_while_stopped():
    """The fake's own check (b-CAP guide 4.4), driven by hand: a point late while the robot moves is
    a command value creation delay and slave mode is released; late while stopped is fine."""
    from gen2pac.targets.denso.bcap.transport import TcpTransport

    with FakeRC8(START_DEG, period=0.001, underflow_s=0.05) as srv:
        c = BCapClient(TcpTransport(LOCALHOST, srv.port))
        for cmd, param in (("TakeArm", Variant.array(VT_I4, [0, 1])), ("Motor", Variant.i4(1)),
                           ("slvChangeMode", Variant.i4(0x202))):
            c.robot_execute(2, cmd, param, timeout=2)
        opt = float(0x400000 | 0x3F)
        p0 = START_DEG + [0.0, 0.0, opt]
        c.robot_execute(2, "slvMove", Variant.array(VT_R8, p0), timeout=2)
        time.sleep(0.1)  # late, but the robot stands still: fine
        c.robot_execute(2, "slvMove", Variant.array(VT_R8, p0), timeout=2)
        p1 = [START_DEG[0] + 0.01] + START_DEG[1:] + [0.0, 0.0, opt]
        c.robot_execute(2, "slvMove", Variant.array(VT_R8, p1), timeout=2)
        time.sleep(0.1)  # late while moving
        with pytest.raises(BCapFailure) as err:
            c.robot_execute(2, "slvMove", Variant.array(VT_R8, p1), timeout=2)
        assert err.value.hresult == 0x84201482 and "Command value creation delay" in str(err.value)
        with pytest.raises(BCapFailure) as err:
            c.robot_execute(2, "slvMove", Variant.array(VT_R8, p1), timeout=2)
        assert err.value.hresult == 0x83500121  # slave mode released
        c.transport.close()


def test_stop_ramp_and_approach_stay_within_the_limits():
    lim = stream.CommandLimits((150.0,) * 6, (965.0,) * 6, 0.008)
    from gen2pac.targets.denso.stream.command import approach, first_excess, stop_ramp

    prev, last = [0.0] * 6, [1.2, -0.4, 0, 0, 0, 0.01]  # 150 deg/s on J1
    ramp = stop_ramp(prev, last, lim)
    seq = [prev, last] + ramp + [ramp[-1]] * 2
    assert first_excess(seq, lim) is None and len(ramp) == math.ceil(150 / (965 * 0.95 * 0.008))
    assert ramp[-1] == ramp[-2]  # at rest
    pts = approach([0.0] * 6, [0.1, 0, 0, 0, 0, -0.05], lim)
    assert pts[-1] == [0.1, 0, 0, 0, 0, -0.05] and first_excess([[0.0] * 6] * 2 + pts + [pts[-1]] * 2, lim) is None


@pytest.mark.slow
def test_stream_torque_check_agrees_with_the_planner_on_the_same_rows(planned):
    """Issue 20 item 2: at 100 % the setpoints are trajectory.csv's rows; the stream's torques equal
    the planner's (the tau columns), resting first and last rows included (friction in the
    direction the joint starts / stopped moving)."""
    job = stream.load_job(planned)
    sp = stream.resample(job, 100)
    tau = stream.check_setpoints(job, sp)["tau"]
    with (planned / "trajectory.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    planner = np.array([[float(r[f"tau{j}_Nm"]) for j in range(1, 7)] for r in rows])
    assert np.allclose(tau, planner, atol=2e-3)  # the CSV's decimals


@pytest.mark.slow
def test_speed_prints_the_planned_figure_of_plan_json(planned, tmp_path):
    planned_s = json.loads((planned / "plan.json").read_text())["duration_s"]
    r = run("stream", planned, "--speed", "50", "--dry-run", tmp_path / "x.log")
    assert r.exit_code == 0, r.output
    assert f"(planned {planned_s:.3f} s)" in r.output


def test_a_robot_without_a_denso_controller_is_refused(tmp_path, short):
    plan = json.loads((short / "plan.json").read_text())
    r = run("stream", short, "--dry-run", tmp_path / "x.log")
    assert r.exit_code == 0 and "Assumed: the arm is on an RC8 (robot.toml names denso-rc7" in r.output
    (short / "plan.json").write_text(json.dumps({**plan, "robot": {"name": "kr6r900"}}))
    r = run("stream", short, "--dry-run", tmp_path / "y.log")
    assert r.exit_code == 2 and "kuka-krc4" in r.output and "b-CAP slave mode, an RC8 feature" in r.output
    assert not (tmp_path / "y.log").exists()


# ============================================================================ formats, J7 / J8, late replies (issue 24)


def test_formats_encode_and_decode_as_denso_lays_them_out():
    from gen2pac.targets.denso.stream.formats import SlaveFormats

    nine = START_DEG + [0.0, 0.0, float(0x400000 | 0x3F)]
    assert SlaveFormats(0, 2).move_param(nine) == Variant.array(VT_R8, nine)
    assert SlaveFormats(256, 258).move_param(nine) == Variant.variants([Variant.array(VT_R8, nine), Variant.i4(0)])
    assert SlaveFormats(288, 290).move_param(nine) == Variant.variants([Variant.array(VT_R8, nine), Variant.i4(0),
                                                                      Variant.i4(0)])
    eight = Variant.array(VT_R8, START_DEG + [0.0, 0.0])
    assert SlaveFormats(0, 2).joints(eight) == (START_DEG + [0.0, 0.0], {})
    assert SlaveFormats(256, 258).joints(Variant.variants([eight, Variant.i4(0x00A50003)])) == \
        (START_DEG + [0.0, 0.0], {"Mini I/O": 0x00A50003})
    assert SlaveFormats(288, 290).joints(Variant.variants([eight, Variant.i4(5), Variant.i4(7)]))[1] == \
        {"Mini I/O": 5, "Hand I/O": 7}
    for fmt, wrong in ((258, eight), (2, Variant.variants([eight, Variant.i4(0)])),
                       (258, Variant.variants([Variant.array(VT_R8, START_DEG), Variant.i4(0)])), (2, None)):
        with pytest.raises(Exception, match=f"slvRecvFormat {fmt} gives"):
            SlaveFormats(0, fmt).joints(wrong)


def test_vs_robot_formats_come_from_robot_toml_receiving_as_denso_documents_sending_no_outputs():
    from gen2pac.execution.params import load_params
    from gen2pac.model.schema import CONTROLLER, validate
    from gen2pac.errors import UserError

    f = stream.formats_for(load_robot("vs6556g"))
    assert (f.send, f.recv) == (0, 258)  # 256 would write Mini I/O outputs 16-31 as 0 with every setpoint
    assert "denso_robot_ros2 denso_robot_control/README.md" in f.source and "VS-060" in f.source
    assert "gripper" in f.source
    f = stream.formats_for(load_robot("kr6r900"))  # no keys: the pose alone
    assert (f.send, f.recv) == (0, 2) and "COBOTTA" in f.source
    assert "slave_send_format" not in load_params(load_robot("vs6556g")).as_dict()  # not a plan.json figure
    with pytest.raises(UserError, match="slave_send_format.*one of 0, 32, 256, 288"):
        validate({"slave_send_format": 258}, CONTROLLER, "robot.toml [controller]")


@pytest.mark.slow
def test_vs_robot_streams_with_format_0_258_and_reads_the_replies_in_that_layout(short):
    with FakeRC8(START_DEG, period=0.0005) as srv:
        r = stream_to(srv, short, "--yes")
    assert r.exit_code == 0, r.output
    assert srv.formats == {"slvSendFormat": 0, "slvRecvFormat": 258} and srv.errors == []
    assert [v for _, v in srv.taken] == expected_points(short)
    assert srv.io_words == [[]] * len(srv.slv_received)  # no output word with any setpoint


@pytest.mark.slow
def test_a_send_format_with_mini_io_writes_the_outputs_as_0_and_says_so(short, monkeypatch):
    from gen2pac.cli import stream as cli_stream
    from gen2pac.targets.denso.stream.formats import SlaveFormats

    monkeypatch.setattr(cli_stream, "formats_for", lambda robot: SlaveFormats(256, 258, "a user's robot.toml"))
    with FakeRC8(START_DEG, period=0.0005) as srv:
        r = stream_to(srv, short, "--yes")
    assert r.exit_code == 0, r.output
    assert srv.formats == {"slvSendFormat": 256, "slvRecvFormat": 258} and srv.errors == []
    assert srv.io_words == [[0]] * len(srv.slv_received)  # the Mini I/O word with every setpoint, 0
    assert "slvSendFormat 256 / slvRecvFormat 258 (each setpoint writes the Mini I/O outputs as 0" in r.output


@pytest.mark.slow
def test_robot_without_formats_streams_the_pose_alone(short, monkeypatch):
    from gen2pac.cli import stream as cli_stream
    from gen2pac.targets.denso.stream.formats import SlaveFormats

    monkeypatch.setattr(cli_stream, "formats_for", lambda robot: SlaveFormats())
    with FakeRC8(START_DEG, period=0.0005) as srv:
        r = stream_to(srv, short, "--yes")
    assert r.exit_code == 0, r.output
    assert srv.formats == {"slvSendFormat": 0, "slvRecvFormat": 2} and srv.errors == []
    assert srv.io_words == [[]] * len(srv.slv_received) and "slvSendFormat 0 / slvRecvFormat 2;" in r.output


@pytest.mark.slow
def test_axes_beyond_the_robot_s_are_sent_as_0_as_denso_s_driver_does(short):
    with FakeRC8(START_DEG + [12.5, -3.0], period=0.0005) as srv:  # the controller reports J7, J8
        r = stream_to(srv, short, "--yes")
    assert r.exit_code == 0, r.output
    assert srv.slv_received and all(v[6:] == [0.0, 0.0] for _, v in srv.slv_received)


@pytest.mark.slow
def test_measured_cycle_is_reported_and_on_time_replies_raise_no_warning(short):
    with FakeRC8(START_DEG, period=0.008) as srv:
        r = stream_to(srv, short, "--yes")
    assert r.exit_code == 0, r.output
    m = re.search(r"measured reply-to-reply cycle median ([\d.]+) ms, worst ([\d.]+) ms \(planned 8 ms; (\d+) replies",
                  r.output)
    assert m and 6.0 < float(m.group(1)) < 12.0 and float(m.group(2)) >= float(m.group(1))
    assert "warning" not in r.output


@pytest.mark.slow
def test_replies_each_20ms_late_are_measured_and_warned_about(short):
    with FakeRC8(START_DEG, period=0.0005, faults=Faults(slow_from=1, slow_by=0.02)) as srv:
        r = stream_to(srv, short, "--yes", "--max-late", "1000")
    assert r.exit_code == 0, r.output
    m = re.search(r"in ([\d.]+) s measured \(measured reply-to-reply cycle median ([\d.]+) ms, worst ([\d.]+) ms "
                  r"\(planned 8 ms; (\d+) replies more than 1.5 periods", r.output)
    assert m and float(m.group(2)) >= 20.0 and int(m.group(4)) == len(srv.taken) - 1
    assert float(m.group(1)) >= 0.02 * (len(srv.taken) - 1)
    assert "warning: the controller's replies lagged: measured median reply-to-reply cycle" in r.output
    assert "against the planned 8 ms (over 1.5 x)" in r.output


def test_a_few_late_replies_that_stretch_the_motion_are_warned_about_though_the_median_is_on_time():
    from gen2pac.cli.stream import lag_warning
    from gen2pac.targets.denso.stream.session import SessionResult

    # 43 of 177 replies 13 ms after the previous (the fake RC8 with each reply 5 ms late): median 8 ms, 15 % longer
    res = SessionResult(sent=178, elapsed_s=1.65, longest_gap_s=0.013, buf_full=0, cycles=[0.008] * 134 + [0.0133] * 43,
                        late=43)
    assert res.cycle_median_s == 0.008 and res.lagged
    assert lag_warning(res).startswith("warning: the controller's replies lagged: 43 late replies made the "
                                       "reply-to-reply cycles together 16 % longer than planned (over 10 %)")
    on_time = SessionResult(sent=178, elapsed_s=1.42, longest_gap_s=0.01, buf_full=0, cycles=[0.008] * 170 + [0.01] * 7)
    assert not on_time.lagged and lag_warning(on_time) is None


@pytest.mark.slow
def test_consecutive_late_replies_stop_the_stream_with_the_stop_ramp(short):
    with FakeRC8(START_DEG, period=0.0005, faults=Faults(slow_from=10, slow_by=0.02)) as srv:
        r = stream_to(srv, short, "--yes")  # --max-late 5 by default
    assert r.exit_code == 4
    assert ("stopped at setpoint 14 of 33 (14 confirmed): 5 replies in a row came more than 1.5 x 8 ms after the "
            "previous one") in r.output
    assert RAMP_OK in r.output and shutdown_after_last_setpoint(srv) == SHUTDOWN
    ramp = [v for _, v in srv.slv_received[14:]]
    assert ramp and ramp[-1] == ramp[-2] == ramp[-3]  # decelerated to rest, the rest point repeated
