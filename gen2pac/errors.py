"""One exception family. The CLI maps each class to an exit code and prints one line.

- :class:`UserError` (exit 2): the input is wrong (a value, a file, a name); the message names the
  value and what would be valid.
- :class:`PlanningError` (exit 1): the input is well-formed but no trajectory satisfies the limits,
  or a solver failed.
- :class:`ControllerError` (exit 4): a controller or the connection to it failed (gen2pac stream).
- :class:`StreamInterrupted` (exit 130): Ctrl-C while streaming, after the safe shutdown.
- :class:`Terminated` (exit 143, 128 + SIGTERM): SIGTERM, raised where the command is, as Ctrl-C's
  KeyboardInterrupt is (it is one), so the same clean-up runs.
"""

from __future__ import annotations


class Gen2pacError(Exception):
    """Base of every error gen2pac raises on purpose."""

    exit_code = 1


class UserError(Gen2pacError):
    """Bad user input: unknown robot, malformed joint list, invalid name, bad output folder..."""

    exit_code = 2


class RobotModelError(UserError):
    """A robot description (URDF / robot.toml) that cannot be used."""


class PlanningError(Gen2pacError):
    """Well-formed input for which no valid trajectory was found."""

    exit_code = 1


class InfeasibleError(PlanningError):
    """The limits cannot be met, e.g. gravity alone needs more torque than a joint has."""


class ControllerError(Gen2pacError):
    """The controller or the connection failed: no connection, an error reply, a lost connection,
    a reply too late or malformed, a robot not where the trajectory starts. Exit code 4."""

    exit_code = 4


class StreamInterrupted(Gen2pacError):
    """The user pressed Ctrl-C (SIGINT); exit code 130 as for any interrupted command."""

    exit_code = 130


class Terminated(KeyboardInterrupt):
    """SIGTERM (``kill PID``), raised in the command like Ctrl-C's KeyboardInterrupt; exit code 143."""

    exit_code = 143
