//! The variable table: the single source of truth for value references,
//! names, causality, variability, units and start values of an FMU.
//!
//! A model lists its variables once, as a `static` slice of [`Variable`].
//! The C ABI reads and writes values through the accessors, the packaging
//! tool writes modelDescription.xml and the HTML documentation from the same
//! table, and the start value in the XML is read from `M::default()` through
//! the getter, so code and XML cannot drift apart.

/// FMI 2.0 causality (the subset the project uses).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// Settable before and during initialization; fixed afterwards.
    Parameter,
    /// Set by the master at every communication point.
    Input,
    /// Computed by the model, read by the master.
    Output,
    /// Internal value exposed for inspection.
    Local,
}

/// FMI 2.0 variability (the subset the project uses).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    /// Parameter fixed after initialization.
    Fixed,
    /// Parameter that may also be changed between steps.
    Tunable,
    /// Changes only at communication points (Integer/Boolean signals).
    Discrete,
    /// Real signal.
    Continuous,
}

/// How the ABI reads and writes the value inside the model struct.
/// `set` is `None` for outputs and locals.
pub enum Accessor<M> {
    Real {
        get: fn(&M) -> f64,
        set: Option<fn(&mut M, f64)>,
    },
    Integer {
        get: fn(&M) -> i32,
        set: Option<fn(&mut M, i32)>,
    },
    Boolean {
        get: fn(&M) -> bool,
        set: Option<fn(&mut M, bool)>,
    },
    /// A String (a file name, for example): the getter lends the model's
    /// text, the setter copies the master's.
    String {
        get: fn(&M) -> &str,
        set: Option<fn(&mut M, &str)>,
    },
}

/// The FMI base type of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    String,
}

/// What the initial value of an output (computed in
/// fmi2ExitInitializationMode) is computed from: the `dependencies` of its
/// `<Unknown>` in ModelStructure/InitialUnknowns. The knowns of
/// Initialization Mode are the inputs and the parameters (all
/// `initial="exact"`). Listing a known that the value does not use is
/// harmless for a master (it only orders the initialization); leaving out
/// one it uses is wrong, so the default of the output constructors is the
/// conservative [`InitialDeps::PARAMETERS`]. `tests/tests/model_structure.rs`
/// probes the declaration through the C ABI.
///
/// Outputs have no such declaration for Step Mode: every output of the
/// project is computed in fmi2DoStep (or fmi2ExitInitializationMode) and
/// only read by its getter, so none depends directly on an input
/// (`dependencies=""` under ModelStructure/Outputs). A getter of an output
/// must therefore read stored values, never compute from an input.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct InitialDeps {
    /// Names of the inputs and parameters the initial value is computed from.
    pub knowns: &'static [&'static str],
    /// Computed from (possibly) every parameter: all are listed.
    pub all_parameters: bool,
}

impl InitialDeps {
    /// Computed from the parameters only (for example the initial state of
    /// a plant), not from any input.
    pub const PARAMETERS: InitialDeps = InitialDeps { knowns: &[], all_parameters: true };
    /// A constant: depends on no known (`dependencies=""`).
    pub const NONE: InitialDeps = InitialDeps { knowns: &[], all_parameters: false };
    /// Computed from exactly these inputs and parameters.
    pub const fn on(knowns: &'static [&'static str]) -> InitialDeps {
        InitialDeps { knowns, all_parameters: false }
    }
}

/// An Integer type whose values are codes (a mode, a state): written to
/// TypeDefinitions as `<SimpleType name description><Integer min max/>`
/// and used by the variables declared with it ([`with_int_type`]). The
/// description gives the meaning of every code.
///
/// With `items` (the name of every code from `min` to `max`, in order) the
/// type is an enumeration in FMI 3.0: an `EnumerationType` with one `Item`
/// per code, its variables `Enumeration` variables, read and written with
/// fmi3GetInt64 / fmi3SetInt64. FMI 2.0 keeps the Integer type.
#[derive(Debug, PartialEq, Eq)]
pub struct IntegerType {
    pub name: &'static str,
    pub description: &'static str,
    pub min: i32,
    pub max: i32,
    pub items: &'static [&'static str],
}

impl IntegerType {
    /// An enumeration in FMI 3.0 (see [`IntegerType::items`]).
    pub fn is_enumeration(&self) -> bool {
        !self.items.is_empty()
    }
}

/// Longest variable description in modelDescription.xml [characters].
pub const SUMMARY_MAX: usize = 120;

