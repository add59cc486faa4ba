"""Running a sweep: one row on a worker (:func:`_run_one`), where rows run (this process or a
Dask cluster, whose workers :func:`preflight` checks first), the progress bar, and
:func:`sweep` / :func:`run_plan`, which tie the plan to the output directory."""
from __future__ import annotations

import datetime
import json
import os
import sys
import time
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from .. import _swan
from .plan import SweepPlan, _version
from .store import (ROWS_CSV, ROWS_PARQUET, SUMMARY_JSON, SWEEP_JSON, SweepDirError, SweepResult, _check_resume,
                    _csv_text, _json_safe, _make_row, _plot_files, _read_done, _RowWriter, _write_atomic,
                    _write_parquet)

STATUS_INVALID = "invalid"
"""Status of a row whose scenario does not load (the sampled value is out of bounds, ...)."""
STATUS_ERROR = "error"
"""Status of a row whose run raised something else, or whose worker died."""

SERIAL = "serial"
"""``client=SERIAL``: run every row in this process, one after the other (no Dask)."""


# ---- one row ----------------------------------------------------------------------------------

def _run_one(base: Tuple[str, str, List[str]], row: int, overrides: List[str]) -> Dict[str, Any]:
    """Loads and runs one row on a worker; never raises (a failure is a status)."""
    text, source, base_overrides = base
    t0 = time.perf_counter()
    out: Dict[str, Any] = {"row": row, "status": STATUS_ERROR, "success": False, "metrics": {},
                           "sim_time": float("nan"), "message": "", "failed_criteria": []}
    try:
        sc = _swan.load_scenario_text(text, source, list(base_overrides) + list(overrides))
    except ValueError as e:
        out.update(status=STATUS_INVALID, message=str(e))
    except Exception as e:  # noqa: BLE001 - a row records whatever went wrong
        out.update(message=f"{type(e).__name__}: {e}")
    else:
        try:
            r = _swan.run(sc, None, False)
            out.update(status=r["status"], success=bool(r["success"]), sim_time=float(r["sim_time"]),
                       message=r["message"], failed_criteria=list(r["failed_criteria"]),
                       metrics={name: float(value) for name, value, _ in r["metrics"]})
        except Exception as e:  # noqa: BLE001
            out.update(message=f"{type(e).__name__}: {e}")
    out["wall_time"] = time.perf_counter() - t0
    return out


def _run_batch(base: Tuple[str, str, List[str]], items: List[Tuple[int, List[str]]]) -> List[Dict[str, Any]]:
    """The Dask task: a few rows, one after the other."""
    return [_run_one(base, row, ov) for row, ov in items]


# ---- progress ---------------------------------------------------------------------------------

class _Progress:
    """Rows done of a sweep: ``callback(done, total)`` after each row, or tqdm's bar on stderr
    when no callback is given and stderr is a terminal (Debian: python3-tqdm; without it, no bar)."""

    def __init__(self, total: int, done: int, failed: int, callback: Any):
        self.total, self.done, self.failed = total, done, failed
        self.callback = callback if callable(callback) else None
        self.bar = None
        if callback is None and sys.stderr.isatty():
            try:
                from tqdm import tqdm
            except ImportError:  # pragma: no cover - depends on the machine
                tqdm = None
            if tqdm is not None:
                self.bar = tqdm(total=total, initial=done, unit="run", file=sys.stderr, dynamic_ncols=True,
                                desc="swan sweep", postfix={"failed": failed})
        if self.callback is not None:
            self.callback(self.done, self.total)

    def add(self, success: bool) -> None:
        self.done += 1
        self.failed += 0 if success else 1
        if self.callback is not None:
            self.callback(self.done, self.total)
        if self.bar is not None:
            if not success:
                self.bar.set_postfix(failed=self.failed, refresh=False)
            self.bar.update(1)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


# ---- execution --------------------------------------------------------------------------------

def _get_client(client: Any, workers: Optional[int]) -> Tuple[Any, Callable[[], None], str]:
    """(client, close function, description) for ``client``: None → a LocalCluster of its own."""
    try:
        from distributed import Client, LocalCluster
    except ImportError as e:  # pragma: no cover - depends on the machine
        raise RuntimeError("swan.sweep needs dask.distributed (Debian: python3-distributed); "
                           "client='serial' runs without it") from e
    if client is None:
        import logging
        n = workers if workers is not None else (os.cpu_count() or 1)
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None,
                               silence_logs=logging.ERROR)
        c = Client(cluster)

        def close() -> None:
            c.close()
            cluster.close()
        return c, close, f"LocalCluster({n} workers)"
    if workers is not None:
        raise ValueError("workers= applies only to the LocalCluster sweep() creates (client=None)")
    if isinstance(client, str):
        c = Client(client, timeout="30s")
        return c, c.close, client
    if isinstance(client, Client):
        return client, lambda: None, str(getattr(client, "scheduler", "client"))
    raise TypeError(f"client: expected None, 'serial', a scheduler address or a distributed.Client, "
                    f"got {type(client).__name__}")


