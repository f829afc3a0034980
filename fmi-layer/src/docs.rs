//! documentation/index.html generation from the variable table.
//!
//! [`documentation_html`] writes one self-contained HTML page (inline CSS, no
//! external resources): the model's identity and capabilities, the model
//! author's equations fragment (`M::documentation_html()`), a table of every
//! variable with the same start values, bounds and units as
//! modelDescription.xml, the Integer code types with the meaning of their
//! codes, and the unit definitions.

use crate::model::FmuModel;
use crate::variables::{VarType, Variable};
use crate::xml::{
    causality_name, escape, format_real, has_start, initial_for, type_name, used_int_types, used_units, value_text,
    variability_name, GENERATION_TOOL, LOG_CATEGORIES,
};
use std::fmt::Write;

const STYLE: &str = "body{font-family:system-ui,-apple-system,'Segoe UI',sans-serif;max-width:75em;margin:2em \
    auto;padding:0 1em;line-height:1.45;color:#222}\
h1,h2{border-bottom:1px solid #ccc;padding-bottom:.2em}\
table{border-collapse:collapse;margin:1em 0;font-size:.92em}\
th,td{border:1px solid #ccc;padding:.25em .5em;text-align:left;vertical-align:top}\
th{background:#f3f3f3}\
td.num{text-align:right;font-family:ui-monospace,monospace;white-space:nowrap}\
code,td.name{font-family:ui-monospace,monospace}\
tr.parameter td.name{color:#064}tr.input td.name{color:#036}tr.output td.name{color:#630}\
div.wide{overflow-x:auto;max-width:100%}\
td.name{white-space:nowrap}td.desc{min-width:22em}";

fn bound_text(ty: VarType, b: Option<f64>) -> String {
    match b {
        None => String::new(),
        Some(x) if ty == VarType::Integer && x.fract() == 0.0 => format!("{}", x as i64),
        Some(x) => format_real(x),
    }
}

/// The documentation page of `M` (documentation/index.html in the FMU).
pub fn documentation_html<M: FmuModel>() -> String {
    let vars = M::variables();
    let model = M::default();
    let mut h = String::with_capacity(512 * vars.len() + 8192);
    write_head::<M>(&mut h);
    write_identity::<M>(&mut h);
    write_model_fragment::<M>(&mut h);
    write_variables(&mut h, vars, &model);
    write_int_types(&mut h, vars);
    write_units(&mut h, vars);
    h.push_str("</body>\n</html>\n");
    h
}

/// The document head (title, inline style) and the page title with the
/// model's description.
fn write_head<M: FmuModel>(h: &mut String) {
    let title = escape(M::MODEL_NAME);
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta \
            charset=\"utf-8\">\n<title>{title}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n<h1>{title}</h1>\
                \n<p>{}</p>\n",
        escape(M::DESCRIPTION)
    );
}

/// The table of the model's identity, default experiment, capabilities and
/// log categories.
fn write_identity<M: FmuModel>(h: &mut String) {
    let exp = M::default_experiment();
    h.push_str("<table>\n");
    let exp_text = format!(
        "start {} s, stop {} s, communication step {} s",
        format_real(exp.start_time),
        format_real(exp.stop_time),
        format_real(exp.step_size)
    );
    for (k, v) in [
        ("FMI version", "2.0 Co-Simulation".to_string()),
        ("modelIdentifier", M::MODEL_IDENTIFIER.to_string()),
        ("GUID", M::GUID.to_string()),
        ("generation tool", GENERATION_TOOL.to_string()),
        ("default experiment", exp_text),
        (
            "capabilities",
            "variable communication step size, get/set and serialize FMU state; no input interpolation, \
            no directional derivatives"
                .to_string(),
        ),
        ("log categories", LOG_CATEGORIES.iter().map(|(name, _)| *name).collect::<Vec<_>>().join(", ")),
    ] {
        let _ = writeln!(h, "<tr><th>{}</th><td>{}</td></tr>", escape(k), escape(&v));
    }
    h.push_str("</table>\n");
}

/// The model author's fragment (`M::documentation_html()`), which brings
/// its own headings.
fn write_model_fragment<M: FmuModel>(h: &mut String) {
    h.push_str("<section class=\"model\">\n");
    h.push_str(M::documentation_html());
    if !M::documentation_html().ends_with('\n') {
        h.push('\n');
    }
    h.push_str("</section>\n");
}

