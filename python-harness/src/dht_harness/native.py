"""The native engine of studies: ``dht-master serve`` (crate master/, ``master/src/serve.rs``).

One ``dht-master serve`` process per Python process (so one per Dask worker process), started on the
first task and kept: it loads each FMU once and reuses its instances with fmi2Reset between tasks. A
request is one JSON line (FMU paths, start values, cycle, window, exchange order), the reply one JSON
line with the metrics document of ``dht-master run`` (the definitions of :mod:`dht_harness.metrics`,
equal to 1e-9; ``tests/test_native_master.py``) or the message of a failure.

A reply that does not come within the timeout, or a process that exits, fails the task with a
message (the process is killed and the next task starts a new one): never a hang.

The binary: ``$DHT_MASTER``, else ``dht-master`` in ``$CARGO_TARGET_DIR/release/``, in the
checkout's ``target/release/`` (after ``cargo build --release -p master``), or on ``PATH``.
"""

from __future__ import annotations

import atexit
import json
import os
import select
import shutil
import subprocess
import tempfile
import time
from pathlib import Path
from typing import Dict, List, Optional, Tuple

from .fmus import repo_root

ENV_MASTER = "DHT_MASTER"
#: the default time a task may take on the native engine [s]
TIMEOUT_DEFAULT_S = 120.0


class NativeError(RuntimeError):
    """The native engine did not answer (crash, timeout) or is not there."""


def search_path() -> List[Tuple[Path, str]]:
    """Candidate dht-master binaries, in order, with why each is looked at."""

    out = []
    env = os.environ.get(ENV_MASTER)
    if env:
        out.append((Path(env), f"${ENV_MASTER}"))
    target = os.environ.get("CARGO_TARGET_DIR")
    if target:
        out.append((Path(target) / "release" / "dht-master", "$CARGO_TARGET_DIR/release"))
    root = repo_root()
    if root is not None:
        out.append((root / "target" / "release" / "dht-master", "the checkout's target/release"))
    which = shutil.which("dht-master")
    if which:
        out.append((Path(which), "PATH"))
    return out


def find_master() -> Optional[str]:
    """The dht-master binary of :func:`search_path`, or None."""
    for p, _ in search_path():
        if p.is_file() and os.access(p, os.X_OK):
            return str(p.resolve())
    return None


def where_looked() -> str:
    return ", ".join(f"{p} ({why})" for p, why in search_path()) or "nowhere (no checkout, not on PATH)"


class Server:
    """One ``dht-master serve`` process."""

    def __init__(self, binary: str):
        self.binary = binary
        self.stderr = tempfile.TemporaryFile()
        try:
            self.proc = subprocess.Popen(
                [binary, "serve"], stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=self.stderr
            )
        except OSError as e:
            self.stderr.close()
            raise NativeError(f"cannot start {binary} serve: {e}") from None
        self.buf = b""

    def alive(self) -> bool:
        return self.proc.poll() is None

    def _stderr_tail(self) -> str:
        try:
            self.stderr.seek(0)
            text = self.stderr.read().decode(errors="replace").strip()
        except (OSError, ValueError):
            return ""
        return " | ".join(text.splitlines()[-5:])

    def request(self, doc: Dict[str, object], timeout_s: float) -> Dict[str, object]:
        """The reply to one request; NativeError on a crash or timeout (the process is then stopped)."""
        try:
            self.proc.stdin.write((json.dumps(doc) + "\n").encode())
            self.proc.stdin.flush()
        except (BrokenPipeError, OSError):
            raise self._died() from None
        fd = self.proc.stdout.fileno()
        deadline = time.monotonic() + timeout_s
        while b"\n" not in self.buf:
            left = deadline - time.monotonic()
            if left <= 0:
                self.close()
                raise NativeError(
                    f"dht-master serve gave no reply within {timeout_s:g} s (task timeout); process killed"
                )
            ready, _, _ = select.select([fd], [], [], left)
            if not ready:
                continue
            chunk = os.read(fd, 1 << 16)
            if not chunk:
                raise self._died()
            self.buf += chunk
        line, _, self.buf = self.buf.partition(b"\n")
        try:
            return json.loads(line)
        except ValueError:
            self.close()
            raise NativeError(f"dht-master serve replied with a line that is not JSON: {line[:200]!r}") from None

    def _died(self) -> NativeError:
        try:
            rc = self.proc.wait(5)
        except subprocess.TimeoutExpired:
            rc = None
        tail = self._stderr_tail()
        self.close()
        how = (
            f"exited with status {rc}"
            if rc is not None and rc >= 0
            else (f"was killed by signal {-rc}" if rc is not None else "stopped answering")
        )
        return NativeError(f"dht-master serve {how}" + (f": {tail}" if tail else ""))

    def close(self):
        if self.proc.poll() is None:
            try:
                self.proc.stdin.close()
                self.proc.wait(2)
            except (OSError, subprocess.TimeoutExpired):
                self.proc.kill()
                self.proc.wait()
        for f in (self.proc.stdout, self.stderr):
            try:
                f.close()
            except OSError:
                pass


_SERVERS: Dict[str, Server] = {}


def _close_all():
    for s in list(_SERVERS.values()):
        s.close()
    _SERVERS.clear()


atexit.register(_close_all)


def evaluate(binary: str, doc: Dict[str, object], timeout_s: float = TIMEOUT_DEFAULT_S) -> Dict[str, object]:
    """One request on this process's server of ``binary`` (started when needed, restarted after a crash)."""
    s = _SERVERS.get(binary)
    if s is None or not s.alive():
        if s is not None:
            s.close()
        s = _SERVERS[binary] = Server(binary)
    try:
        return s.request(doc, timeout_s)
    except NativeError:
        _SERVERS.pop(binary, None)
        raise
