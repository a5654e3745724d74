//! SSP 1.0 (System Structure and Parameterization): the coupled system as a `.ssp` archive, a
//! `SystemStructure.ssd` beside the FMUs in `resources/`, so that other tools (fmpy's simulate_ssp)
//! can run the same system. Reading expects the standard's usual prefixes (`ssd:`, `ssc:`, `ssv:`).

use std::io::{Read, Write};
use std::path::Path;

use anyhow::{Context, Result, bail};
use serde::Deserialize;

/// A component: an FMU in the archive.
#[derive(Clone, Debug, PartialEq)]
pub struct Component {
    /// Element name (e.g. `vehicle`).
    pub name: String,
    /// Path of its FMU inside the archive (e.g. `resources/Vehicle.fmu`).
    pub source: String,
    /// Connectors: (name, kind `input` | `output` | `parameter`).
    pub connectors: Vec<(String, String)>,
    /// Parameter values bound to it: (variable, value).
    pub parameters: Vec<(String, f64)>,
}

/// A connection from an output connector to an input connector.
#[derive(Clone, Debug, PartialEq)]
pub struct SspConnection {
    /// Start element and connector.
    pub from: (String, String),
    /// End element and connector.
    pub to: (String, String),
}

/// A system of components and connections.
#[derive(Clone, Debug, PartialEq)]
pub struct SystemStructure {
    /// Name of the system.
    pub name: String,
    /// Components.
    pub components: Vec<Component>,
    /// Connections.
    pub connections: Vec<SspConnection>,
    /// DefaultExperiment stopTime, s.
    pub stop_time: Option<f64>,
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

impl SystemStructure {
    /// The SystemStructure.ssd text.
    pub fn to_ssd(&self) -> String {
        let mut x = String::new();
        x += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
        x += &format!(
            "<ssd:SystemStructureDescription xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\" xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\" xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\" version=\"1.0\" name=\"{}\">\n",
            escape(&self.name)
        );
        x += &format!("  <ssd:System name=\"{}\">\n    <ssd:Elements>\n", escape(&self.name));
        for c in &self.components {
            x += &format!(
                "      <ssd:Component name=\"{}\" type=\"application/x-fmu-sharedlibrary\" source=\"{}\">\n",
                escape(&c.name),
                escape(&c.source)
            );
            x += "        <ssd:Connectors>\n";
            for (name, kind) in &c.connectors {
                x += &format!(
                    "          <ssd:Connector name=\"{}\" kind=\"{kind}\"><ssc:Real/></ssd:Connector>\n",
                    escape(name)
                );
            }
            x += "        </ssd:Connectors>\n";
            if !c.parameters.is_empty() {
                x += "        <ssd:ParameterBindings>\n          <ssd:ParameterBinding>\n            <ssd:ParameterValues>\n";
                x += &format!(
                    "              <ssv:ParameterSet version=\"1.0\" name=\"{}\">\n                <ssv:Parameters>\n",
                    escape(&c.name)
                );
                for (name, value) in &c.parameters {
                    x += &format!(
                        "                  <ssv:Parameter name=\"{}\"><ssv:Real value=\"{value:?}\"/></ssv:Parameter>\n",
                        escape(name)
                    );
                }
                x += "                </ssv:Parameters>\n              </ssv:ParameterSet>\n            </ssd:ParameterValues>\n          </ssd:ParameterBinding>\n        </ssd:ParameterBindings>\n";
            }
            x += "      </ssd:Component>\n";
        }
        x += "    </ssd:Elements>\n    <ssd:Connections>\n";
        for c in &self.connections {
            x += &format!(
                "      <ssd:Connection startElement=\"{}\" startConnector=\"{}\" endElement=\"{}\" endConnector=\"{}\"/>\n",
                escape(&c.from.0),
                escape(&c.from.1),
                escape(&c.to.0),
                escape(&c.to.1)
            );
        }
        x += "    </ssd:Connections>\n  </ssd:System>\n";
        if let Some(stop) = self.stop_time {
            x += &format!("  <ssd:DefaultExperiment startTime=\"0.0\" stopTime=\"{stop:?}\"/>\n");
        }
        x += "</ssd:SystemStructureDescription>\n";
        x
    }

