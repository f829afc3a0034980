"""Co-simulation master for DhtPlant.fmu and a controller FMU (FMI 2.0 or 3.0 Co-Simulation, through FMPy).

Connections are made by name (docs/interface.md): every controller input whose
name equals a plant output is fed from it, every plant input whose name equals
a controller output is fed from it; the master supplies only ``v_target``.

Step order at each communication point t_k = t_0 + k h (h = 10 ms, t_0 the start time):
read plant outputs at t_k -> set controller inputs (and v_target(t_k)) ->
controller doStep(t_k, h) -> read controller outputs -> set plant inputs ->
plant doStep(t_k, h).

Row k of the recording holds the plant outputs at t_k, v_target(t_k) and the
controller outputs computed from them at t_k (the commands applied over
[t_k, t_k + h]). Every output of both FMUs is recorded, so every connected
signal and the plant-only outputs (T_clutch, T_eng, T_isg, T_tm, energies...)
are in it.

Value references are batched: one fmi2Get/fmi2Set call per FMU, per type
(Real, Integer, Boolean) and per step, into ctypes arrays allocated once; the
raw fmi2 functions of the FMPy FMU2Slave object are called directly with those
arrays and every returned status is checked.

Windows: the plant starts at rest at the start time (0 by default), so a run
for a window [t_start, t_stop] simulates from 0 to t_stop and crops the record
to the window afterwards (:meth:`SimulationResult.crop`); metrics should be
computed on the whole record and then selected (``metrics.evaluate(...,
window=...)``).

FMU logging: ``log_categories`` (names of the FMUs' LogCategories, e.g.
``["logEvents", "logStatusError"]``) instantiates the FMUs with logging off and
then enables exactly those categories with fmi2SetDebugLogging;
``debug_logging=True`` is FMPy's switch (loggingOn at instantiate: every
category). Every message goes to Python ``logging`` (``dht_harness.fmu.plant``
/ ``.controller``), to ``log_sink(role, status, category, message)`` when given,
and is counted per category in :attr:`SimulationResult.fmu_log`.

After an FMU returned fmi2Error or fmi2Fatal it is only freed (fmi2FreeInstance),
never terminated: FMI 2.0 allows no fmi2Terminate in those states.

FMI 3.0 FMUs (fmiVersion="3.0" in the archive's modelDescription) run through the same
batches and step loop: :class:`Slave` loads them with FMPy's FMU3Slave and gives the loop
functions of the FMI 2.0 signatures (fmi3GetFloat64 and fmi3GetInt32 with nValues, the
Booleans converted between the row's C ints and fmi3Boolean, fmi3DoStep with its output
flags); the names in the messages are the fmi3 ones.
"""

from __future__ import annotations

import ctypes
import logging
import math
import os
import shutil
import tempfile
import time as _time
from collections import deque
from dataclasses import dataclass, field, replace
from functools import lru_cache
from typing import Callable, Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy.fmi3 import FMU3Slave, fmi3Boolean, fmi3Float64

try:  # FMPy's native proxy formats the variadic log message before it reaches Python
    from fmpy.logging import addLoggerProxy
except Exception:  # pragma: no cover - platform without the proxy library
    addLoggerProxy = None

from fmpy import calloc, free

from .metrics import DEFAULT_ROAD_LOAD

log = logging.getLogger("dht_harness.master")

STEP_S = 0.01
V_TARGET = "v_target"

_STATUS = ["OK", "Warning", "Discard", "Error", "Fatal", "Pending"]
# FMPy's setter of each exchange type, by FMI version
_SETTERS = {
    "fmi2": {"Real": "setReal", "Integer": "setInteger", "Boolean": "setBoolean"},
    "fmi3": {"Real": "setFloat64", "Integer": "setInt32", "Boolean": "setBoolean"},
}
_LEVEL = [logging.INFO, logging.WARNING, logging.WARNING, logging.ERROR, logging.CRITICAL, logging.INFO]

#: Candidate names of the plant's road-load parameters (first match wins).
ROAD_LOAD_NAMES = {
    "m": ("m", "m_veh", "m_vehicle", "mass", "vehicle_mass"),
    "Cd": ("Cd", "C_d", "cd", "c_d", "c_w", "Cd_air"),
    "A": ("A", "A_f", "A_front", "A_frontal", "A_veh", "area_front"),
    "f": ("f", "f_roll", "f_r", "fr", "f_rr", "c_roll", "mu_roll"),
    "rho": ("rho", "rho_air", "air_density"),
    "g": ("g", "g_grav", "gravity"),
}


class SimulationTimeout(RuntimeError):
    """The stepping loop ran longer than its wall-clock limit (``SimulationOptions.timeout_s``)."""


class FmuError(RuntimeError):
    """An FMU could not be loaded, refused a call or failed a step; carries its recent log messages."""

    def __init__(self, message: str, fmu: str = "", log_messages: Sequence[str] = ()):
        self.fmu = fmu
        self.log_messages = list(log_messages)
        text = message
        if self.log_messages:
            text += (
                "\n  last log messages of " + (fmu or "the FMU") + ":\n    " + "\n    ".join(self.log_messages[-15:])
            )
        super().__init__(text)


class ConnectionError_(FmuError):
    """The two FMUs cannot be connected by name."""


@lru_cache(maxsize=32)
def _read_md(path: str, mtime: float, size: int):
    md = read_model_description(path, validate=False)
    if md.fmiVersion == "3.0":
        # the exchange types under their FMI 2.0 names (Float64 Real, Int32 Integer), so that every
        # reader of v.type (connections, batches, start values, SSV checks) treats both versions alike
        for v in md.modelVariables:
            v.type = _FMI2_TYPE.get(v.type, v.type)
    return md


# FMI 3.0 variable types -> the FMI 2.0 exchange type the harness uses for them
_FMI2_TYPE = {"Float64": "Real", "Int32": "Integer"}
_FMI3_NAME = {"Real": "Float64", "Integer": "Int32"}


def model_description(path: str, role: str = "fmu"):
    """FMPy's model description of the FMU at ``path`` (read once per file version); FmuError when the
    file is missing or its modelDescription.xml cannot be read."""
    path = os.path.abspath(path)
    if not os.path.isfile(path):
        raise FmuError(f"FMU not found: {path}", role)
    st = os.stat(path)
    try:
        return _read_md(path, st.st_mtime, st.st_size)
    except Exception as e:
        raise FmuError(f"{path}: cannot read modelDescription.xml: {e}", role) from None


