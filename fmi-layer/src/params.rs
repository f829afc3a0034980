//! Parameters declared once, beside their component: [`parameter_table!`]
//! gives each field of a component's parameter struct its FMI name, value
//! reference, unit, bounds, variability, default, the values of the named
//! presets and a one-line description, in one row. The model's variable
//! table, its defaults, its presets and the documentation's parameter table
//! are read from these rows.
//!
//! ```
//! use fmi_layer::params::{real, Part, ParamTable};
//!
//! #[derive(Debug, Clone, Copy, PartialEq)]
//! pub struct SpringParams {
//!     /// Stiffness [N/m].
//!     pub k: f64,
//! }
//! fmi_layer::parameter_table! {
//!     /// The spring's parameters.
//!     pub SpringTable: SpringParams + Default {
//!         k = 1000.0, real("k_spring", 1000, "N/m", 0.0, 1e6).above_min().tunable().preset("stiff", 5000.0),
//!             "spring stiffness; assumption";
//!     }
//! }
//!
//! struct Model { spring: SpringParams }
//! impl Part<SpringTable> for Model {
//!     fn part(&self) -> &SpringParams { &self.spring }
//!     fn part_mut(&mut self) -> &mut SpringParams { &mut self.spring }
//! }
//! assert_eq!(SpringParams::default().k, 1000.0);
//! let rows = SpringTable::declare::<Model>();
//! assert_eq!(rows[0].variable.name, "k_spring");
//! assert_eq!(rows[0].value_in("stiff"), Some(fmi_layer::presets::ParamValue::Real(5000.0)));
//! ```

use crate::presets::ParamValue;
use crate::variables::*;

/// The parameter table of one component (a type made by
/// [`parameter_table!`]): the defaults of its parameter struct and one
/// [`Declared`] row per parameter.
pub trait ParamTable: Sized {
    /// The component's parameter struct.
    type Params;
    /// Set every declared parameter of `p` to its default.
    fn set_defaults(p: &mut Self::Params);
    /// The struct with every declared parameter at its default (the
    /// struct's own `Default` for a field the table does not declare).
    fn defaults() -> Self::Params
    where
        Self::Params: Default,
    {
        let mut p = Self::Params::default();
        Self::set_defaults(&mut p);
        p
    }
    /// The rows, for a model `M` that holds this component's parameters.
    fn declare<M: Part<Self>>() -> Vec<Declared<M>>;
}

/// A model that holds the parameters of the table `T` (one implementation
/// per component instance: a plant with two motors implements it for two
/// tables of the same struct).
pub trait Part<T: ParamTable> {
    fn part(&self) -> &T::Params;
    fn part_mut(&mut self) -> &mut T::Params;
}

/// The FMI base type of a declared parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Real,
    Integer,
    Boolean,
}

/// What a row says about its parameter, apart from the struct field and
/// the description: built by [`real`], [`integer`] or [`boolean`] and the
/// methods that refine it.
#[derive(Debug, Clone, PartialEq)]
pub struct Spec {
    pub name: &'static str,
    pub vr: u32,
    pub kind: Kind,
    pub unit: &'static str,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub min_exclusive: bool,
    pub tunable: bool,
    pub int_type: Option<&'static IntegerType>,
    /// Listed in every preset file (the parameters that tell the presets apart).
    pub in_presets: bool,
    /// The value of the parameter in the named presets that differ from its default.
    pub preset_values: Vec<(&'static str, ParamValue)>,
}

/// A Real parameter with its unit and bounds `min ..= max`.
pub fn real(name: &'static str, vr: u32, unit: &'static str, min: f64, max: f64) -> Spec {
    Spec { unit, min: Some(min), max: Some(max), ..spec(name, vr, Kind::Real) }
}

/// An Integer parameter (bounds from [`Spec::range`] or [`Spec::int_type`]).
pub fn integer(name: &'static str, vr: u32) -> Spec {
    spec(name, vr, Kind::Integer)
}

/// A Boolean parameter.
pub fn boolean(name: &'static str, vr: u32) -> Spec {
    spec(name, vr, Kind::Boolean)
}

fn spec(name: &'static str, vr: u32, kind: Kind) -> Spec {
    Spec {
        name,
        vr,
        kind,
        unit: "",
        min: None,
        max: None,
        min_exclusive: false,
        tunable: false,
        int_type: None,
        in_presets: false,
        preset_values: Vec::new(),
    }
}

impl Spec {
    /// The lower bound itself refused too (a strictly positive quantity;
    /// [`above_min`]).
    pub fn above_min(mut self) -> Self {
        assert!(self.min.is_some(), "{}: above_min needs a lower bound", self.name);
        self.min_exclusive = true;
        self
    }