/// The one-line summary of a variable's description that
/// modelDescription.xml carries (a tool shows it in a table cell; the FMU's
/// documentation/index.html carries the whole text): the description itself
/// when it has at most [`SUMMARY_MAX`] characters, else its text up to the
/// first clause break (" (", ": ", "; ") within that length, else up to its
/// last ", " or space within it, closed by "...".
pub fn summary(description: &str) -> std::borrow::Cow<'_, str> {
    if description.chars().count() <= SUMMARY_MAX {
        return description.into();
    }
    let head: String = description.chars().take(SUMMARY_MAX - 3).collect();
    let first_break = [" (", ": ", "; "].iter().filter_map(|b| head.find(b)).min();
    match first_break {
        Some(k) if k > 0 => head[..k].to_string().into(),
        _ => {
            let k = head.rfind(", ").or_else(|| head.rfind(' ')).unwrap_or(head.len());
            format!("{}...", &head[..k]).into()
        }
    }
}

/// One entry of the variable table.
pub struct Variable<M> {
    /// FMI name (the contract names of docs/design.md section 2 are kept exactly).
    pub name: &'static str,
    /// Value reference, unique over the whole table (all types).
    pub vr: u32,
    pub causality: Causality,
    pub variability: Variability,
    /// Unit name as declared in UnitDefinitions ("" for none).
    pub unit: &'static str,
    /// Meaning, and for parameters the source or reason of the default.
    pub description: &'static str,
    /// Optional lower bound, checked when the master sets the value.
    pub min: Option<f64>,
    /// The lower bound itself is refused too (a strictly positive
    /// quantity such as an inertia or a ratio, [`above_min`]). FMI 2.0 has
    /// no exclusive bound: modelDescription.xml declares `min`, a setter
    /// accepts the bound, and [`check_parameter_bounds`] refuses it at
    /// initialization.
    pub min_exclusive: bool,
    /// Optional upper bound, checked when the master sets the value.
    pub max: Option<f64>,
    /// Outputs only: what the initial value is computed from
    /// (ModelStructure/InitialUnknowns); ignored for other causalities.
    pub initial_deps: InitialDeps,
    /// Integer variables: the code type they are declared with
    /// ([`with_int_type`]), `None` for a plain Integer.
    pub int_type: Option<&'static IntegerType>,
    pub access: Accessor<M>,
}

impl<M> Variable<M> {
    pub fn var_type(&self) -> VarType {
        match self.access {
            Accessor::Real { .. } => VarType::Real,
            Accessor::Integer { .. } => VarType::Integer,
            Accessor::Boolean { .. } => VarType::Boolean,
            Accessor::String { .. } => VarType::String,
        }
    }

    /// Current value as f64 (Integer and Boolean converted; NaN for a
    /// String, which has no number), for XML start values and
    /// documentation.
    pub fn value_f64(&self, m: &M) -> f64 {
        match self.access {
            Accessor::Real { get, .. } => get(m),
            Accessor::Integer { get, .. } => get(m) as f64,
            Accessor::Boolean { get, .. } => {
                if get(m) {
                    1.0
                } else {
                    0.0
                }
            }
            Accessor::String { .. } => f64::NAN,
        }
    }

    pub fn is_settable(&self) -> bool {
        match self.access {
            Accessor::Real { set, .. } => set.is_some(),
            Accessor::Integer { set, .. } => set.is_some(),
            Accessor::Boolean { set, .. } => set.is_some(),
            Accessor::String { set, .. } => set.is_some(),
        }
    }
}

/// `v` with the [`InitialDeps`] `deps`, in a table:
/// `with_initial_deps(InitialDeps::NONE, real_output(...))`.
pub const fn with_initial_deps<M>(deps: InitialDeps, mut v: Variable<M>) -> Variable<M> {
    v.initial_deps = deps;
    v
}

/// `v` (an input) with the range of values it can physically take
/// (`min ..= max`): fmi2SetReal / fmi3SetFloat64 refuse a value outside it
/// with a message, and modelDescription.xml declares it.
pub const fn with_range<M>(min: f64, max: f64, mut v: Variable<M>) -> Variable<M> {
    v.min = Some(min);
    v.max = Some(max);
    v
}

/// `v` typed with the Integer code type `t`: the variable's bounds become
/// the type's (`t.min ..= t.max`), checked when it is set, and
/// modelDescription.xml declares it with `declaredType` (TypeDefinitions
/// carry the meaning of the codes).
pub const fn with_int_type<M>(t: &'static IntegerType, mut v: Variable<M>) -> Variable<M> {
    v.int_type = Some(t);
    v.min = Some(t.min as f64);
    v.max = Some(t.max as f64);
    v
}

/// `v` (a parameter with a lower bound) refusing its lower bound itself at
/// initialization: `above_min(real_param("J_e", .., Some(0.0), ..))` is a
/// positive inertia.
pub const fn above_min<M>(mut v: Variable<M>) -> Variable<M> {
    assert!(v.min.is_some(), "above_min needs a lower bound");
    v.min_exclusive = true;
    v
}

