"""RC8 controller error codes a slave-mode stream can meet, in words, with their sources and the next step.

An RC8 reports its own errors as HRESULTs 0x8xxxxxxx whose low digits are the number in its error
list; a code here is a *controller error* (the controller stopped something), not a failure of
gen2pac. Each entry: (name, what it means, next step for the user, source). Sources (read for
facts only):

- G: DENSO, *Specifications of b-CAP Communication for RC8* v1.0.1 (2013), section 4 (slave mode;
  a copy in the public repository quangounet/denso, ``bcap/Doc/b-CAP_Guide_RC8_en.pdf``): 4.4
  command value creation delay, 4.7 command speed / acceleration limits, pendant setting 153.
- J: start-jsk/denso ``denso_controller/src/main.cpp`` (the JSK driver's error handling: its
  comments and log texts for each code; the axis is the last digit, 1..8).
- D: DENSORobot/denso_robot_ros ``denso_robot_core/include/denso_robot_core/denso_robot.h``
  (E_BUF_FULL, S_BUF_FULL).

gen2pac never clears a controller error itself (DENSO's and JSK's drivers call ClearError
automatically); the user clears it on the pendant after reading it.
"""

from __future__ import annotations

CLEAR = "clear the error on the teach pendant (or with ClearError from your own tool) once you know its cause"
LIMITS = ("check pendant setting 153 (Speed setting for b-CAP Slave) and ExtSpeed, put the values the pendant "
          "shows into robot.toml [controller] stream_speed_deg_s / stream_accel_deg_s2 (or a --controller-params "
          "file), plan again, or stream with a lower --speed")

# codes whose last hex digit is the axis (1..8): base -> entry
AXIS_CODES = {
    0x84204050: ("Excessive command speed", "a setpoint's speed (q[k+1] - q[k]) / 8 ms is over the axis's command "
                 "speed limit; the controller released slave mode", f"{CLEAR}; {LIMITS}", "G 4.7; J"),
    0x84204040: ("Excessive command acceleration", "a setpoint's acceleration (q[k+1] - 2 q[k] + q[k-1]) / (8 ms)^2 "
                 "is over the axis's command acceleration limit; the controller released slave mode",
                 f"{CLEAR}; {LIMITS}", "G 4.7; J"),
    0x83204070: ("Joint angle over the software limit", "a setpoint lies outside the axis's software motion range",
                 f"{CLEAR}; check the range in robot.toml against the controller's software limits and plan again",
                 "J"),
}

CODES = {
    0x84201482: ("Command value creation delay", "the slave-mode buffer ran empty while the robot moved (setpoints "
                 "came later than every 8 ms); the controller released slave mode",
                 f"{CLEAR}; stream from an unloaded PC on a direct wired link, see the reply gaps with --log",
                 "G 4.4; J"),
    0x84201486: ("Controller not in Auto mode or emergency stop", "JSK's driver waits here for the mode switch "
                 "back to Auto and the emergency stop released", "set the controller to Auto, release the "
                 f"emergency stop, {CLEAR}", "J"),
    0x83500121: ("Not in slave mode", "a slvMove reached a controller that is not (or no longer) in slave mode, "
                 "e.g. after it released slave mode on an earlier error", f"read the earlier error; {CLEAR}", "J"),
    0x83204231: ("Invalid command, everything stopped", "JSK's driver: an invalid command was sent and the "
                 "controller stopped; restart the session", f"{CLEAR}; restart the controller connection", "J"),
    0x83501032: ("Command not allowed in slave mode", "a command the controller refuses while in slave mode",
                 "leave slave mode first (slvChangeMode 0); report it as a gen2pac bug if gen2pac sent it", "J"),
    0x81501025: ("An error is pending", "the controller takes no command while an error is active",
                 f"read the pending error on the pendant; {CLEAR}", "J"),
    0x83201483: ("E_BUF_FULL", "the slave-mode buffer is full, the point was not taken",
                 "gen2pac waits 8 ms and sends the same point again (at most 25 times); persistent: the controller "
                 "is not taking points, check it", "D"),
    0x0F200501: ("S_BUF_FULL", "the point was taken, the slave-mode buffer is now full", "none (gen2pac waits one "
                 "period)", "D"),
}


def lookup(code: int):
    """(name, meaning, next step, source, axis or None) for a known RC8 code, else None."""
    code &= 0xFFFFFFFF
    if code in CODES:
        return (*CODES[code], None)
    base, axis = code & 0xFFFFFFF0, code & 0xF
    if base in AXIS_CODES and 1 <= axis <= 8:
        return (*AXIS_CODES[base], axis)
    return None


def is_controller_error(code: int) -> bool:
    """An RC8 controller error (0x81.., 0x83.., 0x84..: the controller's error list), not a b-CAP or COM code."""
    return (code >> 24) & 0xFF in (0x81, 0x83, 0x84)


def describe(code: int, names=None) -> str:
    """``controller error 0x84204042 (Excessive command acceleration on J2: ...)``; unknown
    controller errors by number."""
    hit = lookup(code)
    if hit is None:
        return f"controller error 0x{code:08X} (not in gen2pac's table; see the RC8 error list)"
    name, what, _next, source, axis = hit
    on = ""
    if axis is not None:
        on = f" on {names[axis - 1]}" if names is not None and axis <= len(names) else f" on axis {axis}"
    return f"controller error 0x{code:08X} ({name}{on}: {what}; source {source})"


def next_step(code: int) -> str | None:
    hit = lookup(code)
    return None if hit is None else hit[2]
