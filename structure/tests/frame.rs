//! The plane-frame core against closed forms: a simply supported beam's bending frequencies
//! (f_n = n²π/(2L²) √(EI/m), thesis eq. D.11) converging at the fourth order of consistent Hermite
//! elements, its first axial frequency c/4L, the static deflection PL³/48EI at midspan (exact at the
//! nodes), a hanger's elongation PL/EA, mass-normalised modes, and refusals.

use vbi_structure::frame::element::Section;
use vbi_structure::frame::{Frame, Member, simply_supported_beam};

/// The 25 m beam of App. E.1.3: E 2.87e9 N/m², I 2.90 m⁴, 2303 kg/m (A 1 m² for its axial stiffness).
const SECTION: Section = Section { youngs_modulus: 2.87e9, area: 1.0, second_moment: 2.90, mass_per_length: 2303.0 };
const LENGTH: f64 = 25.0;

fn bending_exact(n: usize) -> f64 {
    let ei_m = SECTION.youngs_modulus * SECTION.second_moment / SECTION.mass_per_length;
    (n * n) as f64 * std::f64::consts::PI / (2.0 * LENGTH * LENGTH) * ei_m.sqrt()
}

/// (bending, axial) frequencies of the FE beam, Hz, sorted apart by each mode's dominant motion.
fn frequencies(elements: usize) -> (Vec<f64>, Vec<f64>) {
    let frame = simply_supported_beam(LENGTH, SECTION, elements);
    let modes = frame.modes(40).unwrap();
    let (mut bending, mut axial) = (vec![], vec![]);
    for (k, f) in modes.frequencies().into_iter().enumerate() {
        let shape = modes.shapes.column(k);
        let largest = |dof: usize| (0..frame.nodes.len()).map(|i| shape[3 * i + dof].abs()).fold(0.0, f64::max);
        if largest(1) > largest(0) { bending.push(f) } else { axial.push(f) }
    }
    (bending, axial)
}

/// A fine mesh keeps its lowest frequencies: 500 elements (the K.1 study's finest) give f₁, f₂, f₃
/// within 1e-6 (the reduction on the mass matrix gave f₁ 56 % off there: its rounding grows as
/// ω_max² / ω₁², ten orders of magnitude at this mesh).
#[test]
fn a_fine_mesh_keeps_its_lowest_frequencies() {
    let (bending, _) = frequencies(500);
    for k in 1..=3 {
        let off = bending[k - 1] / bending_exact(k) - 1.0;
        assert!(off.abs() < 1e-6, "f{k} {} against {}: {off:e}", bending[k - 1], bending_exact(k));
    }
}

#[test]
fn bending_frequencies_converge_at_the_fourth_order() {
    let meshes = [4, 8, 16, 32];
    let errors: Vec<Vec<f64>> = meshes
        .iter()
        .map(|&n| {
            let (bending, _) = frequencies(n);
            (1..=3).map(|k| (bending[k - 1] / bending_exact(k) - 1.0).abs()).collect()
        })
        .collect();
    for mode in 0..3 {
        let order = (errors[1][mode] / errors[2][mode]).log2();
        println!(
            "mode {}: relative errors {:?} at 4, 8, 16, 32 elements; order {order:.2}",
            mode + 1,
            errors.iter().map(|e| format!("{:.1e}", e[mode])).collect::<Vec<_>>()
        );
        assert!(
            (3.6..=4.4).contains(&order),
            "mode {}: order {order:.2} ({:?})",
            mode + 1,
            errors.iter().map(|e| e[mode]).collect::<Vec<_>>()
        );
        assert!(errors[3][mode] < 1e-5, "mode {} at 32 elements: {:e}", mode + 1, errors[3][mode]);
    }
    assert!((frequencies(32).0[0] - 4.778).abs() < 1e-3, "f1 of App. E.1.3");
}

#[test]
fn the_first_axial_frequency_is_that_of_a_fixed_free_bar() {
    // Pinned at one end, on a roller at the other: axially fixed–free, f = c / 4L.
    let c = (SECTION.youngs_modulus * SECTION.area / SECTION.mass_per_length).sqrt();
    let (_, axial) = frequencies(32);
    assert!((axial[0] / (c / (4.0 * LENGTH)) - 1.0).abs() < 1e-3, "{} vs {}", axial[0], c / (4.0 * LENGTH));
}

