//! The frame file: a plane or space frame the Bridge FMU analyses with the same elements, eigen
//! solvers and Sturm counts as the built-in arches. TOML (or the same keys in JSON, by the file's
//! extension):
//!
//! ```toml
//! description = "a three-span continuous girder"
//! kind = "plane"                      # plane (x, y; dofs u, v, rz) | space (x, y, z; u, v, w, rx, ry, rz)
//! nodes = [[0.0, 0.0], [2.5, 0.0]]    # m; y is up; indices from 0
//! track = [0, 1]                      # the track's nodes from x = 0, along +x, joined by members
//! supports = [{ node = 0, fixed = ["u", "v"] }]
//! masses = [{ node = 1, mass = 500.0 }]   # kg, lumped, in every translation
//! [sections.girder]
//! E = 2.1e11                          # N/m²
//! A = 0.05                            # m²
//! I = 0.01                            # m⁴ (plane); space: Iy (about local y, bending in the depth's
//!                                     # plane), Iz, J, and G or nu
//! mass_per_length = 1000.0            # kg/m; or density (kg/m³) × area × mass_factor
//! # or, instead of A and I: shape = { kind = "i", w1 = …, w2 = …, h = …, t1 = …, t2 = …, t3 = … }
//! [[members]]
//! section = "girder"
//! chain = [0, 1]                      # or pairs = [[0, 1], …]
//! link = false                        # axial only (a pin-jointed bar)
//! depth = [0.0, 1.0, 0.0]             # space: the section's depth direction (default up)
//! ```
//!
//! Section shapes, dimensions in m as Ansys's SECDATA orders them (thesis App. N.2.1):
//! `hollow-rectangle` (w, h, tw, tf), `hat` (w1, w2, w3, h, t1 … t5), `i` (w1, w2, h, t1, t2, t3),
//! `rectangle` (b, h).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::{Fault, number};

/// The most nodes a frame file may have (the 3D arch has about a thousand).
pub const MAX_NODES: usize = 200_000;
/// The most nodes a plane frame may have: its matrices and eigensolution are dense (3000 degrees of
/// freedom are 72 MB a matrix and seconds of solving; a space frame's are sparse).
pub const MAX_PLANE_NODES: usize = 1000;
/// The most members a frame file may have.
pub const MAX_MEMBERS: usize = 400_000;

/// Plane or space.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    /// In the x–y plane: three degrees of freedom a node (u, v, rz).
    Plane,
    /// In space: six a node (u, v, w, rx, ry, rz).
    Space,
}

impl Kind {
    /// Coordinates a node has.
    pub fn dimensions(self) -> usize {
        match self {
            Kind::Plane => 2,
            Kind::Space => 3,
        }
    }

    /// `plane` or `space`.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Plane => "plane",
            Kind::Space => "space",
        }
    }

    /// The degrees of freedom of a node by name, in their order.
    pub fn dofs(self) -> &'static [&'static str] {
        match self {
            Kind::Plane => &["u", "v", "rz"],
            Kind::Space => &["u", "v", "w", "rx", "ry", "rz"],
        }
    }
}

/// A frame file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrameFile {
    /// Free text.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// `plane` | `space`.
    pub kind: Kind,
    /// Node coordinates, m: (x, y) or (x, y, z), y up.
    pub nodes: Vec<Vec<f64>>,
    /// The track's nodes from x = 0: consecutive ones joined by a member, along +x at one height.
    pub track: Vec<usize>,
    /// Supports.
    pub supports: Vec<Support>,
    /// Lumped masses.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub masses: Vec<LumpedMass>,
    /// Sections by name.
    pub sections: BTreeMap<String, Section>,
    /// Members, in groups of one section.
    pub members: Vec<Members>,
}

/// A support: the named degrees of freedom of a node held at zero.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Support {
    /// The node.
    pub node: usize,
    /// Its degrees of freedom held: `u`, `v`, `rz` (plane); `u`, `v`, `w`, `rx`, `ry`, `rz` (space).
    pub fixed: Vec<String>,
}

