//! Frequency weightings of whole-body vibration as the standards define them: analog transfer
//! functions of band limiting, acceleration–velocity transition and upward step (ISO 2631-1:1997
//! Annex A, Table A.2; ISO 8041:2005 Table 3), applied to sampled signals exactly in the frequency
//! domain (each FFT bin multiplied by H(j2πf)), so there is no frequency warping to correct.

use std::f64::consts::{FRAC_1_SQRT_2, PI};

use rustfft::FftPlannerScalar;
use rustfft::num_complex::Complex64;

/// The parameters of one weighting (frequencies in Hz; `f3 = None` for no a-v transition and
/// `f5 = None` for no upward step).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Weighting {
    /// Name for reports.
    pub name: &'static str,
    /// Band limiting: high pass at f1, low pass at f2 (second order, Q = 1/√2).
    pub f1: f64,
    /// Low-pass corner.
    pub f2: f64,
    /// a-v transition: zero at f3, pole pair at f4 with quality Q4.
    pub f3: Option<f64>,
    /// Pole pair of the a-v transition.
    pub f4: f64,
    /// Its quality.
    pub q4: f64,
    /// Upward step: zero pair at f5 (quality Q5), pole pair at f6 (quality Q6).
    pub f5: Option<f64>,
    /// Its quality.
    pub q5: f64,
    /// Pole pair of the upward step.
    pub f6: f64,
    /// Its quality.
    pub q6: f64,
    /// Gain K.
    pub gain: f64,
}

/// Wk, vertical, seated (ISO 2631-1:1997 Table A.2; ISO 8041:2005 Table 3).
pub const WK: Weighting = Weighting {
    name: "Wk (ISO 2631-1)",
    f1: 0.4,
    f2: 100.0,
    f3: Some(12.5),
    f4: 12.5,
    q4: 0.63,
    f5: Some(2.37),
    q5: 0.91,
    f6: 3.35,
    q6: 0.91,
    gain: 1.0,
};

/// Wb, vertical, for railway vehicles (ISO 2631-4:2001 Table A.1, with Q1 exact as ISO 8041:2005
/// Table 3 states it; the weighting ISO 2631-1 names for rail passengers).
pub const WB_ISO: Weighting = Weighting {
    name: "Wb (ISO 2631-4)",
    f1: 0.4,
    f2: 100.0,
    f3: Some(16.0),
    f4: 16.0,
    q4: 0.55,
    f5: Some(2.5),
    q5: 0.9,
    f6: 4.0,
    q6: 0.95,
    gain: 1.024,
};

/// Wb of EN 12299:2009 Annex C, which the thesis (App. P.3.3) says differs from ISO 2631-4's.
/// EN 12299 itself could not be read here: these are its parameters as the secondary literature
/// cites them (those of ENV 12299:1999), and the EN 12299 figures built on them are provisional
/// until checked against the standard.
pub const WB_EN12299: Weighting = Weighting {
    name: "Wb (EN 12299, provisional)",
    f1: 0.4,
    f2: 100.0,
    f3: Some(16.0),
    f4: 16.0,
    q4: 0.63,
    f5: Some(2.5),
    q5: 0.8,
    f6: 4.0,
    q6: 0.8,
    gain: 1.0,
};

impl Weighting {
    /// H(j2πf), the product of the four factors times K (ISO 2631-1 eqs. A.1–A.5).
    pub fn response(&self, f: f64) -> Complex64 {
        let s = Complex64::new(0.0, 2.0 * PI * f);
        let w = |f: f64| 2.0 * PI * f;
        let (w1, w2) = (w(self.f1), w(self.f2));
        let high = s * s / (s * s + s * w1 / FRAC_1_SQRT_2 + w1 * w1);
        let low = w2 * w2 / (s * s + s * w2 / FRAC_1_SQRT_2 + w2 * w2);
        let transition = match self.f3 {
            Some(f3) => {
                let (w3, w4) = (w(f3), w(self.f4));
                (1.0 + s / w3) / (1.0 + s / (self.q4 * w4) + s * s / (w4 * w4))
            }
            None => Complex64::new(1.0, 0.0),
        };
        let step = match self.f5 {
            Some(f5) => {
                let (w5, w6) = (w(f5), w(self.f6));
                (s * s + s * w5 / self.q5 + w5 * w5) / (s * s + s * w6 / self.q6 + w6 * w6)
            }
            None => Complex64::new(1.0, 0.0),
        };
        self.gain * high * low * transition * step
    }

    /// |H(j2πf)|.
    pub fn magnitude(&self, f: f64) -> f64 {
        self.response(f).norm()
    }

    /// The weighted signal of samples `a` at interval `dt` (s): the analog filter's response from
    /// rest, computed by one FFT of the signal padded with zeros (at least 20 s of them, so that the
    /// 0.4 Hz band limit's tail does not wrap round onto the start), H applied to every bin.
    pub fn apply(&self, a: &[f64], dt: f64) -> Vec<f64> {
        if a.is_empty() {
            return vec![];
        }
        let pad = (20.0 / dt).ceil() as usize;
        let n = (a.len() + pad).next_power_of_two();
        let mut x: Vec<Complex64> = a.iter().map(|&v| Complex64::new(v, 0.0)).collect();
        x.resize(n, Complex64::new(0.0, 0.0));
        // The scalar planner: the same bits on every machine (the SIMD ones choose by the CPU); one
        // per thread, so that its plans (and their twiddles) serve every record of a length.
        thread_local! {
            static PLANNER: std::cell::RefCell<FftPlannerScalar<f64>> = std::cell::RefCell::new(FftPlannerScalar::new());
        }
        let (forward, inverse) = PLANNER.with(|p| {
            let mut p = p.borrow_mut();
            (p.plan_fft_forward(n), p.plan_fft_inverse(n))
        });
        forward.process(&mut x);
        let df = 1.0 / (n as f64 * dt);
        let half: Vec<Complex64> = (0..=n / 2).map(|k| self.response(k as f64 * df)).collect();
        for (k, bin) in x.iter_mut().enumerate() {
            // Bins above n/2 are the negative frequencies: H(−jω) = conj H(jω) keeps the result real.
            *bin *= if k <= n / 2 { half[k] } else { half[n - k].conj() };
        }
        inverse.process(&mut x);
        x.iter().take(a.len()).map(|c| c.re / n as f64).collect()
    }
}
