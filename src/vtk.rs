//! A bridge's mesh and mode shapes as a VTK legacy file (ASCII, `DATASET POLYDATA`; VTK *File
//! Formats*, "Simple Legacy Formats"): the nodes as points, the members as lines, and each mode as
//! a point vector field `mode_<n>` (the nodes' translations; ParaView's "Warp By Vector" shows it),
//! with the frequencies in the header.

use std::fmt::Write;

/// A mesh: points (x, y, z), lines between them, and per mode its frequency and each point's
/// translation.
pub struct Mesh {
    /// Point coordinates, m.
    pub points: Vec<[f64; 3]>,
    /// Lines by point index.
    pub lines: Vec<[usize; 2]>,
    /// Per mode: the frequency, Hz, and a translation per point.
    pub modes: Vec<(f64, Vec<[f64; 3]>)>,
}

impl Mesh {
    /// The VTK legacy text.
    pub fn to_vtk(&self, title: &str) -> String {
        let mut s = String::new();
        let title: String = title.chars().filter(|c| *c != '\n').take(200).collect();
        let _ = writeln!(s, "# vtk DataFile Version 3.0\n{title}\nASCII\nDATASET POLYDATA");
        let _ = writeln!(s, "POINTS {} double", self.points.len());
        for p in &self.points {
            let _ = writeln!(s, "{:?} {:?} {:?}", p[0], p[1], p[2]);
        }
        let _ = writeln!(s, "LINES {} {}", self.lines.len(), 3 * self.lines.len());
        for [a, b] in &self.lines {
            let _ = writeln!(s, "2 {a} {b}");
        }
        if !self.modes.is_empty() {
            let _ = writeln!(s, "POINT_DATA {}", self.points.len());
        }
        for (n, (frequency, shape)) in self.modes.iter().enumerate() {
            let _ = writeln!(s, "VECTORS mode_{}_{:.4}Hz double", n + 1, frequency);
            for v in shape {
                let _ = writeln!(s, "{:?} {:?} {:?}", v[0], v[1], v[2]);
            }
        }
        s
    }
}
