"""The [samples] table: sampled columns and the samples of each method (grid, random, lhs, table,
morris, sobol)."""

from __future__ import annotations

import itertools
from typing import Dict, List, Tuple

import numpy as np

from . import sensitivity
from .checks import StudyError, check_keys, check_number, check_value, check_variable
from .model import Column, Study

METHODS = ("grid", "random", "lhs", "table", "morris", "sobol")


def _address(where: str, a: str, plant_md, ctrl_mds) -> List[object]:
    """The variables an address names (the plant's, or every controller's)."""
    side, _, nm = a.partition(".")
    if side == "plant" and nm:
        return [check_variable(f"{where}: {a}", plant_md, nm, "plant")]
    if side == "controller" and nm:
        return [check_variable(f"{where}: {a}", md, nm, "controller") for md in ctrl_mds]
    raise StudyError(f"{where}: parameter {a!r}: address it as plant.NAME or controller.NAME")


def _column(w: str, key: str, spec, plant_md, ctrl_mds) -> Tuple[Column, object]:
    """(the column, its spec without ``sets``) of one [samples.parameters] entry."""
    targets = [key]
    if isinstance(spec, dict) and "sets" in spec:
        sets = spec["sets"]
        if not isinstance(sets, list) or not sets or not all(isinstance(x, str) for x in sets):
            raise StudyError(f"{w}: {key}: sets must be a list of plant.NAME / controller.NAME")
        if len(set(sets)) != len(sets):
            raise StudyError(f"{w}: {key}: a parameter is listed twice in sets")
        targets = list(sets)
        spec = {k: v for k, v in spec.items() if k != "sets"}
    elif not key.startswith(("plant.", "controller.")):
        raise StudyError(
            f"{w}: parameter {key!r}: address it as plant.NAME or controller.NAME, or name a "
            "group and give the parameters it sets with sets = [...]"
        )
    for a in targets:
        _address(f"{w}: {key}", a, plant_md, ctrl_mds)
    kind = "factor" if isinstance(spec, dict) and "factor" in spec else "value"
    return Column(key, targets, kind), spec


def parse_samples(where: str, s, plant_md, ctrl_mds) -> Tuple[str, List[Column], List[Dict[str, object]]]:
    """(method, the sampled columns, the samples: column name -> number)."""
    if s is None:
        return "none", [], [{}]
    if not isinstance(s, dict):
        raise StudyError(f"{where}: samples must be a table ([samples])")
    w = f"{where}: samples"
    method = s.get("method")
    if method not in METHODS:
        raise StudyError(f"{w}: method {method!r}: expected one of {', '.join(METHODS)}")
    allowed = {
        "grid": ("method", "parameters"),
        "random": ("method", "parameters", "n", "seed"),
        "lhs": ("method", "parameters", "n", "seed"),
        "table": ("method", "parameters", "rows"),
        "morris": ("method", "parameters", "n", "seed", "levels"),
        "sobol": ("method", "parameters", "n", "seed"),
    }[method]
    check_keys(f"{w} ({method})", s, allowed + ("link_copies",))
    names = _sample_names(w, method, s.get("parameters"))
    if method == "table":
        return method, *_table_samples(w, names, s.get("rows"), plant_md, ctrl_mds)
    params = s["parameters"]
    specs = {}
    cols = []
    for a in names:
        col, specs[a] = _column(w, a, params[a], plant_md, ctrl_mds)
        cols.append(col)
    all_vars = {c.name: [v for a in c.targets for v in _address(w, a, plant_md, ctrl_mds)] for c in cols}
    if method == "grid":
        axes = [_grid_axis(w, c, specs[c.name]) for c in cols]
        return method, cols, [dict(zip(names, combo)) for combo in itertools.product(*axes)]
    if method in ("morris", "sobol"):
        return method, cols, _sensitivity_samples(w, method, s, cols, specs, all_vars)
    return method, cols, _uniform_samples(w, method, s, cols, specs, all_vars)


def sensitivity_design(study: Study):
    """(factor names, ranges, options, SALib sample matrix) of a study with method morris or sobol."""

    s = study.doc["samples"]
    w = f"SPEC {study.path}: samples"
    opts = sensitivity.options(w, study.method, s)
    ranges = [_range_of(w, study.method, c, s["parameters"][c.name]) for c in study.columns]
    names = [c.name for c in study.columns]
    return names, ranges, opts, sensitivity.sample(study.method, names, ranges, opts)


def _range_of(w: str, method: str, c: Column, spec) -> Tuple[float, float]:
    if c.kind == "factor":
        return float(spec["factor"][0]), float(spec["factor"][1])
    return float(spec["min"]), float(spec["max"])


def _rows_to_samples(x, cols: List[Column], all_vars) -> List[Dict[str, object]]:
    """One sample per row of the design `x`: column name to value, rounded where every variable the column sets
    is an Integer or Enumeration."""
    out = []
    for row in x:
        smp = {}
        for c, val in zip(cols, row):
            val = float(val)
            if c.kind == "value" and all(v.type in ("Integer", "Enumeration") for v in all_vars[c.name]):
                val = int(round(val))
            smp[c.name] = val
        out.append(smp)
    return out


def _sensitivity_samples(w: str, method: str, s, cols: List[Column], specs, all_vars) -> List[Dict[str, object]]:
    """morris / sobol: SALib's design over each column's range (seeded)."""

    try:
        opts = sensitivity.options(w, method, s)
        ranges = [_uniform_range(w, method, c, specs[c.name], all_vars[c.name]) for c in cols]
        x = sensitivity.sample(method, [c.name for c in cols], ranges, opts)
    except sensitivity.SensitivityError as e:
        raise StudyError(str(e)) from None
    return _rows_to_samples(x, cols, all_vars)


