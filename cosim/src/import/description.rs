//! modelDescription.xml of an FMI 2.0 FMU, as far as a Co-Simulation master needs it. Unknown
//! elements and attributes are ignored; a missing required one is an error that names it.

use serde::Deserialize;

use crate::{Error, Result};

#[derive(Debug, Deserialize)]
struct RawDescription {
    #[serde(rename = "@fmiVersion")]
    fmi_version: Option<String>,
    #[serde(rename = "@modelName")]
    model_name: Option<String>,
    #[serde(rename = "@guid")]
    guid: Option<String>,
    #[serde(rename = "CoSimulation")]
    co_simulation: Option<RawCoSimulation>,
    #[serde(rename = "ModelVariables")]
    model_variables: Option<RawVariables>,
    #[serde(rename = "ModelStructure", default)]
    model_structure: Option<RawStructure>,
}

#[derive(Debug, Deserialize)]
struct RawStructure {
    #[serde(rename = "Outputs", default)]
    outputs: Option<RawUnknowns>,
}

#[derive(Debug, Deserialize)]
struct RawUnknowns {
    #[serde(rename = "Unknown", default)]
    unknowns: Vec<RawUnknown>,
}

#[derive(Debug, Deserialize)]
struct RawUnknown {
    #[serde(rename = "@index")]
    index: Option<String>,
    #[serde(rename = "@dependencies", default)]
    dependencies: Option<String>,
}

#[derive(Debug, Deserialize)]
struct RawCoSimulation {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: Option<String>,
    #[serde(rename = "@canHandleVariableCommunicationStepSize", default)]
    variable_step: Option<String>,
    #[serde(rename = "@canInterpolateInputs", default)]
    interpolate_inputs: Option<String>,
    #[serde(rename = "@maxOutputDerivativeOrder", default)]
    max_output_derivative_order: Option<String>,
    #[serde(rename = "@canGetAndSetFMUstate", default)]
    get_set_state: Option<String>,
    #[serde(rename = "@canSerializeFMUstate", default)]
    serialize_state: Option<String>,
    #[serde(rename = "@providesDirectionalDerivative", default)]
    directional_derivative: Option<String>,
}

#[derive(Debug, Deserialize)]
struct RawVariables {
    #[serde(rename = "ScalarVariable", default)]
    variables: Vec<RawVariable>,
}

#[derive(Debug, Deserialize)]
struct RawVariable {
    #[serde(rename = "@name")]
    name: Option<String>,
    #[serde(rename = "@valueReference")]
    value_reference: Option<String>,
    #[serde(rename = "@causality", default)]
    causality: Option<String>,
    #[serde(rename = "@variability", default)]
    variability: Option<String>,
    #[serde(rename = "Real")]
    real: Option<RawReal>,
}

#[derive(Debug, Deserialize)]
struct RawReal {
    #[serde(rename = "@start", default)]
    start: Option<String>,
    #[serde(rename = "@nominal", default)]
    nominal: Option<String>,
}

/// One scalar variable.
#[derive(Clone, Debug, PartialEq)]
pub struct ScalarVariable {
    /// Name.
    pub name: String,
    /// Value reference.
    pub value_reference: u32,
    /// causality (default "local").
    pub causality: String,
    /// variability (default "continuous").
    pub variability: String,
    /// Whether it is of type Real.
    pub is_real: bool,
    /// Start value, for Reals that have one.
    pub start: Option<f64>,
    /// Nominal value, for Reals that declare one (a scale for convergence measures).
    pub nominal: Option<f64>,
}

/// The Co-Simulation capabilities a master uses.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Capabilities {
    /// canHandleVariableCommunicationStepSize.
    pub variable_step: bool,
    /// canInterpolateInputs.
    pub interpolate_inputs: bool,
    /// maxOutputDerivativeOrder.
    pub max_output_derivative_order: u32,
    /// canGetAndSetFMUstate.
    pub get_set_state: bool,
    /// canSerializeFMUstate.
    pub serialize_state: bool,
    /// providesDirectionalDerivative.
    pub directional_derivative: bool,
}

/// What an output depends on directly (ModelStructure/Outputs/Unknown, FMI 2.0 §2.2.8).
#[derive(Clone, Debug, PartialEq)]
pub enum Dependencies {
    /// Not stated: the output may depend on every input (the standard's default).
    All,
    /// The value references of the variables it depends on directly (empty: on none).
    Only(Vec<u32>),
}

impl Dependencies {
    /// Whether the variable `vr` is among them.
    pub fn contains(&self, vr: u32) -> bool {
        match self {
            Dependencies::All => true,
            Dependencies::Only(v) => v.contains(&vr),
        }
    }
}

