//! The model's variable table, from which modelDescription.xml is written.

/// causality of a ScalarVariable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    /// Set before initialization (or, if tunable, between steps).
    Parameter,
    /// Set by the environment at communication points.
    Input,
    /// Computed by the model.
    Output,
    /// Internal, visible for inspection.
    Local,
}

impl Causality {
    /// The attribute value.
    pub fn as_str(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
        }
    }
}

/// variability of a ScalarVariable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    /// Fixed after initialization.
    Fixed,
    /// May change between steps.
    Tunable,
    /// Changes continuously in time.
    Continuous,
}

impl Variability {
    /// The attribute value.
    pub fn as_str(self) -> &'static str {
        match self {
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Continuous => "continuous",
        }
    }
}

/// One real scalar variable. Its value reference is its index in the table.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    /// Structured name, e.g. `contact[3].force`.
    pub name: String,
    /// causality.
    pub causality: Causality,
    /// variability.
    pub variability: Variability,
    /// Start value (required for parameters and inputs).
    pub start: Option<f64>,
    /// SI unit, e.g. `m/s2` (declared in UnitDefinitions).
    pub unit: &'static str,
    /// What it is.
    pub description: String,
    /// For an output: the indices (0-based) of the inputs it depends on directly.
    pub depends_on: Vec<usize>,
}

impl Variable {
    /// A parameter with its start value.
    pub fn parameter(name: impl Into<String>, start: f64, unit: &'static str, description: impl Into<String>) -> Self {
        Variable {
            name: name.into(),
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            start: Some(start),
            unit,
            description: description.into(),
            depends_on: vec![],
        }
    }

    /// A local value fixed at instantiation, for inspection (computed by the model, no start value).
    pub fn fixed_local(name: impl Into<String>, unit: &'static str, description: impl Into<String>) -> Self {
        Variable {
            name: name.into(),
            causality: Causality::Local,
            variability: Variability::Fixed,
            start: None,
            unit,
            description: description.into(),
            depends_on: vec![],
        }
    }

    /// A continuous input with its start value.
    pub fn input(name: impl Into<String>, start: f64, unit: &'static str, description: impl Into<String>) -> Self {
        Variable {
            name: name.into(),
            causality: Causality::Input,
            variability: Variability::Continuous,
            start: Some(start),
            unit,
            description: description.into(),
            depends_on: vec![],
        }
    }

    /// A continuous output; `depends_on` lists the table indices of the inputs it depends on directly.
    pub fn output(
        name: impl Into<String>,
        unit: &'static str,
        description: impl Into<String>,
        depends_on: Vec<usize>,
    ) -> Self {
        Variable {
            name: name.into(),
            causality: Causality::Output,
            variability: Variability::Continuous,
            start: None,
            unit,
            description: description.into(),
            depends_on,
        }
    }
}

/// The units used by the models, with their SI base-unit exponents (kg, m, s) for UnitDefinitions.
pub const UNITS: &[(&str, i32, i32, i32)] = &[
    ("m", 0, 1, 0),
    ("m/s", 0, 1, -1),
    ("m/s2", 0, 1, -2),
    ("N", 1, 1, -2),
    ("N/m", 1, 0, -2),
    ("N.s/m", 1, 0, -1),
    ("N.m2", 1, 3, -2),
    ("kg", 1, 0, 0),
    ("kg/m", 1, -1, 0),
    ("kg.m2", 1, 2, 0),
    ("J", 1, 2, -2),
    ("rad", 0, 0, 0),
    ("rad/s2", 0, 0, -2),
    ("1", 0, 0, 0),
    ("s", 0, 0, 1),
    ("Hz", 0, 0, -1),
];