def check_roles(plant: str, plant_md, controllers: Sequence[str], ctrl_mds) -> None:
    """The roles from the model descriptions, before a run (FmuError naming the FMU in the wrong place): a
    plant outputs v_veh and does not read v_target; a controller reads v_target."""

    def reads_target(md):
        return any(v.name == "v_target" and v.causality == "input" for v in md.modelVariables)

    def outputs_speed(md):
        return any(v.name == "v_veh" and v.causality == "output" for v in md.modelVariables)

    name = os.path.basename
    if reads_target(plant_md):
        plant_given = [name(c) for c, md in zip(controllers, ctrl_mds) if outputs_speed(md)]
        raise FmuError(
            f"--plant {name(plant)}: {plant_md.modelName} reads v_target as a controller does; a plant outputs "
            "v_veh"
            + (f" (plant and controller swapped? --controller {plant_given[0]} is a plant)" if plant_given else ""),
            "plant",
        )
    if not outputs_speed(plant_md):
        raise FmuError(
            f"--plant {name(plant)}: {plant_md.modelName} has no output v_veh: not a plant of this interface"
        )
    for c, md in zip(controllers, ctrl_mds):
        if not reads_target(md):
            what = "; it outputs v_veh: the plant given as a controller?" if outputs_speed(md) else ""
            raise FmuError(f"--controller {name(c)}: {md.modelName} has no input v_target{what}", "controller")


def unit_of(v) -> str:
    """The unit of an FMPy ModelVariable (its own, else its declared type's; "" when none)."""
    u = getattr(v, "unit", None)
    if not u and getattr(v, "declaredType", None) is not None:
        u = getattr(v.declaredType, "unit", None)
    return u or ""


def check_log_categories(md, categories: Sequence[str], path: str = "") -> List[str]:
    """The categories, checked against the FMU's LogCategories (FmuError naming the valid ones)."""
    known = [c.name for c in getattr(md, "logCategories", []) or []]
    bad = [c for c in categories if c not in known]
    if bad:
        where = os.path.basename(path) if path else md.modelName
        raise FmuError(
            f"{where}: unknown log categor{'y' if len(bad) == 1 else 'ies'} {', '.join(bad)}; "
            f"the FMU declares {', '.join(known) if known else 'no LogCategories'}",
            md.modelName,
        )
    return list(categories)


_ctype = {"Real": ctypes.c_double, "Integer": ctypes.c_int, "Boolean": ctypes.c_int}
_nptype = {"Real": np.float64, "Integer": np.int32, "Boolean": np.int32}
TYPES = ("Real", "Integer", "Boolean")


#: prefix of the folders FMUs are unpacked into: ``dht-harness-fmu-<pid>-<random>`` in the temporary directory
UNPACK_PREFIX = "dht-harness-fmu-"
_unpack_swept = False


def _process_ended(pid: int) -> bool:
    """True only when no process ``pid`` runs (POSIX; elsewhere never known, so False)."""
    if os.name != "posix":
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    except OSError:
        return False
    return False


def remove_stale_unpacked(folder: str) -> None:
    """Remove the unpacked FMUs in ``folder`` of processes that ended without freeing them (a killed worker);
    the folders of live processes are never touched."""
    try:
        names = os.listdir(folder)
    except OSError:
        return
    for name in names:
        pid = name[len(UNPACK_PREFIX) :].split("-", 1)[0] if name.startswith(UNPACK_PREFIX) else ""
        if pid.isdigit() and int(pid) != os.getpid() and _process_ended(int(pid)):
            shutil.rmtree(os.path.join(folder, name), ignore_errors=True)


def unpack(path: str) -> str:
    """Unpack an FMU into a new folder of this process (removed by :meth:`FmuSlave.free`), after removing
    once per process what ended processes left behind."""
    global _unpack_swept
    if not _unpack_swept:
        _unpack_swept = True
        remove_stale_unpacked(tempfile.gettempdir())
    return extract(path, unzipdir=tempfile.mkdtemp(prefix=f"{UNPACK_PREFIX}{os.getpid()}-"))


# FMPy's native logger proxy keeps a single static target (the last callback registered), so all
# FMUs log through one Python function that routes each message by its componentEnvironment
# (a per-instance id given at instantiate) to the Slave it belongs to.
_SLAVES: Dict[int, Slave] = {}
_next_env = [1]


def _dispatch_log(env, instance_name, status, category, message):
    try:
        slave = _SLAVES.get(int(env)) if env else None
        if slave is not None:
            slave._logger(env, instance_name, status, category, message)
        else:
            name = instance_name.decode("utf-8", "replace") if instance_name else "fmu"
            msg = message.decode("utf-8", "replace") if message else ""
            logging.getLogger(f"dht_harness.fmu.{name}").log(
                _LEVEL[status] if 0 <= status < len(_LEVEL) else logging.ERROR, "%s", msg
            )
    except Exception:  # never let an exception cross into the FMU
        pass


_LOGGER_CALLBACK = fmi2CallbackLoggerTYPE(_dispatch_log)


class _Batch:
    """Value references and a value buffer (ctypes array with a NumPy view) for one type."""

    def __init__(self, typ: str, names: List[str], vrs: List[int]):
        self.typ = typ
        self.names = list(names)
        self.n = len(names)
        self.vr = (ctypes.c_uint * max(self.n, 1))(*vrs)
        self.buf = (_ctype[typ] * max(self.n, 1))()
        self.np = np.ctypeslib.as_array(self.buf)[: self.n]
        self.index = {nm: i for i, nm in enumerate(names)}


def _fmi3_integers(get32: Callable, set32: Callable, get64: Callable, set64: Callable, enumerations) -> Tuple:
    """get/set of Integer batches with (instance, vr, n, buffer of C ints): fmi3GetInt32 for the Int32
    variables and fmi3GetInt64 for those in ``enumerations`` (the Enumeration variables), each batch split
    once (by the address of its vr array) into the two kinds."""
    plans: Dict[int, object] = {}

    def plan(vr, n):
        key = ctypes.addressof(vr)
        if key not in plans:
            k64 = [i for i in range(n) if vr[i] in enumerations]
            k32 = [i for i in range(n) if vr[i] not in enumerations]
            plans[key] = None
            if k64:
                v32 = (ctypes.c_uint * max(len(k32), 1))(*[vr[i] for i in k32])
                v64 = (ctypes.c_uint * len(k64))(*[vr[i] for i in k64])
                plans[key] = (k32, v32, (ctypes.c_int32 * max(len(k32), 1))(), k64, v64, (ctypes.c_int64 * len(k64))())
        return plans[key]

    def get_int(c, vr, n, buf):
        p = plan(vr, n)
        if p is None:
            return get32(c, vr, n, buf, n)
        k32, vr32, b32, k64, vr64, b64 = p
        st = get32(c, vr32, len(k32), b32, len(k32)) if k32 else 0
        if st > 1:  # worse than fmi3Warning: the values are undefined
            return st
        st = max(st, get64(c, vr64, len(k64), b64, len(k64)))
        for j, i in enumerate(k32):
            buf[i] = b32[j]
        for j, i in enumerate(k64):
            buf[i] = b64[j]
        return st

    def set_int(c, vr, n, buf):
        p = plan(vr, n)
        if p is None:
            return set32(c, vr, n, buf, n)
        k32, vr32, b32, k64, vr64, b64 = p
        for j, i in enumerate(k32):
            b32[j] = buf[i]
        for j, i in enumerate(k64):
            b64[j] = buf[i]
        st = set32(c, vr32, len(k32), b32, len(k32)) if k32 else 0
        return st if st > 1 else max(st, set64(c, vr64, len(k64), b64, len(k64)))

    return get_int, set_int


