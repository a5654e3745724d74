//! SSP 1.0 (System Structure and Parameterization): the coupled system as a `.ssp` archive, a
//! `SystemStructure.ssd` beside the FMUs in `resources/`, so that other tools (fmpy's simulate_ssp)
//! can run the same system. Reading expects the standard's usual prefixes (`ssd:`, `ssc:`, `ssv:`).

use std::io::{Read, Write};
use std::path::Path;

use serde::Deserialize;

use crate::import::Fmu;
use crate::simulator::Simulator;
use crate::system::{System, SystemBuilder};
use crate::{Error, Instance, Result};

fn bad(origin: &str, problem: impl Into<String>) -> Error {
    Error::Ssp { origin: origin.to_string(), problem: problem.into() }
}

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

impl Component {
    /// Whether its `source` leaves the archive (`../…` or an absolute path).
    pub fn is_outside(&self) -> bool {
        Path::new(&self.source).has_root() || self.source.contains("..")
    }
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
    /// DefaultExperiment startTime, s (0, or before it a train's run-in).
    pub start_time: f64,
    /// The communication step, s, as the DefaultExperiment's annotation of the Open Simulation
    /// Platform (`com.opensimulationplatform`: `osp:FixedStepAlgorithm baseStepSize`), which SSP
    /// 1.0 leaves to annotations and libcosim and its tools read.
    pub step: Option<f64>,
}