#[test]
fn a_point_load_at_midspan_deflects_by_pl3_over_48ei() {
    for elements in [2, 10, 40] {
        let frame = simply_supported_beam(LENGTH, SECTION, elements);
        let mut f = vec![0.0; frame.dofs()];
        let mid = elements / 2;
        f[3 * mid + 1] = -1.0e5;
        let u = frame.static_solution(&f).unwrap();
        let exact = -1.0e5 * LENGTH.powi(3) / (48.0 * SECTION.youngs_modulus * SECTION.second_moment);
        assert!((u[3 * mid + 1] / exact - 1.0).abs() < 1e-10, "{elements} elements: {} vs {exact}", u[3 * mid + 1]);
    }
}

#[test]
fn a_hanger_stretches_by_pl_over_ea_and_the_modes_are_mass_normalised() {
    // A vertical link hung from a pinned node, loaded at its lower end (its rotations carry nothing).
    let steel = Section { youngs_modulus: 2.1e11, area: 0.01, second_moment: 0.0, mass_per_length: 78.5 };
    let frame = Frame {
        nodes: vec![[0.0, 10.0], [0.0, 0.0]],
        members: vec![Member { nodes: [0, 1], section: steel, link: true }],
        fixed: vec![(0, 0), (0, 1), (1, 0)],
        masses: vec![],
    };
    let mut f = vec![0.0; 6];
    f[4] = -2.0e5;
    let u = frame.static_solution(&f).unwrap();
    assert!((u[4] - (-2.0e5 * 10.0 / (2.1e11 * 0.01))).abs() < 1e-15);
    let beam = simply_supported_beam(LENGTH, SECTION, 8);
    let modes = beam.modes(6).unwrap();
    let (_, m) = beam.assemble();
    let gram = modes.shapes.transpose() * m * &modes.shapes;
    for i in 0..6 {
        for j in 0..6 {
            let expected = if i == j { 1.0 } else { 0.0 };
            assert!((gram[(i, j)] - expected).abs() < 1e-9, "φᵀMφ[{i}][{j}] = {}", gram[(i, j)]);
        }
    }
}

#[test]
fn bad_frames_are_refused() {
    let mut frame = simply_supported_beam(LENGTH, SECTION, 4);
    frame.fixed.clear();
    let e = frame.static_solution(&vec![0.0; frame.dofs()]).unwrap_err();
    assert!(e.contains("mechanism"), "{e}");
    let mut frame = simply_supported_beam(LENGTH, SECTION, 4);
    frame.members[0].nodes = [0, 9];
    assert!(frame.modes(3).unwrap_err().contains("member 0"));
    let mut frame = simply_supported_beam(LENGTH, SECTION, 4);
    frame.members[1].section.youngs_modulus = -1.0;
    assert!(frame.validate().unwrap_err().contains("member 1"));
    frame.members[1].section.youngs_modulus = 1.0;
    frame.fixed.push((7, 1));
    assert!(frame.validate().unwrap_err().contains("node 7"));
}

/// An inclined cantilever bends as a horizontal one: a load across its axis at the tip deflects it by
/// PL³/3EI along that direction, and one along its axis stretches it by PL/EA, at any angle.
#[test]
fn inclined_members_are_rotated_correctly() {
    let s = Section { youngs_modulus: 2.1e11, area: 0.02, second_moment: 1e-4, mass_per_length: 100.0 };
    let (l, p) = (5.0, 1000.0);
    for angle in [0.0f64, 0.3, 1.1, 2.5] {
        let (c, sn) = (angle.cos(), angle.sin());
        let n = 8;
        let nodes: Vec<[f64; 2]> =
            (0..=n).map(|k| [l * k as f64 / n as f64 * c, l * k as f64 / n as f64 * sn]).collect();
        let members = (0..n).map(|k| Member { nodes: [k, k + 1], section: s, link: false }).collect();
        let frame = Frame { nodes, members, fixed: vec![(0, 0), (0, 1), (0, 2)], masses: vec![] };
        let mut across = vec![0.0; frame.dofs()];
        (across[3 * n], across[3 * n + 1]) = (-p * sn, p * c);
        let u = frame.static_solution(&across).unwrap();
        let along = -u[3 * n] * sn + u[3 * n + 1] * c;
        assert!((along / (p * l.powi(3) / (3.0 * 2.1e11 * 1e-4)) - 1.0).abs() < 1e-9, "{angle}: {along}");
        let mut axial = vec![0.0; frame.dofs()];
        (axial[3 * n], axial[3 * n + 1]) = (p * c, p * sn);
        let u = frame.static_solution(&axial).unwrap();
        let stretch = u[3 * n] * c + u[3 * n + 1] * sn;
        assert!((stretch / (p * l / (2.1e11 * 0.02)) - 1.0).abs() < 1e-9, "{angle}: {stretch}");
    }
}
