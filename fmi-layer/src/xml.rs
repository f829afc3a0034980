//! modelDescription.xml generation from the variable table.
//!
//! [`model_description`] writes a complete FMI 2.0 Co-Simulation
//! modelDescription.xml for a model: identity, capability flags, the unit
//! definitions of every unit the table uses, log categories, the default
//! experiment, one ScalarVariable per table entry (start values read from
//! `M::default()` through the getters) and the ModelStructure.
//!
//! The output is deterministic (no generation date), so the copies committed
//! under `modelDescription/` can be compared with what the code generates.
//!
//! Everything the FMI 2.0 standard forbids and that the table could express
//! (an unknown unit, an illegal causality/variability pair, a start value
//! outside its bounds, a non-finite number, a duplicate name or value
//! reference) is refused with a panic naming the variable, so a wrong table
//! fails the unit tests and the packaging tool instead of producing an FMU
//! that a master rejects.

use crate::model::FmuModel;
use crate::variables::{summary, Accessor, Causality, IntegerType, VarType, Variability, Variable};
use std::collections::HashSet;
use std::fmt::Write;

/// Version of the generating crate, written into `generationTool`.
pub const GENERATION_TOOL: &str = concat!("dht fmi-layer ", env!("CARGO_PKG_VERSION"));

/// Log categories declared in modelDescription.xml (name, description):
/// exactly those the ABI filters on.
pub use crate::instance::LOG_CATEGORIES;

/// A unit known to the generator, with its SI base-unit exponents.
/// A value `v` in this unit is `factor * v` in the base units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnitDef {
    pub name: &'static str,
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub a: i32,
    pub k: i32,
    pub rad: i32,
    pub factor: f64,
}

const fn unit(name: &'static str, kg: i32, m: i32, s: i32, a: i32, k: i32, rad: i32) -> UnitDef {
    UnitDef { name, kg, m, s, a, k, rad, factor: 1.0 }
}

const fn scaled(name: &'static str, kg: i32, m: i32, s: i32, rad: i32, factor: f64) -> UnitDef {
    UnitDef { name, kg, m, s, a: 0, k: 0, rad, factor }
}

/// Every unit a variable table may use. A unit missing here makes
/// [`model_description`] panic: add it with its exponents rather than
/// leaving it undeclared. Angles carry the `rad` exponent (FMI 2.0 keeps
/// radians as a base unit so rad/s and 1/s stay distinct).
pub const UNITS: &[UnitDef] = &[
    //    name          kg  m   s   A  K  rad
    unit("1", 0, 0, 0, 0, 0, 0),
    unit("rad", 0, 0, 0, 0, 0, 1),
    scaled("deg", 0, 0, 0, 1, std::f64::consts::PI / 180.0),
    unit("rad/s", 0, 0, -1, 0, 0, 1),
    scaled("rpm", 0, 0, -1, 1, 2.0 * std::f64::consts::PI / 60.0),
    unit("rad/s2", 0, 0, -2, 0, 0, 1),
    unit("rad/s3", 0, 0, -3, 0, 0, 1),
    unit("s/rad", 0, 0, 1, 0, 0, -1),
    unit("s2/rad", 0, 0, 2, 0, 0, -1),
    unit("s", 0, 0, 1, 0, 0, 0),
    unit("1/s", 0, 0, -1, 0, 0, 0),
    unit("Hz", 0, 0, -1, 0, 0, 0),
    unit("m", 0, 1, 0, 0, 0, 0),
    unit("m2", 0, 2, 0, 0, 0, 0),
    unit("m3", 0, 3, 0, 0, 0, 0),
    unit("m/s", 0, 1, -1, 0, 0, 0),
    scaled("km/h", 0, 1, -1, 0, 1.0 / 3.6),
    unit("m/s2", 0, 1, -2, 0, 0, 0),
    unit("m/s3", 0, 1, -3, 0, 0, 0),
    unit("kg", 1, 0, 0, 0, 0, 0),
    unit("kg/s", 1, 0, -1, 0, 0, 0),
    unit("kg/m3", 1, -3, 0, 0, 0, 0),
    unit("kg.m2", 1, 2, 0, 0, 0, 0),
    unit("N", 1, 1, -2, 0, 0, 0),
    unit("N/m", 1, 0, -2, 0, 0, 0),
    unit("N.s/m", 1, 0, -1, 0, 0, 0),
    unit("N.m", 1, 2, -2, 0, 0, 0),
    unit("N.m/s", 1, 2, -3, 0, 0, 0),
    unit("N.m/m", 1, 1, -2, 0, 0, 0),
    unit("N.m.s/m", 1, 1, -1, 0, 0, 0),
    unit("rad/s2/N.m", -1, -2, 0, 0, 0, 1),
    unit("N.m/rad", 1, 2, -2, 0, 0, -1),
    unit("N.m.s/rad", 1, 2, -1, 0, 0, -1),
    unit("N.m/Pa", 0, 3, 0, 0, 0, 0),
    unit("Pa", 1, -1, -2, 0, 0, 0),
    unit("Pa/s", 1, -1, -3, 0, 0, 0),
    scaled("bar", 1, -1, -2, 0, 1.0e5),
    unit("J", 1, 2, -2, 0, 0, 0),
    unit("J/kg", 0, 2, -2, 0, 0, 0),
    unit("kg/J", 0, -2, 2, 0, 0, 0),
    scaled("g/kWh", 0, -2, 2, 0, 1.0e-3 / 3.6e6),
    unit("W", 1, 2, -3, 0, 0, 0),
    unit("V", 1, 2, -3, -1, 0, 0),
    unit("A", 0, 0, 0, 1, 0, 0),
    unit("Ohm", 1, 2, -3, -2, 0, 0),
    unit("K", 0, 0, 0, 0, 1, 0),
];

/// The definition of `name` in [`UNITS`], if any.
pub fn unit_def(name: &str) -> Option<&'static UnitDef> {
    UNITS.iter().find(|u| u.name == name)
}

/// The base-unit element of `u` with the tag `tag` (`BaseUnit` in
/// modelDescription.xml, `ssc:BaseUnit` in SSP files): the non-zero SI
/// exponents, then the factor unless it is 1, as in
/// `<BaseUnit s="-1" rad="1" factor="0.10471975511965977"/>`.
pub fn base_unit_element(tag: &str, u: &UnitDef) -> String {
    let mut x = format!("<{tag}");
    for (attr, e) in [("kg", u.kg), ("m", u.m), ("s", u.s), ("A", u.a), ("K", u.k), ("rad", u.rad)] {
        if e != 0 {
            let _ = write!(x, " {attr}=\"{e}\"");
        }
    }
    if u.factor != 1.0 {
        let _ = write!(x, " factor=\"{}\"", format_real(u.factor));
    }
    x.push_str("/>");
    x
}