/// A lumped mass on a node, in each translation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LumpedMass {
    /// The node.
    pub node: usize,
    /// kg.
    pub mass: f64,
}

/// A section: its values, or a shape of the built-in kinds with a density.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Section {
    /// Young's modulus, N/m².
    #[serde(rename = "E")]
    pub youngs_modulus: f64,
    /// Shear modulus, N/m² (space frames; or `nu`).
    #[serde(rename = "G", default, skip_serializing_if = "Option::is_none")]
    pub shear_modulus: Option<f64>,
    /// Poisson's ratio (space frames, instead of G: G = E / 2(1 + ν)).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nu: Option<f64>,
    /// Area, m².
    #[serde(rename = "A", default, skip_serializing_if = "Option::is_none")]
    pub area: Option<f64>,
    /// Second moment of area, m⁴ (plane frames).
    #[serde(rename = "I", default, skip_serializing_if = "Option::is_none")]
    pub second_moment: Option<f64>,
    /// Second moment about the local y axis (bending in the depth's plane), m⁴ (space frames).
    #[serde(rename = "Iy", default, skip_serializing_if = "Option::is_none")]
    pub iy: Option<f64>,
    /// Second moment about the local z axis, m⁴ (space frames).
    #[serde(rename = "Iz", default, skip_serializing_if = "Option::is_none")]
    pub iz: Option<f64>,
    /// St Venant torsion constant, m⁴ (space frames).
    #[serde(rename = "J", default, skip_serializing_if = "Option::is_none")]
    pub torsion: Option<f64>,
    /// Mass per length, kg/m (or `density`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass_per_length: Option<f64>,
    /// A built-in shape instead of A, I, Iy, Iz, J.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shape: Option<Shape>,
    /// Density, kg/m³: mass per length = density × A × mass_factor.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density: Option<f64>,
    /// A factor on the density's mass (the thesis's mod_* factors for what the sections leave out).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass_factor: Option<f64>,
}

/// The built-in thin-walled shapes (dimensions in m, thesis App. N.2.1's SECDATA order).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Shape {
    /// HREC: width, height, web and flange thicknesses.
    HollowRectangle {
        /// Width.
        w: f64,
        /// Height.
        h: f64,
        /// Web thickness.
        tw: f64,
        /// Flange thickness.
        tf: f64,
    },
    /// HATS: brim widths, top width, height, brim, top and web thicknesses.
    Hat {
        /// Brim 1 width.
        w1: f64,
        /// Brim 2 width.
        w2: f64,
        /// Top width.
        w3: f64,
        /// Height.
        h: f64,
        /// Brim 1 thickness.
        t1: f64,
        /// Brim 2 thickness.
        t2: f64,
        /// Top thickness.
        t3: f64,
        /// Web 1 thickness.
        t4: f64,
        /// Web 2 thickness.
        t5: f64,
    },
    /// I with unequal flanges: bottom and top widths, depth, their thicknesses, the web's.
    I {
        /// Bottom flange width.
        w1: f64,
        /// Top flange width.
        w2: f64,
        /// Depth.
        h: f64,
        /// Bottom flange thickness.
        t1: f64,
        /// Top flange thickness.
        t2: f64,
        /// Web thickness.
        t3: f64,
    },
    /// A solid rectangle b × h (h the depth).
    Rectangle {
        /// Width.
        b: f64,
        /// Depth.
        h: f64,
    },
}

impl Shape {
    /// Its dimensions by name.
    pub fn dimensions(&self) -> Vec<(&'static str, f64)> {
        match *self {
            Shape::HollowRectangle { w, h, tw, tf } => vec![("w", w), ("h", h), ("tw", tw), ("tf", tf)],
            Shape::Hat { w1, w2, w3, h, t1, t2, t3, t4, t5 } => vec![
                ("w1", w1),
                ("w2", w2),
                ("w3", w3),
                ("h", h),
                ("t1", t1),
                ("t2", t2),
                ("t3", t3),
                ("t4", t4),
                ("t5", t5),
            ],
            Shape::I { w1, w2, h, t1, t2, t3 } => {
                vec![("w1", w1), ("w2", w2), ("h", h), ("t1", t1), ("t2", t2), ("t3", t3)]
            }
            Shape::Rectangle { b, h } => vec![("b", b), ("h", h)],
        }
    }

