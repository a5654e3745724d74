//! Thin-walled steel sections from the dimensions the thesis gives (App. N.2.1, Tables N.1–N.2, in
//! Ansys's SECDATA order): the hollow rectangle (HREC), the hat (HATS) and the I-section with unequal
//! flanges (I). Each is a set of rectangles: the area and the second moments about the centroid are
//! exact for them; the torsion constant is Bredt's for the closed box and Σ b t³/3 for the open ones.
//! The depth (the section's height) is along the local z axis, so `iy` is the strong-axis moment.

/// Geometric properties of a section.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Geometry {
    /// Area, m².
    pub area: f64,
    /// Second moment about the horizontal centroidal axis (bending in the plane of the height), m⁴.
    pub iy: f64,
    /// Second moment about the vertical axis, m⁴.
    pub iz: f64,
    /// St Venant torsion constant, m⁴.
    pub torsion: f64,
}

/// A rectangle b (horizontal) × h (vertical) centred at (x, y).
struct Rect {
    b: f64,
    h: f64,
    x: f64,
    y: f64,
}

fn of_rectangles(parts: &[Rect], torsion: f64) -> Geometry {
    let area: f64 = parts.iter().map(|r| r.b * r.h).sum();
    let yc = parts.iter().map(|r| r.b * r.h * r.y).sum::<f64>() / area;
    let xc = parts.iter().map(|r| r.b * r.h * r.x).sum::<f64>() / area;
    let iy = parts.iter().map(|r| r.b * r.h.powi(3) / 12.0 + r.b * r.h * (r.y - yc).powi(2)).sum();
    let iz = parts.iter().map(|r| r.h * r.b.powi(3) / 12.0 + r.b * r.h * (r.x - xc).powi(2)).sum();
    Geometry { area, iy, iz, torsion }
}

/// HREC: width w, height h, web thickness tw (both sides), flange thickness tf (top and bottom).
pub fn hollow_rectangle(w: f64, h: f64, tw: f64, tf: f64) -> Geometry {
    let inner = h - 2.0 * tf;
    let parts = [
        Rect { b: w, h: tf, x: 0.0, y: 0.5 * tf },
        Rect { b: w, h: tf, x: 0.0, y: h - 0.5 * tf },
        Rect { b: tw, h: inner, x: -0.5 * (w - tw), y: 0.5 * h },
        Rect { b: tw, h: inner, x: 0.5 * (w - tw), y: 0.5 * h },
    ];
    // Bredt: J = 4 A_m² / ∮ ds/t on the wall's mid-line.
    let (bm, hm) = (w - tw, h - tf);
    let torsion = 4.0 * (bm * hm).powi(2) / (2.0 * hm / tw + 2.0 * bm / tf);
    of_rectangles(&parts, torsion)
}

/// HATS: brim widths w1, w2 (at the bottom, outside the webs), top width w3, height h, brim
/// thicknesses t1, t2, top thickness t3, web thicknesses t4, t5.
#[allow(clippy::too_many_arguments)]
pub fn hat(w1: f64, w2: f64, w3: f64, h: f64, t1: f64, t2: f64, t3: f64, t4: f64, t5: f64) -> Geometry {
    let web = h - t3;
    let parts = [
        Rect { b: w3, h: t3, x: 0.0, y: h - 0.5 * t3 },
        Rect { b: t4, h: web, x: -0.5 * (w3 - t4), y: 0.5 * web },
        Rect { b: t5, h: web, x: 0.5 * (w3 - t5), y: 0.5 * web },
        Rect { b: w1, h: t1, x: -0.5 * w3 - 0.5 * w1, y: 0.5 * t1 },
        Rect { b: w2, h: t2, x: 0.5 * w3 + 0.5 * w2, y: 0.5 * t2 },
    ];
    let torsion = (w1 * t1.powi(3) + w2 * t2.powi(3) + w3 * t3.powi(3) + web * (t4.powi(3) + t5.powi(3))) / 3.0;
    of_rectangles(&parts, torsion)
}

/// I: bottom flange width w1, top flange width w2, depth h, bottom and top flange thicknesses t1,
/// t2, web thickness t3.
pub fn i_section(w1: f64, w2: f64, h: f64, t1: f64, t2: f64, t3: f64) -> Geometry {
    let web = h - t1 - t2;
    let parts = [
        Rect { b: w1, h: t1, x: 0.0, y: 0.5 * t1 },
        Rect { b: t3, h: web, x: 0.0, y: t1 + 0.5 * web },
        Rect { b: w2, h: t2, x: 0.0, y: h - 0.5 * t2 },
    ];
    let torsion = (w1 * t1.powi(3) + w2 * t2.powi(3) + web * t3.powi(3)) / 3.0;
    of_rectangles(&parts, torsion)
}
