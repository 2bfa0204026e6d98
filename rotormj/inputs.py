"""Reading user text files safely: `read_text_file`, and `excerpt` for echoing file content.

Case, study and FRF files come from users and may be anything: a directory, a FIFO (reading it
would block forever), a device, a huge file, Latin-1 or binary bytes, a symbolic link to a
system file.  `read_text_file` reads only regular files below a size bound and reports
undecodable bytes by line and offset; messages echo file content only through `excerpt`, a
short escaped quote.
"""

from __future__ import annotations

import stat
from pathlib import Path
from typing import Callable

__all__ = ["read_text_file", "excerpt", "MAX_TEXT_BYTES"]

#: Largest text input read, bytes (a 200,000-line, 9-column FRF CSV is ~40 MB).
MAX_TEXT_BYTES = 512 * 1024 * 1024


def excerpt(text, limit: int = 24, quote: bool = True) -> str:
    """A short, escaped quote of file content for an error message.

    Non-printable characters are escaped (``repr``), and anything past ``limit`` characters is
    cut and marked with ``...``; the result is quoted.

    Parameters
    ----------
    text : str or bytes or object
        The content (converted with ``str``).
    limit : int
        Characters kept at most.
    quote : bool
        Keep the quotes of the ``repr``.
    """
    if isinstance(text, bytes):
        text = text.decode("utf-8", "backslashreplace")
    s = str(text)
    cut = len(s) > limit
    s = s[:limit]
    r = repr(s)
    r = r[:-1] + "..." + r[-1] if cut else r
    return r if quote else r[1:-1]


def read_text_file(path, make_error: Callable[[str], Exception], *, what: str = "file",
                   max_bytes: int = MAX_TEXT_BYTES, encoding: str = "utf-8") -> str:
    """The text of a user file, or a clear error.

    Parameters
    ----------
    path : str or Path
        The file.
    make_error : callable(str) -> Exception
        Builds the error to raise from a message (e.g. ``lambda m: CaseError("", m)``); the
        message starts with the path.
    what : str
        How to call the file in messages (``"case file"``).
    max_bytes : int
        Larger files are refused.
    encoding : str
        ``"utf-8"`` or ``"utf-8-sig"`` (a BOM is then dropped).

    Raises
    ------
    Exception
        From ``make_error``: missing, not a regular file, too large, unreadable, or not valid
        UTF-8 (naming the line and byte offset of the first bad byte).
    """
    p = Path(path)
    try:
        st = p.stat()
    except FileNotFoundError:
        raise make_error(f"{what} {str(p)!r} not found") from None
    except OSError as exc:
        raise make_error(f"{what} {str(p)!r}: {exc.strerror or exc}") from None
    if stat.S_ISDIR(st.st_mode):
        raise make_error(f"{what} {str(p)!r} is a directory")
    if not stat.S_ISREG(st.st_mode):
        # FIFOs, sockets and devices: reading could block forever or never end
        raise make_error(f"{what} {str(p)!r} is not a regular file")
    if st.st_size > max_bytes:
        raise make_error(f"{what} {str(p)!r} is {st.st_size / 2**20:.0f} MiB; the limit is "
                         f"{max_bytes / 2**20:.0f} MiB")
    try:
        data = p.read_bytes()
    except OSError as exc:
        raise make_error(f"{what} {str(p)!r}: cannot read ({exc.strerror or exc})") from None
    if b"\0" in data[:8192]:
        raise make_error(f"{what} {str(p)!r} is binary (NUL bytes), not a text file")
    try:
        return data.decode(encoding)
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        raise make_error(f"{what} {str(p)!r}: not UTF-8 text (byte 0x{data[exc.start]:02x} at offset {exc.start}, "
                         f"line {line}); save it as UTF-8") from None
