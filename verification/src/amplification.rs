//! Dynamic amplification of a moving constant force against Frýba's speed parameter α = v/(2 f₁ L).

use vbi_reference::fryba::{deflection, speed_for_parameter};
use vbi_reference::{Beam, MovingForce};

/// The dynamic amplification at one speed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AmplificationRow {
    /// Speed parameter α.
    pub alpha: f64,
    /// Speed, m/s.
    pub speed: f64,
    /// Peak |midspan deflection| while the force is on the span, over P L³/(48 EI).
    pub while_on_span: f64,
    /// The same including the free vibration over two fundamental periods after it has left.
    pub overall: f64,
}

/// The amplification for each α, by Frýba's series with the beam's modes, sampled at `samples`
/// points over the crossing (and in proportion over the free vibration).
pub fn dynamic_amplification(beam: &Beam, alphas: &[f64], samples: usize) -> Vec<AmplificationRow> {
    let load = [MovingForce { offset: 0.0, force: 1.0 }];
    let static_deflection = beam.static_midspan_deflection_exact(1.0).abs();
    alphas
        .iter()
        .map(|&alpha| {
            let speed = speed_for_parameter(beam, alpha);
            let crossing = beam.length / speed;
            let after = 2.0 / beam.natural_frequency(1);
            let dt = crossing / samples as f64;
            let total = ((crossing + after) / dt).ceil() as usize;
            let (mut on_span, mut overall) = (0.0f64, 0.0f64);
            for k in 0..=total {
                let t = k as f64 * dt;
                let w = deflection(beam, speed, &load, 0.5 * beam.length, t).abs();
                if k <= samples {
                    on_span = on_span.max(w);
                }
                overall = overall.max(w);
            }
            AmplificationRow {
                alpha,
                speed,
                while_on_span: on_span / static_deflection,
                overall: overall / static_deflection,
            }
        })
        .collect()
}
