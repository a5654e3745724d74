//! The 3D model of the Kuilenburgse spoorbrug (thesis App. N), built as the APDL code of N.2.1 builds
//! it: two parabolic arches (eq. M.1) over the main girders at z = 0 and 10.30 m, longitudinal girders
//! at z = 3.15 and 7.15 m, a transverse girder at every hanger, end girders 0 and A, end portals and
//! X arch bracings between the arches, bottom bracings as links, 13 hangers a side; sections from
//! Tables N.1–N.2 with the mass factors of N.2.1 (mod_*), steel E = 2.1e11 N/m², ν = 0.3.
//!
//! Differences from the thesis's Ansys model: Euler–Bernoulli frame elements (BEAM188 is a
//! Timoshenko beam with shear deformation), the sections' rectangles instead of Ansys's section
//! integration, and the longitudinal girders meshed with `girder_elements` a panel (the thesis: 25).

use std::collections::HashMap;

use super::element::SpaceSection;
use super::sections::{Geometry, hat, hollow_rectangle, i_section};
use super::{SpaceFrame, SpaceMember};
use crate::frame::arch2d::{HANGER_SPACING, HANGERS, SPAN, arch_height};

/// The distance between the main girders, m (l_tr).
pub const WIDTH: f64 = 10.3;
/// The longitudinal girders' z, m (l_l1, l_l2); the train runs over the second.
pub const LONGITUDINAL: [f64; 2] = [3.15, 7.15];
/// The end transverse girder A's x, m (on the nearest girder node, as Ansys's kp() picks).
pub const GIRDER_A: f64 = 4.469;
/// Mesh size of the members other than the girders, m (APDL `lesize,all,3`).
pub const ELEMENT_SIZE: f64 = 3.0;

const E: f64 = 2.1e11;
const POISSON: f64 = 0.3;
const DENSITY: f64 = 7850.0;
const UP: [f64; 3] = [0.0, 1.0, 0.0];

fn section(g: Geometry, mass_factor: f64) -> SpaceSection {
    SpaceSection {
        youngs_modulus: E,
        shear_modulus: E / (2.0 * (1.0 + POISSON)),
        area: g.area,
        iy: g.iy,
        iz: g.iz,
        torsion: g.torsion,
        mass_per_length: mass_factor * DENSITY * g.area,
    }
}

/// The sections of N.2.1 with their mass factors, by member kind.
pub struct Sections {
    /// Arch (HREC), mod_arch 1.43.
    pub arch: SpaceSection,
    /// Main girder (HATS), mod_mgir 1.58.
    pub main_girder: SpaceSection,
    /// Hanger (I), mod_hang 0.83.
    pub hanger: SpaceSection,
    /// Longitudinal girder (HATS), mod_lgir 1.98.
    pub longitudinal_girder: SpaceSection,
    /// End transverse girder 0 (I), mod_tgir 0.79.
    pub end_girder: SpaceSection,
    /// End transverse girder A (I), mod_tgir 0.79.
    pub girder_a: SpaceSection,
    /// Transverse girder (I), mod_tgir 0.79.
    pub transverse_girder: SpaceSection,
    /// End portal (HREC), mod_por 1.74.
    pub portal: SpaceSection,
    /// Arch bracing (I), mod_brac 1.22.
    pub arch_bracing: SpaceSection,
    /// Bottom bracing (link, A = 9.1e-3 m²), mod_bot 1.17.
    pub bottom_bracing: SpaceSection,
}

/// Tables N.1–N.2 in the SECDATA order of N.2.1.
pub fn sections() -> Sections {
    let link = Geometry { area: 9.1e-3, iy: 0.0, iz: 0.0, torsion: 0.0 };
    Sections {
        arch: section(hollow_rectangle(1.80, 4.00, 0.018, 0.044), 1.43),
        main_girder: section(hat(0.200, 0.200, 1.290, 1.42, 0.020, 0.020, 0.036, 0.026, 0.026), 1.58),
        hanger: section(i_section(0.40, 0.40, 0.40, 0.030, 0.030, 0.016), 0.83),
        longitudinal_girder: section(hat(0.400, 0.400, 1.900, 1.134, 0.028, 0.028, 0.024, 0.014, 0.014), 1.98),
        end_girder: section(i_section(0.900, 1.046, 1.773, 0.032, 0.066, 0.020), 0.79),
        girder_a: section(i_section(0.460, 0.694, 1.448, 0.064, 0.096, 0.020), 0.79),
        transverse_girder: section(i_section(0.380, 0.360, 1.504, 0.096, 0.108, 0.028), 0.79),
        portal: section(hollow_rectangle(1.000, 1.212, 0.020, 0.020), 1.74),
        arch_bracing: section(i_section(0.380, 0.380, 0.700, 0.032, 0.032, 0.017), 1.22),
        bottom_bracing: section(link, 1.17),
    }
}