    /// Parses SystemStructure.ssd text.
    pub fn from_ssd(xml: &str) -> Result<Self> {
        let raw: raw::Root =
            serde_xml_rs::from_str(xml).map_err(|e| anyhow::anyhow!("not a valid SystemStructure.ssd: {e}"))?;
        let required =
            |v: Option<String>, what: &str| v.with_context(|| format!("SystemStructure.ssd: missing {what}"));
        let mut components = Vec::new();
        for c in raw.system.elements.components {
            let name = required(c.name, "a Component's @name")?;
            let source = required(c.source, &format!("@source of component `{name}`"))?;
            let connectors = c
                .connectors
                .map(|cs| cs.connectors)
                .unwrap_or_default()
                .into_iter()
                .map(|k| (k.name.unwrap_or_default(), k.kind.unwrap_or_default()))
                .collect();
            let mut parameters = Vec::new();
            for binding in c.bindings.map(|b| b.bindings).unwrap_or_default() {
                for set in binding.values.map(|v| v.sets).unwrap_or_default() {
                    for p in set.parameters.map(|p| p.parameters).unwrap_or_default() {
                        let name = required(p.name, "a Parameter's @name")?;
                        let value = p
                            .real
                            .and_then(|r| r.value)
                            .with_context(|| format!("SystemStructure.ssd: parameter `{name}` has no Real value"))?;
                        parameters.push((name, value));
                    }
                }
            }
            components.push(Component { name, source, connectors, parameters });
        }
        let mut connections = Vec::new();
        for c in raw.system.connections.map(|c| c.connections).unwrap_or_default() {
            let from = (required(c.start_element, "@startElement")?, required(c.start_connector, "@startConnector")?);
            let to = (required(c.end_element, "@endElement")?, required(c.end_connector, "@endConnector")?);
            for (element, connector) in [&from, &to] {
                let known = components.iter().find(|k| &k.name == element).with_context(|| {
                    format!("SystemStructure.ssd: a connection names the unknown element `{element}`")
                })?;
                if !known.connectors.iter().any(|(n, _)| n == connector) {
                    bail!("SystemStructure.ssd: element `{element}` has no connector `{connector}`");
                }
            }
            connections.push(SspConnection { from, to });
        }
        Ok(SystemStructure {
            name: raw.name.unwrap_or_default(),
            components,
            connections,
            stop_time: raw.experiment.and_then(|e| e.stop_time),
        })
    }

    /// Writes the .ssp: SystemStructure.ssd and each component's FMU at its source path.
    pub fn write_ssp(&self, out: &Path, fmus: &[(&str, &Path)]) -> Result<()> {
        let file = std::fs::File::create(out).with_context(|| format!("cannot create {}", out.display()))?;
        let mut zip = zip::ZipWriter::new(file);
        let options = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Stored)
            .last_modified_time(zip::DateTime::default());
        zip.start_file("SystemStructure.ssd", options)?;
        zip.write_all(self.to_ssd().as_bytes())?;
        for c in &self.components {
            let (_, path) = fmus
                .iter()
                .find(|(n, _)| *n == c.name)
                .with_context(|| format!("no FMU given for component `{}`", c.name))?;
            zip.start_file(c.source.as_str(), options)?;
            zip.write_all(&std::fs::read(path).with_context(|| format!("cannot read {}", path.display()))?)?;
        }
        zip.finish()?;
        Ok(())
    }

    /// Reads the SystemStructure.ssd of a .ssp.
    pub fn read_ssp(path: &Path) -> Result<Self> {
        let mut archive = zip::ZipArchive::new(
            std::fs::File::open(path).with_context(|| format!("cannot open {}", path.display()))?,
        )?;
        let mut xml = String::new();
        archive
            .by_name("SystemStructure.ssd")
            .with_context(|| format!("{}: no SystemStructure.ssd", path.display()))?
            .read_to_string(&mut xml)?;
        SystemStructure::from_ssd(&xml).with_context(|| format!("{}", path.display()))
    }
}

mod raw {
    use super::Deserialize;