/// The variable counts and the table of every variable.
fn write_variables<M>(h: &mut String, vars: &[Variable<M>], model: &M) {
    let count = |c| vars.iter().filter(|v| v.causality == c).count();
    use crate::variables::Causality as C;
    let _ = writeln!(
        h,
        "<h2>Variables</h2>\n<p>{} variables: {} parameters, {} inputs, {} outputs, {} locals. Value references are \
            unique over all types. \
Start values are those of modelDescription.xml; outputs and locals are calculated by the model during \
    initialization.</p>",
        vars.len(),
        count(C::Parameter),
        count(C::Input),
        count(C::Output),
        count(C::Local)
    );
    // the variable table scrolls inside its box when the window is narrower than it, and the descriptions
    // keep a readable width (not a word per line)
    h.push_str(
        "<div class=\"wide\"><table>\n<tr><th>name</th><th>value \
        reference</th><th>causality</th><th>variability</th><th>type</th><th>unit</th><th>start</th><th>min</th>\
            <th>max</th><th>description</th></tr>\n",
    );
    for v in vars {
        let ty = v.var_type();
        let start = start_cell(v, model);
        let causality = causality_name(v.causality);
        let _ = writeln!(
            h,
            "<tr class=\"{causality}\"><td class=\"name\">{}</td><td \
                class=\"num\">{}</td><td>{causality}</td><td>{}</td><td>{}</td><td>{}</td><td class=\"num\">{}</td><td \
                    class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"desc\">{}</td></tr>",
            escape(v.name),
            v.vr,
            variability_name(v.variability),
            match v.int_type {
                Some(t) => format!("{} ({})", type_name(ty), escape(t.name)),
                None => type_name(ty).to_string(),
            },
            escape(v.unit),
            escape(&start),
            bound_text(ty, v.min),
            bound_text(ty, v.max),
            escape(v.description).replace("&#10;", "<br>"),
        );
    }
    h.push_str("</table></div>\n");
}

/// The start column: the start value of `model` where modelDescription.xml
/// has one, else the `initial` attribute in parentheses.
fn start_cell<M>(v: &Variable<M>, model: &M) -> String {
    if has_start(v.causality) {
        value_text(v, model)
    } else {
        match initial_for(v.causality, v.variability) {
            Ok(Some(initial)) => format!("({initial})"),
            _ => String::new(),
        }
    }
}

/// The Integer code types of the table (modelDescription's TypeDefinitions
/// of `declaredType` Integers) with their range and codes (nothing when no
/// variable has one).
fn write_int_types<M>(h: &mut String, vars: &[Variable<M>]) {
    let types = used_int_types(vars);
    if !types.is_empty() {
        h.push_str("<h2>Integer types</h2>\n<table>\n<tr><th>type</th><th>min</th><th>max</th><th>codes</th></tr>\n");
        for t in types {
            let _ = writeln!(
                h,
                "<tr><td><code>{}</code></td><td class=\"num\">{}</td><td class=\"num\">{}</td><td>{}</td></tr>",
                escape(t.name),
                t.min,
                t.max,
                escape(t.description)
            );
        }
        h.push_str("</table>\n");
    }
}

/// The units of the table in SI base units (nothing when no variable has a
/// unit).
fn write_units<M>(h: &mut String, vars: &[Variable<M>]) {
    let units = used_units(vars);
    if !units.is_empty() {
        h.push_str("<h2>Units</h2>\n<table>\n<tr><th>unit</th><th>in SI base units</th></tr>\n");
        for u in units {
            let mut parts = Vec::new();
            if u.factor != 1.0 {
                parts.push(format_real(u.factor));
            }
            for (sym, e) in [("kg", u.kg), ("m", u.m), ("s", u.s), ("A", u.a), ("K", u.k), ("rad", u.rad)] {
                match e {
                    0 => {}
                    1 => parts.push(sym.to_string()),
                    e => parts.push(format!("{sym}<sup>{e}</sup>")),
                }
            }
            let si = if parts.is_empty() { "1".to_string() } else { parts.join(" &middot; ") };
            let _ = writeln!(h, "<tr><td><code>{}</code></td><td>{si}</td></tr>", escape(u.name));
        }
        h.push_str("</table>\n");
    }
}

/// The parameters of `M` as a Markdown section (docs/parameters.md): one
/// row per parameter with its unit, default, the value of every preset
/// that differs from the default (a column per preset that differs
/// anywhere), bounds, variability, value reference and description. The
/// defaults are read from `M::default()` like modelDescription.xml's start
/// values, the preset values from `presets`.
pub fn parameters_markdown<M: FmuModel>(presets: &[crate::presets::Preset]) -> String {
    let model = M::default();
    let params: Vec<&Variable<M>> =
        M::variables().iter().filter(|v| v.causality == crate::variables::Causality::Parameter).collect();
    let default_of = |v: &Variable<M>| value_text(v, &model);
    let preset_text = |p: &crate::presets::Preset, v: &Variable<M>| {
        p.values.iter().find(|(n, _, _)| *n == v.name).map(|(_, x, _)| param_value_text(*x))
    };
    let differs = |p: &crate::presets::Preset, v: &Variable<M>| preset_text(p, v).is_some_and(|x| x != default_of(v));
    let columns: Vec<&crate::presets::Preset> =
        presets.iter().filter(|p| params.iter().any(|v| differs(p, v))).collect();
    let mut h = String::new();
    let _ = writeln!(h, "## {}\n\n{}\n", M::MODEL_NAME, md_cell(M::DESCRIPTION));
    if !columns.is_empty() {
        h.push_str("A preset's column shows its value where it differs from the default:");
        for p in &columns {
            let _ = write!(h, " `{}` ({}),", p.name, md_cell(p.description));
        }
        h.pop();
        h.push_str(".\n\n");
    }
    h.push_str("| name | unit | default |");
    columns.iter().for_each(|p| {
        let _ = write!(h, " {} |", p.name);
    });
    h.push_str(" min | max | variability | value reference | description |\n|---|---|---|");
    columns.iter().for_each(|_| h.push_str("---|"));
    h.push_str("---|---|---|---|---|\n");
    for v in params {
        let ty = v.var_type();
        let _ = write!(h, "| `{}` | {} | {} |", v.name, v.unit, default_of(v));
        for p in &columns {
            let cell = if differs(p, v) { preset_text(p, v).unwrap_or_default() } else { String::new() };
            let _ = write!(h, " {cell} |");
        }
        let min = match (v.min, v.min_exclusive) {
            (Some(_), true) => format!("> {}", bound_text(ty, v.min)),
            _ => bound_text(ty, v.min),
        };
        let _ = writeln!(
            h,
            " {min} | {} | {} | {} | {} |",
            bound_text(ty, v.max),
            variability_name(v.variability),
            v.vr,
            md_cell(v.description)
        );
    }
    h
}