/// The declared type of the Real variables with a given unit, written to
/// TypeDefinitions as `<SimpleType name><Real quantity unit displayUnit
/// nominal/></SimpleType>` (the variables refer to it with
/// `declaredType`, and keep their own `unit` for readers that do not
/// resolve types). The display unit is declared as a `<DisplayUnit>` of the
/// unit, with the factor from the two units' definitions in [`UNITS`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RealType {
    pub unit: &'static str,
    /// Type name (unique).
    pub name: &'static str,
    /// Physical quantity (Modelica.Units.SI naming).
    pub quantity: &'static str,
    /// Unit a tool shows the values in, `""` for the unit itself.
    pub display_unit: &'static str,
    /// Typical magnitude where it is far from 1 (scaling for tools).
    pub nominal: Option<f64>,
}

const fn rt(
    unit: &'static str,
    name: &'static str,
    quantity: &'static str,
    display_unit: &'static str,
    nominal: Option<f64>,
) -> RealType {
    RealType { unit, name, quantity, display_unit, nominal }
}

/// The declared types by unit. Vehicle speeds (m/s) show in km/h, shaft
/// speeds (rad/s) in rpm, pressures in bar, angles in deg. A unit without
/// an entry (dimensionless, or a compound unit of a controller gain)
/// gets no declared type.
pub const REAL_TYPES: &[RealType] = &[
    rt("rad", "Angle", "Angle", "deg", None),
    rt("rad/s", "AngularVelocity", "AngularVelocity", "rpm", None),
    rt("rpm", "AngularVelocity_rpm", "AngularVelocity", "", None),
    rt("rad/s2", "AngularAcceleration", "AngularAcceleration", "", None),
    rt("rad/s3", "AngularJerk", "AngularJerk", "", None),
    rt("s", "Time", "Time", "", None),
    rt("m", "Length", "Length", "", None),
    rt("m2", "Area", "Area", "", None),
    rt("m3", "Volume", "Volume", "", None),
    rt("m/s", "Velocity", "Velocity", "km/h", None),
    rt("km/h", "Velocity_kmh", "Velocity", "", None),
    rt("m/s2", "Acceleration", "Acceleration", "", None),
    rt("m/s3", "Jerk", "Jerk", "", None),
    rt("kg", "Mass", "Mass", "", Some(1e3)),
    rt("kg/s", "MassFlowRate", "MassFlowRate", "", None),
    rt("kg/m3", "Density", "Density", "", None),
    rt("kg.m2", "MomentOfInertia", "MomentOfInertia", "", None),
    rt("N", "Force", "Force", "", None),
    rt("N/m", "TranslationalSpringConstant", "TranslationalSpringConstant", "", None),
    rt("N.s/m", "TranslationalDampingConstant", "TranslationalDampingConstant", "", None),
    rt("N.m", "Torque", "Torque", "", Some(1e2)),
    rt("N.m/s", "TorqueRate", "TorqueRate", "", Some(1e3)),
    rt("N.m/rad", "RotationalSpringConstant", "RotationalSpringConstant", "", Some(1e4)),
    rt("N.m.s/rad", "RotationalDampingConstant", "RotationalDampingConstant", "", None),
    rt("Pa", "Pressure", "Pressure", "bar", Some(1e6)),
    rt("Pa/s", "PressureRate", "PressureRate", "", Some(1e6)),
    rt("bar", "Pressure_bar", "Pressure", "", None),
    rt("J", "Energy", "Energy", "", Some(1e6)),
    rt("W", "Power", "Power", "", Some(1e5)),
    rt("V", "Voltage", "ElectricPotential", "", None),
    rt("A", "Current", "ElectricCurrent", "", None),
    rt("Ohm", "Resistance", "Resistance", "", None),
    rt("K", "Temperature", "ThermodynamicTemperature", "", None),
];

/// The declared type of the Real variables with unit `unit`, if any.
pub fn real_type(unit: &str) -> Option<&'static RealType> {
    REAL_TYPES.iter().find(|t| t.unit == unit)
}

/// Factor of the display unit of `t`: a value in the display unit is this
/// factor times the value in the type's unit (FMI 2.0 DisplayUnit).
pub fn display_factor(t: &RealType) -> Option<f64> {
    if t.display_unit.is_empty() {
        return None;
    }
    let (u, d) = (unit_def(t.unit)?, unit_def(t.display_unit)?);
    // rounded to 15 significant digits: 1 / (1 / 3.6) is 3.6, not
    // 3.5999999999999996
    format!("{:.14e}", u.factor / d.factor).parse().ok()
}

/// FMI spelling of a causality.
pub fn causality_name(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
    }
}

/// FMI spelling of a variability.
pub fn variability_name(v: Variability) -> &'static str {
    match v {
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

/// FMI element name of a type.
pub fn type_name(t: VarType) -> &'static str {
    match t {
        VarType::Real => "Real",
        VarType::Integer => "Integer",
        VarType::Boolean => "Boolean",
        VarType::String => "String",
    }
}

/// The `initial` attribute the generator writes for a causality/variability
/// pair (FMI 2.0 section 2.2.7), or an error for a pair the standard forbids.
///
/// - parameter (fixed, tunable): `exact`, start required;
/// - input (discrete, continuous): no `initial` attribute allowed, start
///   required;
/// - output, local (discrete, continuous; local also fixed, tunable):
///   `calculated`, no start: the model computes them in
///   fmi2ExitInitializationMode.
pub fn initial_for(c: Causality, v: Variability) -> Result<Option<&'static str>, String> {
    use Causality as C;
    use Variability as V;
    match (c, v) {
        (C::Parameter, V::Fixed | V::Tunable) => Ok(Some("exact")),
        (C::Input, V::Discrete | V::Continuous) => Ok(None),
        (C::Output, V::Discrete | V::Continuous) => Ok(Some("calculated")),
        (C::Local, _) => Ok(Some("calculated")),
        _ => Err(format!(
            "causality=\"{}\" with variability=\"{}\" is not allowed by FMI 2.0",
            causality_name(c),
            variability_name(v)
        )),
    }
}