    /// Whether the walls fit inside the outline.
    fn walls_fit(&self) -> bool {
        match *self {
            Shape::HollowRectangle { w, h, tw, tf } => 2.0 * tw < w && 2.0 * tf < h,
            Shape::Hat { w3, h, t3, t4, t5, t1, t2, .. } => t4 + t5 < w3 && t3 < h && t1 < h && t2 < h,
            Shape::I { w1, w2, h, t1, t2, t3 } => t1 + t2 < h && t3 <= w1.min(w2),
            Shape::Rectangle { .. } => true,
        }
    }
}

/// A group of members of one section.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Members {
    /// The section's name.
    pub section: String,
    /// Nodes joined one after the other.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub chain: Vec<usize>,
    /// Node pairs, one member each.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub pairs: Vec<[usize; 2]>,
    /// Axial only.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub link: bool,
    /// Space frames: the section's depth direction (default [0, 1, 0], up).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depth: Option<[f64; 3]>,
}

impl Members {
    /// Its members as node pairs: the chain's, then the pairs.
    pub fn node_pairs(&self) -> impl Iterator<Item = [usize; 2]> + '_ {
        self.chain.windows(2).map(|w| [w[0], w[1]]).chain(self.pairs.iter().copied())
    }
}

impl FrameFile {
    /// Parses and checks a frame file's text, TOML or (`json`) JSON.
    pub fn parse(text: &str, json: bool) -> Result<FrameFile, Fault> {
        let file: FrameFile = if json {
            serde_json::from_str(text).map_err(|e| Fault::new("", format!("not a frame file: {e}")))?
        } else {
            toml::from_str(text)
                .map_err(|e| Fault::new("", format!("not a frame file: {}", e.to_string().trim_end())))?
        };
        file.check()?;
        Ok(file)
    }

