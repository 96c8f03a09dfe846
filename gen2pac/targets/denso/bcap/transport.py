"""b-CAP transports: TCP (a byte stream cut into packets) and UDP (one datagram a packet), :func:`open_transport`.

Sources (read, not copied; MIT licensed): DENSORobot/orin_bcap ``C/include/dn_udp.h`` (largest
UDP packet 503 bytes); the packet framing is in :mod:`gen2pac.targets.denso.bcap.codec`.
"""

from __future__ import annotations

import ipaddress
import re
import socket
import struct
import time
from typing import Callable

from gen2pac.errors import ControllerError, StreamInterrupted, UserError
from gen2pac.targets.denso.bcap.codec import MIN_PACKET, SOH, BCapProtocolError

# ---------------------------------------------------------------------------- errors


class BCapTimeout(ControllerError):
    """No reply within the allowed time."""


class BCapConnectionLost(ControllerError):
    """The connection broke (closed by the peer, reset, unreachable)."""


# ---------------------------------------------------------------------------- constants

MAX_PACKET = 16 * 1024 * 1024  # our own sanity bound on a reply's length field
UDP_MAX_PACKET = 503  # orin_bcap dn_udp.h
DEFAULT_PORT = 5007

# ---------------------------------------------------------------------------- the address

_LABEL = re.compile(r"[A-Za-z0-9](?:[A-Za-z0-9-]{0,61}[A-Za-z0-9])?")


def check_host(host: str) -> str:
    """``host`` if it is an IP address or a well-formed host name (RFC 1123: labels of 1 to 63
    letters, digits and inner hyphens, at most 253 characters), else UserError naming it. Nothing
    is looked up."""
    try:
        ipaddress.ip_address(host)
        return host
    except ValueError:
        pass
    name = host[:-1] if host.endswith(".") else host
    labels = name.split(".")
    why = None
    if not name:
        why = "it is empty"
    elif len(name) > 253:
        why = f"it has {len(name)} characters, at most 253 are allowed"
    elif any(not label for label in labels):
        why = "it has an empty label (two dots in a row, or a dot at the start)"
    else:
        bad = next((label for label in labels if not _LABEL.fullmatch(label)), None)
        if bad is not None:
            why = (f"its label {bad[:70]!r} is not 1 to 63 letters, digits or inner hyphens")
    if why is None:
        return host
    raise UserError(f"--host {host[:80]!r} is not an IP address or a host name ({why}); give the controller's "
                    "address, e.g. 192.168.0.1, or its host name")


def _address(host: str, port: int, kind: str, family: int = socket.AF_UNSPEC) -> tuple:
    """The first address ``host`` resolves to, else ControllerError naming the host (the name may
    be right and the name service unreachable: a connection failure, exit 4)."""
    check_host(host)
    stype = socket.SOCK_DGRAM if kind == "UDP" else socket.SOCK_STREAM
    try:
        infos = socket.getaddrinfo(host, port, family, stype)
    except (socket.gaierror, UnicodeError) as exc:
        raise ControllerError(
            f"cannot resolve the host name {host!r} ({getattr(exc, 'strerror', None) or exc}); check --host, or give "
            "the controller's IP address"
        ) from None
    return infos[0]


# ---------------------------------------------------------------------------- transports

Interrupt = Callable[[], bool]
_SLICE = 0.05  # s: longest single wait while an interrupt flag is watched


def _recv(sock, deadline: float, interrupt: Interrupt | None) -> bytes:
    """One ``recv`` before ``deadline`` (else BCapTimeout), waiting in slices of ``_SLICE`` while an
    interrupt flag is watched (StreamInterrupted when it is set); other socket errors (OSError) go
    to the caller, which names the transport."""
    while True:
        left = deadline - time.monotonic()
        if left <= 0:
            raise BCapTimeout("timeout")
        if interrupt is not None and interrupt():
            raise StreamInterrupted("interrupted (Ctrl-C)")
        sock.settimeout(min(left, _SLICE) if interrupt is not None else left)
        try:
            return sock.recv(65536)
        except (socket.timeout, TimeoutError):
            continue