def _fmi3_functions(raw: Callable, enumerations=frozenset()) -> Tuple[dict, dict, Callable]:
    """The FMI 3.0 functions of one FMU as the step loop calls FMI 2.0's: get/set by type with
    (instance, vr, n, buffer), the Booleans through a C bool buffer, the Integers through fmi3GetInt32
    and, for the value references in ``enumerations`` (the Enumeration variables), fmi3GetInt64
    (:func:`_fmi3_integers`), and doStep(instance, t, h, flag)."""
    f_get = {"Real": raw("fmi3GetFloat64"), "Integer": raw("fmi3GetInt32")}
    f_set = {"Real": raw("fmi3SetFloat64"), "Integer": raw("fmi3SetInt32")}
    get_b, set_b, step = raw("fmi3GetBoolean"), raw("fmi3SetBoolean"), raw("fmi3DoStep")
    get_int, set_int = _fmi3_integers(
        f_get["Integer"], f_set["Integer"], raw("fmi3GetInt64"), raw("fmi3SetInt64"), enumerations
    )

    def with_n(f):
        return lambda c, vr, n, buf: f(c, vr, n, buf, n)

    def get_bool(c, vr, n, buf):
        tmp = (ctypes.c_bool * max(n, 1))()
        st = get_b(c, vr, n, tmp, n)
        buf[:n] = tmp[:n]
        return st

    def set_bool(c, vr, n, buf):
        return set_b(c, vr, n, (ctypes.c_bool * max(n, 1))(*buf[:n]), n)

    flags = (fmi3Boolean(), fmi3Boolean(), fmi3Boolean(), fmi3Float64())
    refs = tuple(ctypes.byref(x) for x in flags)

    def do_step(c, t, h, no_set_prior):
        st = step(c, t, h, bool(no_set_prior), *refs)
        return st if st or not flags[2].value else 2  # an early return (never allowed) as fmi3Discard

    return (
        {"Real": with_n(f_get["Real"]), "Integer": get_int, "Boolean": get_bool},
        {"Real": with_n(f_set["Real"]), "Integer": set_int, "Boolean": set_bool},
        do_step,
    )


