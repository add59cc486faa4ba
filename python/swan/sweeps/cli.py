"""The command line of sweeps, ``python3 -m swan.sweeps SPEC.yaml`` (what ``swan sweep`` runs):
reads the spec file, runs it, stops cleanly on SIGINT or SIGTERM and prints a summary
(docs/sweeps.md, "Command line")."""
from __future__ import annotations

import argparse
import os
import signal
import sys
from typing import Any, Dict, Iterable, Optional

from .execute import SERIAL, SweepWorkerError, run_plan
from .plan import SweepPlan
from .specfile import load_sweep_spec
from .spec import SweepSpecError
from .store import ROWS_CSV, SweepDirError, SweepResult


def _print_summary(res: SweepResult, plan: SweepPlan) -> None:
    s = res.stats
    print(f"rows: {len(res)} ({s.get('ran', 0)} run now, {s.get('resumed', 0)} kept from before)")
    print("status: " + ", ".join(f"{k} {v}" for k, v in res.status_counts().items()))
    print(f"success rate: {res.success_rate():.4g}")
    for m in plan.metrics_of_interest:
        p = res.percentiles(m)
        unit = plan.metric_units.get(m, "")
        print(f"  {m:<26} p5 {p['p5']:.4g}  p50 {p['p50']:.4g}  p95 {p['p95']:.4g}  max {p['max']:.4g} {unit}"
              f"  ({p['finite']} finite)")
    print(f"wall time {s.get('wall_time_s', float('nan')):.3f} s on {s.get('executor')} "
          f"({s.get('workers')} workers): {s.get('runs_per_s', float('nan')):.3g} runs/s")
    if res.out_dir:
        print(f"outputs in {res.out_dir} (rows.csv, sweep.json, sweep_summary.json)")


def _default_out(spec_path: str) -> str:
    stem = os.path.basename(spec_path)
    for suffix in (".yaml", ".yml", ".sweep"):
        if stem.endswith(suffix):
            stem = stem[: -len(suffix)]
    return stem + "-sweep"


class SweepInterrupted(KeyboardInterrupt):
    """SIGINT or SIGTERM arrived during ``swan sweep`` (``signum``): raised where the main thread
    is, so the cluster is shut down and rows.csv is closed on whole rows on the way out."""

    def __init__(self, signum: int):
        super().__init__(f"signal {signum}")
        self.signum = signum


def _catch_stop_signals() -> Dict[int, Any]:
    """SIGINT and SIGTERM raise :class:`SweepInterrupted` once; a second signal takes its default
    action (kills at once), as for ``swan run``. Returns the handlers it replaced."""
    previous = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}

    def on_stop(signum: int, _frame: Any) -> None:
        for s in previous:
            signal.signal(s, signal.SIG_DFL)
        raise SweepInterrupted(signum)

    for s in previous:
        signal.signal(s, on_stop)
    return previous


def main(argv: Optional[Iterable[str]] = None) -> int:
    ap = argparse.ArgumentParser(prog="python3 -m swan.sweeps",
                                 description="Run a sweep spec (YAML) on Dask; rows go to DIR/rows.csv (docs/sweeps.md).")
    ap.add_argument("spec", help="sweep spec file (YAML: base, parameters, n, seed, seed_keys, metrics)")
    ap.add_argument("--out", help="output directory (default: SPEC name without .sweep.yaml, plus -sweep)")
    ap.add_argument("--scheduler", help="Dask scheduler address tcp://HOST:PORT (default: a local cluster)")
    ap.add_argument("--workers", type=int, help="local cluster size (default: the CPU count)")
    ap.add_argument("--serial", action="store_true", help="run in this process, no Dask")
    ap.add_argument("--resume", action="store_true", help="continue the sweep in --out, skipping finished rows")
    ap.add_argument("--overwrite", action="store_true", help="replace a sweep already in --out")
    ap.add_argument("--n", type=int, help="samples per grid point (replaces the spec's n)")
    ap.add_argument("--seed", type=int, help="random seed (replaces the spec's seed)")
    ap.add_argument("--batch-size", type=int, default=1, help="rows per Dask task (default 1)")
    args = ap.parse_args(list(argv) if argv is not None else None)

    def bad(msg: str) -> int:
        print(msg, file=sys.stderr)
        print("swan sweep: nothing was run or written", file=sys.stderr)
        return 2

    chosen = [x for x in (args.scheduler is not None, args.serial) if x]
    if len(chosen) > 1:
        return bad("swan sweep: --scheduler and --serial exclude each other")
    if args.workers is not None and (args.scheduler is not None or args.serial):
        return bad("swan sweep: --workers sets the size of the local cluster; it does not apply with "
                   + ("--scheduler" if args.scheduler is not None else "--serial"))
    if args.workers is not None and args.workers < 1:
        return bad(f"swan sweep: --workers {args.workers}: an integer >= 1")
    if args.n is not None and args.n < 1:
        return bad(f"swan sweep: --n {args.n}: an integer >= 1")
    if args.seed is not None and args.seed < 0:
        return bad(f"swan sweep: --seed {args.seed}: an integer >= 0")
    if args.batch_size < 1:
        return bad(f"swan sweep: --batch-size {args.batch_size}: an integer >= 1")
    try:
        spec = load_sweep_spec(args.spec)
        plan = spec.plan(n=args.n, seed=args.seed)
    except SweepSpecError as e:
        return bad(str(e))
    except ImportError as e:  # pragma: no cover - yaml missing
        return bad(f"swan sweep: reading spec files needs Python's yaml module (Debian: python3-yaml): {e}")
    except OSError as e:
        return bad(f"swan sweep: {args.spec}: {e.strerror or e}")
    out = args.out or _default_out(args.spec)
    client: Any = SERIAL if args.serial else args.scheduler
    previous = _catch_stop_signals()
    try:
        res = run_plan(plan, client=client, out=out, resume=args.resume, workers=args.workers,
                       batch_size=args.batch_size, overwrite=args.overwrite)
    except (SweepDirError, SweepWorkerError) as e:
        return bad(f"swan sweep: {e}")
    except KeyboardInterrupt as e:  # SIGINT or SIGTERM: run_plan has closed the rows and the cluster
        signum = getattr(e, "signum", signal.SIGINT)
        where = (f"finished rows are in {out}/rows.csv; continue with --resume"
                 if os.path.exists(os.path.join(out, ROWS_CSV)) else "nothing was written")
        print(f"\nswan sweep: interrupted by signal {signum}; {where}", file=sys.stderr)
        return 128 + signum
    except Exception as e:  # noqa: BLE001 - the cluster failed (unreachable scheduler, no workers, ...)
        print(f"swan sweep: {type(e).__name__}: {e}", file=sys.stderr)
        if os.path.exists(os.path.join(out, ROWS_CSV)):
            print(f"swan sweep: finished rows are in {out}/rows.csv; continue with --resume", file=sys.stderr)
        return 1
    finally:
        for s, h in previous.items():
            signal.signal(s, h)
    _print_summary(res, plan)
    return 0
