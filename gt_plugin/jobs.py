"""The one table runner: many independent simulations on local worker processes or a Dask
cluster, their rows written in order, error rows, number formatting and progress.

Shared by every command that runs many simulations (``gt_plugin.batch``, ``gt_plugin.traffic``)
and by the sweeps of ``scripts/``. Each task is a picklable object and ``fn(task)`` returns its CSV
row (a dict of strings, :func:`fmt` for numbers) or, for a sweep, any picklable result; a task
that raises becomes the row :func:`error_row` builds. Processes, never threads: libsumo holds one
simulation per process.
"""

from __future__ import annotations

import csv
import sys
import time
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from typing import IO, Any, Callable, Iterable, Iterator, Mapping, Sequence, TypeVar

from gt_plugin.cli import UserError
from gt_plugin.measure.trace import fmt

__all__ = ["Row", "fmt", "error_message", "error_row", "run_local", "run_dask", "map_local",
           "ordered", "Progress", "write_in_order", "run_table"]

Row = dict[str, str]
T = TypeVar("T")
R = TypeVar("R")


def error_message(exc: BaseException) -> str:
    """An exception as an ``error`` field: its type and message on one line."""
    return " ".join(f"{type(exc).__name__}: {exc}".split()) or type(exc).__name__


def error_row(columns: Sequence[str], ids: Row, exc: BaseException) -> Row:
    """The row of a task that raised: its identifying fields, the error, the rest empty."""
    row = {k: "" for k in columns}
    row.update(ids)
    row["error"] = error_message(exc)
    return row


def run_local(fn: Callable[[T], Row], tasks: Sequence[T], workers: int,
              on_error: Callable[[T, BaseException], Row]) -> Iterator[tuple[int, Row]]:
    """(index, row) of every task, in completion order, on ``workers`` local processes."""
    if workers <= 1:
        for i, t in enumerate(tasks):
            yield i, fn(t)
        return
    with ProcessPoolExecutor(max_workers=workers) as ex:
        futures: dict[Future, int] = {ex.submit(fn, t): i for i, t in enumerate(tasks)}
        for f in as_completed(futures):
            i = futures[f]
            try:
                yield i, f.result()
            except Exception as exc:  # the worker itself died (e.g. a native crash)
                yield i, on_error(tasks[i], exc)


def run_dask(fn: Callable[[T], Row], tasks: Sequence[T], address: str,
             on_error: Callable[[T, BaseException], Row]) -> Iterator[tuple[int, Row]]:
    """The same on a running Dask distributed scheduler, connected to at once (a scheduler that
    cannot be reached fails before anything is written).

    Raises
    ------
    UserError
        Dask is not installed, or the scheduler cannot be reached.
    """
    try:
        from distributed import Client
    except ImportError:
        raise UserError("--scheduler needs Dask: pip install 'gt-sumo[dask]'") from None
    try:
        client = Client(address, timeout="10s")
    except (OSError, ValueError) as exc:  # unreachable; an address Dask cannot read
        raise UserError(f"--scheduler {address}: cannot connect: {exc}") from None
    return _dask_results(client, fn, tasks, on_error)


def _dask_results(client: Any, fn: Callable[[T], Row], tasks: Sequence[T],
                  on_error: Callable[[T, BaseException], Row]) -> Iterator[tuple[int, Row]]:
    from distributed import as_completed as dask_completed

    try:
        futures = client.map(fn, list(tasks), pure=False)
        index = {f.key: i for i, f in enumerate(futures)}
        for f in dask_completed(futures):
            i = index[f.key]
            try:
                yield i, f.result()
            except Exception as exc:  # a lost worker
                yield i, on_error(tasks[i], exc)
    finally:
        client.close()


def map_local(fn: Callable[[T], R], tasks: Sequence[T], workers: int,
              chunksize: int = 1) -> list[R]:
    """Every task's result, in task order, on ``workers`` local processes, ``chunksize`` tasks
    to a message (a sweep's runner: a task that raises stops the sweep)."""
    if workers <= 1:
        return [fn(t) for t in tasks]
    with ProcessPoolExecutor(max_workers=workers) as ex:
        return list(ex.map(fn, tasks, chunksize=chunksize))


def ordered(results: Iterable[tuple[int, Row]], n: int) -> Iterator[Row]:
    """Rows in task order as soon as all earlier ones are in (results arrive in any order)."""
    pending: dict[int, Row] = {}
    nxt = 0
    for idx, row in results:
        pending[idx] = row
        while nxt in pending:
            yield pending.pop(nxt)
            nxt += 1
    assert nxt == n and not pending


