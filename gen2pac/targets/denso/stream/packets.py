"""``gen2pac stream --dry-run`` and ``--log``: the stand-in controller and the packet log.

Module level imports are the standard library and the b-CAP codec only (``gen2pac --help`` stays cheap).
"""

from __future__ import annotations

import time

from gen2pac.errors import UserError
from gen2pac.targets.denso.bcap.codec import (
    VT_ARRAY, VT_BSTR, VT_R8, Variant, decode_packet, describe_bytes, encode_packet,
)
from gen2pac.targets.denso.bcap.codes import CONTROLLER_CONNECT, CONTROLLER_GETROBOT, ROBOT_EXECUTE, ROBOT_MOVE, S_OK
from gen2pac.targets.denso.stream.formats import SlaveFormats
from gen2pac.targets.denso.stream.session import SLAVE_AXES

DRY_CONTROLLER_HANDLE = 1  # --dry-run: stand-ins for the handles a controller assigns
DRY_ROBOT_HANDLE = 2


class DryRunController:
    """A stand-in transport for ``--dry-run``: answers every request S_OK at once, as a controller
    would that gives handle 1 to the controller and 2 to the robot and reports the robot at the
    trajectory's start. Nothing leaves the process."""

    peer = "dry run"

    def __init__(self, position_deg: list[float], udp: bool = False):
        self.kind = "UDP" if udp else "TCP"
        self.position = [float(x) for x in position_deg]
        self._replies: list[bytes] = []
        self.recv_format = 2

    def send(self, data: bytes, timeout: float = 0.0) -> None:
        p = decode_packet(data)
        ret: list[Variant] = []
        if p.code == CONTROLLER_CONNECT:
            ret = [Variant.i4(DRY_CONTROLLER_HANDLE)]
        elif p.code == CONTROLLER_GETROBOT:
            ret = [Variant.i4(DRY_ROBOT_HANDLE)]
        elif p.code == ROBOT_MOVE and len(p.args) > 2 and p.args[2].vt == VT_BSTR:
            text = str(p.args[2].value)
            if text.startswith("@E J(") and text.endswith(")"):
                values = [float(x) for x in text[5:-1].split(",")]
                self.position[: len(values)] = values  # it moved there: CurJnt reports the pose as sent
        elif p.code == ROBOT_EXECUTE and len(p.args) > 1 and p.args[1].value == "CurJnt":
            ret = [Variant.array(VT_R8, self.position)]
        elif p.code == ROBOT_EXECUTE and len(p.args) > 2 and p.args[1].value == "slvRecvFormat":
            self.recv_format = int(p.args[2].value)
        elif p.code == ROBOT_EXECUTE and len(p.args) > 2 and p.args[1].value == "slvMove":
            pose = p.args[2] if p.args[2].vt == VT_R8 | VT_ARRAY else p.args[2].value[0]
            ret = [SlaveFormats(recv=self.recv_format).reply_value(list(pose.value[:SLAVE_AXES]))]
        self._replies.append(encode_packet(p.serial, S_OK, ret, p.reserved))

    def recv_packet(self, deadline: float, resync: bool = False, interrupt=None) -> bytes:
        return self._replies.pop(0)

    def close(self) -> None:
        pass


class PacketLog:
    """``--log``: ``seconds<TAB>send|recv<TAB>hex<TAB>decoded`` per packet (seconds since the log
    was opened, monotonic clock), after one ``#`` header line with the wall-clock start.
    ``dry=True`` (``--dry-run``): sent packets only, ``hex<TAB>decoded``, no header."""

    def __init__(self, path, dry: bool = False):
        self.dry = dry
        try:
            self.fh = open(path, "w", encoding="utf-8", newline="\n")
        except OSError as exc:
            raise UserError(f"cannot write {str(path)!r} ({exc.strerror or exc})") from None
        self.t0 = time.monotonic()
        self.count = 0
        if not dry:
            stamp = time.strftime("%Y-%m-%dT%H:%M:%S%z")
            self.fh.write(f"# gen2pac stream log, started {stamp}; columns: seconds, direction, hex bytes, decoded\n")

    def __call__(self, direction: str, data: bytes) -> None:
        text = describe_bytes(data, request=direction == "send")
        if self.dry:
            if direction == "send":
                self.fh.write(f"{data.hex()}\t{text}\n")
                self.count += 1
            return
        self.fh.write(f"{time.monotonic() - self.t0:.6f}\t{direction}\t{data.hex()}\t{text}\n")
        self.count += 1

    def close(self) -> None:
        self.fh.close()


def _fan_out(*hooks):
    hooks = [h for h in hooks if h is not None]
    if not hooks:
        return None

    def call(direction, data):
        for h in hooks:
            h(direction, data)

    return call
