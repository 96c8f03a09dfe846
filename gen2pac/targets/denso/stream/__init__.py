"""The ``gen2pac stream`` engine: a planned trajectory run on a DENSO RC8 by b-CAP slave mode."""

from __future__ import annotations

from gen2pac.targets.denso.stream.command import END_REPEATS, START_COPIES, CommandLimits, framed
from gen2pac.targets.denso.stream.formats import SlaveFormats, formats_for
from gen2pac.targets.denso.stream.plan import Job, Move, load_job
from gen2pac.targets.denso.stream.session import (
    AFTER_MOVE_TOLERANCE_DEG,
    BUF_FULL_LIMIT,
    CONTROLLER_NAME,
    LATE_FACTOR,
    MAX_LATE,
    STRETCH_FACTOR,
    MACHINE,
    MODE_J_SYNC,
    MODE_OFF,
    MOVE_SPEED_PCT,
    PROVIDER,
    ROBOT_NAME,
    SETUP_TIMEOUT,
    SHUTDOWN_TIMEOUT,
    SLAVE_AXES,
    START_TOLERANCE_DEG,
    SessionResult,
    SlaveSession,
)
from gen2pac.targets.denso.stream.packets import (
    DRY_CONTROLLER_HANDLE,
    DRY_ROBOT_HANDLE,
    DryRunController,
    PacketLog,
    _fan_out,
)
from gen2pac.targets.denso.stream.setpoints import (
    PERIOD, Setpoints, check_command, check_setpoints, hermite5, largest_passing_speed, resample,
)

__all__ = [
    "END_REPEATS", "START_COPIES", "CommandLimits", "framed",
    "SlaveFormats", "formats_for", "Job", "Move", "load_job",
    "AFTER_MOVE_TOLERANCE_DEG", "BUF_FULL_LIMIT", "CONTROLLER_NAME", "LATE_FACTOR", "MAX_LATE", "STRETCH_FACTOR",
    "DRY_CONTROLLER_HANDLE", "DRY_ROBOT_HANDLE",
    "MACHINE", "MODE_J_SYNC", "MODE_OFF", "MOVE_SPEED_PCT", "PROVIDER", "ROBOT_NAME", "SETUP_TIMEOUT",
    "SHUTDOWN_TIMEOUT", "SLAVE_AXES", "START_TOLERANCE_DEG", "DryRunController", "PacketLog", "SessionResult",
    "SlaveSession", "_fan_out",
    "PERIOD", "Setpoints", "check_command", "check_setpoints", "hermite5", "largest_passing_speed", "resample",
]
