//! The verdicts: the codes' and standards' scales for a measure.

/// The label of the first band whose upper bound the value is below (`inclusive`: not above), else
/// `beyond`.
fn band(value: f64, bands: &[(f64, &'static str)], inclusive: bool, beyond: &'static str) -> &'static str {
    let within = |bound: f64| if inclusive { value <= bound } else { value < bound };
    bands.iter().find(|(bound, _)| within(*bound)).map_or(beyond, |(_, label)| label)
}

/// EN 1990:2002+A1 Annex A2, Table A2.9: the level of comfort for a peak vertical body acceleration
/// b_v (m/s²): very good ≤ 1.0, good ≤ 1.3, acceptable ≤ 2.0, else not acceptable.
pub fn eurocode_level(peak_body_acceleration: f64) -> &'static str {
    band(peak_body_acceleration, &[(1.0, "very good"), (1.3, "good"), (2.0, "acceptable")], true, "not acceptable")
}

/// EN 1990 Annex A2, A2.4.4.2.1(4): the peak deck acceleration allowed, m/s² (3.5 on ballasted
/// track, 5 on direct fastening), for frequencies up to the greater of 30 Hz, 1.5 n₀ and n₂.
pub fn deck_acceleration_limit(ballasted: bool) -> f64 {
    if ballasted { 3.5 } else { 5.0 }
}

/// ISO 2631-1:1997 C.2.3 (thesis Table P.1): likely reactions to a weighted RMS acceleration in
/// public transport. The standard's bands overlap (0.5–1 and 0.8–1.6, …); this gives the band whose
/// upper end the value does not exceed: < 0.315 not uncomfortable, < 0.63 a little uncomfortable,
/// < 1 fairly uncomfortable, < 1.6 uncomfortable, < 2.5 very uncomfortable, else extremely.
pub fn iso2631_perception(weighted_rms: f64) -> &'static str {
    let bands = [
        (0.315, "not uncomfortable"),
        (0.63, "a little uncomfortable"),
        (1.0, "fairly uncomfortable"),
        (1.6, "uncomfortable"),
        (2.5, "very uncomfortable"),
    ];
    band(weighted_rms, &bands, false, "extremely uncomfortable")
}

/// EN 12299:2009 Table 8 (thesis Table P.2): the mean comfort index N_MV: < 1.5 very comfortable,
/// < 2.5 comfortable, < 3.5 medium, < 4.5 uncomfortable, else very uncomfortable.
pub fn en12299_mean_comfort(n_mv: f64) -> &'static str {
    let bands = [(1.5, "very comfortable"), (2.5, "comfortable"), (3.5, "medium"), (4.5, "uncomfortable")];
    band(n_mv, &bands, false, "very uncomfortable")
}

/// EN 12299:2009 Table 9 (thesis Table P.3), preliminary: the continuous comfort Cc_z(t), m/s²:
/// < 0.20 very comfortable, < 0.30 comfortable, < 0.40 medium, else less comfortable.
pub fn en12299_continuous_comfort(cc: f64) -> &'static str {
    band(cc, &[(0.20, "very comfortable"), (0.30, "comfortable"), (0.40, "medium")], false, "less comfortable")
}
