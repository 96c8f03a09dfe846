"""A fake DENSO RC8 b-CAP server for the tests: localhost only, one connection at a time.

It speaks the framing (TCP, or UDP with one packet per datagram), answers the calls of a slave-mode
session like a controller would, takes one ``slvMove`` setpoint per ``period`` in synchronous mode
(the reply is sent when the point is taken, on the controller's clock), records everything, and
injects faults on request (see :class:`Faults`). Every wait is bounded: sockets time out, the
handler stops on :meth:`FakeRC8.close` or after ``idle_limit`` seconds without a packet.

Like an RC8 in slave mode (DENSO, Specifications of b-CAP Communication for RC8 v1.0.1, section 4)
it checks every point it takes, when configured: ``command_speed`` / ``command_accel`` (deg/s,
deg/s^2 per axis) against ``(q[k] - q[k-1]) / T`` and ``(q[k] - 2 q[k-1] + q[k-2]) / T^2`` with
T = ``command_period`` (8 ms, whatever the fake's own fast clock), from the position it stood at
when slave mode began: over a limit, 0x8420405n "Excessive command speed" or 0x8420404n
"Excessive command acceleration" (n: the axis, 1..8); ``underflow_s``: a point later than that
after the previous one while the robot moves (the last two points differ), 0x84201482 "Command
value creation delay" (not while stopped). On such an error it releases slave mode: every further
slvMove is answered 0x83500121. ``GetErrorDescription`` (Controller_Execute) answers the code's text.

It reads each slvMove in the layout ``slvSendFormat`` set and answers in the one ``slvRecvFormat``
set, built here from DENSO's driver's layout (denso_robot_core/src/denso_robot.cpp, read for the
facts): without I/O bits one VT_R8 array; with Mini I/O (0x100) and / or Hand I/O (0x20) a VARIANT
array of the VT_R8 array and one VT_I4 word per bit, Mini I/O first (``mini_io`` / ``hand_io`` are
the input words it reports).
"""

from __future__ import annotations

import math
import re
import socket
import struct
import threading
import time
from dataclasses import dataclass, field

from gen2pac.targets.denso.bcap import (
    CONTROLLER_CONNECT,
    CONTROLLER_DISCONNECT,
    CONTROLLER_GETROBOT,
    E_BUF_FULL,
    E_FAIL,
    E_INVALIDARG,
    E_NOTIMPL,
    S_BUF_FULL,
    ROBOT_EXECUTE,
    ROBOT_MOVE,
    ROBOT_RELEASE,
    S_EXECUTING,
    S_OK,
    SERVICE_START,
    SERVICE_STOP,
    VT_ARRAY,
    VT_BSTR,
    VT_I4,
    VT_R8,
    VT_VARIANT,
    BCapProtocolError,
    Variant,
    decode_packet,
    encode_packet,
    function_name,
)

LOCALHOST = "127.0.0.1"
CONTROLLER_EXECUTE = 17
E_NOT_SLAVE = 0x83500121
E_COMMAND_DELAY = 0x84201482
TEXTS = {0x84204050: "Excessive command speed", 0x84204040: "Excessive command acceleration",
         E_COMMAND_DELAY: "Command value creation delay", E_NOT_SLAVE: "Not in slave mode"}


@dataclass
class Faults:
    """Faults to inject; ``k`` counts setpoints from 1 (the k-th distinct point to be taken)."""

    buf_full_at: int | None = None  # reply E_BUF_FULL to the first ``buf_full_times`` sends of point k
    buf_full_times: int = 1
    error_at: int | None = None  # reply ``error_code`` to point k (not taken)
    error_code: int = E_FAIL
    drop_at: int | None = None  # close the connection on receiving point k
    late_at: int | None = None  # take point k, but reply ``late_by`` seconds late
    late_by: float = 0.3
    malformed_at: int | None = None  # reply to point k with a broken packet (EOT byte wrong)
    executing_replies: int = 1  # S_EXECUTING replies before the final reply to Robot_Move
    success_code_at: int | None = None  # take point k but answer S_BUF_FULL (a success code, not S_OK)
    slow_from: int | None = None  # take every point from k on, but reply ``slow_by`` seconds late
    slow_by: float = 0.02


@dataclass
class Request:
    t: float
    serial: int
    reserved: int
    func: str
    command: str | None
    args: tuple
    raw: bytes