    #[derive(Deserialize)]
    pub struct Root {
        #[serde(rename = "@name")]
        pub name: Option<String>,
        #[serde(rename = "ssd:System")]
        pub system: System,
        #[serde(rename = "ssd:DefaultExperiment")]
        pub experiment: Option<Experiment>,
    }
    #[derive(Deserialize)]
    pub struct Experiment {
        #[serde(rename = "@stopTime")]
        pub stop_time: Option<f64>,
    }
    #[derive(Deserialize)]
    pub struct System {
        #[serde(rename = "ssd:Elements")]
        pub elements: Elements,
        #[serde(rename = "ssd:Connections")]
        pub connections: Option<Connections>,
    }
    #[derive(Deserialize)]
    pub struct Elements {
        #[serde(rename = "ssd:Component", default)]
        pub components: Vec<Component>,
    }
    #[derive(Deserialize)]
    pub struct Component {
        #[serde(rename = "@name")]
        pub name: Option<String>,
        #[serde(rename = "@source")]
        pub source: Option<String>,
        #[serde(rename = "ssd:Connectors")]
        pub connectors: Option<Connectors>,
        #[serde(rename = "ssd:ParameterBindings")]
        pub bindings: Option<Bindings>,
    }
    #[derive(Deserialize)]
    pub struct Connectors {
        #[serde(rename = "ssd:Connector", default)]
        pub connectors: Vec<Connector>,
    }
    #[derive(Deserialize)]
    pub struct Connector {
        #[serde(rename = "@name")]
        pub name: Option<String>,
        #[serde(rename = "@kind")]
        pub kind: Option<String>,
    }
    #[derive(Deserialize)]
    pub struct Bindings {
        #[serde(rename = "ssd:ParameterBinding", default)]
        pub bindings: Vec<Binding>,
    }
    #[derive(Deserialize)]
    pub struct Binding {
        #[serde(rename = "ssd:ParameterValues")]
        pub values: Option<Values>,
    }
    #[derive(Deserialize)]
    pub struct Values {
        #[serde(rename = "ssv:ParameterSet", default)]
        pub sets: Vec<Set>,
    }
    #[derive(Deserialize)]
    pub struct Set {
        #[serde(rename = "ssv:Parameters")]
        pub parameters: Option<Parameters>,
    }
    #[derive(Deserialize)]
    pub struct Parameters {
        #[serde(rename = "ssv:Parameter", default)]
        pub parameters: Vec<Parameter>,
    }
    #[derive(Deserialize)]
    pub struct Parameter {
        #[serde(rename = "@name")]
        pub name: Option<String>,
        #[serde(rename = "ssv:Real")]
        pub real: Option<Real>,
    }
    #[derive(Deserialize)]
    pub struct Real {
        #[serde(rename = "@value")]
        pub value: Option<f64>,
    }
    #[derive(Deserialize)]
    pub struct Connections {
        #[serde(rename = "ssd:Connection", default)]
        pub connections: Vec<Connection>,
    }
    #[derive(Deserialize)]
    pub struct Connection {
        #[serde(rename = "@startElement")]
        pub start_element: Option<String>,
        #[serde(rename = "@startConnector")]
        pub start_connector: Option<String>,
        #[serde(rename = "@endElement")]
        pub end_element: Option<String>,
        #[serde(rename = "@endConnector")]
        pub end_connector: Option<String>,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn system() -> SystemStructure {
        SystemStructure {
            name: "vbi".into(),
            components: vec![
                Component {
                    name: "vehicle".into(),
                    source: "resources/Vehicle.fmu".into(),
                    connectors: vec![("contact[1].x".into(), "output".into()), ("contact[1].u".into(), "input".into())],
                    parameters: vec![("speed".into(), 27.78)],
                },
                Component {
                    name: "bridge".into(),
                    source: "resources/Bridge.fmu".into(),
                    connectors: vec![("contact[1].x".into(), "input".into()), ("contact[1].u".into(), "output".into())],
                    parameters: vec![],
                },
            ],
            connections: vec![
                SspConnection {
                    from: ("vehicle".into(), "contact[1].x".into()),
                    to: ("bridge".into(), "contact[1].x".into()),
                },
                SspConnection {
                    from: ("bridge".into(), "contact[1].u".into()),
                    to: ("vehicle".into(), "contact[1].u".into()),
                },
            ],
            stop_time: Some(1.8),
        }
    }

    #[test]
    fn ssd_round_trips() {
        let s = system();
        assert_eq!(SystemStructure::from_ssd(&s.to_ssd()).unwrap(), s);
    }

    #[test]
    fn a_connection_to_an_unknown_connector_is_refused() {
        let bad = system().to_ssd().replace("endConnector=\"contact[1].x\"", "endConnector=\"contact[9].x\"");
        assert!(SystemStructure::from_ssd(&bad).unwrap_err().to_string().contains("no connector `contact[9].x`"));
    }
}