class Progress:
    """How far a long job is, on ``stream`` (stderr): one status line redrawn in place on a
    terminal; otherwise a plain line every ``every_s`` seconds (a log or a pipe gets a few lines,
    not a bar's redraws).

    Parameters
    ----------
    total
        How much there is to do (tasks, or simulated seconds); None when unknown.
    what
        What is counted, after the figures ("trials of 9 cases", "s simulated").
    stream
        Where it goes.
    name
        The command, at the start of each plain line.
    every_s
        Seconds between plain lines.
    clock
        Monotonic seconds (a test's own clock).
    """

    REDRAW_S = 0.2  # a terminal line is redrawn at most this often

    def __init__(self, total: float | None, what: str, stream: IO[str], name: str = "gt-sumo",
                 every_s: float = 30.0, clock: Callable[[], float] = time.monotonic) -> None:
        self.total, self.what, self.stream, self.name = total, what, stream, name
        self.every_s, self.clock = every_s, clock
        self.tty = bool(getattr(stream, "isatty", lambda: False)())
        self.done = 0.0
        self.last = ""
        self.t0 = clock()
        self._shown_at = self.t0
        self._drawn = False
        self._drawn_done = -1.0

    def advance(self, last: str = "", by: float = 1.0) -> None:
        """``by`` more is done; ``last`` names what just finished."""
        self.reach(self.done + by, last)

    def reach(self, done: float, last: str = "") -> None:
        """``done`` of the total is done."""
        self.done = done
        if last:
            self.last = last
        now = self.clock()
        finished = self.total is not None and done >= self.total
        if self.tty:
            if finished or now - self._shown_at >= self.REDRAW_S or not self._drawn:
                self._draw(now)
        elif now - self._shown_at >= self.every_s and not finished:
            self.stream.write(f"{self.name}: {self._line(now, bar=False)}\n")
            self.stream.flush()
            self._shown_at = now

    def _draw(self, now: float) -> None:
        self.stream.write("\r" + self._line(now, bar=True) + " ")
        self.stream.flush()
        self._shown_at, self._drawn, self._drawn_done = now, True, self.done

    def _line(self, now: float, bar: bool) -> str:
        el = now - self.t0
        head = f"{_num(self.done)}/{_num(self.total)}" if self.total else _num(self.done)
        parts = [f"{head} {self.what}"]
        if bar and self.total:
            width = 24
            fill = int(width * min(self.done / self.total, 1.0))
            parts[0] = f"[{'#' * fill}{'.' * (width - fill)}] {parts[0]}"
        if self.last:
            parts.append(f"last done: {self.last}")
        parts.append(f"elapsed {_clock(el)}")
        if self.total and self.done > 0:
            parts.append(f"remaining {_clock(el / self.done * max(self.total - self.done, 0))}")
        return ", ".join(parts)

    def close(self) -> None:
        """End the terminal line, showing where the job ended."""
        if self.tty and self._drawn:
            if self._drawn_done != self.done:
                self._draw(self.clock())
            self.stream.write("\n")
            self.stream.flush()
            self._drawn = False


def _num(x: float | None) -> str:
    if x is None:
        return "?"
    return str(int(x)) if float(x).is_integer() else f"{x:.1f}"


def _clock(s: float) -> str:
    m, sec = divmod(int(s), 60)
    return f"{m}:{sec:02d}"


def write_in_order(results: Iterable[tuple[int, Row]], n: int, write: Callable[[Row], None],
                   progress: Progress, label: Callable[[Row], str]) -> list[Row]:
    """Write every row in task order, each as soon as all earlier ones are in (a killed run loses
    nothing written), advancing ``progress`` as each arrives (``label(row)`` names it); returns
    the rows written. The progress line is closed whatever happens."""
    written: list[Row] = []
    pending: dict[int, Row] = {}
    try:
        for idx, row in results:
            progress.advance(label(row))
            pending[idx] = row
            while len(written) in pending:
                r = pending.pop(len(written))
                write(r)
                written.append(r)
    finally:
        progress.close()
    assert len(written) == n and not pending
    return written


def run_table(fn: Callable[[T], Row], tasks: Sequence[T], columns: Sequence[str],
              out: IO[str], on_error: Callable[[T, BaseException], Row],
              write_header: bool = True, extra: Mapping[str, str] | None = None,
              workers: int = 1, scheduler: str | None = None,
              progress: Progress | None = None,
              label: Callable[[Row], str] = lambda row: "") -> list[Row]:
    """Run every task and write its row to ``out`` in task order (the header first if asked,
    ``extra``'s columns added to every row: the file's provenance), each row flushed; on local
    processes or the Dask scheduler at ``scheduler``. Returns the rows written.

    Raises
    ------
    UserError
        Dask is missing or its scheduler cannot be reached.
    """
    source = (run_dask(fn, tasks, scheduler, on_error) if scheduler
              else run_local(fn, tasks, workers, on_error))
    writer = csv.DictWriter(out, fieldnames=list(columns))
    if write_header:
        writer.writeheader()
        out.flush()
    add = dict(extra or {})

    def write(row: Row) -> None:
        row.update(add)
        writer.writerow(row)
        out.flush()

    return write_in_order(source, len(tasks), write,
                          progress or Progress(len(tasks), "tasks", sys.stderr), label)
