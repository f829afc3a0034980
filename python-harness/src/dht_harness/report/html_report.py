"""report.html: one self-contained page per result folder (run, compare, study, calibrate) and per front.

The page holds the summary tables, interactive Plotly figures with their data embedded, the provenance
block and links to the raw files of the folder. plotly.js is inlined from the installed ``plotly``
package, so the file opens without a network. Figures are drawn by plotly.js from JSON specifications
written into the page; the figures of the single events are drawn when their section is opened, so a
page with many events opens quickly.

:func:`build` reads a result folder and returns the page; :func:`write` writes it to
``report.html`` in that folder (atomically: a failing build writes nothing). The kind of folder is found
from its files (:func:`folder_kind`): ``study.json`` a study, ``calibration.json`` a calibration,
``metrics.json`` with ``runs`` a comparison, ``*.metrics.json`` runs. A folder that holds none of
them, or a file that does not read (truncated JSON, a CSV without its header), is a :class:`ReportError`.

This module reads files only; it does not import the command line (``cli`` imports it).
"""

from __future__ import annotations

import csv
import html
import json
import math
import os
from pathlib import Path
from typing import Dict, Iterable, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from .. import __version__
from . import outputs as report

REPORT_FILE = "report.html"
#: at most this many points per trace of the whole-cycle overview (the CSV rows are decimated)
OVERVIEW_POINTS = 4000
#: at most this many points per trace of an event figure
EVENT_POINTS = 600
#: at most this many rows of a study's results in the page's table (the CSV holds them all)
TABLE_ROWS = 3000
#: seconds drawn before an event's start and after its end
PRE_S, POST_S = 1.0, 1.5
#: the metrics of a study's results drawn and tabulated: column, label
STUDY_METRICS = (
    ("event_max_abs_jerk", "max |jerk| [m/s^3]"),
    ("event_slip_work_J", "slip work [J]"),
    ("event_switch_time_s", "switch time [s]"),
)
PALETTE = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf")


class ReportError(ValueError):
    """A folder that holds no results, or a result file that does not read."""


# ----------------------------------------------------------------------------- reading


def _read_json(path: Path) -> dict:
    try:
        with open(path, encoding="utf-8") as fh:
            doc = json.load(fh)
    except json.JSONDecodeError as e:
        raise ReportError(f"{path}: not a complete JSON document ({e.msg} at line {e.lineno}); truncated?") from None
    except UnicodeDecodeError:
        raise ReportError(f"{path}: not a text file") from None
    if not isinstance(doc, dict):
        raise ReportError(f"{path}: expected a JSON object")
    return doc


def _need(doc: Mapping, keys: Sequence[str], path: Path) -> None:
    missing = [k for k in keys if k not in doc]
    if missing:
        raise ReportError(f"{path}: not a dht-harness result file (no {', '.join(missing)})")


def folder_kind(folder: str) -> str:
    """'study', 'calibrate', 'compare' or 'run' from the files of ``folder`` (ReportError when none fits)."""
    p = Path(folder)
    if not p.is_dir():
        raise ReportError(f"{folder}: no such folder")
    if (p / "calibration.json").is_file():
        return "calibrate"
    if (p / "study.json").is_file():
        return "study"
    if (p / "metrics.json").is_file():
        return "compare"
    if any(p.glob("*.metrics.json")):
        return "run"
    raise ReportError(
        f"{folder}: holds no results of dht-harness (none of metrics.json, <name>.metrics.json, study.json, "
        "calibration.json)"
    )


def _read_csv_rows(path: Path) -> List[Dict[str, str]]:
    try:
        with open(path, newline="", encoding="utf-8") as fh:
            rows = list(csv.DictReader(fh))
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        raise ReportError(f"{path}: does not read as CSV ({e})") from None
    return rows


def _num(text) -> float:
    try:
        return float(text)
    except (TypeError, ValueError):
        return math.nan


def _recording(folder: Path, name: str) -> Optional[np.ndarray]:
    """The CSV recording <name>.csv of a run, or None when there is none (--no-csv)."""
    path = folder / f"{name}.csv"
    if not path.is_file():
        return None
    try:
        data, _ = report.read_csv(str(path))
    except (ValueError, OSError) as e:
        raise ReportError(f"{path}: does not read as a recording ({e})") from None
    if "time" not in (data.dtype.names or ()):
        raise ReportError(f"{path}: no time column")
    return data


# ----------------------------------------------------------------------------- HTML pieces


def esc(x) -> str:
    return html.escape(str(x), quote=True)


def md_to_html(md: str, sortable: bool = False) -> str:
    """A Markdown pipe table of :func:`.outputs.md_table` as an HTML table (other text as a paragraph)."""
    lines = [ln.strip() for ln in md.strip().splitlines() if ln.strip()]
    if not lines or not lines[0].startswith("|"):
        return f"<p>{esc(md)}</p>"

    def cells(line: str) -> List[str]:
        body = line.strip()[1:-1]
        out, cur, i = [], "", 0
        while i < len(body):
            if body[i] == "\\" and i + 1 < len(body) and body[i + 1] == "|":
                cur += "|"
                i += 2
                continue
            if body[i] == "|":
                out.append(cur.strip())
                cur = ""
            else:
                cur += body[i]
            i += 1
        out.append(cur.strip())
        return out

    head = cells(lines[0])
    rows = [cells(ln) for ln in lines[2:]]
    return html_table(head, rows, sortable=sortable)