class Slave:
    """One FMI 2.0 or 3.0 Co-Simulation FMU loaded with FMPy: model description, instance, logger, raw
    calls (``fmi``: "fmi2" or "fmi3", the prefix of the function names in messages)."""

    def __init__(
        self,
        path: str,
        instance_name: str,
        debug_logging: bool = False,
        log_categories: Optional[Sequence[str]] = None,
        log_sink: Optional[Callable] = None,
    ):
        self.path = os.path.abspath(path)
        self.instance_name = instance_name
        self.messages: deque = deque(maxlen=200)
        self.log_sink = log_sink
        self.log_counts: Dict[str, int] = {}  # "category" (or "status" without one) -> messages
        self.last_status = 0  # worst status returned by a call so far
        self.log = logging.getLogger(f"dht_harness.fmu.{instance_name}")
        self.unzipdir = None
        self.fmu = None
        self.instantiated = False
        self.initialized = False
        self.md = model_description(self.path, instance_name)
        if self.md.fmiVersion not in ("2.0", "3.0"):
            raise FmuError(
                f"{self.path}: FMI version {self.md.fmiVersion}, this master runs FMI 2.0 and 3.0", instance_name
            )
        self.fmi = "fmi3" if self.md.fmiVersion == "3.0" else "fmi2"
        if self.md.coSimulation is None:
            raise FmuError(f"{self.path}: the FMU does not support Co-Simulation", instance_name)
        if log_categories:
            check_log_categories(self.md, log_categories, self.path)
        self.vars = {v.name: v for v in self.md.modelVariables}
        try:
            self.unzipdir = unpack(self.path)
            self.fmu = (FMU3Slave if self.fmi == "fmi3" else FMU2Slave)(
                guid=self.md.guid,
                unzipDirectory=self.unzipdir,
                modelIdentifier=self.md.coSimulation.modelIdentifier,
                instanceName=instance_name,
            )
        except Exception as e:
            self.free()
            raise FmuError(f"{self.path}: cannot load the FMU's binary: {e}", instance_name) from None
        fns = getattr(self.fmu, "_functions", {})
        raw = lambda name: fns.get(name) or getattr(self.fmu.dll, name)  # noqa: E731
        if self.fmi == "fmi3":
            enums = frozenset(v.valueReference for v in self.md.modelVariables if v.type == "Enumeration")
            self.f_get, self.f_set, self.f_doStep = _fmi3_functions(raw, enums)
            self._log3 = lambda env, status, category, message: self._logger(env, None, status, category, message)
            try:
                self.fmu.instantiate(loggingOn=debug_logging, logMessage=self._log3)
            except Exception as e:
                self.free()
                raise FmuError(
                    f"{self.path}: fmi3InstantiateCoSimulation failed: {e}", instance_name, self.messages
                ) from None
            self.instantiated = True
            if log_categories and not debug_logging:
                self.call("fmi3SetDebugLogging", self.fmu.setDebugLogging, True, list(log_categories))
            return
        self.f_get = {"Real": raw("fmi2GetReal"), "Integer": raw("fmi2GetInteger"), "Boolean": raw("fmi2GetBoolean")}
        self.f_set = {"Real": raw("fmi2SetReal"), "Integer": raw("fmi2SetInteger"), "Boolean": raw("fmi2SetBoolean")}
        self.f_doStep = raw("fmi2DoStep")
        # callbacks: keep references on self so ctypes does not collect them
        cb = fmi2CallbackFunctions()
        self.env_id = _next_env[0]
        _next_env[0] += 1
        _SLAVES[self.env_id] = self
        cb.logger = _LOGGER_CALLBACK
        cb.componentEnvironment = self.env_id
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        if addLoggerProxy is not None:
            addLoggerProxy(ctypes.byref(cb))
        self.callbacks = cb
        try:
            self.fmu.instantiate(callbacks=cb, loggingOn=debug_logging)
        except Exception as e:
            self.free()
            raise FmuError(f"{self.path}: fmi2Instantiate failed: {e}", instance_name, self.messages) from None
        self.instantiated = True
        if log_categories and not debug_logging:
            self.call("fmi2SetDebugLogging", self.fmu.setDebugLogging, True, list(log_categories))

    # -- logging
    def _logger(self, env, instance_name, status, category, message):
        try:
            msg = message.decode("utf-8", "replace") if message else ""
            cat = category.decode("utf-8", "replace") if category else ""
            st = _STATUS[status] if 0 <= status < len(_STATUS) else str(status)
            self.messages.append(f"[{st}] {cat}: {msg}" if cat else f"[{st}] {msg}")
            key = cat or st
            self.log_counts[key] = self.log_counts.get(key, 0) + 1
            self.log.log(
                _LEVEL[status] if 0 <= status < len(_LEVEL) else logging.ERROR, "%s%s", f"{cat}: " if cat else "", msg
            )
            if self.log_sink is not None:
                self.log_sink(self.instance_name, st, cat, msg)
        except Exception:  # never let an exception cross into the FMU
            pass

    def fail(self, what: str, status: int):
        self.last_status = max(self.last_status, int(status))
        st = _STATUS[status] if 0 <= status < len(_STATUS) else str(status)
        raise FmuError(
            f"{self.instance_name} ({os.path.basename(self.path)}): {what} returned {st}",
            self.instance_name,
            self.messages,
        )

    def check(self, what: str, status) -> None:
        if status is None:
            return
        status = int(status)
        if status == 0:
            return
        if status == 1:
            self.log.warning("%s returned Warning", what)
            return
        self.fail(what, status)

    def call(self, what: str, fn: Callable, *args):
        """Call an FMPy wrapper, turning its exceptions and statuses into FmuError."""
        try:
            res = fn(*args)
        except FmuError:
            raise
        except Exception as e:
            status = getattr(e, "status", None)
            if isinstance(status, int):  # FMPy's FMICallException: the status says it all
                self.fail(what, status)
            self.fail(f"{what} ({type(e).__name__}: {e})", 3)
        else:
            if isinstance(res, int):
                self.check(what, res)
            return res

    # -- variables
    def names(self, causality: str) -> List[str]:
        return [v.name for v in self.md.modelVariables if v.causality == causality]

    def batch(self, typ: str, names: Sequence[str]) -> _Batch:
        return _Batch(typ, list(names), [self.vars[n].valueReference for n in names])

    def by_type(self, names: Sequence[str]) -> Dict[str, List[str]]:
        out = {t: [] for t in TYPES}
        for n in names:
            typ = self.vars[n].type
            if typ == "Enumeration":
                typ = "Integer"
            if typ not in out:
                raise FmuError(f"{self.instance_name}: variable {n} has unsupported type {typ}", self.instance_name)
            out[typ].append(n)
        return out

    def set_start_values(self, values: Mapping[str, object]) -> None:
        """Set start values by name (before initialization): parameters and inputs."""
        for name, value in values.items():
            v = self.vars.get(name)
            if v is None:
                raise FmuError(
                    f"{self.instance_name}: no variable named {name!r} in {os.path.basename(self.path)}",
                    self.instance_name,
                )
            if v.causality not in ("parameter", "input") and v.variability != "tunable":
                raise FmuError(
                    f"{self.instance_name}: {name} has causality {v.causality}; only parameters "
                    f"and inputs can be given start values",
                    self.instance_name,
                )
            typ = "Integer" if v.type == "Enumeration" else v.type
            x = self._typed(v, typ, value)
            fn = "setInt64" if self.fmi == "fmi3" and v.type == "Enumeration" else _SETTERS[self.fmi][typ]
            self.call(f"{self.fmi}{fn[0].upper()}{fn[1:]}({name})", getattr(self.fmu, fn), [v.valueReference], [x])

    def _typed(self, v, typ: str, value):
        """``value`` as the type of ``v``: a Real a number, an Integer a whole number of 32 bits (1.5 is
        refused, not truncated; 2.0 is 2), a Boolean true/false or 1/0; otherwise an FmuError naming it."""

        def bad(what):
            return FmuError(f"{self.instance_name}: {v.causality} {v.name}: {value!r} is {what}", self.instance_name)

        if typ == "Boolean":
            if isinstance(value, bool):
                return value
            text = str(value).strip().lower()
            if text in ("true", "1"):
                return True
            if text in ("false", "0"):
                return False
            raise bad("not a Boolean (true, false, 1 or 0)")
        if isinstance(value, bool):
            raise bad(f"not a number (the variable is {typ})")
        try:
            x = float(value)
        except (TypeError, ValueError):
            raise bad(f"not a number (the variable is {typ})") from None
        if typ == "Real":
            return x
        if typ != "Integer":
            raise FmuError(f"{self.instance_name}: cannot set {v.name} of type {v.type}", self.instance_name)
        if not (math.isfinite(x) and x.is_integer()):
            raise bad("not an integer (the variable is an Integer)")
        if not -(2**31) <= x <= 2**31 - 1:
            raise bad("outside the range of a 32-bit Integer")
        return int(x)

    def start_value(self, name: str, overrides: Optional[Mapping[str, object]] = None):
        if overrides and name in overrides:
            return overrides[name]
        v = self.vars.get(name)
        if v is None or v.start is None:
            return None
        try:
            return float(v.start)
        except (TypeError, ValueError):
            return v.start

    # -- FMU states (FMPy spells the FMI 2.0 and 3.0 functions differently)
    def serialized_state(self) -> bytes:
        """The current FMU state, serialized (the state taken for it freed again)."""
        v3 = self.fmi == "fmi3"
        st = (self.fmu.getFMUState if v3 else self.fmu.getFMUstate)()
        try:
            return bytes((self.fmu.serializeFMUState if v3 else self.fmu.serializeFMUstate)(st))
        finally:
            (self.fmu.freeFMUState if v3 else self.fmu.freeFMUstate)(st)

    def restore_state(self, blob: bytes) -> None:
        """Set the FMU state serialized in ``blob``; the instance counts as initialized."""
        v3 = self.fmi == "fmi3"
        st = (self.fmu.deserializeFMUState if v3 else self.fmu.deSerializeFMUstate)(blob)
        try:
            (self.fmu.setFMUState if v3 else self.fmu.setFMUstate)(st)
        finally:
            (self.fmu.freeFMUState if v3 else self.fmu.freeFMUstate)(st)
        self.initialized = True

    # -- lifecycle
    def initialize(self, start_time: float, stop_time: Optional[float], params: Mapping[str, object]):
        if self.fmi == "fmi3":  # no fmi3SetupExperiment: the times go to fmi3EnterInitializationMode
            if params:
                self.set_start_values(params)
            enter = self.fmu.enterInitializationMode
            self.call("fmi3EnterInitializationMode", enter, None, start_time, stop_time)
        else:
            self.call("fmi2SetupExperiment", self.fmu.setupExperiment, None, start_time, stop_time)
            if params:
                self.set_start_values(params)
            self.call("fmi2EnterInitializationMode", self.fmu.enterInitializationMode)
        self.call(f"{self.fmi}ExitInitializationMode", self.fmu.exitInitializationMode)
        self.initialized = True

    def free(self):
        if self.fmu is not None and self.instantiated:
            # fmi2Terminate is not allowed after fmi2Error / fmi2Fatal (FMI 2.0 state machine):
            # such an instance is only freed
            if self.last_status >= 4:
                # fmi2Fatal: no further call of any kind is allowed, not even fmi2FreeInstance
                self.log.debug("not freed: the FMU returned fmi2Fatal")
                self.instantiated = self.initialized = False
            elif self.initialized and self.last_status < 3:
                try:
                    st = self.fmu.terminate()
                    if st not in (0, 1, None):
                        self.log.error("fmi2Terminate returned %s", st)
                except Exception as e:
                    self.log.error("fmi2Terminate failed: %s", e)
            if self.instantiated:
                try:
                    self.fmu.freeInstance()
                except Exception as e:
                    self.log.error("fmi2FreeInstance failed: %s", e)
            self.instantiated = self.initialized = False
        if self.unzipdir:
            shutil.rmtree(self.unzipdir, ignore_errors=True)
            self.unzipdir = None
        _SLAVES.pop(getattr(self, "env_id", None), None)