/// The annotation type of a DefaultExperiment's fixed step.
const OSP_ANNOTATION: &str = "com.opensimulationplatform";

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
            x += &format!("  <ssd:DefaultExperiment startTime=\"{:?}\" stopTime=\"{stop:?}\"", self.start_time);
            match self.step {
                Some(step) => {
                    x += &format!(
                        ">\n    <ssd:Annotations>\n      <ssc:Annotation type=\"{OSP_ANNOTATION}\">\n        <osp:Algorithm xmlns:osp=\"http://opensimulationplatform.com/SSP/OSPAnnotations\">\n          <osp:FixedStepAlgorithm baseStepSize=\"{step:?}\"/>\n        </osp:Algorithm>\n      </ssc:Annotation>\n    </ssd:Annotations>\n  </ssd:DefaultExperiment>\n"
                    )
                }
                None => x += "/>\n",
            }
        }
        x += "</ssd:SystemStructureDescription>\n";
        x
    }

    /// Parses SystemStructure.ssd text; `origin` names it in errors.
    pub fn from_ssd(xml: &str, origin: &str) -> Result<Self> {
        let raw: raw::Root =
            serde_xml_rs::from_str(xml).map_err(|e| bad(origin, format!("not a valid SystemStructure.ssd: {e}")))?;
        let required = |v: Option<String>, what: &str| v.ok_or_else(|| bad(origin, format!("missing {what}")));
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
                            .ok_or_else(|| bad(origin, format!("parameter `{name}` has no Real value")))?;
                        parameters.push((name, value));
                    }
                }
            }
            if components.iter().any(|k: &Component| k.name == name) {
                return Err(bad(origin, format!("two components are called `{name}`")));
            }
            components.push(Component { name, source, connectors, parameters });
        }
        let mut connections = Vec::new();
        for c in raw.system.connections.map(|c| c.connections).unwrap_or_default() {
            let from = (required(c.start_element, "@startElement")?, required(c.start_connector, "@startConnector")?);
            let to = (required(c.end_element, "@endElement")?, required(c.end_connector, "@endConnector")?);
            for (element, connector) in [&from, &to] {
                let known = components
                    .iter()
                    .find(|k| &k.name == element)
                    .ok_or_else(|| bad(origin, format!("a connection names the unknown element `{element}`")))?;
                if !known.connectors.iter().any(|(n, _)| n == connector) {
                    return Err(bad(origin, format!("element `{element}` has no connector `{connector}`")));
                }
            }
            connections.push(SspConnection { from, to });
        }
        Ok(SystemStructure {
            name: raw.name.unwrap_or_default(),
            components,
            connections,
            stop_time: raw.experiment.as_ref().and_then(|e| e.stop_time),
            start_time: raw.experiment.as_ref().and_then(|e| e.start_time).unwrap_or(0.0),
            step: raw.experiment.as_ref().and_then(raw::Experiment::step),
        })
    }

    /// Writes the .ssp: SystemStructure.ssd and each component's FMU at its source path.
    pub fn write_ssp(&self, out: &Path, fmus: &[(&str, &Path)]) -> Result<()> {
        let at = out.display().to_string();
        let file = std::fs::File::create(out).map_err(Error::io(format!("cannot create {at}")))?;
        let mut zip = zip::ZipWriter::new(file);
        let options = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Stored)
            .last_modified_time(zip::DateTime::default());
        let writing = || Error::archive(format!("cannot write {at}"));
        zip.start_file("SystemStructure.ssd", options).map_err(writing())?;
        zip.write_all(self.to_ssd().as_bytes()).map_err(Error::io(format!("cannot write {at}")))?;
        for c in &self.components {
            let (_, path) = fmus
                .iter()
                .find(|(n, _)| *n == c.name)
                .ok_or_else(|| bad(&at, format!("no FMU given for component `{}`", c.name)))?;
            let data = std::fs::read(path).map_err(Error::io(format!("cannot read {}", path.display())))?;
            zip.start_file(c.source.as_str(), options).map_err(writing())?;
            zip.write_all(&data).map_err(Error::io(format!("cannot write {at}")))?;
        }
        zip.finish().map_err(writing())?;
        Ok(())
    }

    /// Reads the SystemStructure.ssd of a .ssp.
    pub fn read_ssp(path: &Path) -> Result<Self> {
        let at = path.display().to_string();
        let file = std::fs::File::open(path).map_err(Error::io(format!("cannot open {at}")))?;
        let mut archive = zip::ZipArchive::new(file).map_err(Error::archive(format!("{at} is not a zip archive")))?;
        let mut xml = String::new();
        let limit = crate::import::fmu::MAX_XML_BYTES;
        let entry = archive.by_name("SystemStructure.ssd").map_err(|_| bad(&at, "no SystemStructure.ssd"))?;
        // Counted as read: the size an archive declares can lie.
        std::io::Read::take(entry, limit + 1)
            .read_to_string(&mut xml)
            .map_err(Error::io(format!("cannot read {at}")))?;
        if xml.len() as u64 > limit {
            return Err(bad(&at, format!("SystemStructure.ssd has more than {limit} bytes")));
        }
        SystemStructure::from_ssd(&xml, &at)
    }
}

/// A system read from an SSP archive: its FMUs unpacked and opened, in the order of the components.
pub struct SspSystem {
    /// The opened FMUs.
    pub fmus: Vec<Fmu>,
    /// The structure.
    pub structure: SystemStructure,
    _folder: tempfile::TempDir,
}

impl SspSystem {
    /// Opens the .ssp: reads SystemStructure.ssd and opens each component's FMU, which must lie in
    /// the archive (an archive carries what it runs).
    pub fn open(path: &Path) -> Result<Self> {
        Self::open_with(path, false)
    }

    /// [`SspSystem::open`], and with `outside` also components whose `source` leaves the archive
    /// (`../x.fmu`, taken from the .ssp's folder, or an absolute path), as the user allowed.
    pub fn open_with(path: &Path, outside: bool) -> Result<Self> {
        let structure = SystemStructure::read_ssp(path)?;
        let at = path.display().to_string();
        if structure.components.is_empty() {
            return Err(bad(&at, "the system has no components"));
        }
        let folder = tempfile::Builder::new()
            .prefix("vbi-ssp-")
            .tempdir()
            .map_err(Error::io("cannot make a temporary folder"))?;
        crate::import::unpack(path, folder.path())?;
        let mut fmus = Vec::new();
        for c in &structure.components {
            let source = if !c.is_outside() {
                folder.path().join(&c.source)
            } else if outside {
                path.parent().unwrap_or(Path::new(".")).join(&c.source)
            } else {
                return Err(bad(
                    &at,
                    format!(
                        "component `{}`: source `{}` is outside the archive (allow it with --allow-outside-fmus)",
                        c.name, c.source
                    ),
                ));
            };
            fmus.push(Fmu::open(&source)?);
        }
        Ok(SspSystem { fmus, structure, _folder: folder })
    }