def html_table(head: Sequence[str], rows: Sequence[Sequence[object]], sortable: bool = False, cls: str = "") -> str:
    classes = " ".join(c for c in ("sortable" if sortable else "", cls) if c)
    out = [f'<table class="{classes}">' if classes else "<table>", "<thead><tr>"]
    out += [f"<th>{esc(h)}</th>" for h in head]
    out.append("</tr></thead><tbody>")
    for r in rows:
        out.append("<tr>" + "".join(f"<td>{esc(c)}</td>" for c in r) + "</tr>")
    out.append("</tbody></table>")
    return "".join(out)


def _fmt(x, digits: int = 4) -> str:
    if x is None:
        return "-"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, (int, np.integer)):
        return str(int(x))
    if isinstance(x, (float, np.floating)):
        return "-" if not math.isfinite(float(x)) else f"{float(x):.{digits}g}"
    return str(x)


def _numbers(a) -> str:
    """A JSON array of numbers with 6 significant digits (NaN as null)."""
    a = np.asarray(a, dtype=float)
    return "[" + ",".join("null" if not math.isfinite(x) else f"{x:.6g}" for x in a.tolist()) + "]"


def _array(v) -> str:
    """Numbers as :func:`_numbers`, a list of strings as JSON."""
    if isinstance(v, list) and v and isinstance(v[0], str):
        return json.dumps(v)
    return _numbers(v)


class Figure:
    """A plotly.js figure: traces and a layout, written as JSON into the page."""

    def __init__(self, layout: Optional[dict] = None, height: int = 420):
        self.traces: List[Tuple[dict, Dict[str, object]]] = []
        self.layout = {"height": height, "margin": {"l": 70, "r": 20, "t": 40, "b": 50}, **(layout or {})}

    def add(self, x, y, **kw) -> Figure:
        self.traces.append((kw, {"x": x, "y": y}))
        return self

    def json(self) -> str:
        parts = []
        for kw, arrays in self.traces:
            head = json.dumps(kw)[1:-1]
            body = ",".join(f'"{k}":{_array(v)}' for k, v in arrays.items())
            parts.append("{" + (head + "," if head else "") + body + "}")
        return '{"data":[' + ",".join(parts) + '],"layout":' + json.dumps(self.layout) + "}"


class Page:
    """The sections of a report page and its figures."""

    def __init__(self, title: str, kind: str, folder: Optional[Path]):
        self.title, self.kind, self.folder = title, kind, folder
        self.sections: List[Tuple[str, str, str]] = []
        self.n_fig = 0

    def section(self, title: str, body: str) -> None:
        anchor = f"s{len(self.sections) + 1}"
        self.sections.append((anchor, title, body))

    def figure(self, fig: Figure, lazy: bool = False) -> str:
        self.n_fig += 1
        fid = f"fig{self.n_fig}"
        spec = fig.json().replace("</", "<\\/")
        return (
            f'<div class="plot" id="{fid}"></div>'
            f'<script type="application/json" class="figspec" data-target="{fid}" data-lazy="{int(lazy)}">'
            f"{spec}</script>"
        )

    def render(self) -> str:
        nav = "".join(f'<li><a href="#{a}">{esc(t)}</a></li>' for a, t, _ in self.sections)
        body = "".join(f'<section id="{a}"><h2>{esc(t)}</h2>{b}</section>' for a, t, b in self.sections)
        return (
            "<!DOCTYPE html>\n"
            '<html lang="en"><head><meta charset="utf-8">'
            '<meta name="viewport" content="width=device-width, initial-scale=1">'
            f'<meta name="generator" content="dht-harness {esc(__version__)}">'
            f"<title>{esc(self.title)}</title><style>{CSS}</style>"
            f"<script>{_plotlyjs()}</script></head>"
            f'<body data-report-kind="{esc(self.kind)}"><header><h1>{esc(self.title)}</h1>'
            f"<nav><ul>{nav}</ul></nav></header><main>{body}</main>"
            f"<footer>written by dht-harness {esc(__version__)}</footer>"
            f"<script>{JS}</script></body></html>\n"
        )


def _plotlyjs() -> str:
    try:
        from plotly.offline import get_plotlyjs
    except ImportError:
        raise ReportError("report.html needs the plotly package: pip install plotly") from None
    return get_plotlyjs().replace("</script", "<\\/script")


CSS = """
body{font-family:system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;margin:0;color:#222;background:#fafafa}
header{background:#24425e;color:#fff;padding:12px 24px}header h1{margin:0 0 6px;font-size:1.4em}
nav ul{list-style:none;margin:0;padding:0;display:flex;flex-wrap:wrap;gap:4px 16px}
nav a{color:#cde;text-decoration:none}nav a:hover{text-decoration:underline}
main{padding:8px 24px;max-width:1500px}section{margin:18px 0}h2{font-size:1.15em;border-bottom:1px solid #ccc}
h3{font-size:1em}table{border-collapse:collapse;margin:6px 0 14px;font-size:.85em;background:#fff}
th,td{border:1px solid #ccc;padding:3px 7px;text-align:right;vertical-align:top}
th:first-child,td:first-child{text-align:left}th{background:#eef2f6}
table.sortable th{cursor:pointer;user-select:none}table.sortable th:after{content:" \\2195";color:#999}
table.sortable th.asc:after{content:" \\2191";color:#222}table.sortable th.desc:after{content:" \\2193";color:#222}
.scroll{overflow:auto;max-height:640px;border:1px solid #ddd}.plot{width:100%;min-height:200px}
details{margin:6px 0;background:#fff;border:1px solid #ddd;padding:4px 8px}summary{cursor:pointer}
code,pre{font-family:ui-monospace,Menlo,Consolas,monospace;font-size:.85em}pre{white-space:pre-wrap}
.note{color:#555;font-size:.9em}footer{padding:12px 24px;color:#777;font-size:.8em}
table.kv td{text-align:left}table.kv td:first-child{white-space:nowrap;font-weight:600}
.grid{display:grid;grid-template-columns:repeat(auto-fill,minmax(440px,1fr));gap:8px}
"""

