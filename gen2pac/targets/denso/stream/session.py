"""The b-CAP slave-mode session (:class:`SlaveSession`, its constants; the dry run and the log: :mod:`.packets`).

The PC sends one joint setpoint per 8 ms control period (``slvMove``) in synchronous mode
(``slvChangeMode 0x202``: pose type J, each ``slvMove`` answered once the controller has taken the
point), so the controller's clock paces the run and the robot follows the time-optimal trajectory
itself instead of a PTP approximation.

A run, in order: :func:`gen2pac.targets.denso.stream.plan.load_job` reads the planned folder,
:func:`gen2pac.targets.denso.stream.setpoints.resample` and
:func:`gen2pac.targets.denso.stream.setpoints.check_setpoints` make and check the setpoints,
:class:`SlaveSession` runs the b-CAP sequence and its shutdown (see its docstring); the click
command is :mod:`gen2pac.cli.stream`.

Protocol facts (read, not copied): DENSORobot/denso_robot_ros
``denso_robot_core/src/denso_robot.cpp`` (TakeArm with ``[arm group, 1]``, GiveArm, slvChangeMode
with a VT_I4 mode, slvMove with a VT_R8 joint array; entering: TakeArm then slvChangeMode;
leaving: slvChangeMode 0 then GiveArm), ``denso_robot_core/include/denso_robot_core/denso_robot.h``
(mode bits: J = 0x002, asynchronous 0x100, synchronous 0x200; E_BUF_FULL 0x83201483),
``denso_robot_core/src/denso_controller_rc8.cpp`` (provider ``CaoProv.DENSO.VRC``, machine
``localhost``), ``denso_robot_control/src/denso_robot_hw.cpp`` (mode 0x202; E_BUF_FULL is not a
reason to stop, any other failure leaves slave mode); DENSO WAVE's sample bCapSlvMove (reference
B5 of ``shared/reference/controller-execution.md``: controller name ``RC8``, robot ``Robot``,
``Motor`` with VT_I4 1, Robot_Move comp 1 with an ``@E J..`` pose, ``CurJnt`` with VT_EMPTY
answering a VT_R8 array of 8 angles, slvMove with 8 angles, on E_BUF_FULL wait 8 ms and resend the
same point, on another success code than S_OK wait 8 ms). Not verified on a controller: the
Robot_Move option text ``Speed=10`` (PacScript's ``Speed =`` move option, as other b-CAP users
write it).

Module level imports are the standard library and the b-CAP client only (``gen2pac --help`` stays
cheap).
"""

from __future__ import annotations

import contextlib
import signal
import statistics
import threading
import time
from dataclasses import dataclass, field
from typing import Any, Callable

from gen2pac.errors import ControllerError, Gen2pacError, InfeasibleError, StreamInterrupted
from gen2pac.targets.denso.bcap.client import BCapClient, BCapFailure, handle_of
from gen2pac.targets.denso.bcap.codec import VT_BSTR, VT_I4, Variant
from gen2pac.targets.denso.bcap.codes import E_BUF_FULL, S_OK
from gen2pac.targets.denso.bcap.rc8errors import is_controller_error, next_step
from gen2pac.targets.denso.bcap.transport import BCapConnectionLost
from gen2pac.targets.denso.stream.command import END_REPEATS, approach, first_excess, framed, stop_ramp
from gen2pac.targets.denso.stream.formats import SlaveFormats
from gen2pac.targets.denso.stream.setpoints import PERIOD

