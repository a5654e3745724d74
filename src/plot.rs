//! Line plots as inline SVG for the HTML reports, drawn by plotters (its SVG backend only: text is
//! left to the browser's fonts), and text made safe for HTML.

use anyhow::Result;
use plotters::prelude::*;

/// A named line of (x, y) points in a colour ("" for no legend entry).
pub type Line<'a> = (&'a str, Vec<(f64, f64)>, RGBColor);

/// At most 2 × `buckets` points of a line: in each bucket of consecutive points its lowest and its
/// highest, in their order (a page stays small, and every peak the tables report is drawn).
pub(crate) fn thinned(points: &[(f64, f64)], buckets: usize) -> Vec<(f64, f64)> {
    let size = points.len().div_ceil(buckets.max(1)).max(1);
    if size <= 2 {
        return points.to_vec();
    }
    let mut out = Vec::with_capacity(2 * buckets);
    for chunk in points.chunks(size) {
        let low = chunk.iter().enumerate().min_by(|a, b| a.1.1.total_cmp(&b.1.1)).map_or(0, |(k, _)| k);
        let high = chunk.iter().enumerate().max_by(|a, b| a.1.1.total_cmp(&b.1.1)).map_or(0, |(k, _)| k);
        let (first, second) = if low <= high { (low, high) } else { (high, low) };
        out.push(chunk[first]);
        if second != first {
            out.push(chunk[second]);
        }
    }
    out
}

/// A line plot of (x, y) series as SVG text, with vertical dashed lines at the `marks`.
pub fn line_plot(title: &str, x_label: &str, y_label: &str, series: &[Line<'_>], marks: &[f64]) -> Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (760, 300)).into_drawing_area();
        root.fill(&WHITE)?;
        let points = series.iter().flat_map(|(_, p, _)| p.iter());
        let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
        for &(x, y) in points {
            (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
        }
        if x1.is_nan() || x1 <= x0 {
            (x0, x1) = (0.0, 1.0);
        }
        let pad = if y1 > y0 { 0.05 * (y1 - y0) } else { 1.0 };
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 16))
            .margin(8)
            .x_label_area_size(36)
            .y_label_area_size(64)
            .build_cartesian_2d(x0..x1, (y0 - pad)..(y1 + pad))?;
        chart.configure_mesh().x_desc(x_label).y_desc(y_label).draw()?;
        for (name, points, colour) in series {
            let colour = *colour;
            let drawn = chart.draw_series(LineSeries::new(thinned(points, 1000), colour))?;
            if !name.is_empty() {
                drawn.label(*name).legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], colour));
            }
        }
        for &x in marks.iter().filter(|x| (x0..=x1).contains(*x)) {
            let grey = RGBColor(150, 150, 150);
            chart.draw_series(DashedLineSeries::new([(x, y0 - pad), (x, y1 + pad)], 4, 4, grey.stroke_width(1)))?;
        }
        if series.iter().any(|(name, _, _)| !name.is_empty()) {
            chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw()?;
        }
        root.present()?;
    }
    Ok(svg)
}

/// Text as HTML.
pub fn escaped(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}
