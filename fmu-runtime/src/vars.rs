//! The typed variable table: the one source of truth for an FMU's variables.
//!
//! Each FMU crate declares one `&'static [Variable]` table. The runtime uses it for
//! value-reference lookup, type/causality/variability checks, start values (the binary's
//! defaults) and the `modelDescription.xml` emitter; nothing about a variable is written
//! twice.

/// FMI 2.0 base type of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
}

impl VarType {
    pub fn element(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
        }
    }
}

/// FMI 2.0 causality (the subset a co-simulation slave of this project uses).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Causality {
    Parameter,
    Input,
    Output,
    Local,
}

impl Causality {
    pub fn as_str(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
        }
    }
}

/// FMI 2.0 variability.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

impl Variability {
    pub fn as_str(self) -> &'static str {
        match self {
            Variability::Constant => "constant",
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

/// FMI 2.0 `initial` attribute.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

impl Initial {
    pub fn as_str(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Approx => "approx",
            Initial::Calculated => "calculated",
        }
    }
}

/// The dependencies of an output or a state derivative for `ModelStructure/Outputs` and
/// `ModelStructure/Derivatives` (FMI 2.0 §2.2.8).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dependencies {
    /// Not an output or a derivative (or not listed).
    NotApplicable,
    /// Depends on no Known (`dependencies=""`): only on time and parameters, or, for an
    /// output that is itself a continuous state, on nothing but itself.
    NoKnowns,
    /// Depends on exactly these Knowns (by variable name): inputs and, in a model with
    /// Model Exchange, continuous states (variables that a derivative names).
    Knowns(&'static [&'static str]),
}

/// One scalar variable of the model description.
///
/// `vr` is the value reference; every variable of one FMU has a distinct `vr` whatever its
/// type, and the runtime stores every value in one `f64` slot indexed by its position in
/// the table (Integer and Boolean values are exactly representable in `f64`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Variable {
    pub name: &'static str,
    pub vr: u32,
    pub ty: VarType,
    pub causality: Causality,
    pub variability: Variability,
    /// `None` writes no `initial` attribute (mandatory for inputs).
    pub initial: Option<Initial>,
    /// Start value (the binary's default). Ignored (and not written) for
    /// `initial="calculated"`. Booleans: 0.0 or 1.0.
    pub start: f64,
    pub unit: Option<&'static str>,
    pub display_unit: Option<&'static str>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// `nominal` (written for Reals when given): the scale of a continuous state, which
    /// `fmi2GetNominalsOfContinuousStates` returns and integrators use for absolute
    /// tolerances.
    pub nominal: Option<f64>,
    pub description: &'static str,
    pub dependencies: Dependencies,
    /// The inputs an output depends on in Initialization Mode (`ModelStructure/
    /// InitialUnknowns`), when they differ from its [`Variable::dependencies`] at
    /// communication points: `None` (the usual case) for the same inputs; `Some(list)` for an
    /// output that reads a state whose initial value the model builds from inputs (or, with
    /// a shorter list, one whose dependence on an input vanishes at the start).
    pub initial_inputs: Option<&'static [&'static str]>,
    /// For a state derivative (`der(x)`, Model Exchange): the name of its state, written as
    /// the `derivative` attribute (the 1-based index of the state) and listed, in table
    /// order, under `ModelStructure/Derivatives`. The state derivatives' order is the order
    /// of the continuous-state vector of `fmi2GetContinuousStates`.
    pub derivative_of: Option<&'static str>,
}

impl Variable {
    /// Whether the variable has a `start` attribute in the model description.
    pub fn has_start(&self) -> bool {
        !matches!(self.initial, Some(Initial::Calculated))
    }
}

/// A unit and its SI base-unit exponents and factor, for `UnitDefinitions`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnitDef {
    pub name: &'static str,
    /// Exponents of kg, m, s, A, K, mol, cd, rad.
    pub base: [i32; 8],
    pub factor: f64,
    /// Display units of this unit: (name, factor) with display = factor * value.
    pub display: &'static [(&'static str, f64)],
}