@dataclass
class Connection:
    name: str
    typ: str
    source: str  # "plant", "controller" or "master"
    target: str


@dataclass
class SimulationResult:
    data: np.ndarray  # structured array, one row per communication step
    h: float
    plant_path: str
    controller_path: str
    connections: List[Connection]
    road_load: Dict[str, float]
    road_load_source: Dict[str, str]
    elapsed_s: float  # wall time of the stepping loop
    setup_s: float  # wall time to load, instantiate and initialize
    plant_params: Dict[str, object] = field(default_factory=dict)
    controller_params: Dict[str, object] = field(default_factory=dict)
    controller_name: str = ""
    plant_start: Dict[str, object] = field(default_factory=dict)  # plant parameter values used (start or override)
    window: Optional[Tuple[float, float]] = None
    elapsed_cpu_s: float = 0.0  # CPU time of the calling thread in the stepping loop
    t_start: float = 0.0  # start time of the co-simulation (plant at rest)
    plant_model: str = ""  # modelName of each FMU
    controller_model: str = ""
    plant_guid: str = ""
    controller_guid: str = ""
    log_categories: Optional[Dict[str, Optional[List[str]]]] = None  # role -> enabled categories (None: off)
    fmu_log: Dict[str, Dict[str, int]] = field(default_factory=dict)  # role -> category -> messages
    units: Dict[str, str] = field(default_factory=dict)  # column of data -> unit ("" when none)

    @property
    def name(self) -> str:
        return self.controller_name

    def crop(self, t_start: float, t_stop: float) -> SimulationResult:
        t = self.data["time"]
        sel = (t >= t_start - 1e-9) & (t <= t_stop + 1e-9)
        r = SimulationResult(**{**self.__dict__})
        r.data = self.data[sel]
        r.window = (t_start, t_stop)
        return r


def connect_by_name(plant: Slave, ctrl: Slave) -> Tuple[List[Connection], List[str]]:
    """The connection rule of docs/interface.md; returns the connections and warnings."""
    p_out, p_in = plant.names("output"), plant.names("input")
    c_out, c_in = ctrl.names("output"), ctrl.names("input")
    conns, warnings = [], []
    if V_TARGET not in c_in:
        raise ConnectionError_(
            f"{os.path.basename(ctrl.path)} has no input {V_TARGET!r}; it cannot follow a cycle", ctrl.instance_name
        )
    for n in c_in:
        if n == V_TARGET:
            conns.append(Connection(n, ctrl.vars[n].type, "master", "controller"))
        elif n in p_out:
            conns.append(Connection(n, ctrl.vars[n].type, "plant", "controller"))
            if n == "T_clutch":
                warnings.append("the controller reads T_clutch, which the contract reserves for evaluation")
        else:
            warnings.append(f"controller input {n} has no plant output of that name; it keeps its start value")
    for n in p_in:
        if n in c_out:
            conns.append(Connection(n, plant.vars[n].type, "controller", "plant"))
        else:
            warnings.append(f"plant input {n} has no controller output of that name; it keeps its start value")
    for c in conns:
        src = plant if c.source == "plant" else ctrl if c.source == "controller" else None
        dst = ctrl if c.target == "controller" else plant
        if src is not None:
            ts, td = src.vars[c.name].type, dst.vars[c.name].type
            norm = lambda x: "Integer" if x == "Enumeration" else x  # noqa: E731
            if norm(ts) != norm(td):
                raise ConnectionError_(f"type mismatch on {c.name}: {c.source} {ts} -> {c.target} {td}")
    return conns, warnings


def resolve_road_load(plant: Slave, overrides: Optional[Mapping[str, object]] = None):
    """Road-load parameters from the plant's start values (and overrides); defaults where the plant has none."""
    values, source = {}, {}
    for key, candidates in ROAD_LOAD_NAMES.items():
        for cand in candidates:
            v = plant.vars.get(cand)
            if v is not None and v.causality == "parameter" and v.type == "Real":
                val = plant.start_value(cand, overrides)
                if val is not None:
                    values[key] = float(val)
                    source[key] = f"plant parameter {cand}" + (" (override)" if overrides and cand in overrides else "")
                    break
        else:
            values[key] = DEFAULT_ROAD_LOAD[key]
            source[key] = "default (not a plant parameter)"
    return values, source