def _n_workers(client: Any) -> int:
    try:
        return len(client.scheduler_info().get("workers", {}))
    except Exception:  # noqa: BLE001
        return 0


class SweepWorkerError(RuntimeError):
    """A Dask worker cannot run the rows: it does not import swan, or imports another version.
    Raised by the preflight before anything is written; ``swan sweep`` exits 2."""


def preflight(client: Any) -> Dict[str, str]:
    """Checks that every worker of ``client`` imports swan at this process's version.

    Returns worker address → the swan package path it imports; raises :class:`SweepWorkerError`
    naming each worker that fails and why."""
    def probe() -> Dict[str, str]:
        # Nested, so cloudpickle sends it by value: a worker without swan can still run it.
        try:
            import swan as swan_on_worker
            return {"version": str(swan_on_worker.__version__), "path": str(swan_on_worker.__file__)}
        except Exception as e:  # noqa: BLE001 - whatever stops the import is the answer
            return {"error": f"{type(e).__name__}: {e}"}

    answers = client.run(probe)
    ours = _version()
    bad = []
    for worker, a in sorted(answers.items()):
        if "error" in a:
            bad.append(f"{worker}: cannot import swan ({a['error']})")
        elif a["version"] != ours:
            bad.append(f"{worker}: imports swan {a['version']} from {a['path']}, this process runs {ours}")
    if bad:
        raise SweepWorkerError("the Dask workers cannot run this sweep (set PYTHONPATH for them to this swan):\n  "
                               + "\n  ".join(bad))
    return {w: a["path"] for w, a in answers.items()}


class _Executor:
    """Where rows run: this process (``"serial"``) or a Dask cluster (connected, and its workers
    checked by :func:`preflight`, before any file is written, so a scheduler that cannot be
    reached or a worker without swan leaves nothing behind)."""

    def __init__(self, client: Any, workers: Optional[int], worker_timeout: float):
        self.serial = isinstance(client, str) and client == SERIAL
        self.client = None
        self._close: Callable[[], None] = lambda: None
        self.what = SERIAL
        self.worker_timeout = worker_timeout
        if not self.serial:
            self.client, self._close, self.what = _get_client(client, workers)
            try:
                self.client.wait_for_workers(1, timeout=worker_timeout)
                preflight(self.client)
            except BaseException:
                self._close()
                raise

    def close(self) -> None:
        self._close()

    def run(self, plan: SweepPlan, todo: List[int], batch_size: int,
            on_result: Callable[[Dict[str, Any]], None]) -> int:
        """Runs the rows ``todo``; ``on_result`` gets each result as it arrives. Returns the
        number of workers that were there at the start."""
        base = (plan.base_text, plan.base_source, plan.base_overrides)
        items = [(i, plan.overrides(i)) for i in todo]
        batches = [items[k:k + batch_size] for k in range(0, len(items), batch_size)]
        if self.serial:
            for b in batches:
                for r in _run_batch(base, b):
                    on_result(r)
            return 1
        from distributed import as_completed
        c = self.client
        nw = _n_workers(c)
        futures: Dict[Any, List[Tuple[int, List[str]]]] = {}
        try:
            token = f"{os.getpid()}-{time.time_ns()}"
            for b in batches:
                f = c.submit(_run_batch, base, b, key=f"swan-sweep-{token}-{b[0][0]}", pure=False)
                futures[f] = b
            for f in as_completed(list(futures)):
                b = futures.pop(f)
                try:
                    results = f.result()
                except Exception as e:  # noqa: BLE001 - the worker died or the task was lost: still rows
                    results = [{"row": i, "status": STATUS_ERROR, "success": False, "metrics": {},
                                "sim_time": float("nan"), "failed_criteria": [], "wall_time": float("nan"),
                                "message": f"task failed on the cluster: {type(e).__name__}: {e}"} for i, _ in b]
                f.release()
                for r in results:
                    on_result(r)
        finally:
            for f in futures:  # interrupted: do not leave work queued on a shared cluster
                f.cancel()
        return nw