/// A catalogue of SI units with their display units: the default of [`crate::Model::UNITS`]
/// (the plant and the controller use it; each model description declares only the units
/// its variables use, in this order). A model with other units declares its own table.
pub const UNITS: &[UnitDef] = &[
    UnitDef { name: "m", base: [0, 1, 0, 0, 0, 0, 0, 0], factor: 1.0, display: &[] },
    UnitDef { name: "s", base: [0, 0, 1, 0, 0, 0, 0, 0], factor: 1.0, display: &[] },
    UnitDef { name: "kg", base: [1, 0, 0, 0, 0, 0, 0, 0], factor: 1.0, display: &[] },
    UnitDef { name: "m/s", base: [0, 1, -1, 0, 0, 0, 0, 0], factor: 1.0, display: &[] },
    UnitDef { name: "m/s2", base: [0, 1, -2, 0, 0, 0, 0, 0], factor: 1.0, display: &[] },
    UnitDef { name: "N", base: [1, 1, -2, 0, 0, 0, 0, 0], factor: 1.0, display: &[] },
    UnitDef { name: "N.m", base: [1, 2, -2, 0, 0, 0, 0, 0], factor: 1.0, display: &[] },
    UnitDef { name: "N.m.s", base: [1, 2, -1, 0, 0, 0, 0, 0], factor: 1.0, display: &[] },
    UnitDef { name: "kg.m2", base: [1, 2, 0, 0, 0, 0, 0, 0], factor: 1.0, display: &[] },
    UnitDef { name: "rad", base: [0, 0, 0, 0, 0, 0, 0, 1], factor: 1.0, display: &[("deg", 57.295_779_513_082_32)] },
    UnitDef {
        name: "rad/s",
        base: [0, 0, -1, 0, 0, 0, 0, 1],
        factor: 1.0,
        display: &[("deg/s", 57.295_779_513_082_32)],
    },
    UnitDef {
        name: "rad/s2",
        base: [0, 0, -2, 0, 0, 0, 0, 1],
        factor: 1.0,
        display: &[("deg/s2", 57.295_779_513_082_32)],
    },
    UnitDef { name: "1/s", base: [0, 0, -1, 0, 0, 0, 0, 0], factor: 1.0, display: &[] },
    UnitDef { name: "rad/m", base: [0, -1, 0, 0, 0, 0, 0, 1], factor: 1.0, display: &[] },
];

/// Looks a unit up in [`UNITS`].
pub fn unit_def(name: &str) -> Option<&'static UnitDef> {
    UNITS.iter().find(|u| u.name == name)
}

/// A log category declared in `LogCategories`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LogCategory {
    pub name: &'static str,
    pub description: &'static str,
}

/// The log categories of every FMU of this project (index = [`Category`] discriminant).
pub const LOG_CATEGORIES: &[LogCategory] = &[
    LogCategory {
        name: "logStatusError",
        description: "Errors: calls that return fmi2Error or fmi2Fatal, with the reason",
    },
    LogCategory { name: "logStatusWarning", description: "Warnings: calls that return fmi2Warning, with the reason" },
    LogCategory {
        name: "logEvents",
        description: "Life-cycle events: instantiation, initialization, reset, termination, state save/restore",
    },
    LogCategory { name: "logCalls", description: "Every FMI function call with its arguments (verbose)" },
];

/// Index into [`LOG_CATEGORIES`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(usize)]
pub enum Category {
    Error = 0,
    Warning = 1,
    Events = 2,
    Calls = 3,
}

impl Category {
    pub fn name(self) -> &'static str {
        LOG_CATEGORIES[self as usize].name
    }
}

/// The `DefaultExperiment` of a model description.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub tolerance: f64,
    pub step_size: f64,
}

/// Static facts about one FMU, besides its variables.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelInfo {
    /// `modelName`, `modelIdentifier` and the shared library's stem.
    pub model_identifier: &'static str,
    pub description: &'static str,
    pub author: &'static str,
    pub version: &'static str,
    pub copyright: &'static str,
    pub license: &'static str,
    pub default_experiment: DefaultExperiment,
    pub can_get_and_set_fmu_state: bool,
    pub can_serialize_fmu_state: bool,
    /// `providesDirectionalDerivative` (in every interface the model description declares):
    /// the model implements [`crate::Model::directional_derivative`].
    pub provides_directional_derivative: bool,
    /// Declares the Model Exchange interface besides Co-Simulation (`None`: Co-Simulation
    /// only). The continuous states are the variables the table's derivatives name.
    pub model_exchange: Option<ModelExchangeInfo>,
}

