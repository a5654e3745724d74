//! The vehicles of a train as data: bogies (frame, wheelsets, primary and secondary suspension) and
//! coaches (body mass and pitch inertia over two bogies), and the thesis's VIRM-6 preset
//! (App. C.2–C.3, Table C.3, Fig. C.4; positions and masses of the APDL listings in App. L.4).

use crate::file::{Scenario, TrainModel};

/// A spring and a viscous damper in parallel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Suspension {
    /// Stiffness, N/m.
    pub stiffness: f64,
    /// Damping, N s/m.
    pub damping: f64,
}

/// A bogie (thesis Fig. C.6): a frame on the primary suspension over its wheelsets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bogie {
    /// Distance of its contact behind the first contact of the train, m.
    pub offset: f64,
    /// Frame mass m_f, kg.
    pub frame_mass: f64,
    /// Frame pitch inertia, kg m² (m_f [`FRAME_GYRATION_SQUARED`]; the thesis's models do not pitch
    /// their bogies).
    pub frame_pitch_inertia: f64,
    /// Mass of its wheelsets m_w (unsprung: they follow the rail), kg.
    pub wheelset_mass: f64,
    /// Equivalent primary suspension (wheelsets to frame, eqs. C.1–C.2, C.8–C.9).
    pub primary: Suspension,
    /// Equivalent secondary suspension (frame to body, eqs. C.3, C.10–C.11).
    pub secondary: Suspension,
    /// Whether it is a motor bogie (informative).
    pub motor: bool,
}

/// A coach on two bogies (thesis Fig. C.8).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coach {
    /// Car body mass m_v, kg.
    pub body_mass: f64,
    /// Pitch moment of inertia I_v, kg m² (eqs. C.41–C.42).
    pub pitch_inertia: f64,
    /// Front and rear bogie; the body's centre is midway between them.
    pub bogies: [Bogie; 2],
}

/// A train of coaches.
#[derive(Clone, Debug, PartialEq)]
pub struct Consist {
    /// Front to rear.
    pub coaches: Vec<Coach>,
}

impl Consist {
    /// Bogies front to rear.
    pub fn bogies(&self) -> impl Iterator<Item = &Bogie> {
        self.coaches.iter().flat_map(|c| c.bogies.iter())
    }
}

/// 25 % of critical damping, c = 0.25 · 2 √(k m) (thesis eqs. C.4–C.11).
fn quarter_critical(stiffness: f64, mass: f64) -> f64 {
    0.25 * 2.0 * (stiffness * mass).sqrt()
}

/// The RMO 9000 motor and trailer bogies of Table C.3, at `offset`, with the damping of C.8–C.11
/// (computed from the stiffness and the masses: 103 804, 64 996, 81 670 and 75 829 N s/m).
fn bogie(offset: f64, motor: bool) -> Bogie {
    let (frame_mass, wheelset_mass, kp) =
        if motor { (8620.0, 2.0 * 1200.0, 5.0e6) } else { (4970.0, 2.0 * 1700.0, 3.4e6) };
    let ks = 920_000.0;
    // C.10–C.11 use the half coach mass of the motor coach for the motor bogie and of the trailer coach
    // for the trailer bogie.
    let half_body = if motor { 0.5 * 58_000.0 } else { 0.5 * 50_000.0 };
    Bogie {
        offset,
        frame_mass,
        frame_pitch_inertia: frame_mass * FRAME_GYRATION_SQUARED,
        wheelset_mass,
        primary: Suspension { stiffness: kp, damping: quarter_critical(kp, frame_mass) },
        secondary: Suspension { stiffness: ks, damping: quarter_critical(ks, half_body) },
        motor,
    }
}

/// The 6-coach VIRM of Fig. C.4: coaches 1, 3, 6 are motor coaches (51 500 kg, I = 3 091 341 kg m²),
/// the rest trailers (43 500 kg, 2 611 133 kg m²); bogies 2, 6 and 11 are motor bogies. Bogies 20 m
/// apart within a coach and 3.55 + 3.05 m between coaches (APDL listings L.4.1–L.4.3, bog_x).
pub fn virm6() -> Consist {
    let motor_coach = [true, false, true, false, false, true];
    let motor_bogie = |i: usize| matches!(i, 2 | 6 | 11);
    let mut offset = 0.0;
    let mut coaches = Vec::new();
    for (c, motor) in motor_coach.iter().enumerate() {
        let front = bogie(offset, motor_bogie(2 * c + 1));
        let rear = bogie(offset + 20.0, motor_bogie(2 * c + 2));
        offset += 20.0 + 3.55 + 3.05;
        let (body_mass, pitch_inertia) = if *motor { (51_500.0, 3_091_341.0) } else { (43_500.0, 2_611_133.0) };
        coaches.push(Coach { body_mass, pitch_inertia, bogies: [front, rear] });
    }
    Consist { coaches }
}

/// The VIRM's wheelbase, m. The thesis gives none; 2.5 m is the wheelbase of the usual European
/// passenger-coach bogie (the Manchester benchmark coach's is 2.56 m: Iwnicki, The Manchester
/// Benchmarks for Rail Vehicle Simulation, Veh. Syst. Dyn. 30 (1998), Table 1).
pub const VIRM_WHEELBASE: f64 = 2.5;