START_TOLERANCE_DEG = 0.5  # robot farther than this from the start on any axis: refuse (or --move-to-start)
AFTER_MOVE_TOLERANCE_DEG = 0.1  # after the exact move to the start, every axis must be this close
MOVE_SPEED_PCT = 10  # speed of the exact PTP move to the start
SLAVE_AXES = 8  # slvMove carries 8 angles; axes beyond the robot's are sent as 0, as DENSO's driver does
# ... and a 9th value, the option word DENSO's driver sends: 0x400000 | one bit per axis it commands
# (DENSORobot/denso_robot_ros denso_robot_control/src/denso_robot_hw.cpp, write(): a pose of
# JOINT_MAX = 8 values, zero beyond the robot's joints, their bits not set)
SLAVE_OPTION = 0x400000
LATE_FACTOR = 1.5  # a reply more than 1.5 periods after the previous one is late (12 ms at 8 ms)
MAX_LATE = 5  # consecutive late replies before the stream stops (the stop ramp); --max-late
STRETCH_FACTOR = 1.1  # the replies together took over 10 % longer than the planned periods: lagged
MODE_J_SYNC = 0x202  # slvChangeMode: pose type J (0x002) + synchronous (0x200)
MODE_OFF = 0
BUF_FULL_LIMIT = 25  # consecutive E_BUF_FULL replies to one point before giving up (200 ms)
SETUP_TIMEOUT = 5.0  # s, replies to the calls before and after streaming
SHUTDOWN_TIMEOUT = 2.0  # s, each shutdown call
CONTROLLER_NAME = "RC8"
PROVIDER = "CaoProv.DENSO.VRC"
MACHINE = "localhost"
ROBOT_NAME = "Robot"


# ---------------------------------------------------------------------------- the session


@contextlib.contextmanager
def _sigint_sets_flag(session: "SlaveSession"):
    """While streaming, Ctrl-C only sets a flag; the session stops at the next safe point and
    shuts down. (Outside the main thread signals cannot be caught; nothing is changed there.)"""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(signum, frame):
        session.interrupted = True

    old = signal.signal(signal.SIGINT, handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, old)


class BufferStuck(ControllerError):
    """E_BUF_FULL more than BUF_FULL_LIMIT times in a row: the controller takes no points."""


class RepliesLate(ControllerError):
    """``max_late`` replies in a row came more than LATE_FACTOR periods after the previous one: the
    robot no longer follows the planned timing. The stream stops with the stop ramp."""


@dataclass
class SessionResult:
    sent: int
    elapsed_s: float
    longest_gap_s: float
    buf_full: int
    shutdown: list[str] = field(default_factory=list)
    approach: int = 0  # setpoints inserted from the measured start to the trajectory's first point
    cycles: list[float] = field(default_factory=list)  # s, measured: reply-to-reply, one per setpoint after the first
    period: float = PERIOD  # s, the planned cycle
    late: int = 0  # replies more than LATE_FACTOR periods after the previous one

    @property
    def cycle_median_s(self) -> float:
        return statistics.median(self.cycles) if self.cycles else 0.0

    @property
    def cycle_worst_s(self) -> float:
        return max(self.cycles, default=0.0)

    @property
    def stretch(self) -> float:
        """The measured reply-to-reply time over the planned periods it stands for (1.0: on time)."""
        return sum(self.cycles) / (len(self.cycles) * self.period) if self.cycles else 1.0

    @property
    def lagged(self) -> bool:
        """The replies lagged: the measured median cycle is over LATE_FACTOR x the planned period, or
        all the cycles together over STRETCH_FACTOR x the planned time (a few late replies among
        many on time leave the median at the period and still stretch the motion)."""
        return bool(self.cycles) and (self.cycle_median_s > LATE_FACTOR * self.period
                                      or self.stretch > STRETCH_FACTOR)


