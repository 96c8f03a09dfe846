"""b-CAP slave mode's data formats (``slvSendFormat`` / ``slvRecvFormat``): a ``slvMove``'s layout and its reply's.

Per robot, robot.toml ``[controller]`` ``slave_send_format`` / ``slave_recv_format`` with their
sources (:func:`formats_for`); a robot without them streams the pose alone (0 / 2).

Facts (read, not copied; MIT): DENSORobot/denso_robot_ros2 ``denso_robot_control/README.md``
(the values: 0 none, 32 Hand I/O ports 64-71, 256 Mini I/O ports 16-31, 288 both to send; 2 none,
34 Hand I/O ports 48-55 and 64-71, 258 Mini I/O ports 0-31, 290 both to receive; its launch
example gives 0 / 2 for COBOTTA and 256 / 258 for "NOT COBOTTA robots (e.g. VS-060 robot)"; its
launch default is 288 / 292) and ``denso_robot_core/src/denso_robot.cpp`` (CreateSendParameter,
ParseRecvParameter: the layouts below; SENDFMT_HANDIO 0x20, SENDFMT_MINIIO 0x100,
RECVFMT_POSE_J 0x2, RECVFMT_HANDIO 0x20, RECVFMT_MINIIO 0x100 in ``denso_robot.h``).

- Send: without I/O, one ``VT_R8`` array (8 angles and the option word). With I/O, a ``VT_VARIANT``
  array: that ``VT_R8`` array, then the Mini I/O word (``VT_I4``) if 0x100 is set, then the Hand
  I/O word (``VT_I4``) if 0x20 is set.
- Receive (pose type J, 8 angles): without I/O, one ``VT_R8`` array of 8 angles; with I/O, a
  ``VT_VARIANT`` array: that ``VT_R8`` array, then the Mini I/O word, then the Hand I/O word
  (``VT_I4`` each), as set.

The I/O words gen2pac sends are 0, as DENSO's driver sends until a user writes one (its
``m_send_miniio`` / ``m_send_handio`` start at 0): a stream with 256 or 288 drives those output
ports off. gen2pac's plans carry no I/O; give 0 / 2 in robot.toml where a tool hangs on them.

Module level imports are the standard library and the b-CAP codec only (``gen2pac --help`` stays cheap).
"""

from __future__ import annotations

from dataclasses import dataclass

from gen2pac.errors import ControllerError
from gen2pac.targets.denso.bcap.codec import VT_ARRAY, VT_I4, VT_R8, VT_VARIANT, Variant, describe_variant

HAND_IO = 0x20
MINI_IO = 0x100
POSE_J = 0x2
SEND_FORMATS = (0, HAND_IO, MINI_IO, MINI_IO | HAND_IO)  # 0, 32, 256, 288
RECV_FORMATS = tuple(POSE_J | f for f in SEND_FORMATS)  # 2, 34, 258, 290
JOINTS = 8  # the reply's angles (pose type J)
DEFAULT_SOURCE = ("gen2pac's default for a robot.toml that gives none: the pose alone, the values DENSO's ROS 2 "
                  "README gives for COBOTTA (DENSORobot/denso_robot_ros2 denso_robot_control/README.md)")


@dataclass(frozen=True)
class SlaveFormats:
    send: int = 0
    recv: int = POSE_J
    source: str = DEFAULT_SOURCE

    def words(self, fmt: int) -> list[str]:
        """The I/O words after the pose, in DENSO's order."""
        return [name for bit, name in ((MINI_IO, "Mini I/O"), (HAND_IO, "Hand I/O")) if fmt & bit]

    def move_param(self, values: list[float]) -> Variant:
        """The ``slvMove`` argument: the 9 values (8 angles and the option word), and I/O words of 0."""
        pose = Variant.array(VT_R8, values)
        words = self.words(self.send)
        return Variant.variants([pose] + [Variant.i4(0) for _ in words]) if words else pose

    def layout(self, fmt: int, first: str) -> str:
        return ", ".join([first] + [f"the {w} word (I4)" for w in self.words(fmt)])

    def reply_value(self, angles: list[float]) -> Variant:
        """A reply in the receive format (the dry run's stand-in controller): the angles, I/O words of 0."""
        pose = Variant.array(VT_R8, (list(angles) + [0.0] * JOINTS)[:JOINTS])
        words = self.words(self.recv)
        return Variant.variants([pose] + [Variant.i4(0) for _ in words]) if words else pose

    def joints(self, value: Variant | None) -> tuple[list[float], dict[str, int]]:
        """A ``slvMove`` reply's angles and I/O words, decoded by the receive format; a reply in
        another layout is a ControllerError naming what it held and what was expected."""
        words = self.words(self.recv)
        expected = f"slvRecvFormat {self.recv} gives " + (
            f"[{self.layout(self.recv, f'{JOINTS} angles (R8)')}]" if words else f"{JOINTS} angles (R8)")
        items = [value] if not words else (list(value.value) if value is not None and value.vt == VT_VARIANT | VT_ARRAY
                                           else None)
        ok = items is not None and len(items) == 1 + len(words)
        ok = ok and items[0] is not None and items[0].vt == VT_R8 | VT_ARRAY and len(items[0].value) == JOINTS
        ok = ok and all(v.vt == VT_I4 for v in items[1:])
        if not ok:
            held = "nothing" if value is None else describe_variant(value)
            raise ControllerError(f"the slvMove reply holds {held}; {expected}")
        return [float(x) for x in items[0].value], {w: int(v.value) for w, v in zip(words, items[1:])}


def formats_for(robot) -> SlaveFormats:
    """The robot's formats: robot.toml ``[controller]`` ``slave_send_format`` / ``slave_recv_format``
    (validated there by the schema), else the pose alone."""
    from gen2pac.execution.params import robot_params

    p = robot_params(robot)
    if p.slave_send_format is None and p.slave_recv_format is None:
        return SlaveFormats()
    send = 0 if p.slave_send_format is None else p.slave_send_format
    recv = POSE_J if p.slave_recv_format is None else p.slave_recv_format
    src = "; ".join(dict.fromkeys(p.format_sources.get(k, f"{p.origin}") for k in
                                  ("slave_send_format", "slave_recv_format")))
    return SlaveFormats(send, recv, src)