@dataclass
class SimulationOptions:
    """The experiment of :func:`simulate` besides the two FMUs, the cycle and the stop time.

    h: communication step [s]. plant_params / controller_params: start values by name, set before
    initialization. progress(k, n, t): called about 200 times during the run. debug_logging,
    log_categories (a list for both FMUs or a mapping {"plant": [...], "controller": [...]}),
    log_sink: see the module's documentation. t_start: start of the co-simulation [s]; the plant
    starts there at rest.

    timeout_s: wall-clock limit of the stepping loop [s] (None: none); checked between chunks of
    about 1/200 of the steps, so a run that is merely slow stops with :class:`SimulationTimeout`
    (a call that hangs inside an FMU is not interrupted).

    jacobi: exchange values Jacobi-style, as FMPy's ``simulate_ssp`` does: at each communication
    point both FMUs are set from the outputs read after the previous step and then both step, so
    the plant applies the controller's commands one step late. The controller gets v_target(t_k)
    at the step from t_k in both orders: the trace is a source known at every instant, so a Jacobi
    master samples it at the communication point like every other signal (what DhtDriveCycle.fmu
    outputs after its step to t_k, docs/design.md section 2). The default (False) is Gauss-Seidel:
    controller first, then the plant on the commands just computed.
    """

    h: float = STEP_S
    plant_params: Optional[Mapping[str, object]] = None
    controller_params: Optional[Mapping[str, object]] = None
    progress: Optional[Callable[[int, int, float], None]] = None
    debug_logging: bool = False
    jacobi: bool = False
    t_start: float = 0.0
    log_categories: object = None
    log_sink: Optional[Callable[[str, str, str, str], None]] = None
    timeout_s: Optional[float] = None

    @classmethod
    def of(cls, options: Optional[SimulationOptions] = None, **kw) -> SimulationOptions:
        """``options`` (default: the defaults) with the fields given as keywords replaced."""
        if options is not None and not isinstance(options, cls):
            raise TypeError(
                f"options must be a SimulationOptions, not {type(options).__name__} (give h, ... by keyword)"
            )
        return replace(options or cls(), **kw)

    def steps(self, t_stop: float) -> int:
        """The number of communication steps from t_start to t_stop (ValueError when there is none)."""
        if not self.h > 0:
            raise ValueError(f"step size {self.h} s: must be > 0")
        n = int(round((t_stop - self.t_start) / self.h))
        if n <= 0:
            raise ValueError(f"start time {self.t_start} s to stop time {t_stop} s gives no step of {self.h} s")
        return n

    def categories(self) -> Dict[str, Optional[List[str]]]:
        """The log categories per role ("plant", "controller"); None where logging stays off."""
        cats = self.log_categories
        if not isinstance(cats, Mapping):
            cats = {"plant": cats, "controller": cats}
        return {k: list(v) if v else None for k, v in cats.items()}


@dataclass
class Exchange:
    """The batched value exchange of one communication step, as the step loop calls it.

    p_gets, c_sets, c_gets, p_sets: the plant output reads, the controller input writes, the
    controller output reads and the plant input writes, each a list of (raw fmi2Get/fmi2Set
    function, value reference array, length, value buffer), one per type. row: the row buffer
    the batches read and write; ``row[0]`` is v_target. what: id of each function -> its fmi2
    name, for the messages of a status other than OK. pattern: the vector lengths per direction
    and type. The remaining fields are the row's layout, which the result builder reads.
    """

    p_gets: list
    c_sets: list
    c_gets: list
    p_sets: list
    row: ctypes.Array
    what: Dict[int, str] = field(default_factory=dict)
    pattern: Dict[str, Dict[str, int]] = field(default_factory=dict)
    plant: Optional[Slave] = None
    ctrl: Optional[Slave] = None
    p_out: Dict[str, List[str]] = field(default_factory=dict)  # outputs by type, model description order
    c_out: Dict[str, List[str]] = field(default_factory=dict)
    fetch: Dict[str, Dict[str, List[str]]] = field(default_factory=dict)  # role -> type -> fetch order
    offset: Dict[Tuple[str, str], int] = field(default_factory=dict)  # (role, type) -> first index in the row
    n_real: int = 0  # Reals of the row (doubles), then n_int C ints
    n_int: int = 0


def _lead(names: List[str], first: List[str]) -> List[str]:
    """``names`` reordered so that those in ``first`` come first, in the order of ``first``."""
    return [x for x in first if x in names] + [x for x in names if x not in first]