/// The static facts of a model's Model Exchange interface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelExchangeInfo {
    /// `numberOfEventIndicators`.
    pub number_of_event_indicators: usize,
}

/// Checks a variable table for the rules the runtime and the emitter rely on. Returns the
/// list of problems (empty when the table is sound). Used by unit tests of every FMU.
pub fn check_table(vars: &[Variable]) -> Vec<String> {
    check_table_with(vars, UNITS)
}

/// [`check_table`] against a model's own unit table ([`crate::Model::UNITS`]).
pub fn check_table_with(vars: &[Variable], units: &[UnitDef]) -> Vec<String> {
    let unit_def = |name: &str| units.iter().find(|u| u.name == name);
    use Causality as C;
    use Variability as V;
    let mut problems = Vec::new();
    for (i, v) in vars.iter().enumerate() {
        if v.vr as usize != i {
            problems.push(format!("{}: vr {} is not its table index {}", v.name, v.vr, i));
        }
        if vars[..i].iter().any(|w| w.name == v.name) {
            problems.push(format!("{}: duplicate name", v.name));
        }
        if v.description.is_empty() {
            problems.push(format!("{}: no description", v.name));
        }
        let legal = match (v.causality, v.variability) {
            (C::Parameter, V::Fixed | V::Tunable) => matches!(v.initial, Some(Initial::Exact)),
            (C::Input, V::Continuous | V::Discrete) => v.initial.is_none(),
            (C::Output, V::Continuous | V::Discrete) => v.initial.is_some(),
            (C::Output, V::Constant) => matches!(v.initial, Some(Initial::Exact)),
            (C::Local, _) => true,
            _ => false,
        };
        if !legal {
            problems.push(format!(
                "{}: illegal causality/variability/initial {:?}/{:?}/{:?}",
                v.name, v.causality, v.variability, v.initial
            ));
        }
        if v.ty == VarType::Real && v.variability == V::Continuous && v.causality == C::Input {
            // fine
        } else if v.ty != VarType::Real && v.variability == V::Continuous {
            problems.push(format!("{}: only Real variables may be continuous", v.name));
        }
        if let Some(u) = v.unit
            && unit_def(u).is_none()
        {
            problems.push(format!("{}: unit {u} not in the unit table", v.name));
        }
        if let (Some(d), Some(u)) = (v.display_unit, v.unit) {
            let ok = unit_def(u).is_some_and(|ud| ud.display.iter().any(|(n, _)| *n == d));
            if !ok {
                problems.push(format!("{}: display unit {d} not declared under {u}", v.name));
            }
        }
        if let Some(n) = v.nominal
            && !(n.is_finite() && n > 0.0)
        {
            problems.push(format!("{}: nominal {n} is not finite and > 0", v.name));
        }
        if v.has_start() && !v.start.is_finite() {
            problems.push(format!("{}: start value not finite", v.name));
        }
        if let (Some(lo), true) = (v.min, v.has_start())
            && v.start < lo
        {
            problems.push(format!("{}: start {} below min {lo}", v.name, v.start));
        }
        if let (Some(hi), true) = (v.max, v.has_start())
            && v.start > hi
        {
            problems.push(format!("{}: start {} above max {hi}", v.name, v.start));
        }
        let is_derivative = v.derivative_of.is_some();
        if let Some(state) = v.derivative_of {
            if (v.ty, v.causality, v.variability) != (VarType::Real, C::Local, V::Continuous) {
                problems.push(format!("{}: a derivative must be a continuous local Real", v.name));
            }
            match vars.iter().find(|w| w.name == state) {
                Some(w) if w.ty == VarType::Real && w.variability == V::Continuous && w.derivative_of.is_none() => {}
                _ => problems.push(format!("{}: its state {state} is not a continuous Real variable", v.name)),
            }
            if vars[..i].iter().any(|w| w.derivative_of == Some(state)) {
                problems.push(format!("{}: state {state} has a second derivative variable", v.name));
            }
        }
        match (v.causality, v.dependencies) {
            (C::Output, Dependencies::NotApplicable) => {
                problems.push(format!("{}: output without declared dependencies", v.name))
            }
            (_, Dependencies::Knowns(deps)) if v.causality == C::Output || is_derivative => {
                for d in deps {
                    let known = vars.iter().find(|w| w.name == *d).is_some_and(|w| {
                        w.causality == C::Input || vars.iter().any(|x| x.derivative_of == Some(w.name))
                    });
                    if !known {
                        problems.push(format!("{}: dependency {d} is neither an input nor a continuous state", v.name));
                    }
                }
            }
            (_, Dependencies::NoKnowns) if v.causality == C::Output || is_derivative => {}
            (_, Dependencies::NotApplicable) => {}
            _ => problems
                .push(format!("{}: dependencies on a variable that is neither an output nor a derivative", v.name)),
        }
        if let Some(deps) = v.initial_inputs {
            if v.causality != C::Output {
                problems.push(format!("{}: initial dependencies on a non-output", v.name));
            }
            for d in deps {
                match vars.iter().find(|w| w.name == *d) {
                    Some(w) if w.causality == C::Input => {}
                    _ => problems.push(format!("{}: initial dependency {d} is not an input", v.name)),
                }
            }
        }
    }
    problems
}