class TcpTransport:
    """A byte stream cut into packets at their length fields."""

    kind = "TCP"

    def __init__(self, host: str, port: int, connect_timeout: float = 3.0):
        self.peer = f"{host}:{port}"
        addr = _address(host, port, self.kind)[4]
        try:
            self.sock = socket.create_connection(addr[:2], timeout=connect_timeout)  # a numeric address: no lookup
        except OSError as exc:
            raise ControllerError(
                f"cannot connect to {self.peer} over TCP ({exc.strerror or exc}); check --host / --port "
                "and that the controller is on and reachable"
            ) from None
        self.sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self._buf = bytearray()

    def send(self, data: bytes, timeout: float = 2.0) -> None:
        try:
            self.sock.settimeout(timeout)
            self.sock.sendall(data)
        except OSError as exc:
            raise BCapConnectionLost(f"connection to {self.peer} lost while sending ({exc.strerror or exc})") from None

    def _fill(self, deadline: float, interrupt: Interrupt | None) -> None:
        try:
            chunk = _recv(self.sock, deadline, interrupt)
        except OSError as exc:
            raise BCapConnectionLost(f"connection to {self.peer} lost ({exc.strerror or exc})") from None
        if not chunk:
            raise BCapConnectionLost(f"connection closed by {self.peer}")
        self._buf += chunk

    def recv_packet(self, deadline: float, resync: bool = False, interrupt: Interrupt | None = None) -> bytes:
        """The next packet's bytes. With ``resync``, bytes before an SOH and impossible length
        fields are skipped (used after a malformed reply, to still reach the shutdown replies)."""
        buf = self._buf
        while True:
            while len(buf) < 5:
                self._fill(deadline, interrupt)
            if buf[0] != SOH:
                if not resync:
                    bad = bytes(buf[:16]).hex()
                    buf.clear()
                    raise BCapProtocolError(f"reply does not start with SOH 0x01 (bytes {bad})")
                i = buf.find(bytes([SOH]))
                del buf[: (i if i >= 0 else len(buf))]
                continue
            (length,) = struct.unpack_from("<I", buf, 1)
            limit = 64 * 1024 if resync else MAX_PACKET
            if not MIN_PACKET <= length <= limit:
                if not resync:
                    buf.clear()
                    raise BCapProtocolError(f"reply length field {length} is impossible (at least {MIN_PACKET})")
                del buf[:1]
                continue
            while len(buf) < length:
                self._fill(deadline, interrupt)
            out = bytes(buf[:length])
            del buf[:length]
            return out

    def close(self) -> None:
        try:
            self.sock.close()
        except OSError:
            pass


class UdpTransport:
    """One datagram = one packet; the socket is connected, so only the peer's datagrams arrive."""

    kind = "UDP"

    def __init__(self, host: str, port: int, connect_timeout: float = 3.0):
        self.peer = f"{host}:{port}"
        addr = _address(host, port, self.kind, socket.AF_INET)[4]
        try:
            self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
            self.sock.connect(addr)
        except OSError as exc:
            raise ControllerError(f"cannot address {self.peer} over UDP ({exc.strerror or exc}); check --host / --port") from None

    def send(self, data: bytes, timeout: float = 2.0) -> None:
        if len(data) > UDP_MAX_PACKET:
            raise ControllerError(f"packet of {len(data)} bytes is over b-CAP's UDP limit of {UDP_MAX_PACKET}")
        try:
            self.sock.settimeout(timeout)
            self.sock.send(data)
        except OSError as exc:
            raise BCapConnectionLost(f"UDP send to {self.peer} failed ({exc.strerror or exc})") from None

    def recv_packet(self, deadline: float, resync: bool = False, interrupt: Interrupt | None = None) -> bytes:
        try:
            return _recv(self.sock, deadline, interrupt)
        except ConnectionRefusedError:
            raise BCapConnectionLost(f"no b-CAP server answers at {self.peer} (UDP port unreachable)") from None
        except OSError as exc:
            raise BCapConnectionLost(f"UDP receive from {self.peer} failed ({exc.strerror or exc})") from None

    def close(self) -> None:
        try:
            self.sock.close()
        except OSError:
            pass


def open_transport(host: str, port: int, udp: bool = False, connect_timeout: float = 3.0):
    return (UdpTransport if udp else TcpTransport)(host, port, connect_timeout)
