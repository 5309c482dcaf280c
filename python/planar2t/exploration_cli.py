"""``planar2t sweep CONFIG.toml --out DIR``: a dimensional sweep from a TOML file.

The file names the parameters and their values or ranges, the sampling, constraints, the base
design, the pose grid, the objectives with their senses and the executor::

    [sampling]
    method = "grid"            # or "lhs", with n = 200 and seed = 0

    [parameters]               # grid: values = [...] or range = [lo, hi] with num; lhs: range
    L2 = { range = [90, 130], num = 20 }
    L3 = { values = [15, 20, 22.5, 25, 30] }

    [constraints]              # expressions over parameter names
    L4 = "L2"
    L5 = "L3"
    L6 = "-L3"

    [base]                     # optional: keys of a design file (default: the prototype)
    L1 = 195

    [grid]                     # planar2t.design_grid per design
    step = 1.0
    x_anchor = 0.5
    y_max = 95

    [objectives]               # columns of the Pareto front and their senses
    area_mm2 = "max"
    GEC_Tx = "min"
    mean_LCI = "min"

    [executor]                 # "inprocess", "processes" (workers) or "dask" (address, workers)
    kind = "inprocess"
    chunksize = 64             # optional
    # address = "tcp://host:8786" and connect_timeout = 5 (s) for a running Dask scheduler

DIR receives table.csv, table.json, pareto.csv, pareto.png and sweep-partial.jsonl (finished
batches: re-running the same command resumes an interrupted sweep).

Every key is checked before any design is made: its type, shape ([low, high] with low < high),
finiteness, counts (at most :data:`planar2t.sweeps.MAX_DESIGNS` designs), with a did-you-mean for
an unknown key; a failure is exit 2 with one line naming the file and the key. Ctrl-C is exit 130,
the finished batches kept for the resume.
"""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import contextlib
import json
import logging
import math
import multiprocessing
import signal
import threading
import time
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ._core import Design
from ._failure import fail
from ._files import read_toml, shown
from .design import design_from_mapping
from .names import current
from .pareto import Sense, pareto_figure, pareto_front
from .sweeps import (
    DEFAULT_OBJECTIVES,
    OBJECTIVES,
    PARAMETERS,
    DesignSamples,
    GridSpec,
    check_bounds,
    check_count,
    check_design_count,
    check_values,
    grid_designs,
    lhs_designs,
    resume_state,
    select,
    suggestion,
    sweep,
    write_csv,
    write_json,
)

_SECTIONS = ("sampling", "parameters", "constraints", "base", "grid", "objectives", "executor")
_KEYS = {
    "sampling": ("method", "n", "seed"),
    "grid": ("step", "x_anchor", "y_anchor", "y_max"),
    "executor": ("kind", "workers", "chunksize", "address", "connect_timeout"),
}
_METHODS = ("grid", "lhs")
_KINDS = ("inprocess", "processes", "dask")

#: The most worker processes a configuration may ask for (``executor.workers``).
MAX_WORKERS = 256
#: How long to wait for a remote Dask scheduler (s) unless ``executor.connect_timeout`` says.
CONNECT_TIMEOUT = 5.0


@dataclass(frozen=True)
class SweepConfig:
    """A checked sweep configuration: the designs, their grid, the objectives with their
    senses, and the executor's section."""

    samples: DesignSamples
    grid: GridSpec
    senses: dict[str, Sense]
    executor: dict[str, Any]


def _only(table: Mapping[str, Any], keys: Sequence[str], where: str) -> None:
    for k in table:
        if k not in keys:
            raise ValueError(f"{where}: unknown key {shown(k)}{suggestion(k, keys)} "
                             f"(the keys are {', '.join(keys)})")


def _choice(where: str, v: Any, choices: Sequence[str]) -> str:
    if not isinstance(v, str) or v not in choices:
        raise ValueError(f"{where} = {shown(v)}: must be one of "
                         + ", ".join(repr(c) for c in choices) + suggestion(v, choices))
    return v


