//! Frýba's closed-form series for constant forces moving over a simply supported beam
//! (L. Frýba, *Vibration of Solids and Structures under Moving Loads*, 3rd ed., 1999, §1.3,
//! eqs. (1.24)–(1.31)), extended to modal damping and to the free vibration after the force has left.
//!
//! Mode n obeys q̈ + 2ζω_n q̇ + ω_n² q = −(2P / m_b L) sin(Ω_n τ) while the force is on the span
//! (τ = t − d/v ∈ [0, L/v], Ω_n = nπv/L) and is free afterwards; the deflection is
//! w(x, t) = Σ q_n(t) sin(nπx/L). No ODE is integrated: this is the independent check of the
//! integrator path in [`crate::solve`].

use crate::beam::Beam;
use crate::vehicle::MovingForce;

/// sin x / x, with its limit 1 at 0.
fn sinc(x: f64) -> f64 {
    if x == 0.0 { 1.0 } else { x.sin() / x }
}

/// Modal coordinate and its rate, (q_n, q̇_n), of mode n under one moving force at time t.
pub fn modal_response(beam: &Beam, speed: f64, load: &MovingForce, n: usize, t: f64) -> (f64, f64) {
    let tau = t - load.offset / speed;
    if tau <= 0.0 {
        return (0.0, 0.0);
    }
    let crossing = beam.length / speed;
    if tau <= crossing {
        forced(beam, speed, load.force, n, tau)
    } else {
        let (q0, v0) = forced(beam, speed, load.force, n, crossing);
        free(beam, n, q0, v0, tau - crossing)
    }
}

/// Response while the force is on the span, from rest at τ = 0.
fn forced(beam: &Beam, speed: f64, force: f64, n: usize, tau: f64) -> (f64, f64) {
    let amplitude = -force / beam.modal_mass();
    let w = beam.circular_frequency(n);
    let big_omega = n as f64 * std::f64::consts::PI * speed / beam.length;
    let zeta = beam.damping_ratio;
    if zeta == 0.0 {
        // Frýba (1.29) rewritten so that it stays exact at and near resonance Ω = ω:
        // q = A/(ω+Ω) [sin ωτ/ω − τ cos((ω+Ω)τ/2) sinc((ω−Ω)τ/2)].
        let half_sum = 0.5 * (w + big_omega) * tau;
        let s = sinc(0.5 * (w - big_omega) * tau);
        let q = amplitude / (w + big_omega) * ((w * tau).sin() / w - tau * half_sum.cos() * s);
        let v = amplitude * big_omega / (w + big_omega) * tau * half_sum.sin() * s;
        return (q, v);
    }
    // Steady state plus the damped transient that starts the motion from rest.
    let detuning = w * w - big_omega * big_omega;
    let cross = 2.0 * zeta * w * big_omega;
    let denominator = detuning * detuning + cross * cross;
    let (so, co) = (big_omega * tau).sin_cos();
    let q_p = amplitude * (detuning * so - cross * co) / denominator;
    let v_p = amplitude * big_omega * (detuning * co + cross * so) / denominator;
    let wd = w * (1.0 - zeta * zeta).sqrt();
    let c1 = amplitude * cross / denominator;
    let c2 = (zeta * w * c1 - amplitude * big_omega * detuning / denominator) / wd;
    let decay = (-zeta * w * tau).exp();
    let (sd, cd) = (wd * tau).sin_cos();
    let q_h = decay * (c1 * cd + c2 * sd);
    let v_h = decay * ((-zeta * w * c1 + wd * c2) * cd - (zeta * w * c2 + wd * c1) * sd);
    (q_p + q_h, v_p + v_h)
}

/// Free damped vibration of mode n for a time s from (q0, v0).
fn free(beam: &Beam, n: usize, q0: f64, v0: f64, s: f64) -> (f64, f64) {
    let w = beam.circular_frequency(n);
    let zeta = beam.damping_ratio;
    let wd = w * (1.0 - zeta * zeta).sqrt();
    let decay = (-zeta * w * s).exp();
    let (sd, cd) = (wd * s).sin_cos();
    let q = decay * (q0 * cd + (v0 + zeta * w * q0) / wd * sd);
    let v = decay * (v0 * cd - (w * w * q0 + zeta * w * v0) / wd * sd);
    (q, v)
}

/// Deflection w(x, t) under any number of moving forces, summed over the beam's modes (superposition).
pub fn deflection(beam: &Beam, speed: f64, loads: &[MovingForce], x: f64, t: f64) -> f64 {
    (1..=beam.modes)
        .map(|n| {
            let q: f64 = loads.iter().map(|p| modal_response(beam, speed, p, n, t).0).sum();
            q * beam.mode_shape(n, x)
        })
        .sum()
}

/// Frýba's speed parameter α = v / (2 f₁ L) (eq. 1.26): the ratio of the forcing frequency πv/L to ω₁.
pub fn speed_parameter(beam: &Beam, speed: f64) -> f64 {
    speed / (2.0 * beam.natural_frequency(1) * beam.length)
}

/// The speed for a given α.
pub fn speed_for_parameter(beam: &Beam, alpha: f64) -> f64 {
    alpha * 2.0 * beam.natural_frequency(1) * beam.length
}

#[cfg(test)]
mod tests {
    use super::*;

    fn beam(zeta: f64) -> Beam {
        Beam {
            table: None,
            length: 25.0,
            bending_stiffness: 8.323e9,
            mass_per_length: 2303.0,
            damping_ratio: zeta,
            modes: 1,
        }
    }

    /// At resonance the undamped formula reaches the textbook limit A/(2ω²)(sin ωτ − ωτ cos ωτ).
    #[test]
    fn resonance_limit() {
        let b = beam(0.0);
        let v = speed_for_parameter(&b, 1.0);
        let p = MovingForce { offset: 0.0, force: 1e5 };
        let w = b.circular_frequency(1);
        let tau = 0.6 * b.length / v;
        let a = -1e5 / b.modal_mass();
        let expected = a / (2.0 * w * w) * ((w * tau).sin() - w * tau * (w * tau).cos());
        let (q, _) = modal_response(&b, v, &p, 1, tau);
        assert!((q - expected).abs() < 1e-12 * expected.abs(), "{q} vs {expected}");
    }

    /// The rate is the derivative of the displacement (central difference), damped and undamped,
    /// during and after the crossing.
    #[test]
    fn rate_is_the_derivative() {
        for zeta in [0.0, 0.03] {
            let b = beam(zeta);
            let v = speed_for_parameter(&b, 0.4);
            let p = MovingForce { offset: 2.0, force: 1e5 };
            for t in [0.3, 0.5, 1.2] {
                let h = 1e-6;
                let (qp, _) = modal_response(&b, v, &p, 1, t + h);
                let (qm, _) = modal_response(&b, v, &p, 1, t - h);
                let (_, rate) = modal_response(&b, v, &p, 1, t);
                assert!(((qp - qm) / (2.0 * h) - rate).abs() < 1e-6 * rate.abs().max(1e-6));
            }
        }
    }

    /// A very light damping changes the undamped result only a little: the two branches agree.
    #[test]
    fn damped_branch_tends_to_undamped() {
        let v = speed_for_parameter(&beam(0.0), 0.3);
        let p = MovingForce { offset: 0.0, force: 1e5 };
        let (q0, _) = modal_response(&beam(0.0), v, &p, 1, 0.7);
        let (q1, _) = modal_response(&beam(1e-7), v, &p, 1, 0.7);
        assert!((q0 - q1).abs() < 1e-5 * q0.abs());
    }
}