impl Variable {
    /// A template with every optional field empty; the builders below fill it in.
    pub const fn new(
        name: &'static str,
        ty: VarType,
        causality: Causality,
        variability: Variability,
        description: &'static str,
    ) -> Self {
        let initial = match causality {
            Causality::Input => None,
            Causality::Output | Causality::Local => Some(Initial::Calculated),
            Causality::Parameter => Some(Initial::Exact),
        };
        let dependencies = match causality {
            Causality::Output => Dependencies::NoKnowns,
            _ => Dependencies::NotApplicable,
        };
        Variable {
            name,
            vr: 0,
            ty,
            causality,
            variability,
            initial,
            start: 0.0,
            unit: None,
            display_unit: None,
            min: None,
            max: None,
            nominal: None,
            description,
            dependencies,
            initial_inputs: None,
            derivative_of: None,
        }
    }

    /// A continuous Real input with a start value.
    pub const fn input(name: &'static str, start: f64, unit: Option<&'static str>, description: &'static str) -> Self {
        let mut v = Self::new(name, VarType::Real, Causality::Input, Variability::Continuous, description);
        v.start = start;
        v.unit = unit;
        v
    }

    /// A continuous Real output (initial = calculated), depending on states only until
    /// [`Variable::depends_on`] says otherwise.
    pub const fn output(name: &'static str, unit: Option<&'static str>, description: &'static str) -> Self {
        let mut v = Self::new(name, VarType::Real, Causality::Output, Variability::Continuous, description);
        v.unit = unit;
        v
    }

    /// A Real parameter (initial = exact).
    pub const fn parameter(
        name: &'static str,
        variability: Variability,
        start: f64,
        unit: Option<&'static str>,
        description: &'static str,
    ) -> Self {
        let mut v = Self::new(name, VarType::Real, Causality::Parameter, variability, description);
        v.start = start;
        v.unit = unit;
        v
    }

    /// A Boolean parameter (initial = exact).
    pub const fn bool_parameter(
        name: &'static str,
        variability: Variability,
        start: bool,
        description: &'static str,
    ) -> Self {
        let mut v = Self::new(name, VarType::Boolean, Causality::Parameter, variability, description);
        v.start = if start { 1.0 } else { 0.0 };
        v
    }

    /// Sets `displayUnit`.
    pub const fn display(mut self, display_unit: &'static str) -> Self {
        self.display_unit = Some(display_unit);
        self
    }

    /// Sets `nominal`.
    pub const fn nominal(mut self, nominal: f64) -> Self {
        self.nominal = Some(nominal);
        self
    }

    /// Sets `min` and `max`.
    pub const fn range(mut self, min: Option<f64>, max: Option<f64>) -> Self {
        self.min = min;
        self.max = max;
        self
    }