    /// Fresh instances, the parameter bindings applied after instantiation, joined by the
    /// connections; `echo` prints every FMU log message.
    pub fn system(&self, echo: bool) -> Result<System> {
        let mut builder = SystemBuilder::new();
        for (k, c) in self.structure.components.iter().enumerate() {
            let mut i = Instance::new(&self.fmus[k], &c.name, echo)?;
            for (name, value) in &c.parameters {
                let vr = self.fmus[k].description.variable(name)?.value_reference;
                i.set_real(&[vr], &[*value])?;
            }
            builder.add(i);
        }
        for c in &self.structure.connections {
            builder.connect(&format!("{}.{}", c.from.0, c.from.1), &format!("{}.{}", c.to.0, c.to.1));
        }
        builder.build()
    }

    /// Every output connector, as `<component>.<connector>`.
    pub fn output_names(&self) -> Vec<String> {
        let mut names = Vec::new();
        for c in &self.structure.components {
            for (name, kind) in &c.connectors {
                if kind == "output" {
                    names.push(format!("{}.{name}", c.name));
                }
            }
        }
        names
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
        #[serde(rename = "@startTime")]
        pub start_time: Option<f64>,
        #[serde(rename = "ssd:Annotations")]
        pub annotations: Option<Annotations>,
    }
    impl Experiment {
        /// The fixed step of the Open Simulation Platform's annotation, if there is one.
        pub fn step(&self) -> Option<f64> {
            let annotations = self.annotations.as_ref()?;
            let osp = annotations.annotations.iter().find(|a| a.kind.as_deref() == Some(super::OSP_ANNOTATION))?;
            osp.algorithm.as_ref()?.fixed_step.as_ref()?.base_step_size
        }
    }
    #[derive(Deserialize)]
    pub struct Annotations {
        #[serde(rename = "ssc:Annotation", default)]
        pub annotations: Vec<Annotation>,
    }
    #[derive(Deserialize)]
    pub struct Annotation {
        #[serde(rename = "@type")]
        pub kind: Option<String>,
        #[serde(rename = "osp:Algorithm")]
        pub algorithm: Option<Algorithm>,
    }
    #[derive(Deserialize)]
    pub struct Algorithm {
        #[serde(rename = "osp:FixedStepAlgorithm")]
        pub fixed_step: Option<FixedStep>,
    }
    #[derive(Deserialize)]
    pub struct FixedStep {
        #[serde(rename = "@baseStepSize")]
        pub base_step_size: Option<f64>,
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
            start_time: 0.0,
            step: Some(1e-3),
        }
    }

    #[test]
    fn ssd_round_trips() {
        let s = system();
        assert_eq!(SystemStructure::from_ssd(&s.to_ssd(), "test").unwrap(), s);
    }

    #[test]
    fn the_step_is_read_from_the_osp_annotation_and_other_annotations_are_ignored() {
        let none = SystemStructure { step: None, ..system() };
        assert_eq!(SystemStructure::from_ssd(&none.to_ssd(), "test").unwrap(), none);
        let other = system().to_ssd().replace(OSP_ANNOTATION, "org.example");
        assert_eq!(SystemStructure::from_ssd(&other, "test").unwrap().step, None);
    }

    #[test]
    fn a_connection_to_an_unknown_connector_is_refused() {
        let bad = system().to_ssd().replace("endConnector=\"contact[1].x\"", "endConnector=\"contact[9].x\"");
        assert!(
            SystemStructure::from_ssd(&bad, "test").unwrap_err().to_string().contains("no connector `contact[9].x`")
        );
    }
}
