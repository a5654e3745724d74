//! The reference against the thesis author's Matlab results (../shared/reference-data/komen2016).
//!
//! His ode45 ran at its default tolerance (RelTol 1e-3, AbsTol 1e-6) and his scripts have two slips
//! (see `matlab_scripts`). The replica of the scripts, integrated tightly, tells the two apart.

use vbi_verification::matlab_comparison::{RunComparison, compare_run, thesis_runs};

fn comparisons() -> Vec<RunComparison> {
    thesis_runs().iter().map(|(run, crossing)| compare_run(run, crossing).expect("published data")).collect()
}

/// All seven published runs are found and compared.
#[test]
fn every_published_run_is_compared() {
    assert_eq!(comparisons().len(), 7);
}

/// One mass (App. E.1): midspan peak within 0.5 %, the whole series within 1 % of the peak (RMS).
#[test]
fn single_mass_midspan_matches() {
    for c in comparisons().iter().filter(|c| c.run.contains("nv_1")) {
        assert!(c.midspan.peak_error.abs() < 0.005, "{}: peak off by {:.3e}", c.run, c.midspan.peak_error);
        assert!(c.midspan.rms_error < 0.01, "{}: RMS {:.3e}", c.run, c.midspan.rms_error);
    }
}

/// One mass: while it is on the span its displacement matches to 0.1 %; after it has left, the
/// script keeps it coupled to the vibrating beam (no θ in B1), so over the whole run the reference is
/// off by more than 1 %, while the replica, slip included, matches to 0.1 %: the difference is the slip,
/// not ode45's tolerance.
#[test]
fn single_mass_vehicle_difference_is_the_scripts_slip() {
    for c in comparisons().iter().filter(|c| c.run.contains("nv_1")) {
        let (on, all, replica) =
            (c.vehicles_on_span[0].rms_error, c.vehicles[0].rms_error, c.replica_vehicles[0].rms_error);
        assert!(on < 1e-3, "{}: on the span {on:.3e}", c.run);
        assert!(all > 0.01, "{}: whole run only {all:.3e}: the slip should show", c.run);
        assert!(replica < 1e-3, "{}: replica {replica:.3e}", c.run);
    }
}

/// Two masses (App. E.2, K.2): midspan and both masses within 2 % of the peak, and the replica of the
/// scripts (A4 with the second mass's position) closer to the published masses than the reference.
#[test]
fn two_masses_match_within_two_percent() {
    for c in comparisons().iter().filter(|c| c.run.contains("nv_2")) {
        assert!(c.midspan.peak_error.abs() < 0.02, "{}: peak {:.3e}", c.run, c.midspan.peak_error);
        assert!(c.midspan.rms_error < 0.02, "{}: RMS {:.3e}", c.run, c.midspan.rms_error);
        for (r, (ours, replica)) in c.vehicles.iter().zip(&c.replica_vehicles).enumerate() {
            assert!(ours.peak_error.abs() < 0.02 && ours.rms_error < 0.02, "{} mass {}: {ours:?}", c.run, r + 1);
            assert!(replica.rms_error < ours.rms_error, "{} mass {}: replica {replica:?} vs {ours:?}", c.run, r + 1);
        }
    }
}
