//! vbi-comfort: passenger comfort from vertical accelerations, per the codes and standards, and the
//! spectra that show why.
//!
//! - [`weighting`]: Wb and Wk as the standards' analog filters, applied exactly in the frequency domain;
//! - [`measures`]: RMS, running RMS and MTVV, VDV, crest factor, 5-s RMS values and percentiles;
//! - [`scales`]: EN 1990 A2 (Table A2.9), ISO 2631-1 (C.2.3) and EN 12299 (Tables 8 and 9) verdicts;
//! - [`spectrum`]: amplitude spectra, Welch PSD, resampling of uneven samples;
//! - [`assess`]: all of them for one record, as `vbi comfort` reports them.

#![warn(missing_docs)]

pub mod measures;
pub mod scales;
pub mod spectrum;
pub mod weighting;

use serde::Serialize;

/// The most samples a record may have (70 min at 1 kHz): the weighting's FFT holds twice as many.
pub const MAX_SAMPLES: usize = 1 << 22;

/// The shortest sampling interval taken, s (100 kHz; the weightings end at 100 Hz, so a finer record
/// only costs memory: resample it).
pub const MIN_INTERVAL: f64 = 1e-5;

/// The longest sampling interval taken, s (20 Hz: its Nyquist frequency, 10 Hz, lies above the 4–8 Hz
/// band where ISO 2631-1's Wb and Wk weigh most; a coarser record would rate as comfortable what it
/// cannot resolve).
pub const MAX_INTERVAL: f64 = 0.05;

/// Every measure of one vertical acceleration record, SI units (m/s², VDV m/s^1.75).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Assessment {
    /// Peak |a|, unweighted (the Eurocode's b_v).
    pub peak: f64,
    /// RMS, unweighted.
    pub rms: f64,
    /// RMS of the Wb-weighted acceleration (ISO 2631-4).
    pub wb_rms: f64,
    /// RMS of the Wk-weighted acceleration (ISO 2631-1).
    pub wk_rms: f64,
    /// Vibration dose value of the Wb-weighted acceleration.
    pub vdv: f64,
    /// Maximum transient vibration value (1-s running RMS) of the Wb-weighted acceleration.
    pub mtvv: f64,
    /// Peak / RMS of the Wb-weighted acceleration.
    pub crest_factor: f64,
    /// RMS of the EN 12299 Wb-weighted acceleration (provisional parameters, see
    /// [`weighting::WB_EN12299`]).
    pub en12299_wb_rms: f64,
    /// 95th percentile of its 5-s RMS values, a_ZP95.
    pub en12299_p95: f64,
    /// Its vertical mean comfort index N_MV,z = 6 a_ZP95 (EN 12299 eq. for the Standard Method,
    /// thesis eq. P.2; the lateral and longitudinal parts are not simulated).
    pub en12299_n_mv: f64,
    /// The largest 5-s running RMS, the peak of the continuous comfort Cc_z(t).
    pub en12299_cc_max: f64,
    /// EN 1990 A2 Table A2.9 for the peak.
    pub eurocode_level: &'static str,
    /// ISO 2631-1 C.2.3 for the Wb RMS.
    pub iso2631_perception: &'static str,
    /// EN 12299 Table 8 for N_MV,z.
    pub en12299_comfort: &'static str,
    /// Duration, s.
    pub duration: f64,
    /// Sampling interval, s.
    pub dt: f64,
}

/// The largest acceleration a record may hold, m/s² (100 g: far beyond any vehicle body's, so a
/// record beyond it is of another quantity, or in other units).
pub const MAX_ACCELERATION: f64 = 1e3;

/// All measures of the acceleration samples `a` at interval `dt`. Refused: fewer than two samples,
/// an interval that is not a positive number, a sample that is not finite or beyond
/// [`MAX_ACCELERATION`].
pub fn assess(a: &[f64], dt: f64) -> Result<Assessment, String> {
    if a.len() < 2 {
        return Err(format!("{} samples: need two or more", a.len()));
    }
    if !(dt > 0.0 && dt.is_finite()) {
        return Err(format!("the sampling interval {dt} s is not a positive number"));
    }
    if dt > MAX_INTERVAL {
        return Err(format!(
            "sampled every {dt:e} s: comfort needs a sample at least every {MAX_INTERVAL} s (20 Hz) to resolve the 4–8 Hz band the weightings weigh most"
        ));
    }
    if dt < MIN_INTERVAL || a.len() > MAX_SAMPLES {
        return Err(format!(
            "{} samples every {dt:e} s: at most {MAX_SAMPLES} samples, at most every {MIN_INTERVAL:e} s (resample first)",
            a.len()
        ));
    }
    if let Some(k) = a.iter().position(|v| !v.is_finite()) {
        return Err(format!("sample {} is {}, not a finite number", k + 1, a[k]));
    }
    if let Some(k) = a.iter().position(|v| v.abs() > MAX_ACCELERATION) {
        return Err(format!(
            "sample {} is {:e} m/s², beyond {MAX_ACCELERATION} m/s² (100 g): not a vehicle's acceleration (another quantity, or other units?)",
            k + 1,
            a[k]
        ));
    }
    let wb = weighting::WB_ISO.apply(a, dt);
    let wk = weighting::WK.apply(a, dt);
    let en = weighting::WB_EN12299.apply(a, dt);
    let p95 = measures::percentile(&measures::block_rms(&en, dt, 5.0), 95.0);
    let n_mv = 6.0 * p95;
    let peak = measures::peak(a);
    let wb_rms = measures::rms(&wb);
    Ok(Assessment {
        peak,
        rms: measures::rms(a),
        wb_rms,
        wk_rms: measures::rms(&wk),
        vdv: measures::vdv(&wb, dt),
        mtvv: measures::mtvv(&wb, dt),
        crest_factor: measures::crest_factor(&wb),
        en12299_wb_rms: measures::rms(&en),
        en12299_p95: p95,
        en12299_n_mv: n_mv,
        en12299_cc_max: measures::running_rms(&en, dt, 5.0).into_iter().fold(0.0, f64::max),
        eurocode_level: scales::eurocode_level(peak),
        iso2631_perception: scales::iso2631_perception(wb_rms),
        en12299_comfort: scales::en12299_mean_comfort(n_mv),
        duration: (a.len() - 1) as f64 * dt,
        dt,
    })
}