    /// Declares the Knowns an output or a state derivative depends on: inputs (direct
    /// feedthrough) and, with Model Exchange, continuous states.
    pub const fn depends_on(mut self, knowns: &'static [&'static str]) -> Self {
        self.dependencies = Dependencies::Knowns(knowns);
        self
    }

    /// The derivative `der(state)` of a continuous state (Model Exchange): a continuous
    /// local Real (initial = calculated) that depends on no Known until
    /// [`Variable::depends_on`] says which.
    pub const fn derivative(
        name: &'static str,
        state: &'static str,
        unit: Option<&'static str>,
        description: &'static str,
    ) -> Self {
        let mut v = Self::new(name, VarType::Real, Causality::Local, Variability::Continuous, description);
        v.unit = unit;
        v.derivative_of = Some(state);
        v.dependencies = Dependencies::NoKnowns;
        v
    }

    /// Declares the inputs an output depends on in Initialization Mode, where they differ
    /// from those of [`Variable::depends_on`] (see [`Variable::initial_inputs`]).
    pub const fn initially_depends_on(mut self, inputs: &'static [&'static str]) -> Self {
        self.initial_inputs = Some(inputs);
        self
    }

    /// Changes the type (for discrete Boolean/Integer outputs).
    pub const fn discrete(mut self, ty: VarType) -> Self {
        self.ty = ty;
        self.variability = Variability::Discrete;
        self
    }
}

const fn str_eq(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// The index (= value reference) of a variable, evaluated at compile time: a misspelled
/// name fails the build.
pub const fn index_of(vars: &[Variable], name: &str) -> usize {
    let mut i = 0;
    while i < vars.len() {
        if str_eq(vars[i].name, name) {
            return i;
        }
        i += 1;
    }
    panic!("no variable of that name in the table")
}

/// Copies a table into an array and numbers the value references by position.
pub const fn numbered<const N: usize>(vars: &[Variable]) -> [Variable; N] {
    assert!(vars.len() == N);
    let mut out = [vars[0]; N];
    let mut i = 0;
    while i < N {
        out[i] = vars[i];
        out[i].vr = i as u32;
        i += 1;
    }
    out
}

/// A named set of parameter values (name, value), applied over the start values.
pub type ParameterSet = &'static [(&'static str, f64)];

/// `values` with a parameter set applied, names looked up in `vars`. Panics on a name not
/// in the table (a programming error caught by each model's tests).
pub fn with_set(vars: &[Variable], mut values: Vec<f64>, set: ParameterSet) -> Vec<f64> {
    for (name, value) in set {
        let i = vars.iter().position(|v| v.name == *name).expect("parameter set names a variable");
        values[i] = *value;
    }
    values
}

/// `K` consecutive values starting at `start` (an array variable of the table).
pub fn array_at<const K: usize>(values: &[f64], start: usize) -> [f64; K] {
    let mut a = [0.0; K];
    a.copy_from_slice(&values[start..start + K]);
    a
}

// ---- FMI 3.0: arrays and terminals -----------------------------------------------------

/// One variable of the FMI 3.0 editions: a scalar of the table, or an array made of the
/// consecutive table entries `base[1]`, ..., `base[n]` (or `der(base[1])`, ...: the array
/// `der(base)`). Derived from the table, never declared: the FMI 2.0 scalars and the
/// FMI 3.0 arrays are the same variables.
///
/// The FMI 3.0 value reference of a variable is the table index (the FMI 2.0 value
/// reference) of its first element, so it names the whole array, every value reference
/// is unique, and a scalar keeps its FMI 2.0 value reference.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable3 {
    /// `q` for `q[1]`..`q[4]`, `der(q)` for `der(q[1])`..; the table name for a scalar.
    pub name: String,
    /// The FMI 3.0 value reference: the table index of the first element.
    pub vr: u32,
    /// The number of elements (1 for a scalar).
    pub len: usize,
    /// Whether the variable is an array (`<Dimension>`), even one of one element.
    pub is_array: bool,
}

impl Variable3 {
    /// The table indices of its elements.
    pub fn elements(&self) -> std::ops::Range<usize> {
        self.vr as usize..self.vr as usize + self.len
    }
}