/// A preset value as modelDescription.xml writes a start value.
fn param_value_text(v: crate::presets::ParamValue) -> String {
    match v {
        crate::presets::ParamValue::Real(x) => format_real(x),
        crate::presets::ParamValue::Integer(i) => i.to_string(),
        crate::presets::ParamValue::Boolean(b) => b.to_string(),
    }
}

/// Text for a Markdown table cell: `|` escaped, line breaks as spaces.
fn md_cell(text: &str) -> String {
    text.replace('|', "\\|").replace('\n', " ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::xml::tests::Toy;

    #[test]
    fn page_is_self_contained_and_lists_every_variable() {
        let html = documentation_html::<Toy>();
        assert!(html.starts_with("<!DOCTYPE html>"));
        assert!(html.ends_with("</html>\n"));
        assert!(!html.contains("src=") && !html.contains("href="), "no external resources");
        assert!(html.contains("<title>Toy &amp; Co</title>"));
        assert!(html.contains("<p>y = k u</p>"), "model fragment included verbatim");
        for v in Toy::variables() {
            assert!(html.contains(&format!("<td class=\"name\">{}</td>", v.name)), "{}", v.name);
        }
        assert!(html.contains(
            "<td class=\"name\">k</td><td \
                class=\"num\">10</td><td>parameter</td><td>fixed</td><td>Real</td><td>N.m/rad</td><td \
                    class=\"num\">0.1</td><td class=\"num\">0.0</td><td class=\"num\">1000000.0</td><td \
                        class=\"desc\">stiffness &lt;k&gt; &amp; &quot;friends&quot;</td>"
        ));
        assert!(html.contains("<td class=\"num\">(calculated)</td>"));
        assert!(html.contains(
            "<td class=\"name\">state</td><td \
            class=\"num\">21</td><td>output</td><td>discrete</td><td>Integer (ToyState)</td>"
        ));
        assert!(html.contains("<h2>Integer types</h2>"));
        assert!(html.contains(
            "<tr><td><code>ToyState</code></td><td class=\"num\">0</td><td class=\"num\">2</td><td>0 \
            off, 1 on, 2 broken</td></tr>"
        ));
        assert!(html.contains("<td class=\"num\">1</td><td class=\"num\">9</td>"), "integer bounds");
        assert!(html.contains("speed<br>second line"));
        assert!(html.contains(
            "<code>rpm</code></td><td>0.10471975511965977 &middot; s<sup>-1</sup> &middot; \
            rad</td>"
        ));
    }

    /// One row per parameter, a column only for a preset that differs
    /// from the default somewhere, the table's `|` escaped.
    #[test]
    fn parameter_table_in_markdown() {
        use crate::presets::{ParamValue, Preset};
        let same =
            Preset { name: "same", description: "as the default", values: vec![("k", ParamValue::Real(0.1), "")] };
        let stiff = Preset { name: "stiff", description: "stiffer", values: vec![("k", ParamValue::Real(2.0), "")] };
        let md = parameters_markdown::<Toy>(&[same, stiff]);
        assert!(md.starts_with("## Toy & Co\n"), "{md}");
        assert!(md.contains("| name | unit | default | stiff | min |"), "{md}");
        assert!(!md.contains("| same |"), "{md}");
        assert!(md.contains("| `k` | N.m/rad | 0.1 | 2.0 | 0.0 | 1000000.0 | fixed | 10 |"), "{md}");
        let params = Toy::variables().iter().filter(|v| v.causality == crate::variables::Causality::Parameter).count();
        assert_eq!(md.lines().filter(|l| l.starts_with("| `")).count(), params);
        assert_eq!(md_cell("|dw| > 0"), "\\|dw\\| > 0");
    }

    #[test]
    fn page_is_deterministic() {
        assert_eq!(documentation_html::<Toy>(), documentation_html::<Toy>());
    }
}
