//! The space frame against closed forms (cantilevers in both bending planes, a member in torsion, a
//! simply supported beam's frequencies), its sparse eigensolver against the dense one on the 2D arch,
//! the sections against the thesis's Table M.2, and the 3D Kuilenburgse spoorbrug beside App. N.

use vbi_structure::frame::arch2d::kuilenburg as arch2d;
use vbi_structure::space::element::SpaceSection;
use vbi_structure::space::sections::{hat, hollow_rectangle, i_section};
use vbi_structure::space::{SpaceFrame, SpaceMember, arch3d};

const SECTION: SpaceSection = SpaceSection {
    youngs_modulus: 2.1e11,
    shear_modulus: 8.0e10,
    area: 0.02,
    iy: 3.0e-4,
    iz: 1.2e-4,
    torsion: 5.0e-5,
    mass_per_length: 160.0,
};

/// A straight member from the origin along `axis` in `parts` elements, depth `depth`, clamped at
/// the origin.
fn cantilever(axis: [f64; 3], length: f64, parts: usize, depth: [f64; 3]) -> SpaceFrame {
    let norm = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
    let nodes = (0..=parts).map(|k| axis.map(|a| a / norm * length * k as f64 / parts as f64)).collect();
    let members = (0..parts).map(|k| SpaceMember { nodes: [k, k + 1], section: SECTION, depth, link: false }).collect();
    SpaceFrame { nodes, members, fixed: (0..6).map(|d| (0, d)).collect(), masses: vec![] }
}

