"""Dask distributed: the client (a LocalCluster or a scheduler, TLS), progress, and the Runner that runs
batches of tasks through the cache."""

from __future__ import annotations

import contextlib
import logging
import os
import signal
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Dict, Optional, Sequence, Tuple

from ..report import outputs as report
from .cache import read_cache
from .checks import StudyError
from .engines import chunks, run_tasks, task_payload
from .model import Study, Task


def _dashboard(client) -> str:
    try:
        import bokeh  # noqa: F401  (distributed serves its dashboard only with bokeh installed)
    except ImportError:
        return "not served (pip install bokeh to serve it)"
    return client.dashboard_link or "not served"


def security(
    scheduler: Optional[str], ca_file: Optional[str] = None, cert: Optional[str] = None, key: Optional[str] = None
):
    """Dask's Security for a tls:// scheduler from certificate files (None: Dask's configuration,
    distributed.comm.tls.*); StudyError for options that do not fit."""
    given = {"--tls-ca-file": ca_file, "--tls-cert": cert, "--tls-key": key}
    if not any(given.values()):
        return None
    if not scheduler or not scheduler.startswith("tls://"):
        raise StudyError("--tls-ca-file / --tls-cert / --tls-key go with a --scheduler tls://HOST:PORT address")
    for opt, f in given.items():
        if f is None:
            raise StudyError(f"{opt} missing: a TLS connection needs --tls-ca-file, --tls-cert and --tls-key")
        if not os.path.isfile(f):
            raise StudyError(f"{opt} {f}: no such file")
    try:
        from distributed.security import Security
    except ImportError:
        raise StudyError(
            "a study needs Dask distributed (Python 3.10 or later): pip install 'dask[distributed]'"
        ) from None
    return Security(tls_ca_file=ca_file, tls_client_cert=cert, tls_client_key=key, require_encryption=True)


def connect(
    scheduler: Optional[str], workers: Optional[int], dashboard_address: str, verbose: bool = False, security_=None
):
    """(client, cluster or None): a LocalCluster on 127.0.0.1, or the existing scheduler (StudyError when it
    cannot be reached)."""
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise StudyError(
            "a study needs Dask distributed (Python 3.10 or later): pip install 'dask[distributed]'"
        ) from None
    if not verbose:  # distributed sets its loggers to INFO when imported: every scheduler and worker event
        logging.getLogger("distributed").setLevel(logging.WARNING)
    if scheduler:
        try:
            kw = {"security": security_} if security_ is not None else {}
            client = Client(scheduler, timeout="5s", **kw)
        except (OSError, TimeoutError, ValueError, TypeError) as e:
            raise StudyError(f"--scheduler {scheduler}: cannot reach the scheduler ({e})".replace("\n", " ")) from None
        return client, None
    n = workers or os.cpu_count() or 1
    # the worker processes start with SIGINT ignored (inherited): Ctrl-C in a terminal reaches the whole
    # process group, and only this process acts on it (it closes the cluster); the workers would each
    # print a traceback
    with _sigint_ignored():
        cluster = LocalCluster(
            n_workers=n,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=dashboard_address,
            silence_logs=logging.ERROR,
        )
    return Client(cluster), cluster


@contextlib.contextmanager
def _sigint_ignored():

    try:
        old = signal.signal(signal.SIGINT, signal.SIG_IGN)
    except ValueError:  # not the main thread
        old = None
    try:
        yield
    finally:
        if old is not None:
            signal.signal(signal.SIGINT, old)


class Counter:
    """Progress of a study on stderr: one line, rewritten on a terminal; every 10 % otherwise."""

    def __init__(self, total: int, enabled: bool, what: str = "study"):
        self.total, self.enabled, self.tty, self.what = total, enabled, sys.stderr.isatty(), what
        self.t0 = time.perf_counter()
        self.last = -1

    def __call__(self, done: int, failed: int, cached: int):
        if not self.enabled or not self.total:
            return
        n = done + cached
        text = (
            f"  {self.what}: {n}/{self.total} tasks ({cached} cached, {failed} failed) "
            f"{time.perf_counter() - self.t0:6.1f} s"
        )
        if self.tty:
            sys.stderr.write("\r" + text + ("\n" if n >= self.total else ""))
        elif 10 * n // self.total != self.last:
            self.last = 10 * n // self.total
            sys.stderr.write(text + "\n")
        sys.stderr.flush()


@dataclass(frozen=True)
class ClusterOptions:
    """Where and how the tasks run: an existing scheduler's address (else a LocalCluster of `workers`
    processes, one per core by default), the dashboard's address, progress and log output, Dask's
    Security for a tls:// scheduler."""

    scheduler: Optional[str] = None
    workers: Optional[int] = None
    dashboard_address: str = "127.0.0.1:8787"
    quiet: bool = False
    verbose: bool = False
    security: object = None