#: draws the figures (lazy ones when their <details> opens) and sorts the tables by a click on a header
JS = r"""
(function(){
  function draw(s){
    if(s.dataset.drawn)return; s.dataset.drawn="1";
    var spec=JSON.parse(s.textContent), el=document.getElementById(s.dataset.target);
    Plotly.newPlot(el, spec.data, spec.layout, {responsive:true, displaylogo:false});
  }
  document.querySelectorAll("script.figspec").forEach(function(s){
    if(s.dataset.lazy==="1"){
      var d=s.closest("details");
      if(d){d.addEventListener("toggle",function(){if(d.open)draw(s);});return;}
    }
    draw(s);
  });
  function key(td){
    var t=td.textContent.trim(), x=parseFloat(t);
    return (t!=="" && !isNaN(x) && /^[-+]?[0-9.]/.test(t)) ? [0,x] : [1,t.toLowerCase()];
  }
  document.querySelectorAll("table.sortable").forEach(function(tb){
    var ths=tb.tHead.rows[0].cells;
    Array.prototype.forEach.call(ths,function(th,i){
      th.addEventListener("click",function(){
        var asc=!th.classList.contains("asc");
        Array.prototype.forEach.call(ths,function(h){h.classList.remove("asc","desc");});
        th.classList.add(asc?"asc":"desc");
        var body=tb.tBodies[0], rows=Array.prototype.slice.call(body.rows);
        rows.sort(function(a,b){
          var x=key(a.cells[i]), y=key(b.cells[i]);
          if(x[0]!==y[0])return x[0]-y[0];
          var c=x[1]<y[1]?-1:(x[1]>y[1]?1:0);
          return asc?c:-c;
        });
        rows.forEach(function(r){body.appendChild(r);});
      });
    });
  });
})();
"""


# ----------------------------------------------------------------------------- shared sections


def _decimate(data: np.ndarray, points: int) -> np.ndarray:
    step = max(1, int(math.ceil(len(data) / points)))
    return data[::step]


def provenance_html(prov: Optional[Mapping]) -> str:
    """The provenance block of a metrics / study / calibration document."""
    if not prov:
        return '<p class="note">no provenance block in this result</p>'
    out = [
        html_table(
            ["", ""],
            cls="kv",
            rows=[
                ["created (UTC)", prov.get("created_utc", "-")],
                ["host", (prov.get("host") or {}).get("name", "-")],
                ["command", prov.get("command", "-")],
                ["working folder", prov.get("working_directory", "-")],
            ],
        )
    ]
    versions = prov.get("versions") or {}
    if versions:
        out.append("<h3>Versions</h3>" + html_table(["package", "version"], sorted(versions.items())))
    fmus = prov.get("fmus") or {}
    if fmus:
        rows = []
        for role, f in fmus.items():
            sv = f.get("start_values") or {}
            starts = "; ".join(
                f"{k} = {v.get('value')} {v.get('unit') or ''} (default {v.get('default')}, {v.get('source') or '-'})"
                for k, v in sv.items()
            )
            rows.append(
                [role, f.get("model_name", "-"), f.get("file", "-"), f.get("sha256", "-"), f.get("guid", "-"), starts]
            )
        out.append(
            "<h3>FMUs and their start values</h3>"
            + html_table(["role", "model", "file", "SHA-256", "GUID", "start values changed"], rows, cls="prov")
        )
    for key, title in (("cycle", "Cycle"), ("experiment", "Experiment")):
        d = prov.get(key)
        if d:
            out.append(
                f"<h3>{title}</h3>"
                + html_table(
                    ["", ""], [[k, json.dumps(v) if isinstance(v, (dict, list)) else v] for k, v in d.items()], cls="kv"
                )
            )
    warnings = prov.get("warnings") or []
    if warnings:
        out.append("<h3>Warnings</h3><ul>" + "".join(f"<li>{esc(w)}</li>" for w in warnings) + "</ul>")
    return "".join(out)


def files_html(folder: Path, exclude: Iterable[str] = (REPORT_FILE,)) -> str:
    """Links to the result files of the folder (relative, so the folder may be moved)."""
    skip = set(exclude)
    items = []
    for p in sorted(folder.rglob("*")):
        rel = p.relative_to(folder)
        hidden = any(part.startswith(".") for part in rel.parts)  # the record of the sets, a staging folder
        if rel.parts[0] == "cache" or hidden or str(rel) in skip or not p.is_file():
            continue
        size = p.stat().st_size
        items.append(f'<li><a href="{esc(rel.as_posix())}">{esc(rel.as_posix())}</a> ({size / 1024:.1f} kB)</li>')
    if (folder / "cache").is_dir():
        items.append('<li><a href="cache/">cache/</a> (one result per task)</li>')
    return "<ul>" + "".join(items) + "</ul>" if items else "<p>no files</p>"


# ----------------------------------------------------------------------------- run and compare


def _jerk_of(data: np.ndarray) -> np.ndarray:
    """The jerk of the CSV rows [m/s^3]: d a_veh / dt (else d^2 v_veh / dt^2) at the rows' interval."""
    t = data["time"]
    if len(t) < 3:
        return np.full(len(t), math.nan)
    names = data.dtype.names
    a = data["a_veh"] if "a_veh" in names else np.gradient(data["v_veh"], t)
    return np.gradient(a, t)