/// The parts of a modelDescription.xml a master needs.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelDescription {
    /// modelName.
    pub model_name: String,
    /// guid.
    pub guid: String,
    /// CoSimulation/@modelIdentifier.
    pub model_identifier: String,
    /// Capability flags.
    pub capabilities: Capabilities,
    /// ModelVariables.
    pub variables: Vec<ScalarVariable>,
    /// The outputs listed in ModelStructure/Outputs, by value reference, with their dependencies.
    pub output_dependencies: Vec<(u32, Dependencies)>,
}

fn flag(value: &Option<String>, name: &str, origin: &str) -> Result<bool> {
    match value.as_deref() {
        None | Some("false") | Some("0") => Ok(false),
        Some("true") | Some("1") => Ok(true),
        Some(other) => Err(bad(origin, format!("attribute {name}: `{other}` is not a boolean"))),
    }
}

fn bad(origin: &str, problem: impl Into<String>) -> Error {
    Error::ModelDescription { origin: origin.to_string(), problem: problem.into() }
}

fn number<T: std::str::FromStr>(text: &str, origin: &str, what: impl FnOnce() -> String) -> Result<T> {
    text.parse().map_err(|_| bad(origin, what()))
}

impl ModelDescription {
    /// Parses the XML text; `origin` names it in errors.
    pub fn parse(xml: &str, origin: &str) -> Result<Self> {
        let raw: RawDescription =
            serde_xml_rs::from_str(xml).map_err(|e| bad(origin, format!("not a valid modelDescription.xml: {e}")))?;
        let required = |v: Option<String>, what: &str| v.ok_or_else(|| bad(origin, format!("missing required {what}")));
        let version = required(raw.fmi_version, "attribute fmiModelDescription/@fmiVersion")?;
        if version != "2.0" {
            return Err(bad(origin, format!("fmiVersion is `{version}`; this master imports FMI 2.0 only")));
        }
        let cs = raw.co_simulation.ok_or_else(|| bad(origin, "no <CoSimulation> element: not a Co-Simulation FMU"))?;
        let max_order = match cs.max_output_derivative_order.as_deref() {
            None => 0,
            Some(v) => number(v, origin, || format!("maxOutputDerivativeOrder `{v}` is not a number"))?,
        };
        let capabilities = Capabilities {
            variable_step: flag(&cs.variable_step, "canHandleVariableCommunicationStepSize", origin)?,
            interpolate_inputs: flag(&cs.interpolate_inputs, "canInterpolateInputs", origin)?,
            max_output_derivative_order: max_order,
            get_set_state: flag(&cs.get_set_state, "canGetAndSetFMUstate", origin)?,
            serialize_state: flag(&cs.serialize_state, "canSerializeFMUstate", origin)?,
            directional_derivative: flag(&cs.directional_derivative, "providesDirectionalDerivative", origin)?,
        };
        let mut variables = Vec::new();
        for (k, v) in raw.model_variables.map(|m| m.variables).unwrap_or_default().into_iter().enumerate() {
            let at = format!("ScalarVariable {}", k + 1);
            let name = required(v.name, &format!("attribute @name of {at}"))?;
            let vr = required(v.value_reference, &format!("attribute @valueReference of `{name}`"))?;
            let value_reference = number(&vr, origin, || format!("valueReference `{vr}` of `{name}` is not a number"))?;
            let real = |text: Option<&str>, what: &str| -> Result<Option<f64>> {
                text.map(|s| number(s, origin, || format!("{what} `{s}` of `{name}` is not a number"))).transpose()
            };
            let start = real(v.real.as_ref().and_then(|r| r.start.as_deref()), "start")?;
            let nominal = real(v.real.as_ref().and_then(|r| r.nominal.as_deref()), "nominal")?;
            variables.push(ScalarVariable {
                name,
                value_reference,
                causality: v.causality.unwrap_or_else(|| "local".into()),
                variability: v.variability.unwrap_or_else(|| "continuous".into()),
                is_real: v.real.is_some(),
                start,
                nominal,
            });
        }
        let unknowns = raw.model_structure.and_then(|s| s.outputs).map(|o| o.unknowns).unwrap_or_default();
        let mut output_dependencies = Vec::new();
        for (k, u) in unknowns.into_iter().enumerate() {
            let at = format!("ModelStructure/Outputs/Unknown {}", k + 1);
            let variable = |text: &str, what: &str| -> Result<u32> {
                let i: usize = number(text, origin, || format!("{what} `{text}` of {at} is not a number"))?;
                match i.checked_sub(1).and_then(|i| variables.get(i)) {
                    Some(v) => Ok(v.value_reference),
                    None => Err(bad(
                        origin,
                        format!("{what} {i} of {at} is not the index of a ScalarVariable (1…{})", variables.len()),
                    )),
                }
            };
            let index = required(u.index, &format!("attribute @index of {at}"))?;
            let output = variable(&index, "index")?;
            let dependencies = match u.dependencies {
                None => Dependencies::All,
                Some(list) => Dependencies::Only(
                    list.split_whitespace().map(|d| variable(d, "dependency")).collect::<Result<_>>()?,
                ),
            };
            output_dependencies.push((output, dependencies));
        }
        Ok(ModelDescription {
            model_name: required(raw.model_name, "attribute @modelName")?,
            guid: required(raw.guid, "attribute @guid")?,
            model_identifier: required(cs.model_identifier, "attribute CoSimulation/@modelIdentifier")?,
            capabilities,
            variables,
            output_dependencies,
        })
    }

