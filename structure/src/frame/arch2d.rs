//! The 2D model of the Kuilenburgse spoorbrug (thesis App. M): a tied arch of 154.42 m with its
//! parabolic arch y = 0.647585 x − 0.00419366 x² (eq. M.1, 25 m high at midspan), 13 vertical hangers
//! 11.03 m apart, and the equivalent sections of Table M.3 in steel (Table M.4: E = 2.1e11 N/m²,
//! ρ = 7850 kg/m³), with the mass factors of eq. M.5 (arch 1.577, girder 2.101) so that the masses
//! are the bridge's. As the APDL code of M.2.1: girder elements of 11.03/50 m, the arch segments
//! between hangers in 3 elements, each hanger in 3 beam elements; pinned at (0, 0), on a roller at
//! (154.42, 0).

use super::element::Section;
use super::{Frame, Member};

/// The span, m.
pub const SPAN: f64 = 154.42;
/// The hanger spacing, m.
pub const HANGER_SPACING: f64 = 11.03;
/// The number of hangers.
pub const HANGERS: usize = 13;

const STEEL_E: f64 = 2.1e11;
const STEEL_DENSITY: f64 = 7850.0;

/// The arch's height at x, m (eq. M.1).
pub fn arch_height(x: f64) -> f64 {
    0.647585 * x - 0.00419366 * x * x
}

/// Table M.3 with the mass factors of eq. M.5: (arch, girder, hanger).
pub fn sections() -> (Section, Section, Section) {
    let section = |area: f64, second_moment: f64, factor: f64| Section {
        youngs_modulus: STEEL_E,
        area,
        second_moment,
        mass_per_length: factor * STEEL_DENSITY * area,
    };
    (section(0.598, 1.599, 1.577), section(0.447, 0.107, 2.101), section(0.059, 1.75e-3, 1.0))
}

/// The frame, with `girder_elements` elements per hanger spacing (the thesis: 50), `arch_elements`
/// per arch segment and `hanger_elements` per hanger (the thesis: 3 and 3). The girder's nodes come
/// first, from x = 0 to the span, so that node k is at x = k · spacing / girder_elements.
pub fn kuilenburg(girder_elements: usize, arch_elements: usize, hanger_elements: usize) -> Frame {
    let (arch, girder, hanger) = sections();
    let panels = HANGERS + 1;
    let per_panel = girder_elements.max(1);
    let girder_nodes = panels * per_panel + 1;
    let dx = HANGER_SPACING / per_panel as f64;
    let mut nodes: Vec<[f64; 2]> = (0..girder_nodes).map(|k| [k as f64 * dx, 0.0]).collect();
    let mut members: Vec<Member> =
        (0..girder_nodes - 1).map(|k| Member { nodes: [k, k + 1], section: girder, link: false }).collect();
    // A straight run of `parts` elements from node a to the point b (a new node there unless `end`).
    let mut run =
        |nodes: &mut Vec<[f64; 2]>, a: usize, b: [f64; 2], end: Option<usize>, parts: usize, section: Section| {
            let start = nodes[a];
            let mut previous = a;
            for p in 1..=parts.max(1) {
                let node = if p == parts.max(1) && end.is_some() {
                    end.unwrap_or_default()
                } else {
                    let s = p as f64 / parts.max(1) as f64;
                    nodes.push([start[0] + s * (b[0] - start[0]), start[1] + s * (b[1] - start[1])]);
                    nodes.len() - 1
                };
                members.push(Member { nodes: [previous, node], section, link: false });
                previous = node;
            }
            previous
        };
    let mut arch_node = 0;
    for h in 1..=HANGERS {
        let x = h as f64 * HANGER_SPACING;
        let top = run(&mut nodes, arch_node, [x, arch_height(x)], None, arch_elements, arch);
        let bottom = h * per_panel;
        run(&mut nodes, top, [x, 0.0], Some(bottom), hanger_elements, hanger);
        arch_node = top;
    }
    run(&mut nodes, arch_node, [SPAN, 0.0], Some(girder_nodes - 1), arch_elements, arch);
    Frame { nodes, members, fixed: vec![(0, 0), (0, 1), (girder_nodes - 1, 1)], masses: vec![] }
}
