//! modelDescription.xml and documentation/index.html, written from the model's own variable table.

use std::fmt::Write;

use crate::guid::guid;
use crate::instance::LOG_CATEGORIES;
use crate::model::{MAX_INPUT_DERIVATIVE_ORDER, Model};
use crate::variable::{Causality, UNITS, Variable};

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;").replace('\n', " ")
}

/// A number as xs:double, in the shortest form that reads back to the same f64.
fn number(x: f64) -> String {
    format!("{x:?}")
}

/// The modelDescription.xml of `model` built from `config`. Deterministic: no date, so that the same
/// configuration gives the same file.
pub fn model_description<M: Model>(model: &M, config: &str) -> String {
    let variables = model.variables();
    let experiment = model.default_experiment();
    let mut x = String::new();
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{id}" guid="{guid}" description="{d}" version="{v}" generationTool="vbi {v}" variableNamingConvention="structured" numberOfEventIndicators="0">"#,
        id = M::IDENTIFIER,
        guid = guid(M::IDENTIFIER, &M::structure_of(config)),
        d = escape(M::DESCRIPTION),
        v = env!("CARGO_PKG_VERSION"),
    );
    let _ = writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="{}" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="0" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="{}" canNotUseMemoryManagementFunctions="true" canBeInstantiatedOnlyOncePerProcess="false" needsExecutionTool="false" canRunAsynchronuously="false"/>"#,
        M::IDENTIFIER,
        M::PROVIDES_DIRECTIONAL_DERIVATIVE
    );
    let used: Vec<&str> = UNITS.iter().map(|u| u.0).filter(|u| variables.iter().any(|v| v.unit == *u)).collect();
    let _ = writeln!(x, "  <UnitDefinitions>");
    for (name, kg, m, s) in UNITS.iter().filter(|u| used.contains(&u.0)) {
        let mut base = String::new();
        for (symbol, exponent) in [("kg", kg), ("m", m), ("s", s)] {
            if *exponent != 0 {
                let _ = write!(base, r#" {symbol}="{exponent}""#);
            }
        }
        let _ = writeln!(x, r#"    <Unit name="{}"><BaseUnit{base}/></Unit>"#, escape(name));
    }
    let _ = writeln!(x, "  </UnitDefinitions>");
    let _ = writeln!(x, "  <LogCategories>");
    for (name, description) in LOG_CATEGORIES {
        let _ = writeln!(x, r#"    <Category name="{name}" description="{}"/>"#, escape(description));
    }
    let _ = writeln!(x, "  </LogCategories>");
    let _ = writeln!(
        x,
        r#"  <DefaultExperiment startTime="{}" stopTime="{}" stepSize="{}"/>"#,
        number(experiment.start),
        number(experiment.stop),
        number(experiment.step)
    );
    let _ = writeln!(x, "  <ModelVariables>");
    for (vr, v) in variables.iter().enumerate() {
        let _ = writeln!(x, "    <!-- index {} -->", vr + 1);
        let _ = writeln!(
            x,
            r#"    <ScalarVariable name="{}" valueReference="{vr}" causality="{}" variability="{}" description="{}">"#,
            escape(&v.name),
            v.causality.as_str(),
            v.variability.as_str(),
            escape(&v.description)
        );
        let start = v.start.map(|s| format!(r#" start="{}""#, number(s))).unwrap_or_default();
        // A dimensionless variable (a seed, a factor) has no unit attribute: a unit must be defined.
        let unit = if v.unit.is_empty() { String::new() } else { format!(r#" unit="{}""#, escape(v.unit)) };
        let _ = writeln!(x, r#"      <Real{unit}{start}/>"#);
        let _ = writeln!(x, "    </ScalarVariable>");
    }
    let _ = writeln!(x, "  </ModelVariables>");
    let _ = writeln!(x, "  <ModelStructure>");
    let outputs: Vec<(usize, &Variable)> =
        variables.iter().enumerate().filter(|(_, v)| v.causality == Causality::Output).collect();
    let _ = writeln!(x, "    <Outputs>");
    for (i, v) in &outputs {
        let deps: Vec<String> = v.depends_on.iter().map(|d| (d + 1).to_string()).collect();
        let _ = writeln!(x, r#"      <Unknown index="{}" dependencies="{}"/>"#, i + 1, deps.join(" "));
    }
    let _ = writeln!(x, "    </Outputs>");
    let _ = writeln!(x, "    <InitialUnknowns>");
    for (i, _) in &outputs {
        let _ = writeln!(x, r#"      <Unknown index="{}"/>"#, i + 1);
    }
    let _ = writeln!(x, "    </InitialUnknowns>");
    let _ = writeln!(x, "  </ModelStructure>");
    let _ = writeln!(x, "</fmiModelDescription>");
    x
}

/// documentation/index.html: every variable with its value reference, causality, unit, start and
/// description.
pub fn documentation<M: Model>(model: &M) -> String {
    let mut h = String::new();
    let _ = writeln!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{id}</title>",
        id = M::IDENTIFIER
    );
    let _ = writeln!(
        h,
        "<style>body{{font-family:sans-serif}} td,th{{padding:2px 8px;text-align:left}} tr:nth-child(even){{background:#eee}}</style></head><body>"
    );
    let _ = writeln!(h, "<h1>{}</h1>\n<p>{}</p>", M::IDENTIFIER, escape(M::DESCRIPTION));
    let _ = writeln!(
        h,
        "<p>FMI 2.0 Co-Simulation. SI units; vertical quantities upward positive, contact forces downward positive. \
         Inputs may be given with time derivatives up to order {MAX_INPUT_DERIVATIVE_ORDER} (fmi2SetRealInputDerivatives).</p>"
    );
    let _ = writeln!(
        h,
        "<table>\n<tr><th>vr</th><th>name</th><th>causality</th><th>variability</th><th>unit</th><th>start</th><th>description</th></tr>"
    );
    for (vr, v) in model.variables().iter().enumerate() {
        let start = v.start.map(number).unwrap_or_default();
        let _ = writeln!(
            h,
            "<tr><td>{vr}</td><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{start}</td><td>{}</td></tr>",
            escape(&v.name),
            v.causality.as_str(),
            v.variability.as_str(),
            escape(v.unit),
            escape(&v.description)
        );
    }
    let _ = writeln!(h, "</table>\n</body></html>");
    h
}
