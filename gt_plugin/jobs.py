"""Running many independent simulations: local worker processes or a Dask cluster, rows in order.

Shared by the command lines that run batches (``gt_plugin.batch``, ``gt_plugin.traffic``). Each
task is a picklable object and ``fn(task)`` returns its CSV row (a dict of strings); a worker that
dies becomes the row ``on_error(task, exc)``. Processes, never threads: libsumo holds one
simulation per process.
"""

from __future__ import annotations

import csv
import time
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from typing import IO, Callable, Iterable, Iterator, Sequence, TypeVar

from gt_plugin.cli import UserError

__all__ = ["Row", "run_local", "run_dask", "ordered", "Progress", "write_in_order"]

Row = dict[str, str]
T = TypeVar("T")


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
