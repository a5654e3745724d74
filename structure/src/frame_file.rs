//! A frame file ([`vbi_bridge_files::frame`]) as a finite-element model with its track, and a model
//! written back as a frame file (so that the built-in arches ship as files that give their modes).

use vbi_bridge_files::frame::{Kind, LumpedMass, Members, Section as SectionSpec, Shape, Support};
use vbi_bridge_files::{Fault, FrameFile};

use crate::fe::Model;
use crate::frame::element::Section;
use crate::frame::{Frame, Member};
use crate::space::element::SpaceSection;
use crate::space::sections::{Geometry, hat, hollow_rectangle, i_section};
use crate::space::{SpaceFrame, SpaceMember};

/// The section's geometry of a shape (thesis App. N.2.1's formulas, [`crate::space::sections`]); a
/// solid rectangle's torsion constant by Roark's approximation (*Formulas for Stress and Strain*,
/// Table 10.1 case 4), within 4 % for every aspect ratio.
pub fn geometry(shape: &Shape) -> Geometry {
    match *shape {
        Shape::HollowRectangle { w, h, tw, tf } => hollow_rectangle(w, h, tw, tf),
        Shape::Hat { w1, w2, w3, h, t1, t2, t3, t4, t5 } => hat(w1, w2, w3, h, t1, t2, t3, t4, t5),
        Shape::I { w1, w2, h, t1, t2, t3 } => i_section(w1, w2, h, t1, t2, t3),
        Shape::Rectangle { b, h } => {
            let (long, short) = (b.max(h), b.min(h));
            let r = short / long;
            let torsion = long * short.powi(3) * (1.0 / 3.0 - 0.21 * r * (1.0 - r.powi(4) / 12.0));
            Geometry { area: b * h, iy: b * h.powi(3) / 12.0, iz: h * b.powi(3) / 12.0, torsion }
        }
    }
}

/// A section's values: (E, G, A, Iy or I, Iz, J, mass per length).
fn values(s: &SectionSpec) -> [f64; 7] {
    let g = s.shape.as_ref().map(geometry);
    let area = g.map_or(s.area.unwrap_or(0.0), |g| g.area);
    let iy = g.map_or(s.second_moment.or(s.iy).unwrap_or(0.0), |g| g.iy);
    let iz = g.map_or(s.iz.unwrap_or(0.0), |g| g.iz);
    let torsion = g.map_or(s.torsion.unwrap_or(0.0), |g| g.torsion);
    let shear = s.shear_modulus.unwrap_or_else(|| s.nu.map_or(0.0, |nu| s.youngs_modulus / (2.0 * (1.0 + nu))));
    let mass = s.mass_per_length.unwrap_or_else(|| s.density.unwrap_or(0.0) * area * s.mass_factor.unwrap_or(1.0));
    [s.youngs_modulus, shear, area, iy, iz, torsion, mass]
}

/// The model of a checked frame file and its track's nodes.
pub fn model_of(file: &FrameFile) -> Result<(Model, Vec<usize>), Fault> {
    file.check()?;
    let dof = |s: &Support| -> Vec<(usize, usize)> {
        let names = file.kind.dofs();
        s.fixed.iter().filter_map(|d| names.iter().position(|n| n == d)).map(|d| (s.node, d)).collect()
    };
    let fixed: Vec<(usize, usize)> = file.supports.iter().flat_map(dof).collect();
    let masses: Vec<(usize, f64)> = file.masses.iter().map(|m| (m.node, m.mass)).collect();
    let section = |g: &Members| values(&file.sections[&g.section]);
    let model = match file.kind {
        Kind::Plane => {
            let nodes = file.nodes.iter().map(|p| [p[0], p[1]]).collect();
            let mut members = Vec::new();
            for g in &file.members {
                let [e, _, area, i, _, _, mass] = section(g);
                let section = Section { youngs_modulus: e, area, second_moment: i, mass_per_length: mass };
                members.extend(g.node_pairs().map(|nodes| Member { nodes, section, link: g.link }));
            }
            let frame = Frame { nodes, members, fixed, masses };
            frame.validate().map_err(|e| Fault::new("", e))?;
            Model::Plane(frame)
        }
        Kind::Space => {
            let nodes = file.nodes.iter().map(|p| [p[0], p[1], p[2]]).collect();
            let mut members = Vec::new();
            for g in &file.members {
                let [e, shear, area, iy, iz, torsion, mass] = section(g);
                let section = SpaceSection {
                    youngs_modulus: e,
                    shear_modulus: shear,
                    area,
                    iy,
                    iz,
                    torsion,
                    mass_per_length: mass,
                };
                let depth = g.depth.unwrap_or([0.0, 1.0, 0.0]);
                members.extend(g.node_pairs().map(|nodes| SpaceMember { nodes, section, depth, link: g.link }));
            }
            let frame = SpaceFrame { nodes, members, fixed, masses };
            if let Some(k) = frame.members.iter().position(|m| {
                !m.link
                    && crate::space::element::axes(frame.nodes[m.nodes[0]], frame.nodes[m.nodes[1]], m.depth).is_none()
            }) {
                return Err(Fault::new(
                    "members",
                    format!(
                        "member {k} (from 0, over all groups) runs along its depth direction: give the group a depth across it"
                    ),
                ));
            }
            frame.validate().map_err(|e| Fault::new("", e))?;
            Model::Space(frame)
        }
    };
    Ok((model, file.track.clone()))
}