def _event_shapes(events: Sequence[Mapping]) -> List[dict]:
    return [
        {
            "type": "rect",
            "xref": "x",
            "yref": "paper",
            "x0": e["t_start"],
            "x1": e["t_end"] if e.get("t_end") is not None else e["t_start"],
            "y0": 0,
            "y1": 1,
            "fillcolor": "#ff7f0e" if e.get("complete") else "#d62728",
            "opacity": 0.25,
            "line": {"width": 0},
        }
        for e in events
    ]


def _panels(n: int, gap: float = 0.04, weights: Optional[Sequence[float]] = None) -> Dict[str, dict]:
    """Layout axes of n stacked panels sharing the x axis (the first on top)."""
    w = list(weights or [1.0] * n)
    total = sum(w)
    usable = 1.0 - gap * (n - 1)
    axes, top = {}, 1.0
    for i in range(n):
        h = usable * w[i] / total
        name = "yaxis" if i == 0 else f"yaxis{i + 1}"
        axes[name] = {"domain": [max(0.0, top - h), top], "anchor": "x"}
        top -= h + gap
    return axes


def overview_figure(label: str, data: np.ndarray, events: Sequence[Mapping]) -> Figure:
    """The whole record of one run: speeds, jerk of the CSV rows, mode; the E-to-H events shaded."""
    d = _decimate(data, OVERVIEW_POINTS)
    names = d.dtype.names
    axes = _panels(3, weights=[2.0, 1.2, 0.8])
    axes["yaxis"]["title"] = {"text": "speed [km/h]"}
    axes["yaxis2"]["title"] = {"text": "jerk [m/s^3]"}
    axes["yaxis3"]["title"] = {"text": "mode"}
    fig = Figure(
        {
            "title": {"text": f"{label}: whole record (E-to-H events shaded)", "x": 0.01, "xanchor": "left"},
            "xaxis": {"title": {"text": "time [s]"}, "anchor": "y3"},
            **axes,
            "shapes": _event_shapes(events),
            "legend": {"orientation": "h", "y": 1.08, "x": 1, "xanchor": "right"},
            "hovermode": "x unified",
        },
        height=620,
    )
    t = d["time"]
    if "v_target" in names:
        fig.add(t, d["v_target"] * 3.6, name="target", type="scatter", mode="lines", line={"color": "#2ca02c"})
    if "v_veh" in names:
        fig.add(t, d["v_veh"] * 3.6, name="vehicle", type="scatter", mode="lines", line={"color": "#222"})
        fig.add(
            t,
            _jerk_of(data)[:: max(1, int(math.ceil(len(data) / OVERVIEW_POINTS)))],
            name="jerk of the CSV rows (the metrics use every step)",
            type="scatter",
            mode="lines",
            yaxis="y2",
            line={"color": "#9467bd", "width": 1},
        )
    if "mode" in names:
        fig.add(
            t,
            d["mode"],
            name="mode",
            type="scatter",
            mode="lines",
            yaxis="y3",
            line={"color": "#8c564b", "shape": "hv"},
        )
    return fig


#: the panels of an event figure: (title, [(column, scale, label)])
EVENT_PANELS = (
    ("speed [km/h]", (("v_veh", 3.6, "vehicle"),)),
    ("jerk [m/s^3]", (("__jerk__", 1.0, "jerk (CSV rows)"),)),
    ("shaft speed [rpm]", (("w_eng", 30 / math.pi, "engine"), ("w_in", 30 / math.pi, "input shaft"))),
    ("torque [Nm]", (("T_clutch", 1.0, "clutch"), ("T_eng", 1.0, "engine"), ("T_isg", 1.0, "ISG"))),
    ("mode", (("mode", 1.0, "mode"),)),
)
DASHES = ("solid", "dot", "dash", "longdash")


def event_figure(title: str, runs: Sequence[Tuple[str, np.ndarray, Mapping]]) -> Figure:
    """One E-to-H event of one or several runs (label, recording, event), each run in its own colour."""
    axes = _panels(len(EVENT_PANELS), gap=0.03, weights=[1.2, 1, 1.2, 1.2, 0.7])
    for i, (ylabel, _) in enumerate(EVENT_PANELS):
        axes["yaxis" if i == 0 else f"yaxis{i + 1}"]["title"] = {"text": ylabel}
    t0 = min(e["t_start"] for _, _, e in runs) - PRE_S
    t1 = max((e.get("t_end") or e["t_start"]) for _, _, e in runs) + POST_S
    fig = Figure(
        {
            "title": {"text": title},
            "xaxis": {"title": {"text": "time [s]"}, "anchor": f"y{len(EVENT_PANELS)}", "range": [t0, t1]},
            **axes,
            "shapes": _event_shapes([e for _, _, e in runs]),
            "hovermode": "x unified",
        },
        height=760,
    )
    for k, (label, data, _) in enumerate(runs):
        sel = (data["time"] >= t0 - 1e-9) & (data["time"] <= t1 + 1e-9)
        d = data[sel]
        if not len(d):
            continue
        jerk = _jerk_of(data)[sel]
        step = max(1, int(math.ceil(len(d) / EVENT_POINTS)))
        d, jerk = d[::step], jerk[::step]
        color = PALETTE[k % len(PALETTE)]
        for i, (_, cols) in enumerate(EVENT_PANELS):
            for j, (col, scale, what) in enumerate(cols):
                if col == "__jerk__":
                    y = jerk
                elif col in d.dtype.names:
                    y = d[col] * scale
                else:
                    continue
                line = {"color": color, "dash": DASHES[j % len(DASHES)]}
                if col == "mode":
                    line["shape"] = "hv"
                fig.add(
                    d["time"],
                    y,
                    name=f"{label}: {what}" if len(runs) > 1 or len(cols) > 1 else what,
                    type="scatter",
                    mode="lines",
                    yaxis="y" if i == 0 else f"y{i + 1}",
                    line=line,
                    legendgroup=label,
                )
    return fig