def _section(cfg: Mapping[str, Any], name: str) -> dict[str, Any]:
    v = cfg.get(name, {})
    if not isinstance(v, dict):
        raise ValueError(f"[{name}] must be a table, got {name} = {shown(v)}")
    if name in _KEYS:
        _only(v, _KEYS[name], f"[{name}]")
    return v


def _parameter(name: str, spec: Any, allowed: Sequence[str], shape: str) -> dict[str, Any]:
    where = f"parameters.{name}"
    if name not in PARAMETERS:
        raise ValueError(f"[parameters]: unknown parameter {shown(name)}{suggestion(name, PARAMETERS)} "
                         f"(the parameters are {', '.join(PARAMETERS)})")
    if not isinstance(spec, dict):
        raise ValueError(f"{where} = {shown(spec)}: must be a table such as {shape}")
    _only(spec, allowed, where)
    return spec


def samples_from_config(cfg: Mapping[str, Any]) -> DesignSamples:
    """The designs a configuration describes; every count is checked against
    :data:`planar2t.sweeps.MAX_DESIGNS` before a design is made."""
    sampling = _section(cfg, "sampling")
    method = _choice("sampling.method", sampling.get("method", "grid"), _METHODS)
    n = check_count("sampling.n", sampling["n"], 1) if "n" in sampling else None
    seed = check_count("sampling.seed", sampling.get("seed", 0), 0)
    params = _section(cfg, "parameters")
    if not params:
        raise ValueError("[parameters] is empty; name at least one parameter to sweep")
    base_values = _section(cfg, "base")
    base = design_from_mapping(base_values, source="[base]") if base_values else Design.paper()
    constraints = _section(cfg, "constraints")
    if method == "grid":
        axes: dict[str, list[float] | tuple[float, float, int]] = {}
        for name, spec in params.items():
            where = f"parameters.{name}"
            spec = _parameter(name, spec, ("values", "range", "num"),
                              "{ values = [...] } or { range = [low, high], num = N }")
            if "values" in spec:
                if "range" in spec or "num" in spec:
                    raise ValueError(f"{where}: give values = [...] or range = [low, high] with num, "
                                     "not both")
                axes[name] = check_values(name, spec["values"], f"{where}.values")
            elif "range" in spec and "num" in spec:
                lo, hi = check_bounds(name, spec["range"], f"{where}.range")
                axes[name] = (lo, hi, check_count(f"{where}.num", spec["num"], 1))
            else:
                raise ValueError(f"{where} needs values = [...] or range = [low, high] with num")
        sizes = {name: len(a) if isinstance(a, list) else a[2] for name, a in axes.items()}
        check_design_count(math.prod(sizes.values()),
                           "parameters " + " x ".join(f"{k} ({v})" for k, v in sizes.items()))
        values = {name: a if isinstance(a, list) else np.linspace(a[0], a[1], a[2]).tolist()
                  for name, a in axes.items()}
        return grid_designs(values, base=base, constraints=constraints)
    bounds = {}
    for name, spec in params.items():
        # num is the grid's; it may stay when a config switches to lhs (n counts the designs).
        spec = _parameter(name, spec, ("range", "num"), "{ range = [low, high] } (method = 'lhs')")
        if "range" not in spec:
            raise ValueError(f"parameters.{name} needs range = [low, high] for lhs sampling")
        bounds[name] = check_bounds(name, spec["range"], f"parameters.{name}.range")
        if "num" in spec:
            check_count(f"parameters.{name}.num", spec["num"], 1)
    if n is None:
        raise ValueError("[sampling] method = 'lhs' needs n (designs)")
    check_design_count(n, "sampling.n")
    return lhs_designs(bounds, n, seed=seed, base=base, constraints=constraints)