    /// What the output `vr` depends on directly (`All` when ModelStructure does not list it).
    pub fn dependencies(&self, vr: u32) -> &Dependencies {
        self.output_dependencies.iter().find(|(o, _)| *o == vr).map_or(&Dependencies::All, |(_, d)| d)
    }

    /// The variable called `name`.
    pub fn variable(&self, name: &str) -> Result<&ScalarVariable> {
        self.variables
            .iter()
            .find(|v| v.name == name)
            .ok_or_else(|| Error::Invalid(format!("{}: no variable `{name}`", self.model_name)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const XML: &str = r#"<?xml version="1.0"?>
<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{1}" vendorThing="x">
  <CoSimulation modelIdentifier="M" canInterpolateInputs="true" maxOutputDerivativeOrder="1"/>
  <VendorAnnotations><Tool name="t"/></VendorAnnotations>
  <ModelVariables>
    <ScalarVariable name="a" valueReference="0" causality="input"><Real start="1.5" unit="m"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="1"><Integer start="2"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="7" causality="output"><Real/></ScalarVariable>
    <ScalarVariable name="z" valueReference="8" causality="output"><Real/></ScalarVariable>
    <ScalarVariable name="w" valueReference="9" causality="output"><Real/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3" dependencies="1"/>
      <Unknown index="4" dependencies=""/>
    </Outputs>
    <InitialUnknowns><Unknown index="3"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>"#;

    #[test]
    fn reads_what_a_master_needs_and_ignores_the_rest() {
        let d = ModelDescription::parse(XML, "test").unwrap();
        assert_eq!((d.model_identifier.as_str(), d.guid.as_str()), ("M", "{1}"));
        assert!(d.capabilities.interpolate_inputs && !d.capabilities.get_set_state);
        assert_eq!(d.capabilities.max_output_derivative_order, 1);
        assert_eq!(d.variable("a").unwrap().start, Some(1.5));
        assert!(!d.variable("n").unwrap().is_real && d.variable("n").unwrap().causality == "local");
    }

    #[test]
    fn reads_the_direct_dependencies_of_outputs() {
        let d = ModelDescription::parse(XML, "test").unwrap();
        assert_eq!(d.dependencies(7), &Dependencies::Only(vec![0]));
        assert!(d.dependencies(7).contains(0) && !d.dependencies(8).contains(0));
        assert_eq!(d.dependencies(9), &Dependencies::All, "an output not listed may depend on everything");
        let without = XML.replace(r#" dependencies="1""#, "");
        assert_eq!(ModelDescription::parse(&without, "test").unwrap().dependencies(7), &Dependencies::All);
        let e = |xml: String| ModelDescription::parse(&xml, "test").unwrap_err().to_string();
        assert!(e(XML.replace(r#"dependencies="1""#, r#"dependencies="12""#)).contains("dependency 12"));
        assert!(e(XML.replace(r#"index="3" dependencies"#, r#"index="x" dependencies"#)).contains("index `x`"));
        assert!(e(XML.replace(r#"<Unknown index="4" "#, "<Unknown ")).contains("@index of ModelStructure"));
    }

    #[test]
    fn missing_or_wrong_parts_are_named() {
        let e = |xml: &str| ModelDescription::parse(xml, "test").unwrap_err().to_string();
        assert!(e(&XML.replace(r#" guid="{1}""#, "")).contains("@guid"));
        assert!(e(&XML.replace("fmiVersion=\"2.0\"", "fmiVersion=\"3.0\"")).contains("FMI 2.0 only"));
        assert!(
            e(&XML.replace(
                r#"<CoSimulation modelIdentifier="M" canInterpolateInputs="true" maxOutputDerivativeOrder="1"/>"#,
                ""
            ))
            .contains("Co-Simulation")
        );
        assert!(e(&XML.replace(r#"valueReference="0" "#, "")).contains("@valueReference of `a`"));
        assert!(e("<fmiModelDescription").contains("not a valid"));
        assert!(
            e(&XML.replace("canInterpolateInputs=\"true\"", "canInterpolateInputs=\"yes\""))
                .contains("canInterpolateInputs")
        );
    }
}