/// A bogie frame's pitch inertia per unit of its mass, m² (its radius of gyration squared): the
/// Manchester benchmark's frame, 1476 kg m² for 2615 kg (Iwnicki 1998, Table 1), for want of the
/// VIRM's (the thesis gives none). The motor frame (8620 kg) then has 4865 kg m², the trailer
/// (4970 kg) 2805 kg m².
pub const FRAME_GYRATION_SQUARED: f64 = 1476.0 / 2615.0;

/// The names of the built-in presets.
pub const PRESETS: &[&str] = &["virm6"];

impl Scenario {
    /// The preset's consist, if the train names one.
    pub fn consist(&self) -> Option<Consist> {
        match self.train.preset.as_deref() {
            Some("virm6") => Some(virm6()),
            _ => None,
        }
    }

    /// The number of wheel–rail contacts (one per bogie, per axle with `coach-axles`, or per
    /// explicit vehicle and moving force).
    pub fn contact_count(&self) -> usize {
        match self.consist() {
            Some(c) => c.bogies().count() * self.axles_per_bogie(),
            None => self.train.vehicle.len() + self.train.force.len(),
        }
    }

    /// The contacts per bogie: 2 with `coach-axles`, else 1.
    pub fn axles_per_bogie(&self) -> usize {
        if self.train.model == TrainModel::CoachAxles { 2 } else { 1 }
    }

    /// The wheelbase, m: `[train] wheelbase`, else [`VIRM_WHEELBASE`].
    pub fn wheelbase(&self) -> f64 {
        self.train.wheelbase.unwrap_or(VIRM_WHEELBASE)
    }

    /// The offsets of the contacts, in the order of [`Scenario::contact_count`]: per axle a bogie's
    /// front and rear axle, the front axle of the first bogie at 0 (its centre half a wheelbase
    /// behind).
    pub fn contact_offsets(&self) -> Vec<f64> {
        match self.consist() {
            Some(c) if self.axles_per_bogie() == 2 => {
                let w = self.wheelbase();
                c.bogies().flat_map(|b| [b.offset, b.offset + w]).collect()
            }
            Some(c) => c.bogies().map(|b| b.offset).collect(),
            None => {
                self.train.vehicle.iter().map(|v| v.offset).chain(self.train.force.iter().map(|f| f.offset)).collect()
            }
        }
    }

    /// The unsprung mass that follows the rail at each contact, kg: the wheelsets of a bogie (with its
    /// frame in the 1-DOF model, App. C.3.2), an explicit vehicle's `unsprung_mass`, 0 for a force.
    pub fn unsprung_masses(&self) -> Vec<f64> {
        match self.consist() {
            Some(c) => c
                .bogies()
                .flat_map(|b| match self.train.model {
                    TrainModel::OneDof => vec![b.frame_mass + b.wheelset_mass],
                    TrainModel::TwoDof | TrainModel::Coach => vec![b.wheelset_mass],
                    TrainModel::CoachAxles => vec![0.5 * b.wheelset_mass; 2],
                })
                .collect(),
            None => {
                self.train.vehicle.iter().map(|v| v.unsprung_mass).chain(self.train.force.iter().map(|_| 0.0)).collect()
            }
        }
    }

    /// A preset consist's static wheel loads, N, in the order of the contacts: per bogie the weight of
    /// half the body, the frame and the wheelsets (App. C), shared equally by its axles with
    /// `coach-axles`; none without a preset.
    pub fn static_bogie_loads(&self) -> Option<Vec<f64>> {
        let g = self.run.gravity;
        let c = self.consist()?;
        let axles = self.axles_per_bogie();
        Some(
            c.coaches
                .iter()
                .flat_map(|k| k.bogies.iter().map(move |b| g * (0.5 * k.body_mass + b.frame_mass + b.wheelset_mass)))
                .flat_map(|load| std::iter::repeat_n(load / axles as f64, axles))
                .collect(),
        )
    }

    /// Whether the vehicles are 1-DOF sprung masses (as the reference needs).
    pub fn is_one_dof(&self) -> bool {
        self.train.model == TrainModel::OneDof
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Table C.3: the equivalent damping values, rounded to 1 N s/m there (eq. C.8 prints 103 803.7
    /// for 0.25 · 415 210.8 = 103 802.7).
    #[test]
    fn damping_of_table_c3() {
        let m = bogie(0.0, true);
        let t = bogie(0.0, false);
        for (value, table) in [
            (m.primary.damping, 103_804.0),
            (t.primary.damping, 64_996.0),
            (m.secondary.damping, 81_670.0),
            (t.secondary.damping, 75_829.0),
        ] {
            assert!((value - table).abs() < 1.5, "{value} vs {table}");
        }
    }

    /// APDL bog_x: 0, −20, −26.6, …, −153 m; motor bogies 2, 6, 11.
    #[test]
    fn virm6_positions_and_motors() {
        let c = virm6();
        let offsets: Vec<f64> = c.bogies().map(|b| b.offset).collect();
        assert_eq!(offsets.len(), 12);
        assert!((offsets[11] - 153.0).abs() < 1e-9 && (offsets[2] - 26.6).abs() < 1e-9);
        let motors: Vec<usize> = c.bogies().enumerate().filter(|(_, b)| b.motor).map(|(i, _)| i + 1).collect();
        assert_eq!(motors, vec![2, 6, 11]);
        assert_eq!(c.coaches.iter().filter(|c| c.body_mass == 51_500.0).count(), 3);
    }
}