/// `("q", 1)` for `q[1]`, `("der(q)", 2)` for `der(q[2])`; `None` for a scalar name.
pub fn array_element(name: &str) -> Option<(String, usize)> {
    let (inner, wrap) = match name.strip_prefix("der(").and_then(|s| s.strip_suffix(')')) {
        Some(inner) => (inner, true),
        None => (name, false),
    };
    let open = inner.rfind('[')?;
    let index: usize = inner.strip_suffix(']')?[open + 1..].parse().ok()?;
    let base = &inner[..open];
    if base.is_empty() || index == 0 {
        return None;
    }
    Some((if wrap { format!("der({base})") } else { base.to_string() }, index))
}

/// The FMI 3.0 variables of a table, in table order (see [`Variable3`]).
pub fn variables3(vars: &[Variable]) -> Vec<Variable3> {
    let mut out: Vec<Variable3> = Vec::new();
    for (i, v) in vars.iter().enumerate() {
        match array_element(v.name) {
            Some((base, k)) => match out.last_mut() {
                Some(last)
                    if last.is_array && last.name == base && last.vr as usize + last.len == i && k == last.len + 1 =>
                {
                    last.len += 1
                }
                _ => out.push(Variable3 { name: base, vr: i as u32, len: 1, is_array: true }),
            },
            None => out.push(Variable3 { name: v.name.to_string(), vr: i as u32, len: 1, is_array: false }),
        }
    }
    out
}

/// For every table index, the position in [`variables3`] of the variable it belongs to.
pub fn owners3(vars3: &[Variable3], n: usize) -> Vec<usize> {
    let mut owner = vec![0; n];
    for (j, v) in vars3.iter().enumerate() {
        for i in v.elements() {
            owner[i] = j;
        }
    }
    owner
}

/// The rules the FMI 3.0 arrays must follow (empty when they do): the elements of one array
/// are numbered 1..n without a gap, no array name is used twice, and the elements agree in
/// everything an FMI 3.0 variable declares once (type, causality, variability, initial,
/// unit, display unit, min, max, nominal, and the state of a derivative). Per-element
/// `start` values and descriptions are allowed: the emitter lists the starts and joins the
/// descriptions.
pub fn check_arrays(vars: &[Variable]) -> Vec<String> {
    let mut problems = Vec::new();
    let vars3 = variables3(vars);
    for (j, a) in vars3.iter().enumerate() {
        if vars3[..j].iter().any(|b| b.name == a.name) {
            problems.push(format!(
                "{}: a second FMI 3.0 variable of this name (its elements are not consecutive 1..n)",
                a.name
            ));
        }
        if !a.is_array {
            continue;
        }
        let first = &vars[a.vr as usize];
        if array_element(first.name).map(|(_, k)| k) != Some(1) {
            problems.push(format!("{}: the array starts at {}, not at element 1", a.name, first.name));
        }
        for e in &vars[a.elements()] {
            let agrees = e.ty == first.ty
                && e.causality == first.causality
                && e.variability == first.variability
                && e.initial == first.initial
                && e.unit == first.unit
                && e.display_unit == first.display_unit
                && e.min == first.min
                && e.max == first.max
                && e.nominal == first.nominal
                && e.derivative_of.map(|s| array_element(s).map(|(b, _)| b))
                    == first.derivative_of.map(|s| array_element(s).map(|(b, _)| b));
            if !agrees {
                problems.push(format!(
                    "{}: element {} differs from {} in an attribute an FMI 3.0 array declares once",
                    a.name, e.name, first.name
                ));
            }
        }
    }
    problems
}

/// The kind of a terminal member (`variableKind` of `fmiTerminalsAndIcons`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MemberKind {
    Signal,
}

/// One member of a [`Terminal`]: an FMI 3.0 variable (an array or a scalar, by its FMI 3.0
/// name) under the name the matching rule compares.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TerminalMember {
    pub variable: &'static str,
    pub member: &'static str,
    pub kind: MemberKind,
}

/// A terminal of `terminalsAndIcons/terminalsAndIcons.xml`: a named group of variables that
/// connects as one to the terminal of the same `kind` of another FMU (matching rule `bus`:
/// members of the same `memberName` are connected, whatever their order).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Terminal {
    pub name: &'static str,
    /// `terminalKind`: the same string on both ends of a connection.
    pub kind: &'static str,
    pub description: &'static str,
    pub members: &'static [TerminalMember],
}