def _run_tables(runs: Sequence[Tuple[str, Mapping]], models: Sequence[str], wltc: bool) -> List[Tuple[str, str]]:
    """The summary tables of runs (label, metrics document): title, HTML."""
    out = [
        ("Whole cycle", md_to_html(report.whole_cycle_table(runs))),
        ("Whole drive: jerk episodes by cause", md_to_html(report.whole_drive_table(runs))),
    ]
    if wltc and any(m.get("paper_event") for _, m in runs):
        out.insert(
            0,
            (
                "The paper's E-to-H event (WLTC class 3b, the event nearest 606.85 s)",
                md_to_html(
                    report.paper_table([(label, mod, m.get("paper_event")) for (label, m), mod in zip(runs, models)])
                ),
            ),
        )
    out.append(("Every E-to-H event", md_to_html(report.event_table(runs), sortable=True)))
    return out


def _check_run_doc(m: Mapping, path: Path) -> None:
    _need(m, ("events", "summary"), path)
    if not isinstance(m["events"], list) or not isinstance(m["summary"], dict):
        raise ReportError(f"{path}: not a dht-harness metrics document (events, summary)")


def _event_sections(page: Page, recs: Sequence[Tuple[str, Optional[np.ndarray], Mapping]]) -> str:
    """Overview per run, then one lazily drawn figure per matched event."""
    parts = []
    for label, data, m in recs:
        if data is None or not len(data):
            parts.append(f'<p class="note">{esc(label)}: no recording ({esc(label)}.csv absent: --no-csv)</p>')
            continue
        parts.append(page.figure(overview_figure(label, data, m["events"])))
    with_data = [(label, data, m) for label, data, m in recs if data is not None and len(data)]
    if with_data:
        rows = report.match_events([(label, m) for label, _, m in with_data])
        for k, row in enumerate(rows, 1):
            members = [(label, data, e) for (label, data, _), e in zip(with_data, row) if e is not None]
            first = members[0][2]
            ttl = f"event {k}: E-to-H switch at {first['t_start']:.2f} s" + (
                "" if all(e.get("complete") for _, _, e in members) else " (incomplete)"
            )
            parts.append(
                f"<details><summary>{esc(ttl)}</summary>{page.figure(event_figure(ttl, members), lazy=True)}</details>"
            )
        if not rows:
            parts.append('<p class="note">no E-to-H event in the recording</p>')
    return "".join(parts)


def _run_page(folder: Path) -> Page:
    paths = sorted(folder.glob("*.metrics.json"))
    recs = []
    for p in paths:
        m = _read_json(p)
        _check_run_doc(m, p)
        name = p.name[: -len(".metrics.json")]
        recs.append((name, _recording(folder, name), m))
    page = Page(f"dht-harness run: {', '.join(r[0] for r in recs)}", "run", folder)
    runs = [(name, m) for name, _, m in recs]
    models = [m.get("controller_model", "") for _, m in runs]
    wltc = any(((m.get("provenance") or {}).get("cycle") or {}).get("is_wltc_class3b") for _, m in runs)
    for title, body in _run_tables(runs, models, wltc):
        page.section(title, body)
    page.section("Time series (zoom: drag; double-click resets)", _event_sections(page, recs))
    for name, _, m in recs:
        page.section(f"Provenance: {name}", provenance_html(m.get("provenance")))
    page.section("Files", files_html(folder))
    return page


def _compare_page(folder: Path) -> Page:
    path = folder / "metrics.json"
    doc = _read_json(path)
    _need(doc, ("runs", "labels"), path)
    if not isinstance(doc["runs"], dict) or not doc["runs"]:
        raise ReportError(f"{path}: no runs")
    recs = []
    for label, m in doc["runs"].items():
        _check_run_doc(m, path)
        recs.append((label, _recording(folder, label), m))
    cycle = doc.get("cycle") or {}
    page = Page(f"dht-harness compare: {' vs '.join(doc['runs'])} on {cycle.get('name', '?')}", "compare", folder)
    runs = [(label, m) for label, _, m in recs]
    models = [m.get("controller_model", "") for _, m in runs]
    for title, body in _run_tables(runs, models, bool(cycle.get("is_wltc_class3b"))):
        page.section(title, body)
    page.section("Time series (zoom: drag; double-click resets)", _event_sections(page, recs))
    page.section("Provenance", provenance_html(doc.get("provenance")))
    page.section("Files", files_html(folder))
    return page


# ----------------------------------------------------------------------------- study


def _study_rows(folder: Path, doc: Mapping) -> List[Dict[str, str]]:
    name = doc.get("results") or "results.csv"
    path = folder / name
    if not path.is_file():
        raise ReportError(f"{folder}: study.json names {name}, which is absent")
    if path.suffix == ".parquet":
        try:
            import pyarrow.parquet as pq
        except ImportError:
            raise ReportError(f"{path}: reading it needs pyarrow (pip install pyarrow)") from None
        try:
            table = pq.read_table(str(path)).to_pylist()
        except Exception as e:  # pyarrow's errors are of several kinds
            raise ReportError(f"{path}: does not read as Parquet ({e})") from None
        return [{k: "" if v is None else str(v) for k, v in r.items()} for r in table]
    rows = _read_csv_rows(path)
    if rows and not {"controller", "status"} <= set(rows[0]):
        raise ReportError(f"{path}: not a study's results (no controller or status column)")
    return rows