fn unit(v: [f64; 3]) -> [f64; 3] {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    v.map(|x| x / n)
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn dot(a: [f64; 3], b: &[f64]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// A tip force along the depth bends the member with I_y, across it with I_z: P L³/3EI and the
/// rotation P L²/2EI, exact for cubic elements; a tip torque twists it by T L / GJ; an axial force
/// stretches it by P L / EA. On a member in a skew direction.
#[test]
fn a_cantilever_bends_twists_and_stretches_as_the_closed_forms() {
    let (l, p) = (4.0, 1.0e4);
    let axis = unit([1.0, 0.7, -0.4]);
    let depth = unit(cross(cross(axis, [0.0, 1.0, 0.0]), axis));
    let across = cross(depth, axis);
    let frame = cantilever(axis, l, 4, [0.0, 1.0, 0.0]);
    let tip = 6 * 4;
    let e = SECTION.youngs_modulus;
    for (direction, i, what) in [(depth, SECTION.iy, "along the depth (I_y)"), (across, SECTION.iz, "across (I_z)")] {
        let mut f = vec![0.0; frame.dofs()];
        f[tip..tip + 3].copy_from_slice(&direction.map(|d| p * d));
        let u = frame.static_solution(&f).unwrap();
        let deflection = dot(direction, &u[tip..tip + 3]);
        let rotation = dot(cross(axis, direction), &u[tip + 3..tip + 6]);
        let (exact, exact_rotation) = (p * l.powi(3) / (3.0 * e * i), p * l * l / (2.0 * e * i));
        println!(
            "{what}: {deflection:.6e} m (closed form {exact:.6e}), rotation {rotation:.6e} ({exact_rotation:.6e})"
        );
        assert!((deflection / exact - 1.0).abs() < 1e-10, "{what}");
        assert!((rotation / exact_rotation - 1.0).abs() < 1e-10, "{what}: rotation");
    }
    let mut f = vec![0.0; frame.dofs()];
    f[tip + 3..tip + 6].copy_from_slice(&axis.map(|a| p * a));
    let twist = dot(axis, &frame.static_solution(&f).unwrap()[tip + 3..tip + 6]);
    let exact = p * l / (SECTION.shear_modulus * SECTION.torsion);
    assert!((twist / exact - 1.0).abs() < 1e-10, "twist {twist} against {exact}");
    let mut f = vec![0.0; frame.dofs()];
    f[tip..tip + 3].copy_from_slice(&axis.map(|a| p * a));
    let stretch = dot(axis, &frame.static_solution(&f).unwrap()[tip..tip + 3]);
    assert!((stretch / (p * l / (e * SECTION.area)) - 1.0).abs() < 1e-10, "stretch {stretch}");
}

/// A simply supported space beam (pinned, on a roller, torsion held at one end) has the bending
/// frequencies (nπ/L)² √(EI/m)/2π in both planes; the eigensolver returns them in order, and the
/// inertia count at a cut-off between two of them agrees.
#[test]
fn a_simply_supported_beam_has_its_frequencies_in_both_planes() {
    let (l, parts) = (20.0, 40);
    let mut frame = cantilever([1.0, 0.0, 0.0], l, parts, [0.0, 1.0, 0.0]);
    frame.fixed = vec![(0, 0), (0, 1), (0, 2), (0, 3), (parts, 1), (parts, 2)];
    let f = |n: f64, i: f64| {
        (n * std::f64::consts::PI / l).powi(2) * (SECTION.youngs_modulus * i / SECTION.mass_per_length).sqrt()
            / (2.0 * std::f64::consts::PI)
    };
    let mut exact =
        vec![f(1.0, SECTION.iz), f(2.0, SECTION.iz), f(1.0, SECTION.iy), f(2.0, SECTION.iy), f(3.0, SECTION.iz)];
    exact.sort_by(f64::total_cmp);
    let cut = 0.5 * (exact[3] + exact[4]);
    let modes = frame.modes(100, cut).unwrap();
    let ours = modes.frequencies();
    println!("ours {ours:.5?} Hz; closed form {exact:.5?} Hz (cut-off {cut:.3} Hz)");
    assert_eq!(ours.len(), 4, "the modes below the cut-off");
    for (a, b) in ours.iter().zip(&exact) {
        assert!((a / b - 1.0).abs() < 1e-5, "{a} against {b}");
    }
}

/// The 2D arch of App. M as a space frame in its plane (out-of-plane motion held): its lowest 20
/// frequencies by sparse shift-invert Lanczos equal those of the dense eigensolver on the plane
/// frame, and the inertia count at 30 Hz finds the modes the dense solution has below it.
#[test]
fn the_sparse_eigensolver_agrees_with_the_dense_one_on_the_2d_arch() {
    let plane = arch2d(10, 3, 3);
    let big = 1e3;
    let nodes = plane.nodes.iter().map(|p| [p[0], p[1], 0.0]).collect();
    let members = plane
        .members
        .iter()
        .map(|m| SpaceMember {
            nodes: m.nodes,
            section: SpaceSection {
                youngs_modulus: m.section.youngs_modulus,
                shear_modulus: m.section.youngs_modulus,
                area: m.section.area,
                iy: big,
                iz: m.section.second_moment,
                torsion: big,
                mass_per_length: m.section.mass_per_length,
            },
            depth: [0.0, 0.0, 1.0],
            link: m.link,
        })
        .collect();
    let mut fixed: Vec<(usize, usize)> = plane.fixed.iter().map(|&(n, d)| (n, if d == 2 { 5 } else { d })).collect();
    for n in 0..plane.nodes.len() {
        fixed.extend([(n, 2), (n, 3), (n, 4)]);
    }
    let space = SpaceFrame { nodes, members, fixed, masses: vec![] };
    let dense = plane.modes(200).unwrap().frequencies();
    let sparse = space.modes(20, f64::INFINITY).unwrap().frequencies();
    for (a, b) in sparse.iter().zip(&dense) {
        assert!((a / b - 1.0).abs() < 1e-7, "{a} against {b}");
    }
    let below = dense.iter().filter(|f| **f <= 30.0).count();
    let all = space.modes(usize::MAX, 30.0).unwrap().frequencies();
    println!("sparse {:.4?} … ; {} modes below 30 Hz (dense {below})", &sparse[..5], all.len());
    assert_eq!(all.len(), below);
}

/// The sections from their dimensions (Table N.1–N.2) against the areas and second moments the
/// thesis lists for the same members (Table M.2, from its source [73]): within 4 % (the hats'
/// rounded corners and brim details are not in Table N.1; the main girder's I is 3.4 % high).
#[test]
fn the_sections_are_those_of_table_m2() {
    let cases = [
        ("arch", hollow_rectangle(1.80, 4.00, 0.018, 0.044), 0.299, 0.799),
        ("hanger", i_section(0.40, 0.40, 0.40, 0.030, 0.030, 0.016), 0.0294, 8.756e-4),
        ("main girder", hat(0.2, 0.2, 1.29, 1.42, 0.02, 0.02, 0.036, 0.026, 0.026), 0.125, 3.156e-2),
        ("longitudinal girder", hat(0.4, 0.4, 1.9, 1.134, 0.028, 0.028, 0.024, 0.014, 0.014), 0.0983, 2.214e-2),
    ];
    for (name, g, area, second_moment) in cases {
        println!("{name}: A {:.4} m² (Table M.2 {area}), I {:.4e} m⁴ ({second_moment:e})", g.area, g.iy);
        assert!((g.area / area - 1.0).abs() < 0.02, "{name}: area");
        assert!((g.iy / second_moment - 1.0).abs() < 0.04, "{name}: I");
    }
}

/// The 3D model beside App. N: its mass against the bridge's (Table N.3, 2 446 800 kg) within 1 %;
/// its vertical modes beside Table N.4 (1.10, 1.84, 2.64 Hz, the three the thesis compares with the
/// 2D model), each within 5 % of a mode of ours that is mostly vertical; the lateral sways printed,
/// the longitudinal girders' local torsion modes at 1.38 Hz told apart as local, and the deck's first
/// torsion mode found above the vertical ones (3.81 Hz).
#[test]
fn the_3d_model_beside_app_n() {
    let (frame, track) = arch3d::kuilenburg(10);
    let mass = frame.mass();
    let modes = frame.modes(200, 4.0).unwrap();
    let model = vbi_structure::arch::Model::Space(frame);
    let info = model.describe(&modes).unwrap();
    let f = modes.frequencies();
    let vertical: Vec<f64> =
        f.iter().zip(&info).filter(|(_, i)| i.kind == vbi_structure::arch::Kind::Vertical).map(|(f, _)| *f).collect();
    println!(
        "3D: {} track nodes; mass {mass:.0} kg (the bridge 2 446 800); {} modes below 4 Hz, the lowest {:.3?} Hz",
        track.len(),
        f.len(),
        &f[..6]
    );
    assert!((mass / 2_446_800.0 - 1.0).abs() < 0.01, "{mass}");
    for thesis in [1.10, 1.84, 2.64] {
        let nearest =
            vertical.iter().copied().min_by(|a, b| (a - thesis).abs().total_cmp(&(b - thesis).abs())).unwrap();
        println!("Table N.4 {thesis} Hz: our nearest vertical mode {nearest:.3} Hz");
        assert!((nearest / thesis - 1.0).abs() < 0.05, "{thesis}: {nearest}");
    }
    assert_eq!(info[0].kind, vbi_structure::arch::Kind::Lateral, "the lowest is the arches' lateral sway");
    // The cluster at 1.38 Hz: the longitudinal girders twisting between cross girders.
    let cluster: Vec<_> = f.iter().zip(&info).filter(|(f, _)| (1.37..1.39).contains(*f)).collect();
    assert!(cluster.len() > 10 && cluster.iter().all(|(_, i)| i.kind == vbi_structure::arch::Kind::Local));
    // The deck's first torsion mode (the two main girders in opposition), above the first vertical ones.
    let torsion = f.iter().zip(&info).find(|(_, i)| i.kind == vbi_structure::arch::Kind::Torsion).map(|(f, _)| *f);
    println!("3D: {} local modes at 1.38 Hz, the first torsion mode at {torsion:?} Hz", cluster.len());
    assert!(torsion.is_some_and(|t| t > 2.74 && t < 4.0), "{torsion:?}");
}

/// Mesh convergence of the 3D model (issue 10): refined twice from the Bridge FMU's mesh (the
/// longitudinal girders and end panels 10 → 40 elements a panel, every other member 3 → 0.75 m), the
/// two lowest modes (the lateral sway, the antisymmetric vertical mode), the two below 3 Hz that move
/// more than a tenth of the mass vertically (1.88 and 2.74 Hz) and two static deflections of the
/// track change by less than 0.5 %: under 45 kN at every hanger station of each longitudinal girder
/// (midspan), and with the right half's loads reversed (the fourth hanger). (The longitudinal
/// girders' torsion cluster at 1.38 Hz moves by 0.39 %.)
#[test]
fn refining_the_3d_mesh_twice_changes_little() {
    let figures = |girder: usize, size: f64| {
        let (frame, _) = arch3d::meshed(girder, size).unwrap();
        let modes = frame.modes(200, 3.0).unwrap();
        let model = vbi_structure::arch::Model::Space(frame.clone());
        let info = model.describe(&modes).unwrap();
        let f = modes.frequencies();
        // The global vertical modes: each moves more than a tenth of the mass vertically.
        let mass = frame.mass();
        let global: Vec<f64> =
            f.iter().zip(&info).filter(|(_, i)| i.vertical_mass > 0.1 * mass).map(|(f, _)| *f).collect();
        assert_eq!(global.len(), 2, "{global:?}");
        let mut all = vec![f[0], f[1]];
        all.extend(global);
        let node = |p: [f64; 3]| {
            let distance = |q: &[f64; 3]| (0..3).map(|i| (q[i] - p[i]).powi(2)).sum::<f64>();
            (0..frame.nodes.len())
                .min_by(|&a, &b| distance(&frame.nodes[a]).total_cmp(&distance(&frame.nodes[b])))
                .unwrap()
        };
        let spacing = vbi_structure::frame::arch2d::HANGER_SPACING;
        let hangers = vbi_structure::frame::arch2d::HANGERS;
        let deflection = |sign: &dyn Fn(usize) -> f64, at: [f64; 3]| {
            let mut f = vec![0.0; frame.dofs()];
            for i in 1..=hangers {
                for z in arch3d::LONGITUDINAL {
                    f[6 * node([i as f64 * spacing, 0.0, z]) + 1] = -45_000.0 * sign(i);
                }
            }
            frame.static_solution(&f).unwrap()[6 * node(at) + 1]
        };
        let track = arch3d::LONGITUDINAL[1];
        all.push(deflection(&|_| 1.0, [(hangers + 1) as f64 * spacing / 2.0, 0.0, track]));
        all.push(deflection(&|i| if 2 * i < hangers + 1 { 1.0 } else { -1.0 }, [4.0 * spacing, 0.0, track]));
        all
    };
    let (coarse, fine) = (figures(10, 3.0), figures(40, 0.75));
    for (c, f) in coarse.iter().zip(&fine) {
        println!("{c:.6} → {f:.6} ({:+.3} %)", 100.0 * (c / f - 1.0));
    }
    for (c, f) in coarse.iter().zip(&fine) {
        assert!((c / f - 1.0).abs() < 5e-3, "{c} against {f}");
    }
}