/// Whether the generator writes a start value for this causality: parameters
/// and inputs (required there), never outputs and locals (initial="calculated"
/// forbids one).
pub fn has_start(c: Causality) -> bool {
    matches!(c, Causality::Parameter | Causality::Input)
}

/// Shortest text that parses back to exactly `x` (an xs:double without
/// INF/NaN). Panics on a non-finite value: the table must not declare one.
pub fn format_real(x: f64) -> String {
    assert!(x.is_finite(), "non-finite value {x} cannot be written to modelDescription.xml");
    // `{:?}` is the shortest round-trip representation ("0.1", "1e-7",
    // "100.0"), all valid xs:double lexical forms.
    let s = format!("{x:?}");
    if s == "-0.0" {
        "0.0".to_string()
    } else {
        s
    }
}

/// An f64 bound of an Integer variable as i32 text; panics unless integral.
fn format_int_bound(name: &str, what: &str, x: f64) -> String {
    assert!(
        x.is_finite() && x.fract() == 0.0 && x >= i32::MIN as f64 && x <= i32::MAX as f64,
        "Integer variable \"{name}\": {what} {x} is not an i32"
    );
    format!("{}", x as i32)
}

/// Escape text for an XML attribute value or element content. Line breaks
/// and tabs become character references (attribute-value normalisation
/// would otherwise turn them into spaces); other control characters are not
/// allowed in XML 1.0 and panic.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for ch in s.chars() {
        match ch {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\n' => out.push_str("&#10;"),
            '\r' => out.push_str("&#13;"),
            '\t' => out.push_str("&#9;"),
            c if (c as u32) < 0x20 || c == '\u{FFFE}' || c == '\u{FFFF}' => {
                panic!("character U+{:04X} is not allowed in XML 1.0 (in {s:?})", c as u32)
            }
            c => out.push(c),
        }
    }
    out
}

/// Check the table of `M` against the FMI 2.0 rules the generator relies on.
/// Panics naming the offending variable.
pub(crate) fn check_table<M: FmuModel>(vars: &[Variable<M>]) {
    let mut names = HashSet::new();
    let mut vrs = HashSet::new();
    for v in vars {
        assert!(!v.name.is_empty(), "a variable of {} has an empty name", M::MODEL_IDENTIFIER);
        assert!(
            !v.name.chars().any(|c| c == '\n' || c == '\r' || c == '\t'),
            "variable name {:?} contains a line break or tab (not allowed with variableNamingConvention=\"flat\")",
            v.name
        );
        assert!(names.insert(v.name), "variable name \"{}\" is used twice", v.name);
        assert!(vrs.insert(v.vr), "value reference {} is used twice (second time by \"{}\")", v.vr, v.name);
        if let Err(e) = initial_for(v.causality, v.variability) {
            panic!("variable \"{}\": {e}", v.name);
        }
        let ty = v.var_type();
        if ty != VarType::Real {
            assert!(
                v.variability != Variability::Continuous,
                "variable \"{}\" is {} and must not be continuous",
                v.name,
                type_name(ty)
            );
            assert!(v.unit.is_empty(), "variable \"{}\" is {} and cannot carry a unit", v.name, type_name(ty));
        }
        if matches!(ty, VarType::Boolean | VarType::String) {
            assert!(
                v.min.is_none() && v.max.is_none(),
                "{} variable \"{}\" cannot have min/max",
                type_name(ty),
                v.name
            );
        }
        if ty == VarType::String {
            assert!(
                v.causality == Causality::Parameter && v.variability == Variability::Fixed,
                "String variable \"{}\" must be a fixed parameter (the layer sets Strings only before initialization)",
                v.name
            );
        }
        if let Some(t) = v.int_type {
            assert!(
                ty == VarType::Integer,
                "variable \"{}\" has the Integer type {} but is {}",
                v.name,
                t.name,
                type_name(ty)
            );
            assert!(t.min <= t.max, "Integer type {}: min {} > max {}", t.name, t.min, t.max);
        }
        if !v.unit.is_empty() && unit_def(v.unit).is_none() {
            panic!(
                "variable \"{}\" uses unit \"{}\" which is not in fmi_layer::xml::UNITS; add it with its base-unit \
                exponents",
                v.name, v.unit
            );
        }
        if let (Some(lo), Some(hi)) = (v.min, v.max) {
            assert!(lo <= hi, "variable \"{}\": min {lo} > max {hi}", v.name);
        }
        let settable = v.is_settable();
        match v.causality {
            Causality::Parameter | Causality::Input => {
                assert!(settable, "{} \"{}\" needs a setter", causality_name(v.causality), v.name)
            }
            Causality::Output | Causality::Local => {
                assert!(!settable, "{} \"{}\" must not have a setter", causality_name(v.causality), v.name)
            }
        }
    }
}

pub(crate) fn write_bounds<M>(out: &mut String, v: &Variable<M>) {
    let ty = v.var_type();
    for (attr, bound) in [("min", v.min), ("max", v.max)] {
        if let Some(b) = bound {
            let text = match ty {
                VarType::Integer => format_int_bound(v.name, attr, b),
                _ => format_real(b),
            };
            let _ = write!(out, " {attr}=\"{text}\"");
        }
    }
}

pub(crate) fn start_text<M>(v: &Variable<M>, model: &M) -> String {
    if v.var_type() == VarType::String {
        return escape(&value_text(v, model));
    }
    let x = v.value_f64(model);
    assert!(x.is_finite(), "variable \"{}\": start value {x} is not finite", v.name);
    if let Some(lo) = v.min {
        assert!(x >= lo, "variable \"{}\": start value {x} is below min {lo}", v.name);
    }
    if let Some(hi) = v.max {
        assert!(x <= hi, "variable \"{}\": start value {x} is above max {hi}", v.name);
    }
    value_text(v, model)
}

/// The value of `v` in `model` as modelDescription.xml writes a start
/// value (Reals by [`format_real`], Booleans `true`/`false`, Strings as
/// they are: the caller escapes them).
pub(crate) fn value_text<M>(v: &Variable<M>, model: &M) -> String {
    match v.access {
        Accessor::Real { get, .. } => format_real(get(model)),
        Accessor::Integer { get, .. } => format!("{}", get(model)),
        Accessor::Boolean { get, .. } => (if get(model) { "true" } else { "false" }).to_string(),
        Accessor::String { get, .. } => get(model).to_string(),
    }
}