def check_executor(spec: Mapping[str, Any]) -> dict[str, Any]:
    """The executor section, checked: kind, workers (1 to :data:`MAX_WORKERS`), chunksize, and
    for Dask the scheduler's address and connect_timeout (s)."""
    _only(spec, _KEYS["executor"], "[executor]")
    out: dict[str, Any] = {"kind": _choice("executor.kind", spec.get("kind", "inprocess"), _KINDS)}
    for key in ("workers", "chunksize"):
        if spec.get(key) is not None:
            out[key] = check_count(f"executor.{key}", spec[key], 1)
    if out.get("workers", 0) > MAX_WORKERS:
        raise ValueError(f"executor.workers = {out['workers']}: at most {MAX_WORKERS} worker processes")
    if out["kind"] != "dask":
        for key in ("address", "connect_timeout"):
            if key in spec:
                raise ValueError(f"executor.{key} is for kind = 'dask', not {out['kind']!r}")
        return out
    address = spec.get("address", "local")
    if not isinstance(address, str) or not address:
        raise ValueError(f"executor.address = {shown(address)}: must be 'local' or a scheduler "
                         "address such as 'tcp://host:8786'")
    out["address"] = address
    t = spec.get("connect_timeout", CONNECT_TIMEOUT)
    if isinstance(t, bool) or not isinstance(t, (int, float)) or not (math.isfinite(t) and t > 0):
        raise ValueError(f"executor.connect_timeout = {shown(t)}: must be a number of seconds > 0")
    out["connect_timeout"] = float(t)
    return out


class _CancelledFutureRace(logging.Filter):
    """Drops the error Dask's executor logs when a task's result arrives for a future that was
    cancelled (the sweep cancels its futures when it stops): the result is not wanted."""

    def filter(self, record: logging.LogRecord) -> bool:
        exc = record.exc_info[1] if record.exc_info else None
        return not isinstance(exc, cf.InvalidStateError)