def sensitivity_figure(rows: Sequence[Mapping[str, object]], method: str) -> Figure:
    """Bars of the sensitivity indices: one panel per metric, one bar group per factor, a colour per controller."""
    metrics = list(dict.fromkeys(r["metric"] for r in rows))
    ctrls = list(dict.fromkeys(r["controller"] for r in rows))
    value, conf = ("mu_star", "mu_star_conf") if method == "morris" else ("ST", "ST_conf")
    axes = _panels(len(metrics), gap=0.12)
    layout = {"title": {"text": f"{'Morris mu*' if method == 'morris' else 'Sobol total index ST'} per factor"}, **axes}
    for i, m in enumerate(metrics):
        ax = "" if i == 0 else str(i + 1)
        layout[f"yaxis{ax}"]["title"] = {"text": m}
        layout[f"xaxis{ax}"] = {"anchor": f"y{ax}"}
        layout[f"yaxis{ax}"]["anchor"] = f"x{ax}"
    layout["barmode"] = "group"
    fig = Figure(layout, height=max(320, 260 * len(metrics)))
    for i, m in enumerate(metrics):
        ax = "" if i == 0 else str(i + 1)
        for k, c in enumerate(ctrls):
            sel = [r for r in rows if r["metric"] == m and r["controller"] == c]
            fig.traces.append(
                (
                    {
                        "type": "bar",
                        "name": c,
                        "legendgroup": c,
                        "showlegend": i == 0,
                        "marker": {"color": PALETTE[k % len(PALETTE)]},
                        "xaxis": f"x{ax}",
                        "yaxis": f"y{ax}",
                        "x": [r["factor"] for r in sel],
                    },
                    {"y": [_num(r.get(value)) for r in sel]},
                )
            )
            fig.traces[-1][0]["error_y"] = {
                "type": "data",
                "array": [None if not math.isfinite(_num(r.get(conf))) else _num(r.get(conf)) for r in sel],
            }
    return fig


def _study_figures(page: Page, rows: Sequence[Mapping[str, str]], params: Sequence[str]) -> str:
    ok = [r for r in rows if r.get("status") == "ok"]
    ctrls = list(dict.fromkeys(r["controller"] for r in rows))
    parts = []
    present = [(c, label) for c, label in STUDY_METRICS if any(math.isfinite(_num(r.get(c))) for r in ok)]
    if not present:
        return '<p class="note">no task with an event: nothing to draw</p>'
    axes = _panels(len(present), gap=0.1)
    dist = Figure(
        {
            "title": {"text": "distribution per controller (the report's event of each task)"},
            **axes,
            "boxmode": "group",
        },
        height=280 * len(present),
    )
    for i, (c, label) in enumerate(present):
        ax = "" if i == 0 else str(i + 1)
        dist.layout[f"yaxis{ax}"]["title"] = {"text": label}
        dist.layout[f"yaxis{ax}"]["anchor"] = f"x{ax}"
        dist.layout[f"xaxis{ax}"] = {"anchor": f"y{ax}"}
        for k, ctrl in enumerate(ctrls):
            ys = [_num(r.get(c)) for r in ok if r["controller"] == ctrl]
            dist.traces.append(
                (
                    {
                        "type": "box",
                        "name": ctrl,
                        "legendgroup": ctrl,
                        "showlegend": i == 0,
                        "boxpoints": "all",
                        "jitter": 0.4,
                        "marker": {"color": PALETTE[k % len(PALETTE)], "size": 4},
                        "xaxis": f"x{ax}",
                        "yaxis": f"y{ax}",
                    },
                    {"y": ys},
                )
            )
    parts.append(page.figure(dist))
    if params:
        grid = []
        for p in params:
            xs_all = [_num(r.get(p)) for r in ok]
            if not any(math.isfinite(x) for x in xs_all):
                continue
            axes = _panels(len(present), gap=0.08)
            fig = Figure({"title": {"text": f"metrics against {p}"}, **axes}, height=200 * len(present) + 80)
            for i, (c, label) in enumerate(present):
                ax = "" if i == 0 else str(i + 1)
                fig.layout[f"yaxis{ax}"]["title"] = {"text": label}
                fig.layout[f"yaxis{ax}"]["anchor"] = f"x{ax}"
                fig.layout[f"xaxis{ax}"] = {"anchor": f"y{ax}", "matches": "x" if i else None}
                if i == len(present) - 1:
                    fig.layout[f"xaxis{ax}"]["title"] = {"text": p}
                for k, ctrl in enumerate(ctrls):
                    sel = [r for r in ok if r["controller"] == ctrl]
                    fig.add(
                        [_num(r.get(p)) for r in sel],
                        [_num(r.get(c)) for r in sel],
                        type="scatter",
                        mode="markers",
                        name=ctrl,
                        legendgroup=ctrl,
                        showlegend=i == 0,
                        marker={"color": PALETTE[k % len(PALETTE)], "size": 5},
                        xaxis=f"x{ax}",
                        yaxis=f"y{ax}",
                    )
            for key in list(fig.layout):
                if key.startswith("xaxis") and fig.layout[key].get("matches") is None:
                    fig.layout[key].pop("matches", None)
            grid.append(page.figure(fig))
        if grid:
            parts.append(
                "<h3>Each metric against each sampled factor</h3><div class='grid'>" + "".join(grid) + "</div>"
            )
    return "".join(parts)