/// The Integer code types used by the table, in table order, each once.
/// Panics when two different types share a name.
pub fn used_int_types<M>(vars: &[Variable<M>]) -> Vec<&'static IntegerType> {
    let mut out: Vec<&'static IntegerType> = Vec::new();
    for t in vars.iter().filter_map(|v| v.int_type) {
        assert!(
            t.items.is_empty() || t.items.len() as i64 == i64::from(t.max) - i64::from(t.min) + 1,
            "Integer type {}: {} item names for the codes {}..={}",
            t.name,
            t.items.len(),
            t.min,
            t.max
        );
        match out.iter().find(|u| u.name == t.name) {
            Some(u) => assert!(*u == t, "two Integer types are named {}", t.name),
            None => out.push(t),
        }
    }
    out
}

/// The declared types of the Real variables of the table, in the order of
/// [`REAL_TYPES`].
pub fn used_real_types<M>(vars: &[Variable<M>]) -> Vec<&'static RealType> {
    REAL_TYPES.iter().filter(|t| vars.iter().any(|v| v.var_type() == VarType::Real && v.unit == t.unit)).collect()
}

/// The units used by the table, in the order of [`UNITS`].
pub fn used_units<M>(vars: &[Variable<M>]) -> Vec<&'static UnitDef> {
    UNITS.iter().filter(|u| vars.iter().any(|v| v.unit == u.name)).collect()
}

/// The 1-based indices (ascending) of the knowns the initial value of
/// output `v` is computed from, by its [`InitialDeps`]: the named inputs
/// and parameters, and every parameter with `all_parameters`. Panics on a
/// name that is not an input or parameter of the table.
pub fn initial_dependencies<M>(vars: &[Variable<M>], v: &Variable<M>) -> Vec<usize> {
    let deps = v.initial_deps;
    for name in deps.knowns {
        let known = vars.iter().find(|k| k.name == *name).unwrap_or_else(|| {
            panic!("output \"{}\": initial dependency \"{name}\" is not a variable of the table", v.name)
        });
        assert!(
            matches!(known.causality, Causality::Input | Causality::Parameter),
            "output \"{}\": initial dependency \"{name}\" is {}, not an input or parameter",
            v.name,
            causality_name(known.causality)
        );
    }
    vars.iter()
        .enumerate()
        .filter(|(_, k)| deps.knowns.contains(&k.name) || (deps.all_parameters && k.causality == Causality::Parameter))
        .map(|(i, _)| i + 1)
        .collect()
}

/// The complete modelDescription.xml of `M` (FMI 2.0 Co-Simulation).
///
/// ScalarVariables are written in table order, so the index used in
/// ModelStructure is the 1-based position in `M::variables()`.
/// Panics when the table breaks an FMI 2.0 rule (see the module docs).
pub fn model_description<M: FmuModel>() -> String {
    let vars = M::variables();
    check_table::<M>(vars);
    let model = M::default();
    let mut x = String::with_capacity(256 * vars.len() + 4096);
    write_header::<M>(&mut x);
    write_unit_definitions(&mut x, vars);
    write_type_definitions(&mut x, vars);
    write_log_categories(&mut x);
    write_default_experiment::<M>(&mut x);
    write_model_variables(&mut x, vars, &model);
    write_model_structure(&mut x, vars);
    x.push_str("\n</fmiModelDescription>\n");
    x
}

/// The XML declaration, the fmiModelDescription start tag and the
/// CoSimulation element.
fn write_header<M: FmuModel>(x: &mut String) {
    x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        x,
        "<fmiModelDescription\n  fmiVersion=\"2.0\"\n  modelName=\"{}\"\n  guid=\"{}\"\n  description=\"{}\"\
            \n  version=\"{}\"\n  generationTool=\"{}\"\n  variableNamingConvention=\"flat\"\
            \n  numberOfEventIndicators=\"0\">",
        escape(M::MODEL_NAME),
        escape(M::GUID),
        escape(M::DESCRIPTION),
        env!("CARGO_PKG_VERSION"),
        escape(GENERATION_TOOL),
    );

    let _ = writeln!(
        x,
        "\n  <CoSimulation\n    modelIdentifier=\"{}\"\n    canHandleVariableCommunicationStepSize=\"true\"\
            \n    canInterpolateInputs=\"false\"\n    maxOutputDerivativeOrder=\"0\"\
            \n    canRunAsynchronuously=\"false\"\n    canBeInstantiatedOnlyOncePerProcess=\"false\"\
            \n    canNotUseMemoryManagementFunctions=\"true\"\n    canGetAndSetFMUstate=\"true\"\
            \n    canSerializeFMUstate=\"true\"\n    providesDirectionalDerivative=\"false\"/>",
        escape(M::MODEL_IDENTIFIER)
    );
}

/// UnitDefinitions: every unit of the table with its base units and the
/// display unit of its Real type (nothing when no variable has a unit).
pub(crate) fn write_unit_definitions<M>(x: &mut String, vars: &[Variable<M>]) {
    let units = used_units(vars);
    if !units.is_empty() {
        x.push_str("\n  <UnitDefinitions>\n");
        for u in units {
            let _ = writeln!(x, "    <Unit name=\"{}\">\n      {}", escape(u.name), base_unit_element("BaseUnit", u));
            if let Some(t) = real_type(u.name) {
                if let Some(f) = display_factor(t) {
                    let _ = writeln!(
                        x,
                        "      <DisplayUnit name=\"{}\" factor=\"{}\"/>",
                        escape(t.display_unit),
                        format_real(f)
                    );
                }
            }
            x.push_str("    </Unit>\n");
        }
        x.push_str("  </UnitDefinitions>\n");
    }
}

/// TypeDefinitions: (name, description, the type element with its
/// attributes) of the Real types, then the Integer code types.
fn write_type_definitions<M>(x: &mut String, vars: &[Variable<M>]) {
    let mut types: Vec<(&str, &str, String)> = Vec::new();
    for t in used_real_types(vars) {
        let mut element = format!("Real quantity=\"{}\" unit=\"{}\"", escape(t.quantity), escape(t.unit));
        if display_factor(t).is_some() {
            let _ = write!(element, " displayUnit=\"{}\"", escape(t.display_unit));
        }
        if let Some(n) = t.nominal {
            let _ = write!(element, " nominal=\"{}\"", format_real(n));
        }
        types.push((t.name, "", element));
    }
    for t in used_int_types(vars) {
        types.push((t.name, t.description, format!("Integer min=\"{}\" max=\"{}\"", t.min, t.max)));
    }
    if !types.is_empty() {
        x.push_str("\n  <TypeDefinitions>\n");
        for (name, description, element) in &types {
            let _ = write!(x, "    <SimpleType name=\"{}\"", escape(name));
            if !description.is_empty() {
                let _ = write!(x, " description=\"{}\"", escape(description));
            }
            let _ = writeln!(x, ">\n      <{element}/>\n    </SimpleType>");
        }
        x.push_str("  </TypeDefinitions>\n");
    }
}