class Runner:
    """Runs tasks on one Dask client (started on first use, kept until :meth:`close`) with the cache of a
    folder; the study and the calibration (every generation) use the same one."""

    def __init__(self, cache: Path, cluster: ClusterOptions = ClusterOptions()):
        self.cache = cache
        self.cache.mkdir(exist_ok=True)
        self.opts = cluster
        self.quiet = cluster.quiet
        self.client = self.cluster = None
        self.info: Dict[str, object] = {"scheduler": cluster.scheduler or "LocalCluster", "workers": None}

    def _connect(self, name: str, n_tasks: int, n_todo: int, n_cached: int):
        if self.client is None:
            o = self.opts
            self.client, self.cluster = connect(o.scheduler, o.workers, o.dashboard_address, o.verbose, o.security)
            info = self.client.scheduler_info()
            self.info = {
                "scheduler": self.client.scheduler.address,
                "dashboard": _dashboard(self.client),
                "workers": len(info.get("workers", {})),
                "local_cluster": self.cluster is not None,
            }
            if not self.quiet:
                print(
                    f"dht-harness {name}: {n_tasks} task(s), {n_todo} to run, {n_cached} cached; scheduler "
                    f"{self.info['scheduler']} with {self.info['workers']} worker(s); dashboard "
                    f"{self.info['dashboard']}",
                    file=sys.stderr,
                )

    def results(self, study: Study, tasks: Sequence[Task], name: str = "study"):
        """(key -> result, keys taken from the cache, tasks run now, tasks failed now) for these tasks."""

        results: Dict[str, Dict[str, object]] = {}
        from_cache = set()
        todo: Dict[str, Task] = {}
        for t in tasks:
            if t.key in results or t.key in todo:
                continue
            r = read_cache(self.cache, t.key)
            if r is not None:
                results[t.key] = r
                from_cache.add(t.key)
            else:
                todo[t.key] = t
        n_cached = sum(1 for t in tasks if t.key in from_cache)
        done = failed = 0
        progress = Counter(len(tasks), not self.quiet, name)
        if todo:
            self._connect(name, len(tasks), len(todo), n_cached)
            keys = list(todo)
            futures = {
                self.client.submit(
                    run_tasks,
                    [task_payload(study, todo[k], str((self.cache / "states").resolve())) for k in chunk],
                    key=f"dht-tasks-{chunk[0]}-{len(chunk)}",
                    pure=False,
                ): chunk
                for chunk in chunks(keys, self.info.get("workers"))
            }
            per_key: Dict[str, int] = {}  # tasks of the same inputs share one run
            for t in tasks:
                per_key[t.key] = per_key.get(t.key, 0) + 1
            progress(0, 0, n_cached)
            try:
                done, failed = self._gather(futures, results, per_key, progress, n_cached, study)
            except KeyboardInterrupt:
                # Ctrl-C reaches the workers too: what the scheduler then says of the tasks it lost (keys it
                # could not gather from a worker that is gone) is no news to the user, who asked for it
                _quieten_distributed(logging.CRITICAL)
                raise
        return results, from_cache, done, failed

    def _gather(self, futures, results, per_key, progress, n_cached, study) -> Tuple[int, int]:
        """Collect the chunks as they finish, each result (or its chunk's failure) into the cache; (done, failed)."""
        from distributed import as_completed

        done = failed = 0
        for fut in as_completed(list(futures)):
            chunk = futures[fut]
            if fut.status == "finished":
                rs = fut.result()
            else:
                exc = fut.exception()
                rs = [
                    {
                        "key": k,
                        "status": "failed",
                        "message": f"{type(exc).__name__}: {exc}",
                        "events": [],
                        "paper_event": None,
                        "summary": None,
                        "engine": study.engine,
                    }
                    for k in chunk
                ]
            for k, r in zip(chunk, rs):
                report.write_json(r, str(self.cache / f"{k}.json"), indent=None)
                results[k] = r
                done += per_key[k]
                failed += per_key[k] if r["status"] == "failed" else 0
            progress(done, failed, n_cached)
            fut.release()
        return done, failed

    def close(self):
        # the shutdown's own warnings (a worker killed after an interrupted task) are no news to the user
        _quieten_distributed(logging.ERROR)
        if self.client is not None:
            self.client.close()
        if self.cluster is not None:
            self.cluster.close()
        self.client = self.cluster = None


def _quieten_distributed(level: int) -> None:
    """Let Dask's loggers (``distributed`` and those below it that have a level of their own) through only from
    ``level`` on, never lowering a level set before."""
    own = [
        n
        for n, lg in list(logging.root.manager.loggerDict.items())
        if n.startswith("distributed.") and isinstance(lg, logging.Logger) and lg.level != logging.NOTSET
    ]
    for name in ["distributed", *own]:
        logger = logging.getLogger(name)
        logger.setLevel(max(level, logger.getEffectiveLevel()))