def _study_page(folder: Path) -> Page:
    path = folder / "study.json"
    doc = _read_json(path)
    _need(doc, ("counts", "spec"), path)
    rows = _study_rows(folder, doc)
    params = [p for p in doc.get("parameters") or []]
    name = ((doc.get("spec") or {}).get("content") or {}).get("name") or folder.name
    page = Page(f"dht-harness study: {name}", "study", folder)
    c = doc["counts"]
    page.section(
        "Summary",
        html_table(
            ["", ""],
            cls="kv",
            rows=[
                ["specification", (doc.get("spec") or {}).get("file", "-")],
                ["sampling", doc.get("sampling", "-")],
                ["sampled factors", ", ".join(params) or "-"],
                ["tasks", c.get("tasks")],
                ["ok / failed", f"{c.get('ok')} / {c.get('failed')}"],
                ["run now / from the cache", f"{c.get('done')} / {c.get('cached')}"],
                ["wall time [s]", _fmt(doc.get("wall_time_s"))],
            ],
        ),
    )
    sens = doc.get("sensitivity")
    if sens and sens.get("indices"):
        idx = sens["indices"]
        keys = [k for k in idx[0] if k not in ("controller", "metric", "factor")]
        body = page.figure(sensitivity_figure(idx, sens.get("method", "morris")))
        body += html_table(
            ["controller", "metric", "factor", *keys],
            [[r["controller"], r["metric"], r["factor"], *(_fmt(r.get(k)) for k in keys)] for r in idx],
            sortable=True,
        )
        body += f'<p class="note">{esc(sens.get("note", ""))}</p>'
        page.section(f"Sensitivity ({sens.get('method')})", body)
    page.section("Distributions and scatter plots", _study_figures(page, rows, params))
    cols = (
        ["task", "controller", "scenario", "sample"]
        + params
        + ["status"]
        + [c for c, _ in STUDY_METRICS]
        + ["worst_max_abs_jerk", "worst_slip_work_J", "drive_max_abs_jerk", "events", "message"]
    )
    cols = [c for c in cols if not rows or c in rows[0]]
    shown = rows[:TABLE_ROWS]
    body = "<div class='scroll'>" + html_table(
        cols, [[_fmt(_num(r[c])) if _is_num(r.get(c)) else r.get(c, "") for c in cols] for r in shown], sortable=True
    )
    body += "</div>"
    if len(rows) > len(shown):
        body += f'<p class="note">the first {len(shown)} of {len(rows)} rows; every row: {esc(doc.get("results"))}</p>'
    page.section("Results (click a header to sort)", body)
    page.section("Provenance", provenance_html(doc.get("provenance")))
    page.section("Files", files_html(folder))
    return page


def _is_num(text) -> bool:
    if text is None or text == "" or isinstance(text, bool):
        return False
    return math.isfinite(_num(text)) and str(text).lower() not in ("true", "false")


# ----------------------------------------------------------------------------- calibration and front


def front_figure(
    series: Sequence[Tuple[str, Sequence[Sequence[float]], Sequence[str], dict]],
    marks: Sequence[Tuple[str, Sequence[float], dict]] = (),
    title: str = "front",
) -> Figure:
    """(max |jerk|, slip work) points: series (name, [(jerk, slip, switch)], hover texts, marker) and single
    marks (name, point, marker)."""
    fig = Figure(
        {
            "title": {"text": title},
            "xaxis": {"title": {"text": "max |jerk| [m/s^3]"}},
            "yaxis": {"title": {"text": "slip work [J]"}},
            "legend": {"orientation": "v", "x": 1.02, "y": 1, "xanchor": "left"},
            "margin": {"l": 70, "r": 220, "t": 40, "b": 50},
        },
        height=520,
    )
    for name, pts, texts, marker in series:
        pts = [p for p in pts if len(p) >= 2]
        marker = dict(marker)
        mode = marker.pop("mode", "markers")
        extra = {"line": {"color": marker.get("color"), "width": 1}} if "lines" in mode else {}
        fig.add(
            [p[0] for p in pts],
            [p[1] for p in pts],
            type="scatter",
            mode=mode,
            name=name,
            marker=marker,
            **extra,
            text=list(texts),
            hovertemplate="%{x:.3g} m/s^3, %{y:.4g} J<br>%{text}<extra>" + esc(name) + "</extra>",
        )
    for name, p, marker in marks:
        fig.add([p[0]], [p[1]], type="scatter", mode="markers", name=name, marker=marker)
    return fig