/// LogCategories: the layer's [`LOG_CATEGORIES`].
pub(crate) fn write_log_categories(x: &mut String) {
    x.push_str("\n  <LogCategories>\n");
    for (name, description) in LOG_CATEGORIES.iter() {
        let _ = writeln!(x, "    <Category name=\"{}\" description=\"{}\"/>", escape(name), escape(description));
    }
    x.push_str("  </LogCategories>\n");
}

/// DefaultExperiment of `M`; panics unless start < stop and step > 0.
pub(crate) fn write_default_experiment<M: FmuModel>(x: &mut String) {
    let exp = M::default_experiment();
    assert!(
        exp.start_time < exp.stop_time && exp.step_size > 0.0,
        "{}: default experiment needs start < stop and step > 0",
        M::MODEL_IDENTIFIER
    );
    let _ = writeln!(
        x,
        "\n  <DefaultExperiment startTime=\"{}\" stopTime=\"{}\" stepSize=\"{}\"/>",
        format_real(exp.start_time),
        format_real(exp.stop_time),
        format_real(exp.step_size)
    );
}

/// ModelVariables: every variable in table order (index = 1-based
/// position), with the start value of `model` where FMI 2.0 wants one.
fn write_model_variables<M>(x: &mut String, vars: &[Variable<M>], model: &M) {
    x.push_str("\n  <ModelVariables>\n");
    for (i, v) in vars.iter().enumerate() {
        let index = i + 1;
        let _ = write!(
            x,
            "    <!-- {index} -->\n    <ScalarVariable name=\"{}\" valueReference=\"{}\"",
            escape(v.name),
            v.vr
        );
        if !v.description.is_empty() {
            let _ = write!(x, " description=\"{}\"", escape(&summary(v.description)));
        }
        let _ = write!(
            x,
            " causality=\"{}\" variability=\"{}\"",
            causality_name(v.causality),
            variability_name(v.variability)
        );
        if let Ok(Some(initial)) = initial_for(v.causality, v.variability) {
            let _ = write!(x, " initial=\"{initial}\"");
        }
        let _ = write!(x, ">\n      <{}", type_name(v.var_type()));
        let declared = match v.var_type() {
            VarType::Real => real_type(v.unit).map(|t| t.name),
            VarType::Integer => v.int_type.map(|t| t.name),
            VarType::Boolean | VarType::String => None,
        };
        if let Some(name) = declared {
            let _ = write!(x, " declaredType=\"{}\"", escape(name));
        }
        if !v.unit.is_empty() {
            let _ = write!(x, " unit=\"{}\"", escape(v.unit));
        }
        write_bounds(x, v);
        if has_start(v.causality) {
            let _ = write!(x, " start=\"{}\"", start_text(v, model));
        }
        x.push_str("/>\n    </ScalarVariable>\n");
    }
    x.push_str("  </ModelVariables>\n");
}