/// `v` (a parameter) as tunable (`variability="tunable"`): the master may
/// also set it in step mode, between two fmi2DoStep calls; the new value
/// takes effect at the next communication point, after the layer has
/// checked it like the initialization does ([`crate::FmuModel::retune`]):
/// `tunable(real_param("kp", ..))`.
pub const fn tunable<M>(mut v: Variable<M>) -> Variable<M> {
    assert!(matches!(v.causality, Causality::Parameter), "only a parameter can be tunable");
    v.variability = Variability::Tunable;
    v
}

/// `v` (an output from [`real_output`], [`int_output`] or [`bool_output`])
/// as a local variable: readable, never settable, not in ModelStructure.
pub const fn as_local<M>(mut v: Variable<M>) -> Variable<M> {
    v.causality = Causality::Local;
    v
}

/// A Real parameter (fixed), with its unit, bounds and documented default.
/// The default itself is whatever `M::default()` holds.
#[allow(clippy::too_many_arguments)]
pub const fn real_param<M>(
    name: &'static str,
    vr: u32,
    unit: &'static str,
    min: Option<f64>,
    max: Option<f64>,
    description: &'static str,
    get: fn(&M) -> f64,
    set: fn(&mut M, f64),
) -> Variable<M> {
    entry(
        name,
        vr,
        Causality::Parameter,
        Variability::Fixed,
        unit,
        min,
        max,
        description,
        Accessor::Real { get, set: Some(set) },
    )
}

/// A continuous Real input.
pub const fn real_input<M>(
    name: &'static str,
    vr: u32,
    unit: &'static str,
    description: &'static str,
    get: fn(&M) -> f64,
    set: fn(&mut M, f64),
) -> Variable<M> {
    entry(
        name,
        vr,
        Causality::Input,
        Variability::Continuous,
        unit,
        None,
        None,
        description,
        Accessor::Real { get, set: Some(set) },
    )
}

/// A continuous Real output.
pub const fn real_output<M>(
    name: &'static str,
    vr: u32,
    unit: &'static str,
    description: &'static str,
    get: fn(&M) -> f64,
) -> Variable<M> {
    entry(
        name,
        vr,
        Causality::Output,
        Variability::Continuous,
        unit,
        None,
        None,
        description,
        Accessor::Real { get, set: None },
    )
}

/// A discrete Integer input (for example a synchronizer command).
pub const fn int_input<M>(
    name: &'static str,
    vr: u32,
    min: Option<f64>,
    max: Option<f64>,
    description: &'static str,
    get: fn(&M) -> i32,
    set: fn(&mut M, i32),
) -> Variable<M> {
    entry(
        name,
        vr,
        Causality::Input,
        Variability::Discrete,
        "",
        min,
        max,
        description,
        Accessor::Integer { get, set: Some(set) },
    )
}

/// A discrete Integer output (for example a mode or state code).
pub const fn int_output<M>(name: &'static str, vr: u32, description: &'static str, get: fn(&M) -> i32) -> Variable<M> {
    entry(
        name,
        vr,
        Causality::Output,
        Variability::Discrete,
        "",
        None,
        None,
        description,
        Accessor::Integer { get, set: None },
    )
}

/// An Integer parameter (fixed).
pub const fn int_param<M>(
    name: &'static str,
    vr: u32,
    min: Option<f64>,
    max: Option<f64>,
    description: &'static str,
    get: fn(&M) -> i32,
    set: fn(&mut M, i32),
) -> Variable<M> {
    entry(
        name,
        vr,
        Causality::Parameter,
        Variability::Fixed,
        "",
        min,
        max,
        description,
        Accessor::Integer { get, set: Some(set) },
    )
}

/// A Boolean parameter (fixed).
pub const fn bool_param<M>(
    name: &'static str,
    vr: u32,
    description: &'static str,
    get: fn(&M) -> bool,
    set: fn(&mut M, bool),
) -> Variable<M> {
    entry(
        name,
        vr,
        Causality::Parameter,
        Variability::Fixed,
        "",
        None,
        None,
        description,
        Accessor::Boolean { get, set: Some(set) },
    )
}

/// A String parameter (fixed; a String cannot be tunable here), for
/// example the name of a file the model reads at initialization.
pub const fn string_param<M>(
    name: &'static str,
    vr: u32,
    description: &'static str,
    get: fn(&M) -> &str,
    set: fn(&mut M, &str),
) -> Variable<M> {
    entry(
        name,
        vr,
        Causality::Parameter,
        Variability::Fixed,
        "",
        None,
        None,
        description,
        Accessor::String { get, set: Some(set) },
    )
}

