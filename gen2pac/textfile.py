"""A user's text file (a TOML file, a times.csv, a program): read, or refused in one line that names
the file and what was expected. A binary file (an image, an executable, a controller's backup
archive) never reaches a decoder or a parser, so it neither ends as an internal error nor is echoed
back as raw bytes."""

from __future__ import annotations

from pathlib import Path

from gen2pac.errors import UserError

SNIFF = 8192  # bytes looked at (git's test for binary files reads its first 8000: a NUL byte)
_TEXT_CONTROLS = {9, 10, 12, 13, 26}  # tab, LF, FF, CR, and DOS's end-of-file mark (old WINCAPS files)


def binary_evidence(data: bytes) -> str | None:
    """Why ``data`` is not text (a NUL byte, or more than 1 byte in 10 a control byte), or None."""
    head = data[:SNIFF]
    k = head.find(b"\0")
    if k >= 0:
        return f"a NUL byte at offset {k}"
    controls = sum(1 for b in head if b < 32 and b not in _TEXT_CONTROLS)
    if controls * 10 > len(head):
        return f"{controls} control bytes in its first {len(head)}"
    return None


def check_text(data: bytes, name: str, expected: str) -> None:
    """A UserError ``<name>: not a text file (<why>); expected <expected>`` if ``data`` is binary."""
    why = binary_evidence(data)
    if why is not None:
        raise UserError(f"{name}: not a text file ({why}); expected {expected}")


def read_text(path: str | Path, expected: str, option: str | None = None, encoding: str = "utf-8") -> str:
    """The text of the file ``path``, or a UserError naming it (after ``option``, e.g. ``--fit``),
    why it cannot be read and ``expected``, what it should be (e.g. "a TOML file")."""
    p = Path(path)
    name = f"{option} {str(p)!r}" if option else repr(str(p))
    try:
        data = p.read_bytes()
    except OSError as exc:
        raise UserError(f"{name}: cannot read it ({exc.strerror or exc})") from None
    check_text(data, name, expected)
    try:
        return data.decode(encoding)
    except UnicodeDecodeError as exc:
        raise UserError(f"{name}: not {encoding.upper()} text (byte 0x{data[exc.start]:02x} at offset {exc.start}); "
                        f"expected {expected}") from None