/// ModelStructure. Outputs: exactly the outputs, by index, each with dependencies=""
/// (computed in fmi2DoStep, none depends directly on an input; see
/// `InitialDeps`). InitialUnknowns: FMI 2.0 requires every output with
/// initial="calculated" there (FMPy's validate_fmu checks it), each
/// with the knowns its initial value is computed from. Neither list may
/// be empty, so both are left out when the model has no outputs.
fn write_model_structure<M>(x: &mut String, vars: &[Variable<M>]) {
    let outputs: Vec<usize> =
        vars.iter().enumerate().filter(|(_, v)| v.causality == Causality::Output).map(|(i, _)| i + 1).collect();
    if outputs.is_empty() {
        x.push_str("\n  <ModelStructure/>\n");
    } else {
        x.push_str("\n  <ModelStructure>\n    <Outputs>\n");
        for index in &outputs {
            let _ = writeln!(x, "      <Unknown index=\"{index}\" dependencies=\"\"/>");
        }
        x.push_str("    </Outputs>\n    <InitialUnknowns>\n");
        for index in &outputs {
            let deps = initial_dependencies(vars, &vars[index - 1]);
            let list: Vec<String> = deps.iter().map(|i| i.to_string()).collect();
            let _ = writeln!(x, "      <Unknown index=\"{index}\" dependencies=\"{}\"/>", list.join(" "));
        }
        x.push_str("    </InitialUnknowns>\n  </ModelStructure>\n");
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::model::{DefaultExperiment, EventLog};
    use crate::variables::*;
    use serde::{Deserialize, Serialize};

    /// A small model using every kind of table entry.
    #[derive(Debug, Clone, Serialize, Deserialize)]
    pub(crate) struct Toy {
        k: f64,
        n: i32,
        u: f64,
        cmd: i32,
        on: bool,
        y: f64,
        state: i32,
        locked: bool,
        e: f64,
    }

    impl Default for Toy {
        fn default() -> Self {
            Toy { k: 0.1, n: 3, u: -2.5e-7, cmd: 1, on: true, y: 0.0, state: 0, locked: false, e: 0.0 }
        }
    }

    static TOY_STATE: IntegerType = IntegerType {
        name: "ToyState",
        description: "0 off, 1 on, 2 broken",
        min: 0,
        max: 2,
        items: &["off", "on", "broken"],
    };

    static TOY_VARS: &[Variable<Toy>] = &[
        real_param("k", 10, "N.m/rad", Some(0.0), Some(1e6), "stiffness <k> & \"friends\"", |m| m.k, |m, v| m.k = v),
        int_param("n", 11, Some(1.0), Some(9.0), "count", |m| m.n, |m, v| m.n = v),
        real_input("u", 1, "rpm", "speed 'request'", |m| m.u, |m, v| m.u = v),
        int_input("cmd", 2, Some(0.0), Some(2.0), "command", |m| m.cmd, |m, v| m.cmd = v),
        bool_input("on", 3, "enable", |m| m.on, |m, v| m.on = v),
        with_initial_deps(InitialDeps::on(&["u", "k"]), real_output("y", 20, "rad/s", "speed\nsecond line", |m| m.y)),
        with_initial_deps(InitialDeps::NONE, with_int_type(&TOY_STATE, int_output("state", 21, "state", |m| m.state))),
        bool_output("locked", 22, "", |m| m.locked),
        as_local(real_output("e", 30, "J", "energy", |m| m.e)),
    ];

    impl FmuModel for Toy {
        const MODEL_NAME: &'static str = "Toy & Co";
        const MODEL_IDENTIFIER: &'static str = "Toy";
        const GUID: &'static str = "{00000000-0000-0000-0000-000000000001}";
        const DESCRIPTION: &'static str = "toy <model>";
        fn variables() -> &'static [Variable<Self>] {
            TOY_VARS
        }
        fn default_experiment() -> DefaultExperiment {
            DefaultExperiment { start_time: 0.0, stop_time: 10.0, step_size: 0.01 }
        }
        fn documentation_html() -> &'static str {
            "<p>y = k u</p>"
        }
        fn initialize(&mut self, _t: f64, _log: &mut dyn EventLog) -> Result<(), String> {
            Ok(())
        }
        fn do_step(&mut self, _t: f64, _h: f64, _log: &mut dyn EventLog) -> Result<(), String> {
            Ok(())
        }
    }

    /// The elements the XSD orders, in that order.
    const XSD_ORDER: [&str; 8] = [
        "<CoSimulation",
        "<UnitDefinitions>",
        "<LogCategories>",
        "<DefaultExperiment",
        "<ModelVariables>",
        "<ModelStructure>",
        "<Outputs>",
        "<InitialUnknowns>",
    ];

    /// The elements of [`XSD_ORDER`] in the order they stand in `xml`
    /// (each must be present).
    fn element_order(xml: &str) -> Vec<&'static str> {
        let mut found: Vec<(usize, &str)> = XSD_ORDER.iter().map(|e| (xml.find(e).expect(e), *e)).collect();
        found.sort();
        found.into_iter().map(|(_, e)| e).collect()
    }

    #[test]
    fn writes_header_capabilities_and_xsd_order() {
        let xml = model_description::<Toy>();
        assert!(xml.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription"));
        assert!(xml.contains("fmiVersion=\"2.0\""));
        assert!(xml.contains("modelName=\"Toy &amp; Co\""));
        assert!(xml.contains("description=\"toy &lt;model&gt;\""));
        assert!(xml.contains(&format!("generationTool=\"dht fmi-layer {}\"", env!("CARGO_PKG_VERSION"))));
        assert!(!xml.contains("generationDateAndTime"));
        for flag in [
            "modelIdentifier=\"Toy\"",
            "canHandleVariableCommunicationStepSize=\"true\"",
            "canGetAndSetFMUstate=\"true\"",
            "canSerializeFMUstate=\"true\"",
            "canNotUseMemoryManagementFunctions=\"true\"",
            "canInterpolateInputs=\"false\"",
            "maxOutputDerivativeOrder=\"0\"",
            "canRunAsynchronuously=\"false\"",
            "providesDirectionalDerivative=\"false\"",
        ] {
            assert!(xml.contains(flag), "{flag}");
        }
        assert_eq!(element_order(&xml), XSD_ORDER);
        assert!(xml.contains("<DefaultExperiment startTime=\"0.0\" stopTime=\"10.0\" stepSize=\"0.01\"/>"));
        for cat in ["logEvents", "logStatusWarning", "logStatusError", "logAll"] {
            assert!(xml.contains(&format!("<Category name=\"{cat}\"")));
        }
    }

    #[test]
    fn generation_is_deterministic() {
        assert_eq!(model_description::<Toy>(), model_description::<Toy>());
    }

    #[test]
    fn declares_exactly_the_used_units_with_exponents() {
        let xml = model_description::<Toy>();
        assert!(xml.contains("<Unit name=\"N.m/rad\">\n      <BaseUnit kg=\"1\" m=\"2\" s=\"-2\" rad=\"-1\"/>"));
        assert!(xml.contains(
            "<Unit name=\"rad/s\">\n      <BaseUnit s=\"-1\" rad=\"1\"/>\n      <DisplayUnit name=\"rpm\" \
                factor=\"9.54929658551372\"/>\n    </Unit>"
        ));
        assert!(xml.contains(
            "<Unit name=\"rpm\">\n      <BaseUnit s=\"-1\" rad=\"1\" factor=\"0.10471975511965977\"/>\n    </Unit>"
        ));
        assert!(xml.contains("<Unit name=\"J\">\n      <BaseUnit kg=\"1\" m=\"2\" s=\"-2\"/>"));
        assert_eq!(xml.matches("<Unit name=").count(), 4);
    }

    #[test]
    fn scalar_variables_follow_the_fmi2_initial_table() {
        let xml = model_description::<Toy>();
        assert!(xml.contains(
            "<ScalarVariable name=\"k\" valueReference=\"10\" description=\"stiffness &lt;k&gt; &amp; \
                &quot;friends&quot;\" causality=\"parameter\" variability=\"fixed\" initial=\"exact\">\n      <Real \
                    declaredType=\"RotationalSpringConstant\" unit=\"N.m/rad\" min=\"0.0\" max=\"1000000.0\" \
                        start=\"0.1\"/>"
        ));
        assert!(xml.contains(
            "causality=\"parameter\" variability=\"fixed\" initial=\"exact\">\n      <Integer \
            min=\"1\" max=\"9\" start=\"3\"/>"
        ));
        assert!(xml.contains(
            "name=\"u\" valueReference=\"1\" description=\"speed &apos;request&apos;\" causality=\"input\" \
                variability=\"continuous\">\n      <Real declaredType=\"AngularVelocity_rpm\" unit=\"rpm\" \
                    start=\"-2.5e-7\"/>"
        ));
        assert!(xml.contains(
            "name=\"cmd\" valueReference=\"2\" description=\"command\" causality=\"input\" \
            variability=\"discrete\">\n      <Integer min=\"0\" max=\"2\" start=\"1\"/>"
        ));
        assert!(xml.contains("causality=\"input\" variability=\"discrete\">\n      <Boolean start=\"true\"/>"));
        assert!(xml.contains(
            "name=\"y\" valueReference=\"20\" description=\"speed&#10;second line\" causality=\"output\" \
                variability=\"continuous\" initial=\"calculated\">\n      <Real declaredType=\"AngularVelocity\" \
                    unit=\"rad/s\"/>"
        ));
        assert!(xml.contains(
            "name=\"state\" valueReference=\"21\" description=\"state\" causality=\"output\" \
            variability=\"discrete\" initial=\"calculated\">\n      <Integer declaredType=\"ToyState\" min=\"0\" \
                max=\"2\"/>"
        ));
        assert!(xml.contains(
            "name=\"locked\" valueReference=\"22\" causality=\"output\" variability=\"discrete\" \
            initial=\"calculated\">\n      <Boolean/>"
        ));
        assert!(xml.contains(
            "name=\"e\" valueReference=\"30\" description=\"energy\" causality=\"local\" \
            variability=\"continuous\" initial=\"calculated\">\n      <Real declaredType=\"Energy\" unit=\"J\"/>"
        ));
        // inputs never carry initial; outputs and locals never carry start
        for block in xml.split("<ScalarVariable").skip(1) {
            let block = &block[..block.find("</ScalarVariable>").unwrap()];
            if block.contains("causality=\"input\"") {
                assert!(!block.contains("initial="), "{block}");
                assert!(block.contains("start="), "{block}");
            }
            if block.contains("initial=\"calculated\"") {
                assert!(!block.contains("start="), "{block}");
            }
        }
    }

    #[test]
    fn model_structure_lists_every_output_with_its_dependencies() {
        let xml = model_description::<Toy>();
        let ms = &xml[xml.find("<ModelStructure>").unwrap()..];
        // Step Mode: computed in doStep, no direct dependency on an input.
        let outputs = "<Outputs>\n      <Unknown index=\"6\" dependencies=\"\"/>\n      <Unknown index=\"7\" \
            dependencies=\"\"/>\n      <Unknown index=\"8\" dependencies=\"\"/>\n    </Outputs>";
        assert!(ms.contains(outputs), "{ms}");
        // Initialization: y from u and k (ascending), state constant,
        // locked (default) from every parameter (k, n).
        let initial = "<InitialUnknowns>\n      <Unknown index=\"6\" dependencies=\"1 3\"/>\n      <Unknown \
            index=\"7\" dependencies=\"\"/>\n      <Unknown index=\"8\" dependencies=\"1 2\"/>\n    </InitialUnknowns>";
        assert!(ms.contains(initial), "{ms}");
        assert_eq!(ms.matches("<Unknown").count(), 6);
    }

    #[test]
    fn reals_round_trip() {
        for x in [0.0, -0.0, 0.1, 1.0 / 3.0, -2.5e-7, 1e300, 5e-324, 123456789.0, std::f64::consts::PI] {
            let s = format_real(x);
            assert_eq!(s.parse::<f64>().unwrap(), x, "{s}");
            assert!(!s.contains("inf") && !s.contains("NaN"));
        }
        assert_eq!(format_real(-0.0), "0.0");
        assert_eq!(format_real(100.0), "100.0");
    }

    #[test]
    #[should_panic(expected = "non-finite")]
    fn refuses_infinity() {
        format_real(f64::INFINITY);
    }

    #[test]
    fn escapes_markup_and_line_breaks() {
        assert_eq!(escape("a<b>&\"c'\n\t"), "a&lt;b&gt;&amp;&quot;c&apos;&#10;&#9;");
        assert_eq!(escape("N.m · ω"), "N.m · ω");
    }

    #[test]
    fn every_unit_is_unique_and_sane() {
        let mut names = HashSet::new();
        for u in UNITS {
            assert!(names.insert(u.name), "{} twice", u.name);
            assert!(u.factor > 0.0 && u.factor.is_finite());
            assert_eq!(escape(u.name), u.name);
        }
        let rpm = unit_def("rpm").unwrap();
        assert!((rpm.factor * 60.0 - 2.0 * std::f64::consts::PI).abs() < 1e-15);
        assert_eq!(unit_def("N.m").map(|u| (u.kg, u.m, u.s, u.rad)), Some((1, 2, -2, 0)));
        assert!(unit_def("r/min").is_none(), "one spelling: rpm");
        // inverse inertia: (rad/s2) / (N.m) = rad kg-1 m-2
        assert_eq!(unit_def("rad/s2/N.m").map(|u| (u.kg, u.m, u.s, u.rad)), Some((-1, -2, 0, 1)));
        assert!(unit_def("furlong/fortnight").is_none());
    }

    #[test]
    fn real_types_and_display_units_are_consistent() {
        let mut names = HashSet::new();
        let mut units = HashSet::new();
        for t in REAL_TYPES {
            assert!(names.insert(t.name), "type {} twice", t.name);
            assert!(units.insert(t.unit), "unit {} has two types", t.unit);
            let u = unit_def(t.unit).unwrap_or_else(|| panic!("type {}: unit {} not in UNITS", t.name, t.unit));
            if !t.display_unit.is_empty() {
                let d =
                    unit_def(t.display_unit).unwrap_or_else(|| panic!("display unit {} not in UNITS", t.display_unit));
                assert_eq!(
                    (u.kg, u.m, u.s, u.a, u.k, u.rad),
                    (d.kg, d.m, d.s, d.a, d.k, d.rad),
                    "{}: display unit of another dimension",
                    t.name
                );
            }
            assert!(t.nominal.is_none_or(|n| n > 0.0 && n.is_finite()));
        }
        // one spelling per unit: no two units of the same quantity and
        // definition
        for (i, a) in REAL_TYPES.iter().enumerate() {
            for b in &REAL_TYPES[i + 1..] {
                let (ua, ub) = (unit_def(a.unit).unwrap(), unit_def(b.unit).unwrap());
                assert!(
                    !(a.quantity == b.quantity && *ua == UnitDef { name: ua.name, ..*ub }),
                    "{} and {} are the same unit",
                    a.unit,
                    b.unit
                );
            }
        }
        let f = |u| display_factor(real_type(u).unwrap()).unwrap();
        assert_eq!(f("m/s"), 3.6);
        assert_eq!(f("Pa"), 1e-5);
        assert!((f("rad/s") - 60.0 / (2.0 * std::f64::consts::PI)).abs() < 1e-12);
        assert!((f("rad") - 180.0 / std::f64::consts::PI).abs() < 1e-12);
        assert_eq!(display_factor(real_type("N.m").unwrap()), None);
    }

    #[test]
    fn type_definitions_carry_quantity_display_unit_nominal_and_codes() {
        let xml = model_description::<Toy>();
        let td = &xml[xml.find("<TypeDefinitions>").unwrap()..xml.find("</TypeDefinitions>").unwrap()];
        assert!(
            td.contains(
                "<SimpleType name=\"AngularVelocity\">\n      <Real quantity=\"AngularVelocity\" unit=\"rad/s\" \
                    displayUnit=\"rpm\"/>\n    </SimpleType>"
            ),
            "{td}"
        );
        assert!(
            td.contains(
                "<SimpleType name=\"Energy\">\n      <Real quantity=\"Energy\" unit=\"J\" nominal=\"1000000.0\"/>"
            ),
            "{td}"
        );
        assert!(
            td.contains(
                "<SimpleType name=\"ToyState\" description=\"0 off, 1 on, 2 broken\">\n      <Integer \
                min=\"0\" max=\"2\"/>\n    </SimpleType>"
            ),
            "{td}"
        );
        assert_eq!(td.matches("<SimpleType").count(), 5, "{td}");
        let order = ["</UnitDefinitions>", "<TypeDefinitions>", "<LogCategories>"];
        let pos: Vec<usize> = order.iter().map(|e| xml.find(e).unwrap()).collect();
        assert!(pos.windows(2).all(|w| w[0] < w[1]));
    }

    #[test]
    fn initial_table_refuses_illegal_pairs() {
        assert!(initial_for(Causality::Parameter, Variability::Continuous).is_err());
        assert!(initial_for(Causality::Parameter, Variability::Discrete).is_err());
        assert!(initial_for(Causality::Input, Variability::Fixed).is_err());
        assert!(initial_for(Causality::Output, Variability::Tunable).is_err());
        assert_eq!(initial_for(Causality::Input, Variability::Continuous), Ok(None));
        assert_eq!(initial_for(Causality::Parameter, Variability::Tunable), Ok(Some("exact")));
    }

    // A model whose table is wrong in one chosen way; `BAD` selects it.
    macro_rules! bad_model {
        ($name:ident, $vars:expr) => {
            #[derive(Debug, Clone, Default, Serialize, Deserialize)]
            struct $name {
                a: f64,
                b: f64,
            }
            impl FmuModel for $name {
                const MODEL_NAME: &'static str = "bad";
                const MODEL_IDENTIFIER: &'static str = "Bad";
                const GUID: &'static str = "{bad}";
                const DESCRIPTION: &'static str = "";
                fn variables() -> &'static [Variable<Self>] {
                    static V: &[Variable<$name>] = $vars;
                    V
                }
                fn default_experiment() -> DefaultExperiment {
                    DefaultExperiment { start_time: 0.0, stop_time: 1.0, step_size: 0.1 }
                }
                fn documentation_html() -> &'static str {
                    ""
                }
                fn initialize(&mut self, _t: f64, _l: &mut dyn EventLog) -> Result<(), String> {
                    Ok(())
                }
                fn do_step(&mut self, _t: f64, _h: f64, _l: &mut dyn EventLog) -> Result<(), String> {
                    Ok(())
                }
            }
        };
    }

    #[test]
    #[should_panic(expected = "uses unit \"furlong\" which is not in fmi_layer::xml::UNITS")]
    fn refuses_unknown_unit() {
        bad_model!(UnknownUnit, &[real_output("a", 1, "furlong", "", |m| m.a)]);
        model_description::<UnknownUnit>();
    }

    #[test]
    #[should_panic(expected = "value reference 1 is used twice")]
    fn refuses_duplicate_value_reference() {
        bad_model!(DupVr, &[real_output("a", 1, "m", "", |m| m.a), real_output("b", 1, "m", "", |m| m.b)]);
        model_description::<DupVr>();
    }

    #[test]
    #[should_panic(expected = "variable name \"a\" is used twice")]
    fn refuses_duplicate_name() {
        bad_model!(DupName, &[real_output("a", 1, "m", "", |m| m.a), real_output("a", 2, "m", "", |m| m.b)]);
        model_description::<DupName>();
    }

    #[test]
    #[should_panic(expected = "start value 0 is below min 1")]
    fn refuses_start_outside_bounds() {
        bad_model!(OutOfBounds, &[real_param("a", 1, "m", Some(1.0), None, "", |m| m.a, |m, v| m.a = v)]);
        model_description::<OutOfBounds>();
    }

    #[test]
    #[should_panic(expected = "is not allowed by FMI 2.0")]
    fn refuses_continuous_parameter() {
        bad_model!(
            ContParam,
            &[Variable {
                name: "a",
                vr: 1,
                causality: Causality::Parameter,
                variability: Variability::Continuous,
                unit: "",
                description: "",
                min: None,
                min_exclusive: false,
                max: None,
                initial_deps: InitialDeps::PARAMETERS,
                int_type: None,
                access: Accessor::Real { get: |m: &ContParam| m.a, set: Some(|m: &mut ContParam, v| m.a = v) },
            }]
        );
        model_description::<ContParam>();
    }

    #[test]
    fn model_without_outputs_has_empty_model_structure_element() {
        bad_model!(NoOutputs, &[real_param("a", 1, "", None, None, "", |m| m.a, |m, v| m.a = v)]);
        let xml = model_description::<NoOutputs>();
        assert!(xml.contains("<ModelStructure/>"));
        assert!(!xml.contains("<Outputs>") && !xml.contains("<InitialUnknowns>"));
        assert!(!xml.contains("<UnitDefinitions>"));
    }

    #[test]
    #[should_panic(expected = "initial dependency \"b\" is output, not an input or parameter")]
    fn refuses_initial_dependency_on_an_output() {
        bad_model!(
            DepOnOutput,
            &[
                with_initial_deps(InitialDeps::on(&["b"]), real_output("a", 1, "m", "", |m| m.a)),
                real_output("b", 2, "m", "", |m| m.b)
            ]
        );
        model_description::<DepOnOutput>();
    }

    #[test]
    #[should_panic(expected = "initial dependency \"c\" is not a variable of the table")]
    fn refuses_initial_dependency_on_an_unknown_name() {
        bad_model!(DepOnNothing, &[with_initial_deps(InitialDeps::on(&["c"]), real_output("a", 1, "m", "", |m| m.a))]);
        model_description::<DepOnNothing>();
    }
}