def sweep(base_scenario: Any, parameters: Mapping[str, Any], n: Optional[int] = None, seed: int = 0,
          client: Any = None, out: Optional[Union[str, "os.PathLike[str]"]] = None, resume: bool = False,
          progress: Any = None, *, seed_keys: Sequence[str] = (), metrics: Optional[Sequence[str]] = None,
          workers: Optional[int] = None, batch_size: int = 1, overwrite: bool = False,
          worker_timeout: float = 120.0) -> SweepResult:
    """Runs a grid and/or Monte Carlo sweep of a scenario; returns a :class:`SweepResult`.

    Args:
        base_scenario: anything :func:`swan.load_scenario` accepts (path, ``"preset:NAME"``, dict,
            Scenario).
        parameters: dotted ``--set`` key → spec. A list is a grid (cartesian product over the
            gridded keys); ``{"uniform": [lo, hi]}``, ``{"normal": [mean, sd]}``,
            ``{"lognormal": [mu, sigma]}`` (exp of a normal), ``{"choice": [v, ...]}`` draw one
            value per row; ``{"vector": [c0, c1, c2]}`` builds a vector whose components are
            numbers or draws; ``{"direction": [x, y, z], "magnitude": m}`` is ``m`` times the unit
            vector (``m`` a number, a grid list or a draw); a plain number or string is a fixed
            override of every row.
        n: samples per grid point (required when anything is random); None: one row per grid point.
        seed: the only source of randomness: row ``i`` draws from SeedSequence(seed, (i, ...)).
        client: None → a LocalCluster of ``workers`` processes (default: the CPU count), one thread
            each, closed at the end; ``"serial"`` → this process, no Dask; a scheduler address
            (``"tcp://host:port"``) or a ``distributed.Client`` → that cluster (its workers must
            import swan: set PYTHONPATH for them).
        out: directory for rows.csv (appended as rows finish), sweep.json (written first),
            sweep_summary.json and, when pyarrow imports, rows.parquet (at the end).
        resume: with ``out`` holding the same sweep (sweep.json matches), rows already in rows.csv
            are kept and not run again; a different sweep raises :class:`SweepDirError`. An ``out``
            without a sweep starts one.
        progress: ``callable(done, total)``; None → a bar on stderr when it is a terminal; False → quiet.
        seed_keys: integer scenario keys (e.g. ``("environment.seed",)``) that get a seed derived
            from the row, so noise and current variation differ between rows. Not set unless asked.
        metrics: metrics of interest (plots, summaries); default: those the base has criteria on.
        workers: LocalCluster size (only with client=None).
        batch_size: rows per Dask task.
        overwrite: replace the sweep files in ``out`` (without it an existing sweep there is an error).
        worker_timeout: seconds to wait for a first worker on the cluster.

    Raises :class:`SweepSpecError` (a ValueError) for a bad spec or base scenario and
    :class:`SweepDirError` for an ``out`` it will not write into, before anything runs or is written.
    """
    plan = SweepPlan(base_scenario, parameters, n, seed, seed_keys, metrics)
    return run_plan(plan, client=client, out=out, resume=resume, progress=progress, workers=workers,
                    batch_size=batch_size, overwrite=overwrite, worker_timeout=worker_timeout)


def run_plan(plan: SweepPlan, *, client: Any = None, out: Optional[Union[str, "os.PathLike[str]"]] = None,
             resume: bool = False, progress: Any = None, workers: Optional[int] = None, batch_size: int = 1,
             overwrite: bool = False, worker_timeout: float = 120.0) -> SweepResult:
    """Runs a :class:`SweepPlan` (the keyword arguments are those of :func:`sweep`)."""
    _check_run_arguments(client, workers, batch_size)
    spec = plan.spec()
    spec["column_kinds"] = {c: plan.kinds[c] for c in plan.columns}

    out_dir = os.fspath(out) if out is not None else None
    continuing = out_dir is not None and _resuming(out_dir, spec, resume, overwrite)
    done: List[Dict[str, Any]] = _read_done(out_dir, plan) if continuing and out_dir is not None else []
    have = {r["row"] for r in done}
    todo = [i for i in range(plan.total) if i not in have]

    started = datetime.datetime.now().isoformat(timespec="seconds")
    load_start = _loadavg()
    # Connect first: a scheduler that cannot be reached leaves the directory as it was.
    executor = _Executor(client if todo else SERIAL, workers if todo else None, worker_timeout)
    if not todo:
        executor.what = "nothing (every row was already in rows.csv)"
    writer: Optional[_RowWriter] = None
    closers: List[Callable[[], None]] = []
    try:
        if out_dir is not None:
            writer = _start_out_dir(out_dir, plan, spec, done, continuing)

        rows: List[Dict[str, Any]] = list(done)
        bar = _Progress(plan.total, len(done), sum(1 for r in done if not r["success"]),
                        progress if progress is not False else (lambda d, t: None))
        closers.append(bar.close)

        def on_result(res: Dict[str, Any]) -> None:
            row = _make_row(plan, plan.row(res["row"])[2], res)
            rows.append(row)
            if writer is not None:
                writer.write(row)
            bar.add(bool(row["success"]))

        t0 = time.perf_counter()
        n_workers = executor.run(plan, todo, batch_size, on_result)
        elapsed = time.perf_counter() - t0
    finally:
        for close in closers:
            close()
        if writer is not None:
            writer.close()
        executor.close()

    fresh = [r for r in rows if r["row"] not in have]
    stats: Dict[str, Any] = {
        "rows": plan.total,
        "ran": len(fresh),
        "resumed": len(done),
        "executor": executor.what,
        "workers": n_workers,
        "batch_size": batch_size,
        "started": started,
        "finished": datetime.datetime.now().isoformat(timespec="seconds"),
        "wall_time_s": elapsed,
        "runs_per_s": len(fresh) / elapsed if elapsed > 0 and fresh else float("nan"),
        "run_time_sum_s": float(np.nansum([r["wall_time"] for r in fresh])) if fresh else 0.0,
        "load_average_start": load_start,
        "load_average_end": _loadavg(),
    }
    return _finish(plan, rows, spec, stats, out_dir)