@contextlib.contextmanager
def _interrupts_ignored() -> Iterator[None]:
    """SIGINT ignored while worker processes start: they inherit that (Python keeps an ignored
    SIGINT), so a Ctrl-C at the terminal reaches only this process, which stops the sweep and
    then the workers, instead of each worker printing its own KeyboardInterrupt."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def _ignore_interrupts() -> None:
    # A worker leaves Ctrl-C to the parent, which stops the sweep and ends the workers.
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _connect(address: str, timeout: float) -> Any:
    from distributed import Client

    # A short timeout: an unreachable scheduler is a bad config, said in seconds, not half a minute.
    where = f"executor.address = {address!r}"
    try:
        return Client(address, timeout=timeout)
    except (ValueError, TypeError) as e:
        raise ValueError(f"{where}: not a Dask scheduler address ({e})") from None
    except OSError:
        raise ValueError(f"{where}: no Dask scheduler answered within {timeout:g} s "
                         "(executor.connect_timeout)") from None
    except MemoryError:  # the peer sent a frame length no scheduler would
        raise ValueError(f"{where}: the server there does not speak Dask's protocol") from None


@contextlib.contextmanager
def executor_from_config(spec: Mapping[str, Any]) -> Iterator[cf.Executor | None]:
    """The executor a configuration names, shut down (and its Dask cluster closed) on exit; on
    Ctrl-C the worker processes are stopped at once, not after their running batches."""
    checked = check_executor(spec)
    kind, workers = checked["kind"], checked.get("workers")
    if kind == "inprocess":
        yield None
    elif kind == "processes":
        # spawn: a forked worker would inherit the rayon pool without its threads (see sweep).
        spawn = multiprocessing.get_context("spawn")
        ex = cf.ProcessPoolExecutor(max_workers=workers, mp_context=spawn, initializer=_ignore_interrupts)
        try:
            yield ex
        except KeyboardInterrupt:
            for proc in list((getattr(ex, "_processes", None) or {}).values()):
                proc.terminate()
            raise
        finally:
            ex.shutdown(wait=True, cancel_futures=True)
    else:
        try:
            from distributed import Client, LocalCluster
        except ImportError:
            raise ValueError("executor.kind = 'dask' needs dask.distributed: "
                             "pip install 'planar2t[distributed]'") from None
        with contextlib.ExitStack() as stack:
            if checked["address"] == "local":
                try:
                    with _interrupts_ignored():
                        # silence_logs: a task's failure comes back through its future; the
                        # workers' logs are not the user's. CRITICAL, not ERROR: on Ctrl-C a
                        # worker can log "Failed to communicate with scheduler during
                        # heartbeat" (logger.exception, ERROR) while the cluster shuts down.
                        cluster = stack.enter_context(LocalCluster(
                            n_workers=workers or 2, threads_per_worker=1, processes=True,
                            dashboard_address=None, silence_logs=logging.CRITICAL))
                except OSError as e:
                    raise ValueError(f"executor: cannot start a local Dask cluster: {e}") from None
                client = stack.enter_context(Client(cluster))
            else:
                client = stack.enter_context(_connect(checked["address"], checked["connect_timeout"]))
            ex = client.get_executor()
            race = _CancelledFutureRace()
            logging.getLogger("tornado.application").addFilter(race)
            stack.callback(logging.getLogger("tornado.application").removeFilter, race)
            try:
                yield ex
            except KeyboardInterrupt:
                # Dask logs each result that still arrives for a cancelled future, and the
                # closing cluster its lost tasks: Ctrl-C gets one line, not those.
                logging.disable(logging.CRITICAL)
                try:
                    ex.shutdown(wait=False)
                    stack.close()
                finally:
                    logging.disable(logging.NOTSET)
                raise


def config_from_mapping(cfg: Mapping[str, Any]) -> SweepConfig:
    """A checked :class:`SweepConfig` from a parsed configuration; errors name the key."""
    for name in cfg:
        if name not in _SECTIONS:
            raise ValueError(f"unknown section [{str(name)[:60]}]{suggestion(name, _SECTIONS)} "
                             f"(the sections are {', '.join(_SECTIONS)})")
    samples = samples_from_config(cfg)
    grid = GridSpec(**_section(cfg, "grid"))
    senses = _section(cfg, "objectives")
    if len(senses) < 2:
        raise ValueError("[objectives] needs at least two objectives with 'min' or 'max'")
    checked: dict[str, Sense] = {}
    for o, sense in senses.items():
        o = current(o)  # 0.1's "GER_Tx/Ty" is GER_TxTy, with a DeprecationWarning
        if o not in OBJECTIVES:
            raise ValueError(f"[objectives]: unknown objective {shown(o)}{suggestion(o, OBJECTIVES)} "
                             f"(the objectives are {', '.join(OBJECTIVES)})")
        checked[o] = "min" if _choice(f"objectives.{o}", sense, ("min", "max")) == "min" else "max"
    return SweepConfig(samples, grid, checked, check_executor(_section(cfg, "executor")))


def load_config(path: str | Path) -> SweepConfig:
    """Reads and checks a sweep configuration: any failure is a ValueError naming the file and
    the key (a missing, empty, non-regular or > 1 MiB file, bad UTF-8 or TOML, and every bad
    section, key, type, shape, count or value)."""
    cfg, source = read_toml(path, "config file")
    try:
        return config_from_mapping(cfg)
    except (ValueError, TypeError) as e:
        raise ValueError(f"{source}: {e}") from None


def run_sweep(args: argparse.Namespace) -> int:
    """Runs ``planar2t sweep``; returns the exit status: 0, 2 on bad input (the config, the
    output folder, a results file of another sweep), 130 on Ctrl-C (the finished batches stay
    in the results file, and the same command resumes)."""
    results = Path(args.out) / "sweep-partial.jsonl"
    try:
        if args.out == "":
            raise ValueError("--out must name a directory, got ''")
        config = load_config(args.config)
        out = Path(args.out)
        try:
            out.mkdir(parents=True, exist_ok=True)
        except OSError as e:
            raise ValueError(f"--out {args.out!r}: cannot create the directory: {e.strerror or e}") from None
        objectives = list(DEFAULT_OBJECTIVES) + [o for o in config.senses if o not in DEFAULT_OBJECTIVES]
        t0 = time.perf_counter()
        with executor_from_config(config.executor) as ex:
            table = sweep(config.samples, config.grid, objectives, executor=ex,
                          chunksize=config.executor.get("chunksize"),
                          progress=not args.no_progress and not args.json, results_file=results)
        elapsed = time.perf_counter() - t0
        front = pareto_front(table, config.senses)
        proto = sweep([Design.paper()], config.grid, objectives)
        reference = {o: float(proto[o][0]) for o in config.senses}
        files = [out / f for f in ("table.csv", "table.json", "pareto.csv", "pareto.png")]
        try:
            write_csv(table, files[0])
            write_json(table, files[1])
            write_csv(select(table, front), files[2])
            pareto_figure(table, config.senses, front=front, reference=reference).savefig(files[3], dpi=120)
        except OSError as e:
            raise ValueError(f"cannot write {str(e.filename or out)!r}: {e.strerror or e}") from None
    except KeyboardInterrupt:
        saved, total = resume_state(results)
        note = (f"; {saved} of {total} batches saved in {str(results)!r}: run the same command "
                "again to resume" if total else " before the sweep began")
        return fail(args.json, "interrupted", f"interrupted{note}", code=130)
    except (ValueError, TypeError) as e:
        return fail(args.json, "bad_input", str(e))
    senses = config.senses
    feasible = int(np.count_nonzero(table["poses"] > 0))
    summary = {
        "designs": len(table["design"]),
        "feasible": feasible,
        "pareto": int(front.sum()),
        "seconds": elapsed,
        "objectives": dict(senses),
        "prototype": {k: (v if math.isfinite(v) else None) for k, v in reference.items()},
        "files": [str(f) for f in files],
    }
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print(f"designs   {summary['designs']} ({feasible} with a workspace) in {elapsed:.2f} s")
        print(f"pareto    {summary['pareto']} non-dominated for " +
              ", ".join(f"{k} ({v})" for k, v in senses.items()))
        print("prototype " + ", ".join(f"{k} = {v:.6g}" for k, v in reference.items()))
        print(f"wrote     {', '.join(str(f) for f in files)}")
    return 0


#: ``sweep --help``'s summary of the configuration (the module's docstring and
#: docs/exploration.md give the whole of it); its example is a valid configuration.
CONFIG_HELP = """\
configuration (TOML; sections, all optional but [parameters] and [objectives]):
  [sampling]     method = "grid" (default) or "lhs" with n = designs and seed (default 0)
  [parameters]   design parameters to vary: values = [...], or range = [low, high] with num
                 (grid); range = [low, high] (lhs)
  [constraints]  other parameters as expressions of those, e.g. L4 = "L2"
  [base]         keys of a design file for the rest (default: the paper's prototype)
  [grid]         each design's pose grid: step, x_anchor, y_anchor, y_max (mm; default 1,
                 0.5, 0, none)
  [objectives]   at least two columns of the Pareto front, each "min" or "max"
  [executor]     kind = "inprocess" (default), "processes" or "dask"; workers, chunksize;
                 dask: address and connect_timeout (s, default 5)

example:
  [parameters]
  L2 = { range = [90, 130], num = 5 }
  [constraints]
  L4 = "L2"
  [objectives]
  area_mm2 = "max"
  GEC_Tx = "min"
"""


def add_sweep_command(subparsers: Any) -> argparse.ArgumentParser:
    """Adds ``sweep CONFIG.toml --out DIR`` to a ``planar2t`` sub-parser set."""
    p = subparsers.add_parser("sweep", help="dimensional sweep with Pareto front (see docs/exploration.md)",
                              epilog=CONFIG_HELP, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("config", metavar="CONFIG.toml", help="sweep configuration (TOML; its format below)")
    p.add_argument("--out", required=True,
                   help="output directory (table, Pareto front, figure, partial results)")
    p.add_argument("--json", action="store_true", help="print a JSON summary")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=run_sweep)
    return p