def _calibrate_page(folder: Path) -> Page:
    path = folder / "calibration.json"
    doc = _read_json(path)
    _need(doc, ("chosen", "defaults", "variables", "objectives"), path)
    front = _read_csv_rows(folder / "front.csv") if (folder / "front.csv").is_file() else []
    cands = _read_csv_rows(folder / "candidates.csv") if (folder / "candidates.csv").is_file() else []
    compare = _read_csv_rows(folder / "compare.csv") if (folder / "compare.csv").is_file() else []
    names = [v["name"] for v in doc["variables"]]
    objs = list(doc["objectives"])
    name = ((doc.get("spec") or {}).get("content") or {}).get("name") or folder.name
    ctrl = next((k.split(" ", 1)[1] for k in (doc.get("provenance") or {}).get("fmus", {}) if " " in k), "controller")
    page = Page(f"dht-harness calibrate: {name} ({ctrl})", "calibrate", folder)
    d, c = doc["defaults"], doc["chosen"]
    rows = [[o, _fmt(a), _fmt(b)] for o, a, b in zip(objs, d.get("objectives") or [], c.get("objectives") or [])]
    rows += [
        [f"{n} (variable)", _fmt((d.get("values") or {}).get(n)), _fmt((c.get("values") or {}).get(n))] for n in names
    ]
    page.section(
        "Summary",
        html_table(
            ["", ""],
            cls="kv",
            rows=[
                [
                    "candidates / feasible / front points",
                    f"{doc.get('candidates')} / {doc.get('feasible')} / {doc.get('front_points')}",
                ],
                ["aggregate over the scenario set", doc.get("aggregate", "-")],
                ["choice rule", c.get("rule", "-")],
                ["wall time [s]", _fmt(doc.get("wall_time_s"))],
            ],
        )
        + html_table(["", "defaults", "chosen"], rows),
    )

    def pts(rs):
        return [[_num(r.get(objs[0])), _num(r.get(objs[1])), _num(r.get(objs[2]))] for r in rs]

    def texts(rs):
        return [", ".join(f"{n} = {_fmt(_num(r.get(n)))}" for n in names) for r in rs]

    feasible = [r for r in cands if r.get("feasible") in ("True", "true", "1")]
    series = [
        ("candidates (feasible)", pts(feasible), texts(feasible), {"color": "#bbbbbb", "size": 5}),
        (f"{ctrl} front", pts(front), texts(front), {"color": "#1f77b4", "size": 8}),
    ]
    if compare:
        label = compare[0].get("label") or "compared study"
        nd = [r for r in compare if r.get("non_dominated") in ("True", "true", "1")]
        nd.sort(key=lambda r: _num(r.get(objs[0])))
        hover = [f"{r.get('label', '')} sample {r.get('sample', '')}" for r in compare]
        series.append(
            (f"{label}: every point", pts(compare), hover, {"color": "#999999", "size": 5, "symbol": "square"})
        )
        series.append(
            (
                f"{label}: front (--compare-front)",
                pts(nd),
                [f"sample {r.get('sample', '')}" for r in nd],
                {"color": "#d62728", "size": 7, "symbol": "square", "mode": "lines+markers"},
            )
        )
    marks = []
    if c.get("objectives"):
        marks.append(("chosen", c["objectives"], {"color": "#2ca02c", "size": 16, "symbol": "star"}))
    if (
        d.get("objectives")
        and all(math.isfinite(x) for x in d["objectives"][:2] if x is not None)
        and None not in d["objectives"][:2]
    ):
        marks.append(("defaults", d["objectives"], {"color": "#ff7f0e", "size": 13, "symbol": "diamond"}))
    page.section(
        "Front (max |jerk|, slip work)",
        page.figure(front_figure(series, marks, f"{name}: {doc.get('aggregate')} over the scenario set")),
    )
    if (folder / "heldout.md").is_file():
        with open(folder / "heldout.md", encoding="utf-8") as fh:
            page.section("Held-out scenarios", md_to_html(fh.read()))
    if front:
        cols = names + objs + ["generation", "chosen"]
        page.section(
            "Front points (click a header to sort)",
            html_table(
                cols,
                [[_fmt(_num(r.get(k))) if _is_num(r.get(k)) else r.get(k, "") for k in cols] for r in front],
                sortable=True,
            ),
        )
    page.section("Provenance", provenance_html(doc.get("provenance")))
    page.section("Files", files_html(folder))
    return page


def front_page(
    results: str,
    per_controller: Mapping[str, Tuple[Sequence[Sequence[float]], Sequence[int], Sequence[str]]],
    calibration: Sequence[Sequence[float]],
    calibration_file: Optional[str],
    table_md: str,
) -> str:
    """The page of ``dht-harness front``: per controller its points and non-dominated front, the calibration's."""
    page = Page(f"dht-harness front: {results}", "front", None)
    series = []
    for k, (ctrl, (points, nd, texts)) in enumerate(per_controller.items()):
        color = PALETTE[k % len(PALETTE)]
        series.append((f"{ctrl}: every point", points, texts, {"color": color, "size": 5, "opacity": 0.35}))
        front = sorted(nd, key=lambda i: points[i][0])
        series.append(
            (
                f"{ctrl}: non-dominated",
                [points[i] for i in front],
                [texts[i] for i in front],
                {"color": color, "size": 9, "mode": "lines+markers"},
            )
        )
    if calibration:
        series.append(
            (
                f"calibration front ({os.path.basename(calibration_file or '')})",
                sorted(calibration, key=lambda p: p[0]),
                ["" for _ in calibration],
                {"color": "#000000", "size": 9, "symbol": "star", "mode": "lines+markers"},
            )
        )
    page.section("Front (max |jerk|, slip work)", page.figure(front_figure(series, (), f"points of {results}")))
    page.section("Non-dominated points", md_to_html(table_md, sortable=True))
    page.section(
        "Files", f'<ul><li><a href="{esc(Path(os.path.abspath(results)).as_uri())}">{esc(results)}</a></li></ul>'
    )
    return page.render()


# ----------------------------------------------------------------------------- entry points


def build(folder: str) -> str:
    """The report page of a result folder (ReportError when it holds no results or a file does not read)."""
    kind = folder_kind(folder)
    p = Path(folder)
    page = {"run": _run_page, "compare": _compare_page, "study": _study_page, "calibrate": _calibrate_page}[kind](p)
    return page.render()


def write(folder: str, path: Optional[str] = None) -> str:
    """Build the page of ``folder`` and write it to ``path`` (default folder/report.html); returns the path."""
    text = build(folder)
    out = path or os.path.join(folder, REPORT_FILE)
    return report.write_text(text, out)