    /// Reads and checks a frame file: JSON if its name ends in `.json`, else TOML.
    pub fn read(path: &std::path::Path) -> Result<FrameFile, String> {
        let text = crate::read_text(path)?;
        let json = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("json"));
        FrameFile::parse(&text, json).map_err(|f| format!("{}: {f}", path.display()))
    }

    /// The file's TOML text.
    pub fn to_toml(&self) -> Result<String, String> {
        toml::to_string(self).map_err(|e| format!("the frame cannot be written as TOML: {e}"))
    }

    /// Checks everything but the shapes' section values (which the structural model computes): the
    /// nodes' coordinates, every index, section and degree of freedom, the values' signs, the track.
    pub fn check(&self) -> Result<(), Fault> {
        let dims = self.kind.dimensions();
        let n = self.nodes.len();
        let most = if self.kind == Kind::Plane { MAX_PLANE_NODES } else { MAX_NODES };
        if !(2..=most).contains(&n) {
            return Err(Fault::new("nodes", format!("a {} frame needs 2 to {most} nodes, got {n}", self.kind.name())));
        }
        for (k, p) in self.nodes.iter().enumerate() {
            if p.len() != dims {
                return Err(Fault::new(
                    format!("nodes[{k}]"),
                    format!("has {} coordinates; a {} frame's nodes have {dims}", p.len(), self.kind.name()),
                ));
            }
            if let Some(c) = p.iter().position(|v| !(v.is_finite() && v.abs() <= 1e5)) {
                return Err(Fault::new(format!("nodes[{k}][{c}]"), "is not a finite coordinate within 100 km"));
            }
        }
        let node = |at: String, k: usize| -> Result<(), Fault> {
            if k < n {
                Ok(())
            } else {
                Err(Fault::new(at, format!("node {k} does not exist (the file has {n} nodes, from 0)")))
            }
        };
        for (name, s) in &self.sections {
            self.check_section(name, s)?;
        }
        let mut count = 0usize;
        for (g, group) in self.members.iter().enumerate() {
            let at = format!("members[{g}]");
            let section = self.sections.get(&group.section).ok_or_else(|| {
                Fault::new(format!("{at}.section"), format!("no section is named \"{}\"", group.section))
            })?;
            if group.chain.len() == 1 || (group.chain.is_empty() && group.pairs.is_empty()) {
                return Err(Fault::new(at, "has no member: give a chain of two nodes or more, or pairs"));
            }
            for (i, &k) in group.chain.iter().enumerate() {
                node(format!("{at}.chain[{i}]"), k)?;
            }
            for (i, pair) in group.pairs.iter().enumerate() {
                for (j, &k) in pair.iter().enumerate() {
                    node(format!("{at}.pairs[{i}][{j}]"), k)?;
                }
            }
            for (i, [a, b]) in group.node_pairs().enumerate() {
                let length: f64 = (0..dims).map(|d| (self.nodes[b][d] - self.nodes[a][d]).powi(2)).sum::<f64>().sqrt();
                if length.is_nan() || length <= 0.0 {
                    return Err(Fault::new(
                        at.clone(),
                        format!("its member {i} joins nodes {a} and {b}, which are at one place"),
                    ));
                }
            }
            if !group.link {
                let bending = match self.kind {
                    Kind::Plane => section.second_moment.is_some(),
                    Kind::Space => section.iy.is_some() && section.iz.is_some() && section.torsion.is_some(),
                };
                if !bending && section.shape.is_none() {
                    let needs = if self.kind == Kind::Plane { "I" } else { "Iy, Iz and J" };
                    return Err(Fault::new(
                        format!("{at}.section"),
                        format!(
                            "section \"{}\" has no {needs} (or shape) for a member that bends; say link = true for a bar",
                            group.section
                        ),
                    ));
                }
                if self.kind == Kind::Space && section.shear_modulus.is_none() && section.nu.is_none() {
                    return Err(Fault::new(
                        format!("sections.{}", group.section),
                        "a space frame's bending member needs G or nu",
                    ));
                }
            }
            if let Some(d) = group.depth {
                if self.kind == Kind::Plane {
                    return Err(Fault::new(format!("{at}.depth"), "belongs to space frames"));
                }
                if d.iter().any(|v| !v.is_finite()) || d.iter().all(|v| *v == 0.0) {
                    return Err(Fault::new(format!("{at}.depth"), "must be a finite direction, not zero"));
                }
            }
            count += group.node_pairs().count();
        }
        if count == 0 || count > MAX_MEMBERS {
            return Err(Fault::new("members", format!("needs 1 to {MAX_MEMBERS} members, got {count}")));
        }
        let massive = |g: &Members| {
            let s = &self.sections[&g.section];
            s.mass_per_length.is_some_and(|m| m > 0.0) || s.density.is_some()
        };
        if !self.members.iter().any(massive) && self.masses.is_empty() {
            return Err(Fault::new(
                "sections",
                "the frame has no mass: give a section a mass_per_length or density, or a node a lumped mass",
            ));
        }
        if self.supports.is_empty() {
            return Err(Fault::new("supports", "the frame has no support"));
        }
        for (i, s) in self.supports.iter().enumerate() {
            node(format!("supports[{i}].node"), s.node)?;
            if s.fixed.is_empty() {
                return Err(Fault::new(format!("supports[{i}].fixed"), "holds nothing"));
            }
            if let Some(d) = s.fixed.iter().find(|d| !self.kind.dofs().contains(&d.as_str())) {
                return Err(Fault::new(
                    format!("supports[{i}].fixed"),
                    format!(
                        "\"{d}\" is no degree of freedom of a {} frame's node ({})",
                        self.kind.name(),
                        self.kind.dofs().join(", ")
                    ),
                ));
            }
        }
        for (i, m) in self.masses.iter().enumerate() {
            node(format!("masses[{i}].node"), m.node)?;
            if !(m.mass.is_finite() && m.mass > 0.0 && m.mass <= 1e9) {
                return Err(Fault::new(
                    format!("masses[{i}].mass"),
                    format!("must be above 0 and at most 1e9 kg, got {}", number(m.mass)),
                ));
            }
        }
        self.check_track()
    }

    /// Signs and sizes of a section's values.
    fn check_section(&self, name: &str, s: &Section) -> Result<(), Fault> {
        let at = |key: &str| format!("sections.{name}.{key}");
        let positive = |key: &str, v: Option<f64>, range: (f64, f64)| -> Result<(), Fault> {
            match v {
                Some(v) if !(v.is_finite() && v >= range.0 && v <= range.1) => Err(Fault::new(
                    at(key),
                    format!("must be between {} and {}, got {}", number(range.0), number(range.1), number(v)),
                )),
                _ => Ok(()),
            }
        };
        positive("E", Some(s.youngs_modulus), (1e3, 1e13))?;
        positive("G", s.shear_modulus, (1e3, 1e13))?;
        positive("A", s.area, (1e-8, 1e3))?;
        positive("I", s.second_moment, (1e-16, 1e4))?;
        positive("Iy", s.iy, (1e-16, 1e4))?;
        positive("Iz", s.iz, (1e-16, 1e4))?;
        positive("J", s.torsion, (1e-16, 1e4))?;
        positive("density", s.density, (1e-3, 1e5))?;
        positive("mass_factor", s.mass_factor, (1e-3, 1e3))?;
        if let Some(m) = s.mass_per_length
            && !(m.is_finite() && (0.0..=1e7).contains(&m))
        {
            return Err(Fault::new(
                at("mass_per_length"),
                format!("must be between 0 and 1e7 kg/m, got {}", number(m)),
            ));
        }
        if let Some(nu) = s.nu
            && !(nu.is_finite() && (0.0..0.5).contains(&nu))
        {
            return Err(Fault::new(at("nu"), format!("must be in [0, 0.5), got {}", number(nu))));
        }
        if s.nu.is_some() && s.shear_modulus.is_some() {
            return Err(Fault::new(at("nu"), "give G or nu, not both"));
        }
        let plane_keys = [("I", s.second_moment.is_some())];
        let space_keys = [
            ("G", s.shear_modulus.is_some()),
            ("nu", s.nu.is_some()),
            ("Iy", s.iy.is_some()),
            ("Iz", s.iz.is_some()),
            ("J", s.torsion.is_some()),
        ];
        let foreign: Vec<&str> = match self.kind {
            Kind::Plane => space_keys.iter().filter(|(_, given)| *given).map(|(k, _)| *k).collect(),
            Kind::Space => plane_keys.iter().filter(|(_, given)| *given).map(|(k, _)| *k).collect(),
        };
        if let Some(k) = foreign.first() {
            let other = if self.kind == Kind::Plane { "space" } else { "plane" };
            return Err(Fault::new(at(k), format!("belongs to {other} frames")));
        }
        match (&s.shape, s.area) {
            (Some(_), Some(_)) => return Err(Fault::new(at("shape"), "give a shape or the values A, I…, not both")),
            (None, None) => return Err(Fault::new(at("A"), "is required (or a shape)")),
            _ => {}
        }
        if let Some(shape) = &s.shape {
            if s.second_moment.is_some() || s.iy.is_some() || s.iz.is_some() || s.torsion.is_some() {
                return Err(Fault::new(at("shape"), "gives the second moments itself: leave out I, Iy, Iz and J"));
            }
            if let Some((key, v)) =
                shape.dimensions().into_iter().find(|(_, v)| !(v.is_finite() && *v > 0.0 && *v <= 100.0))
            {
                return Err(Fault::new(
                    at(&format!("shape.{key}")),
                    format!("must be above 0 and at most 100 m, got {}", number(v)),
                ));
            }
            if !shape.walls_fit() {
                return Err(Fault::new(at("shape"), "its walls do not fit inside its outline"));
            }
        }
        match (s.mass_per_length, s.density) {
            (Some(_), Some(_)) => Err(Fault::new(at("density"), "give mass_per_length or density, not both")),
            (None, None) => Err(Fault::new(at("mass_per_length"), "is required (or density)")),
            (Some(_), None) if s.mass_factor.is_some() => Err(Fault::new(at("mass_factor"), "goes with density")),
            _ => Ok(()),
        }
    }

    /// The track: two nodes or more, each next one further along +x at the same height (and z),
    /// joined to it by a member that bends.
    fn check_track(&self) -> Result<(), Fault> {
        let t = &self.track;
        if t.len() < 2 {
            return Err(Fault::new("track", "needs two nodes or more"));
        }
        let n = self.nodes.len();
        if let Some(i) = t.iter().position(|&k| k >= n) {
            return Err(Fault::new(
                format!("track[{i}]"),
                format!("node {} does not exist (the file has {n} nodes)", t[i]),
            ));
        }
        let joined: std::collections::HashSet<[usize; 2]> = self
            .members
            .iter()
            .filter(|g| !g.link)
            .flat_map(|g| g.node_pairs().flat_map(|[a, b]| [[a, b], [b, a]]))
            .collect();
        let first = &self.nodes[t[0]];
        let scale = self.nodes.iter().flatten().fold(1.0f64, |m, v| m.max(v.abs()));
        for i in 1..t.len() {
            let (p, q) = (&self.nodes[t[i - 1]], &self.nodes[t[i]]);
            if q[0] <= p[0] {
                return Err(Fault::new(
                    format!("track[{i}]"),
                    format!(
                        "node {} at x = {} is not beyond node {} at x = {}: the track runs along +x",
                        t[i],
                        number(q[0]),
                        t[i - 1],
                        number(p[0])
                    ),
                ));
            }
            if (1..q.len()).any(|d| (q[d] - first[d]).abs() > 1e-9 * scale) {
                return Err(Fault::new(
                    format!("track[{i}]"),
                    format!("node {} is off the track's line (its y or z differs from node {}'s)", t[i], t[0]),
                ));
            }
            if !joined.contains(&[t[i - 1], t[i]]) {
                return Err(Fault::new(
                    format!("track[{i}]"),
                    format!("no member that bends joins nodes {} and {}", t[i - 1], t[i]),
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn girder(nodes: usize, mass: f64) -> String {
        let xs: Vec<String> = (0..nodes).map(|k| format!("[{k}.0, 0.0]")).collect();
        let chain: Vec<String> = (0..nodes).map(|k| k.to_string()).collect();
        format!(
            "kind = \"plane\"\nnodes = [{}]\ntrack = [{}]\nsupports = [{{ node = 0, fixed = [\"u\", \"v\"] }}, {{ node = {}, fixed = [\"v\"] }}]\n[sections.g]\nE = 2.1e11\nA = 0.1\nI = 0.01\nmass_per_length = {mass:?}\n[[members]]\nsection = \"g\"\nchain = [{}]\n",
            xs.join(", "),
            chain.join(", "),
            nodes - 1,
            chain.join(", ")
        )
    }

    /// A plane frame within its dense limit is read; beyond it, or without mass, it is refused at once.
    #[test]
    fn a_plane_frame_is_refused_past_its_dense_limit_and_without_mass() {
        assert!(FrameFile::parse(&girder(11, 1000.0), false).is_ok());
        let big = FrameFile::parse(&girder(MAX_PLANE_NODES + 1, 1000.0), false).unwrap_err();
        assert_eq!(big.at, "nodes", "{big}");
        let massless = FrameFile::parse(&girder(11, 0.0), false).unwrap_err();
        assert_eq!(massless.at, "sections", "{massless}");
    }
}