class SlaveSession:
    """One slave-mode run against one controller, safe by construction.

    The run, in order (setup replies within 5 s, slvMove replies within ``slave_timeout``):

    1. connect (TCP or UDP), ``Service_Start``, ``Controller_Connect`` (``RC8``,
       ``CaoProv.DENSO.VRC``, ``localhost``, ``""``), ``Controller_GetRobot`` (``Robot``);
    2. ``CurJnt``: if any axis is more than 0.5 deg from the trajectory's start, refuse (naming the
       axis and both values) unless ``move_to_start``; nothing has moved yet;
    3. ``TakeArm [0, 1]``, ``Motor 1``, ``Robot_Move`` comp 1 ``@E J(start)`` at 10 % speed (the
       exact move is made in both cases: it removes the up to 0.5 deg residue, so the first
       setpoint is no jump), ``CurJnt`` again (every axis within 0.1 deg, else refuse);
    4. ``slvSendFormat 0``, ``slvRecvFormat 2``, ``slvChangeMode 0x202``, then one ``slvMove``
       per setpoint (9 values: 8 angles and DENSO's option word; the points framed by
       :func:`command.framed`: copies of the measured start first, the end repeated), the next sent as soon as the
       previous is answered (synchronous mode: the controller answers when it has taken the point,
       so its clock paces the run). ``E_BUF_FULL``: wait one period and send the same point again
       (it was not taken; at most 25 times in a row). A success code other than S_OK: wait one
       period before the next point. Anything else stops the run: a failure HRESULT, no reply
       within ``slave_timeout``, a lost connection, a malformed reply, Ctrl-C (checked before
       every setpoint and during every setup wait). Nothing that could move the robot is ever
       re-sent.

    A stop by Ctrl-C, a late or malformed reply or an error of ours (not the controller's own error
    reply, not a lost connection) first sends :func:`command.stop_ramp` from the last sent point
    and velocity to rest, and the rest point twice. On a controller error code, once slave mode is
    left, ``GetErrorDescription`` asks for its text (once). Nothing ever clears an error.

    Shutdown, always (``finally``), in this order, each step only if its counterpart was attempted
    (a step whose reply was lost counts as attempted) and only while the connection is alive (after
    a lost connection the rest is reported as not sent; the controller is never re-contacted):
    ``slvChangeMode 0`` (leave slave mode) -> ``GiveArm`` -> ``Robot_Release`` ->
    ``Controller_Disconnect`` -> ``Service_Stop`` -> close the socket. Each shutdown call waits at
    most 2 s, skips stale replies (to a request that timed out) and re-synchronises on SOH after a
    malformed reply. A failed step is reported and the next one still attempted. Ctrl-C during
    shutdown is ignored (the shutdown is bounded by its timeouts).

    The error raised at the end is one line: at which setpoint (``k of N``, with how many the
    controller confirmed) or in which setup step it stopped, what happened, and what each shutdown
    step did.
    Ctrl-C during the move to the start cannot stop that move (a normal PTP motion; the pendant's
    stop does): the session stops waiting for it and shuts down.
    """

    def __init__(
        self,
        connect: Callable[[], Any],
        points_deg: list[list[float]],
        joint_names: tuple[str, ...],
        *,
        move_to_start: bool = False,
        slave_timeout: float = 0.05,
        on_packet: Callable[[str, bytes], None] | None = None,
        period: float = PERIOD,
        move_timeout: float = 30.0,
        sleep: Callable[[float], None] = time.sleep,
        limits=None,
        range_deg: tuple | None = None,
        formats=None,
        max_late: int = MAX_LATE,
    ):
        self.connect = connect
        self.formats = formats if formats is not None else SlaveFormats()  # slvSendFormat / slvRecvFormat
        self.max_late = max_late
        self.cycles: list[float] = []
        self.late = 0
        self.range_deg = range_deg  # (lo, hi) controller degrees per axis: a stop ramp keeps inside if it can
        self.traj = [list(map(float, p)) for p in points_deg]
        self.limits = limits  # command.CommandLimits or None
        self.points = framed(self.traj)  # re-framed on the measured start once it is known
        self.names = joint_names
        self.dof = len(joint_names)
        self.move_to_start = move_to_start
        self.slave_timeout = slave_timeout
        self.on_packet = on_packet
        self.period = period
        self.move_timeout = move_timeout
        self.sleep = sleep
        self.client: BCapClient | None = None
        self.transport = None
        self.interrupted = False
        self.phase = "connect"
        self.k = 0
        self.confirmed = 0
        self.service_started = False
        self.h_ctrl: int | None = None
        self.h_robot: int | None = None
        self.arm_taken = False
        self.slave_entered = False
        self.moved = False  # the move to the start was sent
        self.pad: list[float] = []
        self.buf_full = 0
        self._t0 = 0.0
        self._t_end = 0.0
        self._gap = 0.0
        self.sent: list[list[float]] = []  # the last setpoints sent (a stop ramp starts from them)
        self.ramp = False  # stopped while moving by something other than the controller: ramp to rest
        self.failure: BaseException | None = None
        self.error_text: str | None = None  # the controller's own text for its error code
        self.approach = 0
        self.option = float(SLAVE_OPTION | ((1 << min(self.dof, SLAVE_AXES)) - 1))

    @property
    def total(self) -> int:
        return len(self.points)

    def _stop_requested(self) -> bool:
        return self.interrupted

    # -- the run
    def run(self) -> SessionResult:
        failure: BaseException | None = None
        with _sigint_sets_flag(self):
            try:
                self._run()
            except BaseException as exc:  # noqa: BLE001 - every failure still shuts down first
                failure = self.failure = exc
            finally:
                steps = self._shutdown()
        shutdown = "shutdown: " + (", ".join(steps) if steps else "nothing to undo")
        if failure is None:
            bad = [s for s in steps if not s.endswith(" ok")]
            if bad:
                raise ControllerError(f"all {self.total} setpoints were taken, but {shutdown}")
            return SessionResult(self.confirmed, self._t_end - self._t0, self._gap, self.buf_full, steps,
                                 self.approach, list(self.cycles), self.period, self.late)
        if isinstance(failure, KeyboardInterrupt):
            failure = StreamInterrupted("interrupted (Ctrl-C)")
        if not isinstance(failure, Gen2pacError):
            raise failure
        if self.k:
            where = f"stopped at setpoint {self.k} of {self.total} ({self.confirmed} confirmed)"
        else:
            moved = "" if self.moved else ", the robot did not move"
            where = f"stopped before streaming (during {self.phase}{moved})"
        said = ""
        if isinstance(failure, BCapFailure) and is_controller_error(failure.hresult):
            if self.error_text:
                said += f"; the controller says: {self.error_text!r}"
            step = next_step(failure.hresult)
            said += f"; next: {step}" if step else "; next: read the error on the teach pendant"
        message = f"{where}: {failure}{said}; {shutdown}"
        if isinstance(failure, StreamInterrupted):
            raise StreamInterrupted(message) from None
        if isinstance(failure, ControllerError):
            raise ControllerError(message) from None
        raise type(failure)(message) from None

    def _check_stop(self) -> None:
        if self.interrupted:
            raise StreamInterrupted("interrupted (Ctrl-C)")

    def _cur_jnt(self, kw) -> list[float]:
        reply = self.client.robot_execute(self.h_robot, "CurJnt", None, **kw)
        v = reply.value
        if v is None or not v.is_array or not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v.value) \
                or len(v.value) < self.dof:
            raise ControllerError(f"CurJnt answered {v}; expected at least {self.dof} joint angles")
        return [float(x) for x in v.value]

    def _far_axes(self, cur: list[float], tol: float) -> list[str]:
        start = self.points[0]
        return [
            f"{self.names[j]} is at {cur[j]:.3f} deg, the trajectory starts at {start[j]:.3f} deg"
            for j in range(self.dof)
            if abs(cur[j] - start[j]) > tol
        ]

    def _run(self) -> None:
        kw = dict(timeout=SETUP_TIMEOUT, interrupt=self._stop_requested)
        self._check_stop()
        self.phase = "connect"
        self.transport = self.connect()
        c = self.client = BCapClient(self.transport, self.on_packet)
        self.phase = "Service_Start"
        self.service_started = True
        c.service_start("", **kw)
        self.phase = "Controller_Connect"
        self.h_ctrl = handle_of(c.controller_connect(CONTROLLER_NAME, PROVIDER, MACHINE, "", **kw), "Controller_Connect")
        self.phase = "Controller_GetRobot"
        self.h_robot = handle_of(c.controller_get_robot(self.h_ctrl, ROBOT_NAME, "", **kw), "Controller_GetRobot")

        self.phase = "the start-position check"
        cur = self._cur_jnt(kw)
        far = self._far_axes(cur, START_TOLERANCE_DEG)
        if far and not self.move_to_start:
            raise ControllerError(
                "the robot is not at the trajectory's start: " + "; ".join(far)
                + f" (more than {START_TOLERANCE_DEG} deg); pass --move-to-start to move it there first "
                f"(exact PTP at {MOVE_SPEED_PCT} % speed)"
            )
        # axes beyond the robot's: 0 and their option bits clear, as DENSO's driver sends them (its
        # write(): a pose of 8 values, zero-filled); the controller's own J7 / J8 are not gen2pac's
        self.pad = [0.0] * max(SLAVE_AXES - self.dof, 0)
        start = self.points[0]
        distance = max(abs(cur[j] - start[j]) for j in range(self.dof))

        self.phase = "TakeArm"
        self.arm_taken = True
        c.robot_execute(self.h_robot, "TakeArm", Variant.array(VT_I4, [0, 1]), **kw)
        self.phase = "Motor on"
        c.robot_execute(self.h_robot, "Motor", Variant.i4(1), **kw)
        self.phase = "the move to the start"
        pose = "@E J(" + ", ".join(f"{x:.6f}" for x in start) + ")"
        self.moved = True
        # generous: move_timeout plus 1 s per degree of the farthest axis (10 % speed is faster)
        c.robot_move(self.h_robot, 1, Variant.bstr(pose), f"Speed={MOVE_SPEED_PCT}",
                     timeout=self.move_timeout + distance, interrupt=self._stop_requested)
        self.phase = "the position check after the move to the start"
        measured = self._cur_jnt(kw)
        far = self._far_axes(measured, AFTER_MOVE_TOLERANCE_DEG)
        if far:
            raise ControllerError(
                "after the move to the start " + "; ".join(far) + f" (more than {AFTER_MOVE_TOLERANCE_DEG} deg)"
            )
        self.points = self._framed_from(measured[: self.dof])
        self._check_stop()
        # the formats first, as DENSO's driver does (denso_robot_core/src/denso_robot.cpp ChangeMode)
        self.phase = f"slvSendFormat {self.formats.send}"
        c.robot_execute(self.h_robot, "slvSendFormat", Variant.i4(self.formats.send), **kw)
        self.phase = f"slvRecvFormat {self.formats.recv}"
        c.robot_execute(self.h_robot, "slvRecvFormat", Variant.i4(self.formats.recv), **kw)
        self.phase = f"slvChangeMode 0x{MODE_J_SYNC:X}"
        self.slave_entered = True
        c.robot_execute(self.h_robot, "slvChangeMode", Variant.i4(MODE_J_SYNC), **kw)

        self.phase = "streaming"
        self._t0 = time.monotonic()
        try:
            self._stream(c)
        except (BCapFailure, BCapConnectionLost, BufferStuck):
            raise  # the controller refused (and stopped), takes no points, or cannot be reached: no ramp
        except BaseException:
            self.ramp = True  # Ctrl-C, a late or malformed reply, an error of ours: decelerate first
            raise
        self._t_end = time.monotonic()
        self.k = 0
        self.phase = "shutdown"

    def _framed_from(self, measured: list[float]) -> list[list[float]]:
        """The setpoints as sent, starting with copies of the measured position; if the step from
        it to the trajectory's first point breaks a command limit, a rest-to-rest approach within
        the limits is put between them. Checked again; nothing is sent that fails."""
        seq = framed(self.traj, start=measured)
        if self.limits is None or first_excess(seq, self.limits) is None:
            return seq
        extra = approach(measured, self.traj[0], self.limits)
        self.approach = len(extra)
        seq = framed(extra + self.traj, start=measured)
        ex = first_excess(seq, self.limits)
        if ex is not None:
            kind, k, j, value, limit = ex
            raise InfeasibleError(f"from the measured start, setpoint {k + 1} would reach a command {kind} of "
                                  f"{abs(value):.1f} on {self.names[j]}, over {limit:.1f}; not streamed")
        return seq

    def _send_point(self, c, point, timeout) -> Any:
        """One slvMove (9 values: 8 angles and the option word, and the send format's I/O words),
        E_BUF_FULL handled; the reply."""
        param = self.formats.move_param(point[: self.dof] + self.pad + [self.option])
        self.sent = (self.sent + [point])[-2:]
        full = 0
        while True:
            try:
                return c.robot_execute(self.h_robot, "slvMove", param, timeout=timeout)
            except BCapFailure as exc:
                if exc.hresult != E_BUF_FULL:
                    raise
                full += 1
                self.buf_full += 1
                if full > BUF_FULL_LIMIT:
                    raise BufferStuck(
                        f"the controller's buffer stayed full (E_BUF_FULL {full} times in a row)"
                    ) from None
                self.sleep(self.period)  # one period, then the same point again: it was not taken

    def _stream(self, c) -> None:
        """Every setpoint, its reply decoded by the receive format; the reply-to-reply cycle measured.
        A reply more than LATE_FACTOR periods after the previous one is late (an interval in which
        gen2pac itself waited, after E_BUF_FULL or another success code, is not counted); ``max_late``
        late replies in a row stop the run (RepliesLate: the stop ramp follows)."""
        last = self._t0
        previous: float | None = None
        waited = False
        run = 0
        for k, point in enumerate(self.points, start=1):
            self.k = k
            self._check_stop()
            full = self.buf_full
            reply = self._send_point(c, point, self.slave_timeout)
            self.confirmed = k
            now = time.monotonic()
            self._gap = max(self._gap, now - last)
            last = now
            self.formats.joints(reply.value)  # the layout the receive format gives, else stop
            waited = waited or self.buf_full != full
            if previous is not None:
                cycle = now - previous
                self.cycles.append(cycle)
                late = cycle > LATE_FACTOR * self.period and not waited
                self.late += late
                run = run + 1 if late else 0
                if run >= self.max_late:
                    raise RepliesLate(
                        f"{run} replies in a row came more than {LATE_FACTOR:g} x {1000 * self.period:g} ms after the "
                        f"previous one (the last {1000 * cycle:.1f} ms, measured): the robot no longer follows the "
                        f"planned timing; stream from an unloaded PC on a direct wired link, or allow more with "
                        f"--max-late")
            previous, waited = now, False
            if reply.code != S_OK:
                self.sleep(self.period)  # e.g. S_BUF_FULL: taken, but give the controller a period
                waited = True

    def _shutdown(self) -> list[str]:
        steps: list[str] = []
        c = self.client
        if c is None:
            return steps
        kw = dict(timeout=SHUTDOWN_TIMEOUT, resync=True)

        def step(label: str, fn: Callable[[], Any]) -> None:
            if c.lost:
                steps.append(f"{label} not sent (connection lost)")
                return
            try:
                fn()
                steps.append(f"{label} ok")
            except BCapConnectionLost:
                steps.append(f"{label} failed (connection lost)")
            except Gen2pacError as exc:
                steps.append(f"{label} failed ({exc})")

        h = self.h_robot
        if self.slave_entered and self.ramp and self.sent and not c.lost:
            steps.append(self._stop_ramp(c))
        if self.slave_entered:
            step("slvChangeMode 0", lambda: c.robot_execute(h, "slvChangeMode", Variant.i4(MODE_OFF), **kw))
        code = getattr(self.failure, "hresult", None)
        if code is not None and is_controller_error(code) and self.h_ctrl is not None and not c.lost \
                and (not self.slave_entered or steps[-1] == "slvChangeMode 0 ok"):
            self.error_text = self._error_description(c, code, kw)
        if self.arm_taken:
            step("GiveArm", lambda: c.robot_execute(h, "GiveArm", None, **kw))
        if self.h_robot is not None:
            step("Robot_Release", lambda: c.robot_release(h, **kw))
        if self.h_ctrl is not None:
            step("Controller_Disconnect", lambda: c.controller_disconnect(self.h_ctrl, **kw))
        if self.service_started:
            step("Service_Stop", lambda: c.service_stop(**kw))
        try:
            self.transport.close()
        except Exception:  # noqa: BLE001 - closing is best effort
            pass
        return steps


    def _stop_ramp(self, c) -> str:
        """From the last sent position and velocity to rest within the command limits, then the
        rest point ``END_REPEATS`` times; the first failure ends it (slave mode is left next)."""
        prev = self.sent[-2] if len(self.sent) > 1 else self.sent[-1]
        last = self.sent[-1]
        ramp = stop_ramp(prev, last, self.limits, self.range_deg) if self.limits is not None else []
        rest = ramp[-1] if ramp else last
        ramp = ramp + [list(rest) for _ in range(END_REPEATS)]
        for i, point in enumerate(ramp, start=1):
            try:
                self._send_point(c, point, SHUTDOWN_TIMEOUT)
            except Gen2pacError as exc:
                return f"stop ramp failed at {i} of {len(ramp)} ({exc})"
        return f"stop ramp ({len(ramp)} setpoints to rest within the command limits) ok"

    def _error_description(self, c, code: int, kw) -> str | None:
        """The controller's own text for its error code (Controller_Execute "GetErrorDescription",
        as DENSO's driver asks outside slave mode: denso_robot_core/src/denso_controller.cpp); once."""
        signed = code - (1 << 32) if code & 0x80000000 else code
        try:
            reply = c.controller_execute(self.h_ctrl, "GetErrorDescription", Variant.i4(signed), **kw)
        except Gen2pacError:
            return None
        v = reply.value
        return v.value if v is not None and v.vt == VT_BSTR and not v.is_array and v.value else None
