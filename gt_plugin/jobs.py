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
from typing import IO, Callable, Iterable, Iterator, Sequence, TypeVar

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
    """The same on a running Dask distributed scheduler.

    Raises
    ------
    UserError
        Dask is not installed, or the scheduler cannot be reached.
    """
    try:
        from distributed import Client
        from distributed import as_completed as dask_completed
    except ImportError:
        raise UserError("--scheduler needs Dask: pip install 'gt-sumo[dask]'") from None
    try:
        client = Client(address, timeout="10s")
    except OSError as exc:
        raise UserError(f"--scheduler {address}: cannot connect: {exc}") from None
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
    """One status line on a terminal (done of total, what now, elapsed, remaining); silent
    otherwise."""

    def __init__(self, total: int, what: str, stream: IO[str]) -> None:
        self.total, self.what, self.stream = total, what, stream
        self.on = stream.isatty()
        self.done = 0
        self.t0 = time.monotonic()

    def tick(self, now: str) -> None:
        self.done += 1
        if not self.on:
            return
        el = time.monotonic() - self.t0
        rem = el / self.done * (self.total - self.done)
        width = 24
        fill = int(width * self.done / max(self.total, 1))
        self.stream.write(f"\r[{'#' * fill}{'.' * (width - fill)}] {self.done}/{self.total} "
                          f"{self.what} (now {now}), elapsed {_clock(el)}, remaining "
                          f"{_clock(rem)} ")
        self.stream.flush()

    def close(self) -> None:
        if self.on:
            self.stream.write("\n")


def _clock(s: float) -> str:
    m, sec = divmod(int(s), 60)
    return f"{m}:{sec:02d}"


def write_in_order(results: Iterable[tuple[int, Row]], n: int, writer: csv.DictWriter,
                   out: IO[str], progress: Progress, now: Callable[[Row], str]) -> int:
    """Write every row in task order, flushed as soon as all earlier ones are in (a killed run
    loses nothing written), ticking ``progress`` with ``now(row)``; returns how many rows carry
    an error. The progress line is closed whatever happens."""
    failed = 0
    try:
        for row in ordered(results, n):
            writer.writerow(row)
            out.flush()
            failed += bool(row["error"])
            progress.tick(now(row))
    finally:
        progress.close()
    return failed


def run_table(fn: Callable[[T], Row], tasks: Sequence[T], columns: Sequence[str],
              out: IO[str], write_header: bool, on_error: Callable[[T, BaseException], Row],
              workers: int = 1, scheduler: str | None = None, what: str = "runs",
              now: Callable[[Row], str] = lambda row: "",
              progress_stream: IO[str] | None = None) -> int:
    """Run every task and write its row to ``out`` in task order (the header first if asked),
    on local processes or the Dask scheduler at ``scheduler``; returns how many rows carry an
    error.

    Raises
    ------
    UserError
        Dask is missing or its scheduler cannot be reached.
    """
    writer = csv.DictWriter(out, fieldnames=list(columns))
    if write_header:
        writer.writeheader()
        out.flush()
    source = (run_dask(fn, tasks, scheduler, on_error) if scheduler
              else run_local(fn, tasks, workers, on_error))
    progress = Progress(len(tasks), what, progress_stream or sys.stderr)
    return write_in_order(source, len(tasks), writer, out, progress, now)
