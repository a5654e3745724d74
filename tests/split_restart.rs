//! Invariant (issue 12, item 3): a run of either FMU split by a serialized FMU state and restarted
//! in a fresh instance gives the same numbers, bit for bit. Random scenarios (the beam with 1-DOF
//! masses, the VIRM-6 as 2-DOF bogies or coaches on the beam, the 2D arch by modal superposition or
//! HHT-α), random smooth inputs and a random split, through the FMI entry points the shared
//! libraries export (fmi2GetFMUstate, fmi2SerializeFMUstate, fmi2DeSerializeFMUstate,
//! fmi2SetFMUstate); 64 cases each (`PROPTEST_CASES` for more).

mod common;

use std::ffi::c_char;

use proptest::prelude::*;
use vbi_bridge_model::BridgeFmu;
use vbi_fmi2::Model;
use vbi_fmi2::entry;
use vbi_fmi2::ffi::{Fmi2Component, Fmi2Status};
use vehicle::VehicleFmu;

const STEP: f64 = 1e-3;

fn cases() -> ProptestConfig {
    common::proptest_config(64)
}

/// The scenario texts the cases draw from.
fn config(which: usize, speed: f64) -> String {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/");
    let read = |f: &str| std::fs::read_to_string(format!("{dir}{f}")).unwrap();
    let text = match which {
        0 => read("thesis-k2-two-25m.toml"),
        1 => read("virm6-coach-25m.toml").replace("model = \"coach\"", "model = \"2dof\""),
        2 => read("virm6-coach-25m.toml"),
        3 => read("virm6-1dof-arch2d.toml"),
        _ => read("virm6-1dof-arch2d.toml").replace("max_frequency = 30.0", "integrator = \"hht\""),
    };
    // The speed as given (the FMUs take it as a parameter; the inputs below move the contacts).
    let text = text.replace("speed_kmh = 125.0", &format!("speed = {speed}"));
    text.replace("speed = 27.78", &format!("speed = {speed}"))
}

/// An initialized instance of M for `config`.
fn instance<M: Model>(config: &str) -> Fmi2Component {
    common::initialized_instance::<M>(config)
}

/// The value references of M's variables of a causality: inputs or outputs.
fn references<M: Model>(config: &str, inputs: bool) -> Vec<(u32, String)> {
    let model = M::from_config(config).unwrap();
    model
        .variables()
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == if inputs { vbi_fmi2::Causality::Input } else { vbi_fmi2::Causality::Output })
        .map(|(k, v)| (k as u32, v.name.clone()))
        .collect()
}

/// Input i at step k: a contact moving at `speed` (positions), else a smooth random signal.
fn input(name: &str, i: usize, k: usize, speed: f64, amplitude: f64, offsets: &[f64]) -> f64 {
    let t = k as f64 * STEP;
    if name.ends_with(".x") {
        return speed * t - offsets.get(i / 2).copied().unwrap_or(0.0);
    }
    let scale = if name.ends_with(".force") {
        1e5
    } else if name.ends_with(".u") {
        1e-3
    } else if name.ends_with(".v") {
        1e-2
    } else {
        1e-1
    };
    scale * amplitude * ((7.0 + i as f64) * t).sin()
}

/// Steps `c` from step `from` to `to`, setting the inputs first; the outputs before each step.
fn run<M: Model>(c: Fmi2Component, config: &str, from: usize, to: usize, speed: f64, amplitude: f64) -> Vec<Vec<f64>> {
    let (ins, outs) = (references::<M>(config, true), references::<M>(config, false));
    let offsets = vbi_scenario::Scenario::parse(config, "case.toml").unwrap().contact_offsets();
    let out_vrs: Vec<u32> = outs.iter().map(|o| o.0).collect();
    (from..to)
        .map(|k| {
            for (i, (vr, name)) in ins.iter().enumerate() {
                let v = input(name, i, k, speed, amplitude, &offsets);
                assert_eq!(unsafe { entry::set_real::<M>(c, vr, 1, &v) }, Fmi2Status::Ok);
            }
            let mut values = vec![0.0; out_vrs.len()];
            assert_eq!(
                unsafe { entry::get_real::<M>(c, out_vrs.as_ptr(), out_vrs.len(), values.as_mut_ptr()) },
                Fmi2Status::Ok
            );
            assert_eq!(entry::do_step::<M>(c, k as f64 * STEP, STEP), Fmi2Status::Ok);
            values
        })
        .collect()
}

/// The state of `c` serialized, restored into a fresh instance.
fn moved_to_a_fresh_instance<M: Model>(c: Fmi2Component, config: &str) -> Fmi2Component {
    let bytes: Vec<c_char> = common::serialized_state::<M>(c).into_iter().map(|b| b as c_char).collect();
    let fresh = instance::<M>(config);
    unsafe {
        let mut restored = std::ptr::null_mut();
        assert_eq!(
            entry::deserialize_fmu_state::<M>(fresh, bytes.as_ptr(), bytes.len(), &mut restored),
            Fmi2Status::Ok
        );
        assert_eq!(entry::set_fmu_state::<M>(fresh, restored), Fmi2Status::Ok);
        entry::free_fmu_state::<M>(fresh, &mut restored);
    }
    fresh
}

fn split_and_restarted<M: Model>(which: usize, speed: f64, amplitude: f64, split: usize) -> Result<(), TestCaseError> {
    let config = config(which, speed);
    let steps = 400;
    let straight = instance::<M>(&config);
    let whole = run::<M>(straight, &config, 0, steps, speed, amplitude);
    let first = instance::<M>(&config);
    run::<M>(first, &config, 0, split, speed, amplitude);
    let second = moved_to_a_fresh_instance::<M>(first, &config);
    let rest = run::<M>(second, &config, split, steps, speed, amplitude);
    for (k, (a, b)) in whole[split..].iter().zip(&rest).enumerate() {
        for (j, (x, y)) in a.iter().zip(b).enumerate() {
            prop_assert_eq!(
                x.to_bits(),
                y.to_bits(),
                "{} case {}: output {} at step {}: {} straight, {} restarted",
                M::IDENTIFIER,
                which % 5,
                j,
                split + k,
                x,
                y
            );
        }
    }
    unsafe {
        for c in [straight, first, second] {
            entry::free_instance::<M>(c);
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(cases())]

    #[test]
    fn the_bridge_restarted_from_a_serialized_state_gives_the_same_bits(
        which in 0usize..5, speed in 10.0..60.0f64, amplitude in 0.2..1.0f64, split in 1usize..399,
    ) {
        split_and_restarted::<BridgeFmu>(which, speed, amplitude, split)?;
    }

    #[test]
    fn the_vehicle_restarted_from_a_serialized_state_gives_the_same_bits(
        which in 0usize..5, speed in 10.0..60.0f64, amplitude in 0.2..1.0f64, split in 1usize..399,
    ) {
        split_and_restarted::<VehicleFmu>(which, speed, amplitude, split)?;
    }
}
