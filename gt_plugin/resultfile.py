"""The one convention for every file a command writes: what made it, never replaced unasked,
never torn.

- **What made it.** A results file carries :class:`Provenance` columns, the same value on every
  row (the command's inputs, options and the version of gt-sumo), so ``pandas.read_csv(FILE)``
  reads it as it is and ``--resume`` can tell a file of the same batch from any other.
- **Never replaced unasked.** An output that exists is refused in one line (:func:`claim`)
  naming ``--overwrite`` (and ``--resume`` where the command has it), before any work.
- **Never torn.** A file is written beside its target as ``FILE.partial`` (rows flushed one by
  one) and renamed onto ``FILE`` once complete (:class:`PartialFile`); whole files that are
  written at once go through :func:`replaced_when_written`. An interrupted command leaves the
  previous ``FILE`` as it was, and the rows so far in ``FILE.partial``.
"""

from __future__ import annotations

import hashlib
import os
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Iterator, Mapping

from gt_plugin import __version__
from gt_plugin.cli import UserError, check_output_path
from gt_plugin.paramsets import SHIPPED_SETS, ParamSetError, load_params

__all__ = ["PARTIAL_SUFFIX", "Provenance", "digest", "params_provenance", "partial_path",
           "claim", "PartialFile", "replaced_when_written", "version"]

PARTIAL_SUFFIX = ".partial"


def version() -> str:
    """The version of gt-sumo that writes the file (``gt_plugin.__version__``, the one source
    of the package's version)."""
    return __version__


def digest(data: bytes | str) -> str:
    """A short content digest (the first 16 hex digits of SHA-256)."""
    raw = data.encode("utf-8") if isinstance(data, str) else data
    return hashlib.sha256(raw).hexdigest()[:16]


def params_provenance(name: str) -> tuple[str, str]:
    """How a results file names ``--params NAME|FILE`` (a shipped name, or the file's absolute
    path) and the digest of every value the set gives (its ``ParamSet``), so that a file made
    with an edited set is told apart.

    Raises
    ------
    UserError
        The set cannot be read.
    """
    try:
        pset = load_params(name)
    except ParamSetError as exc:
        raise UserError(str(exc)) from None
    return (name if name in SHIPPED_SETS else os.path.abspath(name)), digest(repr(pset))


@dataclass(frozen=True)
class Provenance:
    """What produced a results file: columns that hold the same value on every row.

    Attributes
    ----------
    items
        ``(column, value, what)``: ``what`` names the option or input that sets the value, for
        the one line that refuses a file made otherwise (``--seed``, ``the scenario file``).
    """

    items: tuple[tuple[str, str, str], ...]

    @property
    def columns(self) -> tuple[str, ...]:
        """The column names, in order."""
        return tuple(c for c, _, _ in self.items)

    def row(self) -> dict[str, str]:
        """The columns' values, to add to every row."""
        return {c: v for c, v, _ in self.items}

    def difference(self, row: Mapping[str, str]) -> str | None:
        """The first way ``row`` was made otherwise, as words (None: the same)."""
        for column, value, what in self.items:
            got = row.get(column)
            if got != value:
                return (f"made with {what} {_shown(got)}, not {what} {_shown(value)} (column "
                        f"{column})")
        return None


def _shown(v: str | None) -> str:
    return "(none)" if v is None else repr(v) if v == "" or " " in v else v


def partial_path(path: Path) -> Path:
    """Where ``path`` is written until it is complete: ``FILE.partial`` beside it."""
    return path.with_name(path.name + PARTIAL_SUFFIX)


def claim(path: Path | None, flag: str, overwrite: bool, resume: bool | None = None,
          folder: bool = False) -> None:
    """Check an output before any work: its folder must take files, and it must not exist
    unless asked.

    Parameters
    ----------
    path
        The output (None: not asked for; nothing to check).
    flag
        The option that names it, for the message.
    overwrite
        ``--overwrite`` was given: an existing file is replaced (once the new one is complete).
    resume
        None: the command has no ``--resume``. Otherwise whether it was given; a command that has
        it also refuses to start over an interrupted run's ``FILE.partial``.
    folder
        The output is a folder the command writes into; its existence is not refused (the
        command checks the files it would write there).

    Raises
    ------
    UserError
        One line naming the option, the path and what to give.
    """
    if path is None:
        return
    check_output_path(path, flag, folder=folder)
    if overwrite and resume:
        raise UserError(f"{flag} {path}: --overwrite and --resume: give one (--resume continues "
                        "the file, --overwrite starts it again)")
    if folder or overwrite or resume:
        return
    partial = partial_path(path)
    if resume is not None and partial.exists():
        raise UserError(f"{flag} {path}: an interrupted run left its rows in {partial.name}; "
                        "--resume continues it, --overwrite starts again")
    if path.exists():
        ask = ("--resume continues it, --overwrite replaces it" if resume is not None
               else "give --overwrite to replace it")
        raise UserError(f"{flag} {path}: exists; {ask}")


class PartialFile:
    """A text file written as ``FILE.partial`` and renamed onto ``FILE`` by :meth:`commit`.

    Parameters
    ----------
    path
        The target.
    keep
        ``(source, n)``: start from the first ``n`` bytes of ``source`` (a resumed batch's valid
        rows, in ``FILE.partial`` itself, cut there, or in the finished ``FILE``, copied); None:
        start empty.
    """

    def __init__(self, path: Path, keep: tuple[Path, int] | None = None) -> None:
        self.path = path
        self.partial = partial_path(path)
        if keep is not None and keep[0] == self.partial:
            os.truncate(self.partial, keep[1])  # drops a half-written last line
        else:
            head = keep[0].read_bytes()[:keep[1]] if keep is not None else b""
            with open(self.partial, "wb") as raw:
                raw.write(head)
        self.file: IO[str] = open(self.partial, "a", newline="", encoding="utf-8")

    def commit(self) -> None:
        """Close the file and put it in place of the target."""
        self.file.close()
        os.replace(self.partial, self.path)

    def abandon(self) -> None:
        """Close the file and leave it as ``FILE.partial`` (the target untouched); one that holds
        nothing (a run that failed before its first line) is removed."""
        self.file.close()
        if self.partial.stat().st_size == 0:
            self.partial.unlink()


@contextmanager
def replaced_when_written(path: Path) -> Iterator[Path]:
    """A temporary path beside ``path`` (``.NAME.partial.EXT``, the extension kept for writers
    that go by it) to write the whole file to; renamed onto ``path`` when the block ends, removed
    if it raises."""
    tmp = path.with_name(f".{path.stem}{PARTIAL_SUFFIX}{path.suffix}")
    try:
        yield tmp
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    os.replace(tmp, path)