def plan_exchange(plant: Slave, ctrl: Slave, conns: Sequence[Connection]) -> Exchange:
    """The batches, one fmi2Get/fmi2Set per FMU, type and step: all plant outputs (read), v_target
    and the connected controller inputs (write), all controller outputs (read), the connected plant
    inputs (write).

    Nothing is copied between the FMUs: every batch reads or writes a slice of one row buffer, and
    the outputs are fetched in an order that puts each connected signal where the receiving FMU's
    batch reads it (the plant outputs that feed the controller first, in the controller's order,
    right behind v_target; the controller outputs that feed the plant first, in the plant's order).
    The row buffer is recorded with one copy per step (:class:`Recorder`)."""
    p_out = plant.by_type(plant.names("output"))
    c_out = ctrl.by_type(ctrl.names("output"))
    c_in = ctrl.by_type([c.name for c in conns if c.target == "controller"])
    p_in = plant.by_type([c.name for c in conns if c.target == "plant"])
    if V_TARGET not in c_in["Real"]:
        raise ConnectionError_(f"{os.path.basename(ctrl.path)}: input {V_TARGET!r} is not a Real", ctrl.instance_name)
    to_c = {t: [nm for nm in c_in[t] if nm != V_TARGET] for t in TYPES}
    po = {t: _lead(p_out[t], to_c[t]) for t in TYPES}  # plant outputs, fetch order
    co = {t: _lead(c_out[t], p_in[t]) for t in TYPES}  # controller outputs, fetch order
    for t in TYPES:  # guaranteed by connect_by_name (same names, same types)
        assert po[t][: len(to_c[t])] == to_c[t] and co[t][: len(p_in[t])] == p_in[t]
    # Row: Reals [v_target | plant outputs | controller outputs], then C ints (Integers and
    # Booleans) [plant Integers | plant Booleans | controller Integers | controller Booleans]
    off = {("plant", "Real"): 1, ("controller", "Real"): 1 + len(po["Real"])}
    nr = 1 + len(po["Real"]) + len(co["Real"])
    ni = 0
    for who, b in (("plant", po), ("controller", co)):
        for t in ("Integer", "Boolean"):
            off[who, t] = ni
            ni += len(b[t])
    row = (ctypes.c_double * (nr + (ni + 1) // 2))()

    def batch(s, fn, t, names, start):
        vr = (ctypes.c_uint * len(names))(*[s.vars[x].valueReference for x in names])
        byte = start * 8 if t == "Real" else 8 * nr + start * 4
        return fn[t], vr, len(names), (_ctype[t] * len(names)).from_buffer(row, byte)

    ex = Exchange(
        p_gets=[batch(plant, plant.f_get, t, po[t], off["plant", t]) for t in TYPES if po[t]],
        c_sets=[
            batch(ctrl, ctrl.f_set, t, [V_TARGET] + to_c[t], 0)
            if t == "Real"
            else batch(ctrl, ctrl.f_set, t, to_c[t], off["plant", t])
            for t in TYPES
            if c_in[t]
        ],
        c_gets=[batch(ctrl, ctrl.f_get, t, co[t], off["controller", t]) for t in TYPES if co[t]],
        p_sets=[batch(plant, plant.f_set, t, p_in[t], off["controller", t]) for t in TYPES if p_in[t]],
        row=row,
        pattern={
            d: {t: len(b[t]) for t in TYPES if b[t]}
            for d, b in (("plant_get", po), ("controller_set", c_in), ("controller_get", co), ("plant_set", p_in))
        },
        plant=plant,
        ctrl=ctrl,
        p_out=p_out,
        c_out=c_out,
        fetch={"plant": po, "controller": co},
        offset=off,
        n_real=nr,
        n_int=ni,
    )
    for s in (plant, ctrl):  # the call's name for a status message (looked up only when a status is not OK)
        for t in TYPES:
            c_type = _FMI3_NAME.get(t, t) if s.fmi == "fmi3" else t
            ex.what[id(s.f_get[t])] = f"{s.fmi}Get{c_type}"
            ex.what[id(s.f_set[t])] = f"{s.fmi}Set{c_type}"
    return ex


def communication_points(t_start: float, h: float, n: int) -> List[float]:
    """The n communication points passed to the FMUs, accumulated as t_k = t_(k-1) + h, the way the
    FMUs advance their own time, so currentCommunicationPoint always equals the end of the last step."""
    points, acc = [], float(t_start)
    for _ in range(n):
        points.append(acc)
        acc += h
    return points


class Input:
    """The master's input v_target at the n communication points from t_start (FMPy's Input).

    points: the communication points passed to the FMUs (:func:`communication_points`); times: the
    recorded time axis (the same to 1e-9 s, rounded); values: v_target(t_k) at each step, in both
    exchange orders (docs/design.md section 2); as a list in ``list``."""

    def __init__(self, v_target: Callable, t_start: float, h: float, n: int):
        self.points = communication_points(t_start, h, n)
        self.times = np.round(t_start + np.arange(n) * h, 9)
        self.values = np.asarray(v_target(self.times), dtype=float)
        self.list = self.values.tolist()


class Recorder:
    """n rows of the exchange's row buffer, one copy per step: row k at bytes [k size, (k + 1) size)."""

    def __init__(self, row: ctypes.Array, n: int):
        self.n = n
        self.size = ctypes.sizeof(row)
        self.buf = np.empty(n * self.size, dtype=np.uint8)
        self.view = memoryview(self.buf)
        self.row_view = memoryview(row).cast("B")

    def reals(self, n_real: int) -> np.ndarray:
        """The Reals of every row, (n, n_real)."""
        return np.ndarray((self.n, n_real), np.float64, buffer=self.buf, strides=(self.size, 8))

    def ints(self, n_real: int, n_int: int) -> np.ndarray:
        """The C ints (Integers and Booleans) of every row, (n, n_int)."""
        return np.ndarray((self.n, n_int), np.int32, buffer=self.buf, offset=8 * n_real, strides=(self.size, 4))


def _run_steps(plant: Slave, ctrl: Slave, ex: Exchange, points, values, h: float, jacobi: bool, rec, o: int) -> int:
    """Steps at the given communication points with the given v_target values; each step's row goes
    to ``rec`` (a Recorder's view, from byte ``o``) unless it is None. Returns the next byte."""
    p_gets, c_sets, c_gets, p_sets, row, what = ex.p_gets, ex.c_sets, ex.c_gets, ex.p_sets, ex.row, ex.what
    pc, cc = plant.fmu.component, ctrl.fmu.component
    p_step, c_step = plant.f_doStep, ctrl.f_doStep
    row_view = memoryview(row).cast("B")
    sz = len(row_view)
    for tk, vk in zip(points, values):
        for f, vr, m, buf in p_gets:
            if st := f(pc, vr, m, buf):
                plant.check(f"{what.get(id(f), 'fmi2Get')} at t = {tk:.2f} s", st)
        row[0] = vk
        for f, vr, m, buf in c_sets:
            if st := f(cc, vr, m, buf):
                ctrl.check(f"{what.get(id(f), 'fmi2Set')} at t = {tk:.2f} s", st)
        if not jacobi and (st := c_step(cc, tk, h, 1)):
            ctrl.check(f"{ctrl.fmi}DoStep(t = {tk:.2f} s, h = {h} s)", st)
        for f, vr, m, buf in c_gets:
            if st := f(cc, vr, m, buf):
                ctrl.check(f"{what.get(id(f), 'fmi2Get')} at t = {tk:.2f} s", st)
        for f, vr, m, buf in p_sets:
            if st := f(pc, vr, m, buf):
                plant.check(f"{what.get(id(f), 'fmi2Set')} at t = {tk:.2f} s", st)
        if jacobi and (st := c_step(cc, tk, h, 1)):
            ctrl.check(f"{ctrl.fmi}DoStep(t = {tk:.2f} s, h = {h} s)", st)
        if st := p_step(pc, tk, h, 1):
            plant.check(f"{plant.fmi}DoStep(t = {tk:.2f} s, h = {h} s)", st)
        if rec is not None:
            rec[o : o + sz] = row_view
            o += sz
    return o


def step_loop(
    plant: Slave,
    ctrl: Slave,
    ex: Exchange,
    points: Sequence[float],
    values: Sequence[float],
    h: float,
    jacobi: bool = False,
    recorder: Optional[Recorder] = None,
    progress: Optional[Callable[[int, int, float], None]] = None,
    timeout_s: Optional[float] = None,
) -> Tuple[float, float]:
    """The co-simulation's stepping loop over the communication points (FMPy's simulateCS loop).

    Each step (module documentation): read the plant outputs -> set v_target (``values``) and the
    controller inputs -> controller doStep -> read the controller outputs -> set the plant inputs
    -> plant doStep; with ``jacobi`` the controller steps after the plant inputs are set. Every
    status other than OK goes through the FMU's ``check`` (a warning is logged, an error raises
    FmuError). The row goes to ``recorder`` when given; ``progress(k, n, t)`` is called about 200
    times; past ``timeout_s`` [s] of wall time the loop stops with :class:`SimulationTimeout`
    (checked as often). Returns the wall time and the thread's CPU time of the loop [s]."""
    n = len(points)
    chunk = max(1, n // 200) if progress is not None or timeout_s is not None else max(n, 1)
    rec = recorder.view if recorder is not None else None
    o = 0
    c0 = _time.thread_time()
    t0 = _time.perf_counter()
    for k0 in range(0, n, chunk):
        if progress is not None:
            progress(k0, n, points[k0])
        if timeout_s is not None and _time.perf_counter() - t0 > timeout_s:
            raise SimulationTimeout(
                f"co-simulation stopped after its time limit of {timeout_s:g} s, at t = {points[k0]:.2f} s "
                f"of {points[0]:g}..{points[-1] + h:g} s"
            )
        o = _run_steps(plant, ctrl, ex, points[k0 : k0 + chunk], values[k0 : k0 + chunk], h, jacobi, rec, o)
    return _time.perf_counter() - t0, _time.thread_time() - c0


def record_table(ex: Exchange, recorder: Recorder, inp: Input) -> Tuple[np.ndarray, Dict[str, str]]:
    """The recording as a structured array and the unit of each column ("" when none). Columns in
    the model descriptions' order: time, v_target, plant Reals, controller Reals, plant Integers,
    plant Booleans, controller Integers, controller Booleans; a controller output with the name of
    a plant output is ``controller.<name>``."""
    rec_r = recorder.reals(ex.n_real)
    rec_i = recorder.ints(ex.n_real, ex.n_int)
    pos = {}
    for who, fetch in ex.fetch.items():
        for t in TYPES:
            for i, nm in enumerate(fetch[t]):
                pos[who, nm] = ex.offset[who, t] + i
    real_cols = [("plant", nm) for nm in ex.p_out["Real"]] + [("controller", nm) for nm in ex.c_out["Real"]]
    int_cols = [("plant", nm) for nm in ex.p_out["Integer"] + ex.p_out["Boolean"]] + [
        ("controller", nm) for nm in ex.c_out["Integer"] + ex.c_out["Boolean"]
    ]
    dtype = [("time", np.float64), (V_TARGET, np.float64)]
    seen = {"time", V_TARGET}
    units = {"time": "s", V_TARGET: unit_of(ex.ctrl.vars[V_TARGET])}
    fields = []
    for cols, arr, typ in ((real_cols, rec_r, np.float64), (int_cols, rec_i, np.int32)):
        for who, nm in cols:
            key = nm if nm not in seen else f"controller.{nm}"
            seen.add(key)
            units[key] = unit_of((ex.plant if who == "plant" else ex.ctrl).vars[nm])
            dtype.append((key, typ))
            fields.append((key, arr, pos[who, nm]))
    data = np.empty(recorder.n, dtype=dtype)
    data["time"] = inp.times
    data[V_TARGET] = inp.values
    for key, arr, i in fields:
        data[key] = arr[:, i]
    return data, units


def simulate(
    plant_path: str,
    controller_path: str,
    v_target: Callable,
    t_stop: float,
    options: Optional[SimulationOptions] = None,
    **kw,
) -> SimulationResult:
    """Co-simulate plant and controller from t_start (default 0) to t_stop with step h.

    options: a :class:`SimulationOptions`; its fields may also be given as keywords (h=...,
    plant_params=..., controller_params=..., progress=..., debug_logging=..., jacobi=...,
    t_start=..., log_categories=..., log_sink=..., timeout_s=...), which replace those of ``options``.
    The run: :func:`plan_exchange`, :class:`Input`, :func:`step_loop` into a :class:`Recorder`,
    :func:`record_table`.

    v_target: function of time (array) -> m/s, e.g. ``Cycle.v_target``.
    The plant starts at rest at t_start (its own rule; fmi2SetupExperiment passes t_start);
    for a window use ``simulate(..., t_stop=window[1]).crop(*window)`` (compute metrics first).
    """
    opt = SimulationOptions.of(options, **kw)
    n = opt.steps(t_stop)
    plant_params = dict(opt.plant_params or {})
    controller_params = dict(opt.controller_params or {})
    cats = opt.categories()
    t_setup = _time.perf_counter()
    slaves: List[Slave] = []
    try:
        plant = Slave(plant_path, "plant", opt.debug_logging, cats.get("plant"), opt.log_sink)
        slaves.append(plant)
        ctrl = Slave(controller_path, "controller", opt.debug_logging, cats.get("controller"), opt.log_sink)
        slaves.append(ctrl)
        conns, warnings = connect_by_name(plant, ctrl)
        for w in warnings:
            log.warning(w)
        road, road_src = resolve_road_load(plant, plant_params)
        plant_start = {nm: plant.start_value(nm, plant_params) for nm in plant.names("parameter")}
        ex = plan_exchange(plant, ctrl, conns)
        plant.initialize(opt.t_start, t_stop, plant_params)
        ctrl.initialize(opt.t_start, t_stop, controller_params)
        setup_s = _time.perf_counter() - t_setup
        inp = Input(v_target, opt.t_start, opt.h, n)
        recorder = Recorder(ex.row, n)
        elapsed, elapsed_cpu = step_loop(
            plant, ctrl, ex, inp.points, inp.list, opt.h, opt.jacobi, recorder, opt.progress, opt.timeout_s
        )
        if opt.progress is not None:
            opt.progress(n, n, opt.t_start + n * opt.h)
    finally:
        for s in reversed(slaves):
            s.free()
    data, units = record_table(ex, recorder, inp)
    return SimulationResult(
        data=data,
        h=opt.h,
        plant_path=os.path.abspath(plant_path),
        controller_path=os.path.abspath(controller_path),
        connections=conns,
        road_load=road,
        road_load_source=road_src,
        elapsed_s=elapsed,
        setup_s=setup_s,
        plant_params=plant_params,
        controller_params=controller_params,
        controller_name=os.path.splitext(os.path.basename(controller_path))[0],
        plant_start=plant_start,
        elapsed_cpu_s=elapsed_cpu,
        t_start=float(opt.t_start),
        plant_model=plant.md.modelName,
        controller_model=ctrl.md.modelName,
        plant_guid=plant.md.guid,
        controller_guid=ctrl.md.guid,
        log_categories=cats,
        fmu_log={s.instance_name: dict(s.log_counts) for s in slaves},
        units=units,
    )