def _sample_names(w: str, method: str, params) -> List[str]:
    """The sampled parameters' names, each once."""
    if method == "table":
        if not isinstance(params, list) or not params or not all(isinstance(p, str) for p in params):
            raise StudyError(f"{w}: parameters must be a list of names (plant.NAME, controller.NAME)")
    elif not isinstance(params, dict) or not params:
        raise StudyError(f"{w}: no [samples.parameters] table (plant.NAME / controller.NAME = ...)")
    names = list(params)
    if len(set(names)) != len(names):
        raise StudyError(f"{w}: a parameter is listed twice")
    return names


def _table_samples(w: str, names: List[str], rows, plant_md, ctrl_mds) -> Tuple[List[Column], List[Dict[str, object]]]:
    """An explicit table: one column per name, one sample per row."""
    cols = [Column(a, [a]) for a in names]
    for a in names:
        _address(w, a, plant_md, ctrl_mds)
    if not isinstance(rows, list) or not rows:
        raise StudyError(f"{w}: rows: no samples (a sample count of zero); give rows = [[...], ...]")
    out = []
    for i, r in enumerate(rows, 1):
        if not isinstance(r, list) or len(r) != len(names):
            raise StudyError(f"{w}: row {i} must be a list of {len(names)} value(s) ({', '.join(names)})")
        out.append(dict(zip(names, r)))
    return cols, out


def _grid_axis(w: str, c: Column, spec) -> List[object]:
    """A grid column's values: a list, {values = [...]}, {factor = [...]} or {min, max, n}."""
    a = c.name
    if isinstance(spec, dict) and c.kind == "factor":
        check_keys(f"{w}: {a}", spec, ("factor",))
        spec = spec["factor"]
        if not isinstance(spec, list):
            raise StudyError(f"{w}: {a}: a grid's factor is a list of factors, e.g. [0.8, 1.0, 1.2]")
    elif isinstance(spec, dict) and "values" in spec:
        check_keys(f"{w}: {a}", spec, ("values",))
        spec = spec["values"]
        if not isinstance(spec, list):
            raise StudyError(f"{w}: {a}: values must be a list")
    if isinstance(spec, dict):
        check_keys(f"{w}: {a}", spec, ("min", "max", "n", "values", "factor"))
        if not all(k in spec for k in ("min", "max", "n")):
            raise StudyError(f"{w}: {a}: a grid range needs min, max and n")
        n = spec["n"]
        if isinstance(n, bool) or not isinstance(n, int) or n < 1:
            raise StudyError(f"{w}: {a}: n = {n!r}: the sample count must be a whole number >= 1")
        lo, hi = check_number(f"{w}: {a}: min", spec["min"]), check_number(f"{w}: {a}: max", spec["max"])
        return [lo] if n == 1 else [lo + (hi - lo) * i / (n - 1) for i in range(n)]
    if isinstance(spec, list):
        if not spec:
            raise StudyError(f"{w}: {a}: no values (a sample count of zero)")
        if c.kind == "factor":
            spec = [check_number(f"{w}: {a}: factor", x) for x in spec]
        return list(spec)
    raise StudyError(f"{w}: {a}: a grid takes a list of values, {{min, max, n}} or {{factor = [...]}}")


def _uniform_range(w: str, method: str, c: Column, spec, variables) -> Tuple[float, float]:
    """A random / LHS column's range: [min, max] of a value or [LO, HI] of a factor."""
    a = c.name
    if not isinstance(spec, dict):
        raise StudyError(f"{w}: {a}: {method} takes {{min = .., max = ..}} or {{factor = [LO, HI]}}")
    if c.kind == "factor":
        check_keys(f"{w}: {a}", spec, ("factor",))
        f = spec["factor"]
        if not isinstance(f, list) or len(f) != 2:
            raise StudyError(f"{w}: {a}: factor = {f!r}: give the range [LO, HI]")
        lo, hi = check_number(f"{w}: {a}: factor", f[0]), check_number(f"{w}: {a}: factor", f[1])
    else:
        check_keys(f"{w}: {a}", spec, ("min", "max"))
        if "min" not in spec or "max" not in spec:
            raise StudyError(f"{w}: {a}: give min and max")
        lo, hi = check_number(f"{w}: {a}: min", spec["min"]), check_number(f"{w}: {a}: max", spec["max"])
    if not lo < hi:
        raise StudyError(f"{w}: {a}: min {lo:g} must be below max {hi:g}")
    if c.kind == "value":  # a factor's values are checked per task (they depend on the nominal)
        for v in variables:
            for x in (lo, hi):
                check_value(f"{w}: {a}", v, x)
    return lo, hi


def _uniform_samples(w: str, method: str, s, cols: List[Column], specs, all_vars) -> List[Dict[str, object]]:
    """random / lhs: n draws, uniform over each column's range (seeded)."""
    n = s.get("n")
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise StudyError(f"{w}: n = {n!r}: the sample count must be a whole number >= 1")
    seed = s.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise StudyError(f"{w}: seed = {seed!r}: must be a whole number >= 0")
    ranges = [_uniform_range(w, method, c, specs[c.name], all_vars[c.name]) for c in cols]
    lo = [r[0] for r in ranges]
    hi = [r[1] for r in ranges]

    if method == "random":
        u = np.random.default_rng(seed).random((n, len(cols)))
    else:
        from scipy.stats import qmc

        u = qmc.LatinHypercube(d=len(cols), seed=seed).random(n)
    x = np.asarray(lo) + u * (np.asarray(hi) - np.asarray(lo))
    return _rows_to_samples(x, cols, all_vars)