    /// Settable between two steps (`variability="tunable"`; [`tunable`]).
    pub fn tunable(mut self) -> Self {
        self.tunable = true;
        self
    }

    /// Bounds `min ..= max` (an Integer parameter).
    pub fn range(mut self, min: f64, max: f64) -> Self {
        self.min = Some(min);
        self.max = Some(max);
        self
    }

    /// Typed with the code type `t` ([`with_int_type`]).
    pub fn int_type(mut self, t: &'static IntegerType) -> Self {
        self.int_type = Some(t);
        self
    }

    /// Listed in every preset file, at its default unless a preset gives a value.
    pub fn in_presets(mut self) -> Self {
        self.in_presets = true;
        self
    }

    /// The value `v` in the preset `preset` (and listed in every preset file).
    pub fn preset(mut self, preset: &'static str, v: impl Into<ParamValue>) -> Self {
        self.in_presets = true;
        self.preset_values.push((preset, v.into()));
        self
    }
}

impl From<f64> for ParamValue {
    fn from(v: f64) -> Self {
        ParamValue::Real(v)
    }
}

impl From<i32> for ParamValue {
    fn from(v: i32) -> Self {
        ParamValue::Integer(v)
    }
}

impl From<bool> for ParamValue {
    fn from(v: bool) -> Self {
        ParamValue::Boolean(v)
    }
}

/// One row of a parameter table for the model `M`: the variable of the
/// model's table and the parameter's preset values.
pub struct Declared<M> {
    pub variable: Variable<M>,
    pub in_presets: bool,
    pub preset_values: Vec<(&'static str, ParamValue)>,
}

impl<M> Declared<M> {
    /// The parameter's value in the preset `preset`, if it differs from the default.
    pub fn value_in(&self, preset: &str) -> Option<ParamValue> {
        self.preset_values.iter().find(|(p, _)| *p == preset).map(|(_, v)| *v)
    }

