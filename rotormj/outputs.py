"""Output paths, checked before any work starts: `check_output_file`, `check_output_dir`.

The overwrite rule (one for every command):

- an output FILE that exists is refused unless ``overwrite`` is true (the CLI's ``--force``);
- an output DIRECTORY may exist (plots are replaced in it, a sweep resumes in it); it must be a
  directory and writable;
- an output that is one of the command's inputs (the case file, the log, the study) is always
  refused, ``--force`` or not;
- a missing parent directory is created when the work is done, if it can be (its nearest
  existing ancestor must be a writable directory).
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Iterable

from rotormj.errors import RotormjError

__all__ = ["OutputError", "check_output_file", "check_output_dir"]


class OutputError(RotormjError, OSError):
    """An output path that cannot (or must not) be written; names the path and the reason."""


def _same_file(a: Path, b: Path) -> bool:
    try:
        return a.exists() and b.exists() and os.path.samefile(a, b)
    except OSError:
        return False


def _probe_dir(d: Path, what: str, path: Path) -> None:
    """Create and remove a file in ``d``: the only reliable writability test (``os.access``
    says yes to root on read-only mounts and in /proc)."""
    try:
        with tempfile.TemporaryFile(dir=d):
            pass
    except OSError as exc:
        raise OutputError(f"{what} {path}: cannot write in {d} ({exc.strerror or exc})") from None


def _creatable(path: Path, what: str) -> None:
    """Raise unless ``path`` (absent) could be created as a file or directory."""
    parent = path.parent
    while not parent.exists():
        if parent.is_symlink():  # a dangling symlink
            raise OutputError(f"{what} {path}: {parent} is a broken symbolic link")
        if parent == parent.parent:
            break
        parent = parent.parent
    if not parent.is_dir():
        raise OutputError(f"{what} {path}: {parent} is not a directory")
    _probe_dir(parent, what, path)


def check_output_file(path, *, overwrite: bool = False, inputs: Iterable = (), what: str = "output") -> Path:
    """Check that a file can be written at ``path`` under the overwrite rule (module docstring).

    Parameters
    ----------
    path : str or Path
        The output file.
    overwrite : bool
        Allow replacing an existing file (``--force``).
    inputs : iterable of path
        The command's input files: never overwritten.
    what : str
        How to name the output in the message (e.g. ``"--csv"``).

    Returns
    -------
    Path

    Raises
    ------
    OutputError
        Naming the path and the reason: is a directory, would overwrite an input, exists
        (without ``overwrite``), not writable, parent missing and not creatable.
    """
    p = Path(path)
    if str(path) == "":
        raise OutputError(f"{what}: empty path")
    for src in inputs:
        if src is not None and (_same_file(p, Path(src)) or p.resolve() == Path(src).resolve()):
            raise OutputError(f"{what} {p}: is the input {src}; refusing to overwrite it (write elsewhere)")
    if p.is_dir():
        raise OutputError(f"{what} {p}: is a directory, expected a file path")
    if p.exists() or p.is_symlink():
        if not overwrite:
            raise OutputError(f"{what} {p}: exists; give --force (force=True) to overwrite it")
        if not p.exists():
            raise OutputError(f"{what} {p}: is a broken symbolic link")
        try:
            with open(p, "ab"):  # appending nothing changes nothing
                pass
        except OSError as exc:
            raise OutputError(f"{what} {p}: exists and cannot be written ({exc.strerror or exc})") from None
        return p
    _creatable(p, what)
    return p


def check_output_dir(path, *, inputs: Iterable = (), what: str = "output directory") -> Path:
    """Check that ``path`` is (or can be created as) a writable directory.

    Raises
    ------
    OutputError
        If it is a file, an input, not writable, or cannot be created.
    """
    p = Path(path)
    if str(path) == "":
        raise OutputError(f"{what}: empty path")
    for src in inputs:
        if src is not None and _same_file(p, Path(src)):
            raise OutputError(f"{what} {p}: is the input {src}")
    if p.exists():
        if not p.is_dir():
            raise OutputError(f"{what} {p}: exists and is not a directory")
        _probe_dir(p, what, p)
        return p
    if p.is_symlink():
        raise OutputError(f"{what} {p}: is a broken symbolic link")
    _creatable(p, what)
    return p
