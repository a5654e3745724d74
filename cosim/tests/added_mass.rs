//! The added-mass instability, in closed form: a body m₁ on a spring k gets the force of a rider m₂
//! that moves with it (F = −m₂ a), and gives the rider its acceleration (a = (−k x + F)/m₁). The loop
//! a → F → a has the interface Jacobian [[0, 1/m₁], [−m₂, 0]], of spectral radius √(m₂/m₁): an
//! explicit scheme that passes the loop from step to step is unstable exactly when m₂ > m₁. The
//! exact solution is x = x₀ cos(√(k/(m₁+m₂)) t). This is the mechanism of the VIRM's unsprung masses
//! on the bridge.

use nalgebra::DMatrix;
use vbi_cosim::observer::{Column, Observer, Recorder, StabilityGuard};
use vbi_cosim::scheme::{CouplingScheme, GaussSeidel, InterfaceJacobian, Jacobi};
use vbi_cosim::{Error, LinearSimulator, System, simulate};

const K: f64 = 100.0;
const M1: f64 = 1.0;
const X0: f64 = 0.1;

fn system(m2: f64) -> System {
    let body = LinearSimulator::new(
        "body",
        [
            DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -K / M1, 0.0]),
            DMatrix::from_row_slice(2, 1, &[0.0, 1.0 / M1]),
            DMatrix::from_row_slice(2, 2, &[1.0, 0.0, -K / M1, 0.0]),
            DMatrix::from_row_slice(2, 1, &[0.0, 1.0 / M1]),
        ],
        &[X0, 0.0],
        &["F"],
        &["x", "a"],
    )
    .unwrap();
    let rider = LinearSimulator::new(
        "rider",
        [DMatrix::zeros(1, 1), DMatrix::zeros(1, 1), DMatrix::zeros(1, 1), DMatrix::from_element(1, 1, -m2)],
        &[0.0],
        &["a"],
        &["F"],
    )
    .unwrap();
    let mut b = System::builder();
    b.add(body);
    b.add(rider);
    b.connect("body.a", "rider.a").connect("rider.F", "body.F");
    b.build().unwrap()
}

fn exact(m2: f64, t: f64) -> f64 {
    X0 * (t * (K / (M1 + m2)).sqrt()).cos()
}

/// max |x − exact| over 1 s, and the error if the run stopped.
fn error(m2: f64, scheme: &mut dyn CouplingScheme, h: f64, guard: bool) -> Result<f64, Error> {
    let mut sim = system(m2);
    let mut recorder = Recorder::in_memory(vec![Column::of(&sim, "body.x").unwrap()], 1);
    let mut stability = StabilityGuard::new(10, scheme.degree(), false);
    let mut observers: Vec<&mut dyn Observer> = vec![&mut recorder];
    if guard {
        observers.push(&mut stability);
    }
    simulate(&mut sim, scheme, h, 1.0, &mut observers, |_, _| {})?;
    Ok(recorder.rows().map(|r| (r[1] - exact(m2, r[0])).abs()).fold(0.0, f64::max))
}

#[test]
fn the_guard_measures_the_loop_gain_and_refuses_an_unstable_explicit_scheme() {
    match error(2.0, &mut Jacobi { degree: 0 }, 1e-3, true) {
        Err(e) => match e.root() {
            Error::Unstable { gain, through } => {
                assert!((gain - 2f64.sqrt()).abs() < 1e-9, "gain {gain}");
                assert!(through.contains("rider.a") && through.contains("body.F"), "{through}");
            }
            other => panic!("{other}"),
        },
        Ok(e) => panic!("accepted, error {e}"),
    }
    // Below the bound the guard lets it run, and Jacobi converges.
    let stable = error(0.5, &mut Jacobi { degree: 0 }, 1e-3, true).unwrap();
    assert!(stable < 0.02 * X0, "{stable}");
}

#[test]
fn without_the_guard_an_unstable_explicit_scheme_diverges_and_is_stopped() {
    for mut scheme in [Box::new(Jacobi { degree: 0 }) as Box<dyn CouplingScheme>, Box::new(GaussSeidel::two(1, 0))] {
        // √2 per step (Jacobi of degree 0) or 2 + √6 (Gauss–Seidel of degree 1): past 1e100 within the
        // second, or overflow.
        match error(2.0, scheme.as_mut(), 1e-3, false) {
            Err(e) => assert!(matches!(e.root(), Error::NonFinite { .. }), "{e}"),
            Ok(e) => assert!(e > 1e100, "{}: error {e}", scheme.name()),
        }
    }
}

#[test]
fn closing_the_interface_makes_explicit_schemes_stable_and_of_their_order() {
    let steps = [4e-3, 2e-3, 1e-3, 5e-4];
    for degree in 0..=2usize {
        for (jacobi, first) in [(true, 0), (false, 0), (false, 1)] {
            let errors: Vec<f64> = steps
                .iter()
                .map(|&h| {
                    let inner: Box<dyn CouplingScheme> =
                        if jacobi { Box::new(Jacobi { degree }) } else { Box::new(GaussSeidel::two(degree, first)) };
                    error(2.0, &mut InterfaceJacobian::new(inner), h, false).unwrap()
                })
                .collect();
            let p = (errors[0] / errors[3]).ln() / (steps[0] / steps[3]).ln();
            println!("jacobi {jacobi}, first {first}, degree {degree}: order {p:.2}, {errors:?}");
            assert!(
                (p - (degree + 1) as f64).abs() < 0.2,
                "jacobi {jacobi}, first {first}, degree {degree}: order {p:.2}, {errors:?}"
            );
            assert!(errors[2] < 0.05 * X0, "{errors:?}");
        }
    }
}