/// A discrete Boolean input.
pub const fn bool_input<M>(
    name: &'static str,
    vr: u32,
    description: &'static str,
    get: fn(&M) -> bool,
    set: fn(&mut M, bool),
) -> Variable<M> {
    entry(
        name,
        vr,
        Causality::Input,
        Variability::Discrete,
        "",
        None,
        None,
        description,
        Accessor::Boolean { get, set: Some(set) },
    )
}

/// A discrete Boolean output.
pub const fn bool_output<M>(
    name: &'static str,
    vr: u32,
    description: &'static str,
    get: fn(&M) -> bool,
) -> Variable<M> {
    entry(
        name,
        vr,
        Causality::Output,
        Variability::Discrete,
        "",
        None,
        None,
        description,
        Accessor::Boolean { get, set: None },
    )
}

/// Every constructor's entry: no Integer type, the default [`InitialDeps`].
#[allow(clippy::too_many_arguments)]
const fn entry<M>(
    name: &'static str,
    vr: u32,
    causality: Causality,
    variability: Variability,
    unit: &'static str,
    min: Option<f64>,
    max: Option<f64>,
    description: &'static str,
    access: Accessor<M>,
) -> Variable<M> {
    Variable {
        name,
        vr,
        causality,
        variability,
        unit,
        description,
        min,
        min_exclusive: false,
        max,
        initial_deps: InitialDeps::PARAMETERS,
        int_type: None,
        access,
    }
}

/// Check every Real and Integer parameter of `m` against the bounds of the
/// variable table: finite, and within min/max where the table gives them
/// (above min for a [`above_min`] variable). The message names the FMI
/// parameter.
pub fn check_parameter_bounds<M: crate::FmuModel>(m: &M) -> Result<(), String> {
    for v in M::variables().iter().filter(|v| v.causality == Causality::Parameter) {
        let x = match v.access {
            Accessor::Real { get, .. } => get(m),
            Accessor::Integer { get, .. } => get(m) as f64,
            Accessor::Boolean { .. } | Accessor::String { .. } => continue,
        };
        let below = v.min.is_some_and(|lo| x < lo || (v.min_exclusive && x == lo));
        let above = v.max.is_some_and(|hi| x > hi);
        if !x.is_finite() || below || above {
            let lo = v.min.map_or("-inf".to_string(), |b| b.to_string());
            let hi = v.max.map_or("+inf".to_string(), |b| b.to_string());
            let unit = if v.unit.is_empty() || v.unit == "1" { String::new() } else { format!(" {}", v.unit) };
            let open = if v.min_exclusive { '(' } else { '[' };
            return Err(format!("parameter {} = {x}{unit} must be finite and within {open}{lo}, {hi}]", v.name));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Default)]
    struct Toy {
        k: f64,
        y: f64,
    }

    static TOY_VARS: &[Variable<Toy>] = &[
        real_param("k", 1, "N.m/rad", Some(0.0), None, "stiffness", |m| m.k, |m, v| m.k = v),
        real_output("y", 2, "rad", "angle", |m| m.y),
    ];

    #[test]
    fn table_reads_and_writes_through_accessors() {
        let mut toy = Toy::default();
        if let Accessor::Real { set: Some(set), .. } = TOY_VARS[0].access {
            set(&mut toy, 3.5);
        }
        assert_eq!(TOY_VARS[0].value_f64(&toy), 3.5);
        assert!(TOY_VARS[0].is_settable());
        assert!(!TOY_VARS[1].is_settable());
        assert_eq!(TOY_VARS[1].var_type(), VarType::Real);
        toy.y = -1.0;
        assert_eq!(TOY_VARS[1].value_f64(&toy), -1.0);
    }

    #[test]
    fn summary_is_one_line_of_the_description() {
        assert_eq!(summary("ISG torque request at the ISG shaft"), "ISG torque request at the ISG shaft");
        let long = format!("engine torque request (effective after firing, {})", "dead time and lag ".repeat(8));
        assert_eq!(summary(&long), "engine torque request");
        let colon = format!("ECU engine torque report: {}", "an estimate ".repeat(12));
        assert_eq!(summary(&colon), "ECU engine torque report");
        // no clause break within the limit: cut at the last comma or space, marked
        let plain = "word ".repeat(40);
        let s = summary(&plain);
        assert!(
            s.ends_with("...") && s.chars().count() <= SUMMARY_MAX && plain.starts_with(s.trim_end_matches("...")),
            "{s}"
        );
        // a description at the limit stays whole
        let exact = "x".repeat(SUMMARY_MAX);
        assert_eq!(summary(&exact), exact.as_str());
    }
}