def _check_run_arguments(client: Any, workers: Optional[int], batch_size: int) -> None:
    if isinstance(batch_size, bool) or not isinstance(batch_size, int) or batch_size < 1:
        raise ValueError(f"batch_size = {batch_size!r}: an integer >= 1")
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise ValueError(f"workers = {workers!r}: an integer >= 1")
    if workers is not None and client is not None:
        raise ValueError(f"workers = {workers}: applies only to the LocalCluster sweep() creates (client=None), "
                         f"not to client={client!r}")
    if isinstance(client, str) and client != SERIAL and "://" not in client:
        raise ValueError(f"client = {client!r}: 'serial' or a scheduler address such as tcp://127.0.0.1:8786")


def _resuming(out_dir: str, spec: Dict[str, Any], resume: bool, overwrite: bool) -> bool:
    """Whether the sweep continues the one in ``out_dir``; raises :class:`SweepDirError` for a
    directory it will not write into."""
    if os.path.exists(out_dir) and not os.path.isdir(out_dir):
        raise SweepDirError(f"{out_dir}: exists and is not a directory")
    has_sweep = any(os.path.exists(os.path.join(out_dir, f)) for f in (SWEEP_JSON, ROWS_CSV))
    if has_sweep and resume:
        _check_resume(out_dir, spec)
        return True
    if has_sweep and not overwrite:
        raise SweepDirError(f"{out_dir}: already holds a sweep (sweep.json/rows.csv); resume it with resume=True "
                            f"(--resume), replace it with overwrite=True (--overwrite), or choose another directory")
    return False


def _start_out_dir(out_dir: str, plan: SweepPlan, spec: Dict[str, Any], done: List[Dict[str, Any]],
                   continuing: bool) -> _RowWriter:
    """Clears what a previous sweep left in ``out_dir``, writes sweep.json (and the kept rows when
    continuing) and opens rows.csv for appending."""
    os.makedirs(out_dir, exist_ok=True)
    stale = [SUMMARY_JSON, ROWS_PARQUET] + ([] if continuing else [ROWS_CSV] + _plot_files(out_dir))
    for name in stale:
        if os.path.exists(os.path.join(out_dir, name)):
            os.remove(os.path.join(out_dir, name))
    if continuing:  # the kept rows only (drops a line cut short by a kill), then append
        _write_atomic(os.path.join(out_dir, ROWS_CSV), _csv_text(plan.columns, done))
    # A key with no value (no n for a grid, no spec file) is left out, never null; resuming
    # reads a missing key as None, so the comparison with the spec is unchanged.
    written = {k: v for k, v in spec.items() if v is not None}
    _write_atomic(os.path.join(out_dir, SWEEP_JSON), json.dumps(written, indent=2, allow_nan=True) + "\n")
    return _RowWriter(os.path.join(out_dir, ROWS_CSV), plan.columns)


def _finish(plan: SweepPlan, rows: List[Dict[str, Any]], spec: Dict[str, Any], stats: Dict[str, Any],
            out_dir: Optional[str]) -> SweepResult:
    """The result with its summary statistics; rows.csv rewritten in row order, sweep_summary.json
    and rows.parquet written when there is an ``out_dir``."""
    result = SweepResult(rows, plan.columns, spec, stats, out_dir)
    stats["success_rate"] = result.success_rate()
    stats["status_counts"] = result.status_counts()
    stats["metrics"] = {m: result.percentiles(m) for m in plan.metrics_of_interest}
    result.stats = stats
    if out_dir is not None:
        _write_atomic(os.path.join(out_dir, ROWS_CSV), _csv_text(plan.columns, result.rows))
        _write_atomic(os.path.join(out_dir, SUMMARY_JSON), json.dumps(_json_safe(stats), indent=2) + "\n")
        _write_parquet(out_dir, result)
    return result


def _loadavg() -> Optional[List[float]]:
    try:
        return [round(x, 2) for x in os.getloadavg()]
    except OSError:  # pragma: no cover
        return None