    /// Set the parameter in `m` to its value in the preset `preset`, if it
    /// has one there (the setter of its variable; [`declared`] checked the
    /// value's type).
    pub fn apply(&self, m: &mut M, preset: &str) {
        match (self.value_in(preset), &self.variable.access) {
            (None, _) => {}
            (Some(ParamValue::Real(x)), Accessor::Real { set: Some(set), .. }) => set(m, x),
            (Some(ParamValue::Integer(x)), Accessor::Integer { set: Some(set), .. }) => set(m, x),
            (Some(ParamValue::Boolean(x)), Accessor::Boolean { set: Some(set), .. }) => set(m, x),
            (Some(v), _) => unreachable!("{}: preset value {v:?} of another type", self.variable.name),
        }
    }
}

/// The type of a parameter's struct field: f64 (Real), i32 (Integer) or
/// bool (Boolean). Makes the row's variable with the field's accessors.
pub trait Field: Copy + Sized {
    const KIND: Kind;
    fn variable<M>(spec: &Spec, description: &'static str, get: fn(&M) -> Self, set: fn(&mut M, Self)) -> Variable<M>;
}

impl Field for f64 {
    const KIND: Kind = Kind::Real;
    fn variable<M>(s: &Spec, description: &'static str, get: fn(&M) -> f64, set: fn(&mut M, f64)) -> Variable<M> {
        real_param(s.name, s.vr, s.unit, s.min, s.max, description, get, set)
    }
}

impl Field for i32 {
    const KIND: Kind = Kind::Integer;
    fn variable<M>(s: &Spec, description: &'static str, get: fn(&M) -> i32, set: fn(&mut M, i32)) -> Variable<M> {
        int_param(s.name, s.vr, s.min, s.max, description, get, set)
    }
}

impl Field for bool {
    const KIND: Kind = Kind::Boolean;
    fn variable<M>(s: &Spec, description: &'static str, get: fn(&M) -> bool, set: fn(&mut M, bool)) -> Variable<M> {
        bool_param(s.name, s.vr, description, get, set)
    }
}

/// The row of `spec` for a field of type `F` (used by [`parameter_table!`]).
/// Panics when the spec's kind is not the field's type or a preset value's
/// type is not (a declaration error, caught by the owner's tests).
pub fn declared<M, F: Field>(
    spec: Spec,
    description: &'static str,
    get: fn(&M) -> F,
    set: fn(&mut M, F),
) -> Declared<M> {
    assert_eq!(spec.kind, F::KIND, "{}: declared as {:?}, its field is {:?}", spec.name, spec.kind, F::KIND);
    for (preset, v) in &spec.preset_values {
        let kind = match v {
            ParamValue::Real(_) => Kind::Real,
            ParamValue::Integer(_) => Kind::Integer,
            ParamValue::Boolean(_) => Kind::Boolean,
        };
        assert_eq!(kind, F::KIND, "{}: the value of preset {preset} is {kind:?}", spec.name);
    }
    let mut v = F::variable(&spec, description, get, set);
    if spec.min_exclusive {
        v = above_min(v);
    }
    if spec.tunable {
        v = tunable(v);
    }
    if let Some(t) = spec.int_type {
        v = with_int_type(t, v);
        if let (Some(lo), Some(hi)) = (spec.min, spec.max) {
            v.min = Some(lo);
            v.max = Some(hi);
        }
    }
    Declared { variable: v, in_presets: spec.in_presets, preset_values: spec.preset_values }
}

/// Declare the parameters of a component, one row per field, next to its
/// struct: `field = default, spec, "one-line description";` where `spec`
/// is [`real`], [`integer`] or [`boolean`] refined by the methods of
/// [`Spec`]. Makes a unit type `NameTable` implementing [`ParamTable`] for
/// the struct; the model implements [`Part<NameTable>`](Part) to say where
/// it keeps the struct. Two forms:
///
/// - `pub NameTable: Params + Default { rows }`: every field of the struct
///   has a row (the compiler checks it) and the table implements the
///   struct's `Default` from the rows' defaults. A row may leave out the
///   spec and description (`field = default;`): a field that is not a
///   parameter itself (a nested struct with its own table);
/// - `pub NameTable: Params { rows }`: the rows set fields of a struct
///   whose `Default` is the struct's own; a row's field may be a path into
///   nested fields or an element (`sensors.res[0]`). For a struct of which
///   a model holds several instances, each with its table (two motors), or
///   that holds other tables' structs.
///
/// See the module documentation for an example.
#[macro_export]
macro_rules! parameter_table {
    (
        $(#[$meta:meta])*
        $vis:vis $table:ident : $params:ident + Default {
            $( $field:ident = $default:expr $(, $spec:expr, $desc:literal)? ; )*
        }
    ) => {
        $(#[$meta])*
        $vis struct $table;

        impl ::core::default::Default for $params {
            /// Every field at the default of its row in the parameter table.
            fn default() -> Self {
                $params { $( $field: $default, )* }
            }
        }

        impl $crate::params::ParamTable for $table {
            type Params = $params;

            fn set_defaults(p: &mut $params) {
                *p = <$params as ::core::default::Default>::default();
            }

            fn declare<M: $crate::params::Part<Self>>() -> ::std::vec::Vec<$crate::params::Declared<M>> {
                #[allow(unused_imports)]
                use $crate::params::*;
                ::std::vec![$($(
                    $crate::params::declared(
                        $spec,
                        $desc,
                        |m: &M| <M as $crate::params::Part<$table>>::part(m).$field,
                        |m: &mut M, v| <M as $crate::params::Part<$table>>::part_mut(m).$field = v,
                    ),
                )?)*]
            }
        }
    };
    (
        $(#[$meta:meta])*
        $vis:vis $table:ident : $params:ty {
            $( $($field:ident).+ $([$idx:expr])? = $default:expr, $spec:expr, $desc:literal; )*
        }
    ) => {
        $(#[$meta])*
        $vis struct $table;

        impl $crate::params::ParamTable for $table {
            type Params = $params;

            fn set_defaults(p: &mut $params) {
                $( p.$($field).+ $([$idx])? = $default; )*
            }

            fn declare<M: $crate::params::Part<Self>>() -> ::std::vec::Vec<$crate::params::Declared<M>> {
                #[allow(unused_imports)]
                use $crate::params::*;
                ::std::vec![$(
                    $crate::params::declared(
                        $spec,
                        $desc,
                        |m: &M| <M as $crate::params::Part<$table>>::part(m).$($field).+ $([$idx])?,
                        |m: &mut M, v| <M as $crate::params::Part<$table>>::part_mut(m).$($field).+ $([$idx])? = v,
                    ),
                )*]
            }
        }
    };
}

/// Check that each of `rows` sets exactly one number or Boolean of the
/// serde form `params(m)` of a model's parameters, that no two rows set the
/// same one, and that every one has its row (a field a component adds
/// without declaring it fails here), but the fields `not_parameters` (their
/// paths in the serde form, `.a.b[2]`). `model` makes a fresh model. For
/// the owners' tests; the message names the parameters.
pub fn check_declared_once<M>(
    rows: &[Declared<M>],
    model: impl Fn() -> M,
    params: impl Fn(&M) -> serde_json::Value,
    not_parameters: &[&str],
) -> Result<(), String> {
    fn leaves(path: String, v: serde_json::Value, out: &mut Vec<(String, serde_json::Value)>) {
        match v {
            serde_json::Value::Object(o) => o.into_iter().for_each(|(k, x)| leaves(format!("{path}.{k}"), x, out)),
            serde_json::Value::Array(a) => {
                a.into_iter().enumerate().for_each(|(i, x)| leaves(format!("{path}[{i}]"), x, out))
            }
            x => out.push((path, x)),
        }
    }
    let flat = |m: &M| {
        let mut out = Vec::new();
        leaves(String::new(), params(m), &mut out);
        out
    };
    let before = flat(&model());
    let mut owner = std::collections::HashMap::new();
    for d in rows {
        let mut m = model();
        let name = d.variable.name;
        match d.variable.access {
            Accessor::Real { get, set: Some(set) } => {
                let x = get(&m);
                set(&mut m, x + 0.125)
            }
            Accessor::Integer { get, set: Some(set) } => {
                let x = get(&m);
                set(&mut m, x + 1)
            }
            Accessor::Boolean { get, set: Some(set) } => {
                let x = get(&m);
                set(&mut m, !x)
            }
            _ => return Err(format!("{name}: a parameter without a setter")),
        }
        let after = flat(&m);
        let changed: Vec<&String> = after.iter().zip(&before).filter(|(a, b)| a != b).map(|(a, _)| &a.0).collect();
        if changed.len() != 1 {
            return Err(format!("{name} sets {changed:?}, not exactly one field"));
        }
        if let Some(other) = owner.insert(changed[0].clone(), name) {
            return Err(format!("{name} and {other} set the same field {}", changed[0]));
        }
    }
    let undeclared: Vec<&String> = before
        .iter()
        .map(|(p, _)| p)
        .filter(|p| !owner.contains_key(*p) && !not_parameters.contains(&p.as_str()))
        .collect();
    if undeclared.is_empty() {
        Ok(())
    } else {
        Err(format!("fields without a parameter row: {undeclared:?}"))
    }
}

/// Say where a model keeps the struct of each parameter table: one
/// [`Part`] implementation per `Table => path.to.field;`, for the model
/// type with the generics in brackets (`[]` for none):
///
/// ```ignore
/// fmi_layer::parameter_parts! {
///     [S: Strategy] Controller<S> {
///         DriverTable => p.driver;
///     }
/// }
/// ```
#[macro_export]
macro_rules! parameter_parts {
    ($generics:tt $model:ty { $($table:ty => $($field:ident).+;)* }) => {
        $( $crate::parameter_parts!(@one $generics $model, $table, $($field).+); )*
    };
    (@one [$($generics:tt)*] $model:ty, $table:ty, $($field:ident).+) => {
        impl<$($generics)*> $crate::params::Part<$table> for $model {
            fn part(&self) -> &<$table as $crate::params::ParamTable>::Params {
                &self.$($field).+
            }
            fn part_mut(&mut self) -> &mut <$table as $crate::params::ParamTable>::Params {
                &mut self.$($field).+
            }
        }
    };
}