/// Builds the frame, sharing nodes by position (as Ansys's keypoints are shared by the lines).
struct Builder {
    frame: SpaceFrame,
    index: HashMap<[i64; 3], usize>,
    element_size: f64,
}

impl Builder {
    fn node(&mut self, p: [f64; 3]) -> usize {
        let key = p.map(|v| (v * 1e6).round() as i64);
        if let Some(&k) = self.index.get(&key) {
            return k;
        }
        self.frame.nodes.push(p);
        self.index.insert(key, self.frame.nodes.len() - 1);
        self.frame.nodes.len() - 1
    }

    /// A straight line from a to b in `parts` elements (or links).
    fn line(&mut self, a: [f64; 3], b: [f64; 3], parts: usize, section: SpaceSection, depth: [f64; 3], link: bool) {
        let parts = parts.max(1);
        let mut previous = self.node(a);
        for k in 1..=parts {
            let s = k as f64 / parts as f64;
            let next = self.node([a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1]), a[2] + s * (b[2] - a[2])]);
            self.frame.members.push(SpaceMember { nodes: [previous, next], section, depth, link });
            previous = next;
        }
    }

    /// A line meshed with elements of at most the element size.
    fn sized(&mut self, a: [f64; 3], b: [f64; 3], section: SpaceSection, depth: [f64; 3]) {
        let length = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2) + (b[2] - a[2]).powi(2)).sqrt();
        self.line(a, b, (length / self.element_size).ceil() as usize, section, depth, false);
    }
}

/// The frame with `girder_elements` elements a panel on the longitudinal girders and in the end
/// panels of the main girders (the thesis: 25), and the nodes of the track (the longitudinal girder
/// at z = 7.15 m) from x = 0 to the span.
pub fn kuilenburg(girder_elements: usize) -> (SpaceFrame, Vec<usize>) {
    meshed(girder_elements, ELEMENT_SIZE).unwrap_or_else(|e| unreachable!("the default mesh is valid: {e}"))
}