@dataclass
class FakeRC8:
    start_deg: list[float]
    period: float = 0.008
    faults: Faults = field(default_factory=Faults)
    udp: bool = False
    handles: tuple[int, int] = (1, 2)  # controller, robot (the dry run's stand-ins by default)
    idle_limit: float = 10.0
    command_speed: list | None = None  # deg/s per axis: the command speed limit it enforces
    command_accel: list | None = None  # deg/s^2 per axis
    command_period: float = 0.008
    underflow_s: float | None = None  # a later point while moving: command value creation delay
    mini_io: int = 0x00A50003  # the Mini I/O ports 0-31 it reports (recv format bit 0x100)
    answer_format: int | None = None  # answer slvMove in this receive format, whatever slvRecvFormat set
    hand_io: int = 0x0000C100  # the Hand I/O ports it reports (recv format bit 0x20)

    def __post_init__(self):
        self.position = [float(x) for x in self.start_deg] + [0.0] * (8 - len(self.start_deg))
        self.io_words: list[list[int]] = []  # the I/O words each slvMove carried (send format)
        self.requests: list[Request] = []
        self.slv_received: list[tuple[float, list[float]]] = []  # every slvMove, refused ones too
        self.taken: list[tuple[float, list[float]]] = []
        self.ticks: list[int] = []  # the controller tick (period number) at which each point was taken
        self.moves: list[tuple[str, str]] = []  # Robot_Move (pose, option)
        self.connections = 0
        self.mode = 0
        self.arm = False
        self.motor = False
        self._buf_full_done = 0
        self._t_mode = 0.0
        self._last_tick: float | None = None
        self._stop = threading.Event()
        self._lock = threading.Lock()
        self.errors: list[str] = []  # what the fake itself found wrong in a request
        self.controller_errors: list[int] = []  # the errors it raised as a controller (limits, underflow)
        self.formats: dict[str, int] = {}
        self.descriptions: list[int] = []  # the codes GetErrorDescription was asked for
        self._commanded: list[list[float]] = []  # the last two commanded positions
        if self.udp:
            self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        else:
            self.sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
            self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self.sock.bind((LOCALHOST, 0))
        if not self.udp:
            self.sock.listen(1)
        self.sock.settimeout(0.1)
        self.port = self.sock.getsockname()[1]
        self.thread = threading.Thread(target=self._serve, daemon=True)
        self.thread.start()

    # ------------------------------------------------------------------ lifecycle
    def close(self) -> None:
        self._stop.set()
        self.thread.join(timeout=5)
        self.sock.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def wait_idle(self, timeout: float = 5.0) -> None:
        """Until the client has closed its connection (bounded)."""
        t_end = time.monotonic() + timeout
        while time.monotonic() < t_end and self._busy:
            time.sleep(0.005)

    _busy = False

    # ------------------------------------------------------------------ views for the tests
    def calls(self) -> list[str]:
        """``Robot_Execute:slvMove`` style names of the requests, in order."""
        return [f"{r.func}:{r.command}" if r.command else r.func for r in self.requests]

    def calls_compact(self) -> list[str]:
        """:meth:`calls` with each run of slvMove collapsed to ``slvMove*N``."""
        out: list[str] = []
        for c in self.calls():
            if c == "Robot_Execute:slvMove" and out and out[-1].startswith("slvMove*"):
                out[-1] = f"slvMove*{int(out[-1][8:]) + 1}"
            elif c == "Robot_Execute:slvMove":
                out.append("slvMove*1")
            else:
                out.append(c)
        return out

    # ------------------------------------------------------------------ serving
    def _serve(self) -> None:
        if self.udp:
            self._serve_udp()
            return
        while not self._stop.is_set():
            try:
                conn, _ = self.sock.accept()
            except (socket.timeout, TimeoutError):
                continue
            except OSError:
                return
            self.connections += 1
            self._busy = True
            try:
                self._serve_tcp(conn)
            finally:
                self._busy = False
                conn.close()

    def _recv_exact(self, conn, n: int, deadline: float) -> bytes | None:
        out = b""
        while len(out) < n:
            if self._stop.is_set() or time.monotonic() > deadline:
                return None
            try:
                chunk = conn.recv(n - len(out))
            except (socket.timeout, TimeoutError):
                continue
            except OSError:
                return None
            if not chunk:
                return None
            out += chunk
        return out

    def _serve_tcp(self, conn) -> None:
        conn.settimeout(0.05)
        conn.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        while not self._stop.is_set():
            deadline = time.monotonic() + self.idle_limit
            head = self._recv_exact(conn, 5, deadline)
            if head is None:
                return
            (length,) = struct.unpack_from("<I", head, 1)
            rest = self._recv_exact(conn, length - 5, deadline) if length > 5 else b""
            if rest is None:
                return
            action = self._handle(head + rest)
            for kind, payload in action:
                if kind == "drop":
                    try:
                        conn.shutdown(socket.SHUT_RDWR)
                    except OSError:
                        pass
                    return
                if kind == "sleep":
                    self._stop.wait(payload)
                    continue
                try:
                    conn.sendall(payload)
                except OSError:
                    return

    def _serve_udp(self) -> None:
        while not self._stop.is_set():
            try:
                data, addr = self.sock.recvfrom(65536)
            except (socket.timeout, TimeoutError):
                continue
            except OSError:
                return
            self.connections += 1
            for kind, payload in self._handle(data):
                if kind == "sleep":
                    self._stop.wait(payload)
                elif kind == "reply":
                    self.sock.sendto(payload, addr)

    # ------------------------------------------------------------------ the controller
    def _handle(self, raw: bytes) -> list[tuple[str, object]]:
        now = time.monotonic()
        try:
            p = decode_packet(raw)
        except BCapProtocolError as exc:
            self.errors.append(f"undecodable request: {exc}")
            return []
        command = p.args[1].value if p.code == ROBOT_EXECUTE and len(p.args) > 1 and p.args[1].vt == VT_BSTR else None
        with self._lock:
            self.requests.append(Request(now, p.serial, p.reserved, function_name(p.code), command, p.args, raw))

        def reply(code=S_OK, args=()):
            return ("reply", encode_packet(p.serial, code, list(args), p.reserved))

        if p.code == SERVICE_START:
            return [reply()]
        if p.code == SERVICE_STOP:
            return [reply()]
        if p.code == CONTROLLER_CONNECT:
            if [a.vt for a in p.args] != [VT_BSTR] * 4 or p.args[1].value != "CaoProv.DENSO.VRC":
                self.errors.append(f"Controller_Connect arguments {p.args}")
                return [reply(E_INVALIDARG)]
            return [reply(args=[Variant.i4(self.handles[0])])]
        if p.code == CONTROLLER_GETROBOT:
            return [reply(args=[Variant.i4(self.handles[1])])]
        if p.code in (ROBOT_RELEASE, CONTROLLER_DISCONNECT):
            return [reply()]
        if p.code == CONTROLLER_EXECUTE and len(p.args) == 3 and p.args[1].value == "GetErrorDescription":
            code = p.args[2].value & 0xFFFFFFFF
            self.descriptions.append(code)
            text = TEXTS.get(code, TEXTS.get(code & 0xFFFFFFF0))
            return [reply(args=[Variant.bstr(text)])] if text else [reply(E_INVALIDARG)]
        if p.code == ROBOT_MOVE:
            return self._move(p, reply)
        if p.code == ROBOT_EXECUTE and command is not None:
            return self._execute(p, command, reply, now)
        return [reply(E_NOTIMPL)]

    def _move(self, p, reply):
        pose = p.args[2].value if len(p.args) == 4 and p.args[2].vt == VT_BSTR else ""
        option = p.args[3].value if len(p.args) == 4 else ""
        m = re.fullmatch(r"@E J\(([^)]*)\)", pose)
        if not self.arm or p.args[1] != Variant.i4(1) or m is None:
            self.errors.append(f"Robot_Move {p.args} (arm taken: {self.arm})")
            return [reply(E_INVALIDARG)]
        values = [float(x) for x in m.group(1).split(",")]
        self.position[: len(values)] = values
        self.moves.append((pose, option))
        return [reply(S_EXECUTING)] * self.faults.executing_replies + [reply()]

    def _command_check(self, values, now) -> int | None:
        """The controller's check of a point before it takes it (module docstring); the error code."""
        prev, prev2 = self._commanded[-1], self._commanded[-2]
        T = self.command_period
        if self.underflow_s is not None and self._last_tick is not None and prev != prev2 \
                and now - self._last_tick > self.underflow_s:
            return E_COMMAND_DELAY
        for j in range(6):
            if self.command_speed is not None and abs(values[j] - prev[j]) / T > self.command_speed[j]:
                return 0x84204050 + j + 1
            if self.command_accel is not None and \
                    abs(values[j] - 2 * prev[j] + prev2[j]) / (T * T) > self.command_accel[j]:
                return 0x84204040 + j + 1
        self._commanded = [prev, list(values)]
        return None

    def command_use(self) -> tuple[float, float]:
        """The highest fraction of the command speed / acceleration limits the taken points used."""
        pts = [self._start_slave] * 2 + [v for _, v in self.taken] if self.taken else []
        T, sv, sa = self.command_period, 0.0, 0.0
        for k in range(2, len(pts)):
            for j in range(6):
                sv = max(sv, abs(pts[k][j] - pts[k - 1][j]) / T / self.command_speed[j])
                if k >= 2:
                    sa = max(sa, abs(pts[k][j] - 2 * pts[k - 1][j] + pts[k - 2][j]) / T ** 2 / self.command_accel[j])
        return sv, sa

    def _answer(self, values) -> Variant:
        """The slvMove reply in the receive format: the angles, then the Mini I/O and Hand I/O words."""
        fmt = self.answer_format if self.answer_format is not None else self.formats.get("slvRecvFormat", 2)
        angles = Variant.array(VT_R8, values)
        words = ([Variant.i4(self.mini_io)] if fmt & 0x100 else []) + ([Variant.i4(self.hand_io)] if fmt & 0x20 else [])
        return Variant.variants([angles] + words) if words else angles

    def _execute(self, p, command, reply, now):
        param = p.args[2] if len(p.args) > 2 else None
        f = self.faults
        if command == "TakeArm":
            self.arm = param == Variant.array(VT_I4, [0, 1])
            return [reply() if self.arm else reply(E_INVALIDARG)]
        if command == "GiveArm":
            self.arm = False
            return [reply()]
        if command == "Motor":
            self.motor = param == Variant.i4(1)
            return [reply()]
        if command == "CurJnt":
            return [reply(args=[Variant.array(VT_R8, self.position)])]
        if command in ("slvSendFormat", "slvRecvFormat"):
            if param is None or param.vt != VT_I4 or self.mode:
                self.errors.append(f"{command} {param} in mode {self.mode:#x}")
                return [reply(E_INVALIDARG)]
            self.formats[command] = param.value
            return [reply()]
        if command == "slvChangeMode":
            if param is None or param.vt != VT_I4 or param.value not in (0, 0x202):
                return [reply(E_INVALIDARG)]
            if param.value and not (self.arm and self.motor):
                return [reply(E_FAIL)]
            self.mode = param.value
            self._commanded = [list(self.position)] * 2
            if param.value:
                self._start_slave = list(self.position)
            self._t_mode = time.monotonic()
            self._last_tick = None
            return [reply()]
        if command == "slvMove":
            if self.mode == 0 and self.controller_errors:
                return [reply(E_NOT_SLAVE)]  # slave mode was released on an error
            fmt = self.formats.get("slvSendFormat", 0)
            words = (fmt & 0x100 != 0) + (fmt & 0x20 != 0)
            pose, io = param, []
            if words and param is not None and param.vt == (VT_VARIANT | VT_ARRAY) and len(param.value) == 1 + words \
                    and all(v.vt == VT_I4 for v in param.value[1:]):
                pose, io = param.value[0], [v.value for v in param.value[1:]]
            if self.mode != 0x202 or pose is None or pose.vt != (VT_R8 | VT_ARRAY) or len(pose.value) != 9 \
                    or (words and pose is param):
                self.errors.append(f"slvMove {param} in mode {self.mode:#x} (send format {fmt})")
                return [reply(E_FAIL)]
            param = pose
            self.io_words.append(io)
            values = list(param.value[:8])
            if param.value[8] != float(0x400000 | 0x3F):  # DENSO's option word, 6 axes
                self.errors.append(f"slvMove option word {param.value[8]!r}")
            self.slv_received.append((now, values))
            k = len(self.taken) + 1
            error = self._command_check(values, now)
            if error is not None:
                self.controller_errors.append(error)
                self.mode = 0
                return [reply(error)]
            if f.drop_at == k:
                return [("drop", None)]
            if f.error_at == k:
                return [reply(f.error_code)]
            if f.buf_full_at == k and self._buf_full_done < f.buf_full_times:
                self._buf_full_done += 1
                return [reply(E_BUF_FULL)]
            # synchronous mode: the point is taken at the controller's next tick (ticks every
            # ``period`` from the mode change, one point per tick), and only then answered
            if self.period > 0:
                m = math.ceil((now - self._t_mode) / self.period - 1e-9)
                tick = self._t_mode + m * self.period
                if self._last_tick is not None and tick < self._last_tick + self.period - 1e-9:
                    tick = self._last_tick + self.period
                wait = tick - time.monotonic()
                if wait > 0:
                    time.sleep(wait)
                self._last_tick = tick
                self.ticks.append(round((tick - self._t_mode) / self.period))
            t = time.monotonic()
            self.taken.append((t, values))
            self.position = values
            out = reply(S_BUF_FULL if f.success_code_at == k else S_OK, args=[self._answer(values)])
            if f.late_at == k:
                return [("sleep", f.late_by), out]
            if f.slow_from is not None and k >= f.slow_from:
                return [("sleep", f.slow_by), out]
            if f.malformed_at == k:
                bad = bytearray(out[1])
                bad[-1] = 0x05  # EOT replaced: the length is right, the packet is not
                return [("reply", bytes(bad))]
            return [out]
        return [reply(E_NOTIMPL)]