/// A section as a frame file's values (plane: E, A, I; space: E, G, A, Iy, Iz, J) and mass per
/// length, written to the bit.
fn spec(values: [f64; 7], plane: bool, link: bool) -> SectionSpec {
    let [e, g, area, iy, iz, torsion, mass] = values;
    let bends = !link || iy > 0.0;
    SectionSpec {
        youngs_modulus: e,
        shear_modulus: (!plane && g > 0.0).then_some(g),
        area: Some(area),
        second_moment: (plane && bends).then_some(iy),
        iy: (!plane && bends).then_some(iy),
        iz: (!plane && bends).then_some(iz),
        torsion: (!plane && bends).then_some(torsion),
        mass_per_length: Some(mass),
        ..SectionSpec::default()
    }
}

/// A plane section as a frame file's values: (E, G = 0, A, I, Iz = 0, J = 0, mass per length).
pub fn plane_values(s: &Section) -> [f64; 7] {
    [s.youngs_modulus, 0.0, s.area, s.second_moment, 0.0, 0.0, s.mass_per_length]
}

/// A space section as a frame file's values: (E, G, A, Iy, Iz, J, mass per length).
pub fn space_values(s: &SpaceSection) -> [f64; 7] {
    [s.youngs_modulus, s.shear_modulus, s.area, s.iy, s.iz, s.torsion, s.mass_per_length]
}

/// A member as written: its section's values, link flag, depth direction and nodes.
type WrittenMember = ([f64; 7], bool, Option<[f64; 3]>, [usize; 2]);

/// A model and its track as a frame file, members in their order (runs of one section, link flag
/// and depth as one group); sections named by `name` (its index among the distinct ones, and its
/// values) or `section-k`.
pub fn frame_file_of(
    model: &Model,
    track: &[usize],
    description: String,
    name: impl Fn(usize, &[f64; 7]) -> Option<String>,
) -> FrameFile {
    // Each member's (values, link, depth) and nodes.
    let (kind, nodes, fixed, masses, members): (Kind, Vec<Vec<f64>>, _, _, Vec<WrittenMember>) = match model {
        Model::Plane(f) => (
            Kind::Plane,
            f.nodes.iter().map(|p| p.to_vec()).collect(),
            &f.fixed,
            &f.masses,
            f.members.iter().map(|m| (plane_values(&m.section), m.link, None, m.nodes)).collect(),
        ),
        Model::Space(f) => (
            Kind::Space,
            f.nodes.iter().map(|p| p.to_vec()).collect(),
            &f.fixed,
            &f.masses,
            f.members.iter().map(|m| (space_values(&m.section), m.link, Some(m.depth), m.nodes)).collect(),
        ),
    };
    let plane = kind == Kind::Plane;
    let mut distinct: Vec<([u64; 7], bool, String)> = Vec::new();
    let mut sections = std::collections::BTreeMap::new();
    let mut groups: Vec<Members> = Vec::new();
    let mut last: Option<(usize, bool, Option<[u64; 3]>)> = None;
    for (v, link, depth, pair) in members {
        let bits = v.map(f64::to_bits);
        let index = match distinct.iter().position(|(b, l, _)| *b == bits && *l == link) {
            Some(i) => i,
            None => {
                let k = distinct.len();
                let label = name(k, &v).unwrap_or_else(|| format!("section-{}", k + 1));
                sections.insert(label.clone(), spec(v, plane, link));
                distinct.push((bits, link, label));
                k
            }
        };
        let key = (index, link, depth.map(|d| d.map(f64::to_bits)));
        let extends = last == Some(key);
        match groups.last_mut() {
            Some(g) if extends && g.pairs.is_empty() && g.chain.last() == Some(&pair[0]) => g.chain.push(pair[1]),
            Some(g) if extends => {
                // The run no longer chains: its members as pairs from here.
                let chained: Vec<[usize; 2]> = g.chain.windows(2).map(|w| [w[0], w[1]]).collect();
                g.chain.clear();
                g.pairs.extend(chained);
                g.pairs.push(pair);
            }
            _ => groups.push(Members {
                section: distinct[index].2.clone(),
                chain: pair.to_vec(),
                pairs: vec![],
                link,
                depth: if plane { None } else { depth },
            }),
        }
        last = Some(key);
    }
    let mut supports: Vec<Support> = Vec::new();
    for &(node, dof) in fixed {
        let d = kind.dofs()[dof].to_string();
        match supports.iter_mut().find(|s| s.node == node) {
            Some(s) => s.fixed.push(d),
            None => supports.push(Support { node, fixed: vec![d] }),
        }
    }
    FrameFile {
        description: Some(description),
        kind,
        nodes,
        track: track.to_vec(),
        supports,
        masses: masses.iter().map(|&(node, mass)| LumpedMass { node, mass }).collect(),
        sections,
        members: groups,
    }
}