/// [`kuilenburg`] with the other members in elements of at most `element_size` (m, 0.1 to 11.03)
/// instead of [`ELEMENT_SIZE`], and at most 1000 elements a panel: for mesh convergence.
pub fn meshed(girder_elements: usize, element_size: f64) -> Result<(SpaceFrame, Vec<usize>), String> {
    if !((0.1..=HANGER_SPACING).contains(&element_size) && (1..=1000).contains(&girder_elements)) {
        return Err(format!("a mesh of {girder_elements} elements a panel and {element_size} m elements"));
    }
    let s = sections();
    let per_panel = girder_elements.max(1);
    let dx = HANGER_SPACING / per_panel as f64;
    let panels = HANGERS + 1;
    let mut b = Builder { frame: SpaceFrame::default(), index: HashMap::new(), element_size };
    // Main girders: the end panels finely, the others between hangers in elements of at most the
    // element size.
    for z in [0.0, WIDTH] {
        let mut stations: Vec<f64> = (0..=per_panel).map(|k| k as f64 * dx).collect();
        stations.extend((2..panels).map(|i| i as f64 * HANGER_SPACING));
        stations.extend((0..=per_panel).map(|k| SPAN - HANGER_SPACING + k as f64 * dx));
        stations.sort_by(f64::total_cmp);
        stations.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
        for w in stations.windows(2) {
            b.sized([w[0], 0.0, z], [w[1], 0.0, z], s.main_girder, UP);
        }
    }
    // Longitudinal girders: one element between grid points.
    let mut track = Vec::new();
    for (k, z) in LONGITUDINAL.into_iter().enumerate() {
        for j in 0..panels * per_panel {
            let (x0, x1) = (j as f64 * dx, (j + 1) as f64 * dx);
            b.line([x0, 0.0, z], [x1, 0.0, z], 1, s.longitudinal_girder, UP, false);
        }
        if k == 1 {
            track = (0..=panels * per_panel).map(|j| b.node([j as f64 * dx, 0.0, z])).collect();
        }
    }
    let across = |x: f64, through: &[f64]| -> Vec<[f64; 3]> { through.iter().map(|&z| [x, 0.0, z]).collect() };
    let girder = [0.0, LONGITUDINAL[0], LONGITUDINAL[1], WIDTH];
    // End girders 0, the A girders (with their middle node), the transverse girders at the hangers.
    let xa = (GIRDER_A / dx).round() * dx;
    let middle = 0.5 * WIDTH;
    let with_middle = [0.0, LONGITUDINAL[0], middle, LONGITUDINAL[1], WIDTH];
    let mut transverse: Vec<(Vec<[f64; 3]>, SpaceSection)> =
        vec![(across(0.0, &girder), s.end_girder), (across(SPAN, &girder), s.end_girder)];
    transverse.push((across(xa, &with_middle), s.girder_a));
    transverse.push((across(SPAN - xa, &with_middle), s.girder_a));
    for i in 1..=HANGERS {
        transverse.push((across(i as f64 * HANGER_SPACING, &girder), s.transverse_girder));
    }
    for (points, section) in transverse {
        for w in points.windows(2) {
            b.sized(w[0], w[1], section, UP);
        }
    }
    // Bottom bracings (links): from the corners to the A girders' middles and on to the first
    // transverse girder, and an X in every other panel.
    let bracing = |b: &mut Builder, p: [f64; 3], q: [f64; 3]| b.line(p, q, 1, s.bottom_bracing, UP, true);
    for (end, xm, next) in [(0.0, xa, HANGER_SPACING), (SPAN, SPAN - xa, SPAN - HANGER_SPACING)] {
        let m = [xm, 0.0, middle];
        bracing(&mut b, [end, 0.0, 0.0], m);
        bracing(&mut b, [end, 0.0, WIDTH], m);
        bracing(&mut b, m, [next, 0.0, 0.0]);
        bracing(&mut b, m, [next, 0.0, WIDTH]);
    }
    for i in 2..=HANGERS {
        let (x0, x1) = ((i - 1) as f64 * HANGER_SPACING, i as f64 * HANGER_SPACING);
        bracing(&mut b, [x0, 0.0, 0.0], [x1, 0.0, WIDTH]);
        bracing(&mut b, [x1, 0.0, 0.0], [x0, 0.0, WIDTH]);
    }
    // Arches, with keypoints every half hanger spacing, and the hangers.
    // Eq. M.1 gives 2.5 mm at x = L (its rounded coefficients): the arch springs from the girder ends.
    let arch_point = |x: f64, z: f64| [x, if x == 0.0 || x == SPAN { 0.0 } else { arch_height(x) }, z];
    for z in [0.0, WIDTH] {
        let mut stations = vec![0.0];
        stations.extend((1..=2 * HANGERS + 1).map(|i| i as f64 * 0.5 * HANGER_SPACING));
        stations.push(SPAN);
        for w in stations.windows(2) {
            b.sized(arch_point(w[0], z), arch_point(w[1], z), s.arch, UP);
        }
        for i in 1..=HANGERS {
            let x = i as f64 * HANGER_SPACING;
            b.sized([x, 0.0, z], arch_point(x, z), s.hanger, [1.0, 0.0, 0.0]);
        }
    }
    // End portals and the X arch bracings between the arches.
    for x in [1.5 * HANGER_SPACING, SPAN - 1.5 * HANGER_SPACING] {
        b.sized(arch_point(x, 0.0), arch_point(x, WIDTH), s.portal, UP);
    }
    for i in 1..=HANGERS - 2 {
        let x1 = 1.5 * HANGER_SPACING + i as f64 * HANGER_SPACING;
        let x0 = x1 - HANGER_SPACING;
        b.sized(arch_point(x0, 0.0), arch_point(x1, WIDTH), s.arch_bracing, UP);
        b.sized(arch_point(x0, WIDTH), arch_point(x1, 0.0), s.arch_bracing, UP);
    }
    // Supports (N.2.1): one corner fixed in translation, the others on rollers.
    let corner = |b: &mut Builder, x: f64, z: f64| b.node([x, 0.0, z]);
    let (c00, c0w, clw, cl0) =
        (corner(&mut b, 0.0, 0.0), corner(&mut b, 0.0, WIDTH), corner(&mut b, SPAN, WIDTH), corner(&mut b, SPAN, 0.0));
    b.frame.fixed = vec![(c00, 0), (c00, 1), (c00, 2), (c0w, 1), (clw, 1), (cl0, 1), (cl0, 2)];
    Ok((b.frame, track))
}
