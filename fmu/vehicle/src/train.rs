//! The vehicles of a scenario as linear units: 1-DOF sprung masses (thesis C.3.2), 2-DOF bogies
//! (C.3.1) and full coaches with bounce and pitch (C.3.3), or bare moving forces.

use serde::{Deserialize, Serialize};
use vbi_scenario::{Bogie, Scenario, TrainModel};

use crate::unit::{ContactSupport, LinearUnit, Link, Lower};

/// The kinds of unit, each with a fixed list of parameters.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Kind {
    /// A sprung mass over one contact: mass, stiffness, damping, unsprung mass.
    SprungMass,
    /// A 2-DOF bogie over one contact: body mass (half coach), frame mass, wheelset mass, primary
    /// stiffness and damping, secondary stiffness and damping.
    TwoDofBogie,
    /// A coach over two contacts: body mass, pitch inertia, half the bogie distance, then for each
    /// bogie frame mass, wheelset mass, primary stiffness and damping, secondary stiffness and damping.
    Coach,
    /// A coach over four axles (the standard vertical coach): body mass, pitch inertia, half the
    /// bogie distance, half the wheelbase, then for each bogie frame mass, frame pitch inertia,
    /// wheelset mass (both axles), primary stiffness and damping (both axles), secondary stiffness
    /// and damping.
    CoachAxles,
    /// A constant force: force.
    Force,
}

/// A unit: its kind, parameters and contacts.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct UnitSpec {
    /// Kind.
    pub kind: Kind,
    /// Parameter values, in the order of [`UnitSpec::parameter_names`].
    pub parameters: Vec<f64>,
    /// The train's contact indices (0-based) this unit rides on, front first.
    pub contacts: Vec<usize>,
    /// For coaches, the coach index (0-based).
    pub coach: Option<usize>,
}

const BOGIE_PARAMETERS: [(&str, &str); 6] = [
    ("frame_mass", "kg"),
    ("wheelset_mass", "kg"),
    ("primary_stiffness", "N/m"),
    ("primary_damping", "N.s/m"),
    ("secondary_stiffness", "N/m"),
    ("secondary_damping", "N.s/m"),
];

const AXLE_BOGIE_PARAMETERS: [(&str, &str); 7] = [
    ("frame_mass", "kg"),
    ("frame_pitch_inertia", "kg.m2"),
    ("wheelset_mass", "kg"),
    ("primary_stiffness", "N/m"),
    ("primary_damping", "N.s/m"),
    ("secondary_stiffness", "N/m"),
    ("secondary_damping", "N.s/m"),
];

fn axle_bogie_values(b: &Bogie) -> [f64; 7] {
    let [m, w, kp, cp, ks, cs] = bogie_values(b);
    [m, b.frame_pitch_inertia, w, kp, cp, ks, cs]
}

fn bogie_values(b: &Bogie) -> [f64; 6] {
    [b.frame_mass, b.wheelset_mass, b.primary.stiffness, b.primary.damping, b.secondary.stiffness, b.secondary.damping]
}

impl UnitSpec {
    /// Names (structured, 1-based indices) and units of the parameters.
    pub fn parameter_names(&self) -> Vec<(String, &'static str)> {
        let c = |j: usize| self.contacts[j] + 1;
        match self.kind {
            Kind::SprungMass => ["mass", "stiffness", "damping", "unsprung_mass"]
                .iter()
                .zip(["kg", "N/m", "N.s/m", "kg"])
                .map(|(n, u)| (format!("vehicle[{}].{n}", c(0)), u))
                .collect(),
            Kind::TwoDofBogie => std::iter::once((format!("bogie[{}].body_mass", c(0)), "kg"))
                .chain(BOGIE_PARAMETERS.iter().map(|(n, u)| (format!("bogie[{}].{n}", c(0)), *u)))
                .collect(),
            Kind::Coach => {
                let j = self.coach.expect("a coach has an index") + 1;
                let mut names = vec![
                    (format!("coach[{j}].mass"), "kg"),
                    (format!("coach[{j}].pitch_inertia"), "kg.m2"),
                    (format!("coach[{j}].half_bogie_distance"), "m"),
                ];
                for b in 0..2 {
                    names.extend(BOGIE_PARAMETERS.iter().map(|(n, u)| (format!("bogie[{}].{n}", c(b)), *u)));
                }
                names
            }
            Kind::CoachAxles => {
                let j = self.coach.expect("a coach has an index") + 1;
                let mut names = vec![
                    (format!("coach[{j}].mass"), "kg"),
                    (format!("coach[{j}].pitch_inertia"), "kg.m2"),
                    (format!("coach[{j}].half_bogie_distance"), "m"),
                    (format!("coach[{j}].half_wheelbase"), "m"),
                ];
                // Bogies numbered along the train (two per coach), as the other models' contacts are.
                for b in 0..2 {
                    let bogie = 2 * (j - 1) + b + 1;
                    names.extend(AXLE_BOGIE_PARAMETERS.iter().map(|(n, u)| (format!("bogie[{bogie}].{n}"), *u)));
                }
                names
            }
            Kind::Force => vec![(format!("force[{}].force", c(0)), "N")],
        }
    }

    /// Checks the values; the error names the parameter.
    pub fn validate(&self) -> Result<(), String> {
        for ((name, unit), value) in self.parameter_names().iter().zip(&self.parameters) {
            let must_be_positive =
                (*unit == "kg" && !name.ends_with("unsprung_mass") && !name.ends_with("wheelset_mass"))
                    || *unit == "kg.m2"
                    || *unit == "N/m"
                    || *unit == "m";
            let ok = if self.kind == Kind::Force {
                value.is_finite()
            } else if must_be_positive {
                *value > 0.0
            } else {
                *value >= 0.0
            };
            if !ok {
                let rule = if must_be_positive { "> 0" } else { ">= 0" };
                return Err(format!("parameter `{name}` must be {rule}, got {value}"));
            }
        }
        Ok(())
    }

    /// The linear unit for gravity g.
    pub fn build(&self, g: f64) -> LinearUnit {
        let p = &self.parameters;
        let rail_link = |dof: usize, j: usize, k: f64, c: f64| Link {
            upper: vec![(dof, 1.0)],
            lower: Lower::Rail(j),
            stiffness: k,
            damping: c,
        };
        match self.kind {
            Kind::SprungMass => LinearUnit {
                masses: vec![p[0]],
                links: vec![rail_link(0, 0, p[1], p[2])],
                contacts: vec![ContactSupport {
                    static_load: (p[0] + p[3]) * g,
                    unsprung_mass: p[3],
                    body: Some(vec![(0, 1.0)]),
                }],
            },
            Kind::TwoDofBogie => LinearUnit {
                masses: vec![p[0], p[1]],
                links: vec![
                    Link { upper: vec![(0, 1.0)], lower: Lower::Point(vec![(1, 1.0)]), stiffness: p[5], damping: p[6] },
                    rail_link(1, 0, p[3], p[4]),
                ],
                contacts: vec![ContactSupport {
                    static_load: (p[0] + p[1] + p[2]) * g,
                    unsprung_mass: p[2],
                    body: Some(vec![(0, 1.0)]),
                }],
            },
            Kind::Coach => {
                let (mass, inertia, lh) = (p[0], p[1], p[2]);
                let bogie = |b: usize| &p[3 + 6 * b..9 + 6 * b];
                // Dofs: body bounce u (0), pitch φ (1, front up), frames (2, 3). Front bogie at ξ = +lh.
                let mut links = Vec::new();
                let mut contacts = Vec::new();
                for (b, xi) in [(0, lh), (1, -lh)] {
                    let q = bogie(b);
                    let body_point = vec![(0, 1.0), (1, xi)];
                    links.push(Link {
                        upper: body_point.clone(),
                        lower: Lower::Point(vec![(2 + b, 1.0)]),
                        stiffness: q[4],
                        damping: q[5],
                    });
                    links.push(rail_link(2 + b, b, q[2], q[3]));
                    contacts.push(ContactSupport {
                        static_load: (0.5 * mass + q[0] + q[1]) * g,
                        unsprung_mass: q[1],
                        body: Some(body_point),
                    });
                }
                LinearUnit { masses: vec![mass, inertia, bogie(0)[0], bogie(1)[0]], links, contacts }
            }
            Kind::CoachAxles => coach_on_axles(p, g),
            Kind::Force => LinearUnit {
                masses: vec![],
                links: vec![],
                contacts: vec![ContactSupport { static_load: p[0], unsprung_mass: 0.0, body: None }],
            },
        }
    }
}

/// The standard vertical coach on four axles from the parameters of [`Kind::CoachAxles`], for
/// gravity g. Dofs: body bounce u (0) and pitch φ (1, front up), then per bogie its bounce and pitch
/// (2, 3 front; 4, 5 rear). The front bogie's centre is at ξ = +l_h, its front axle at ξ = l_h + a.
/// Each axle carries half the bogie's primary suspension and wheelset mass; its body point is the
/// body above it (u + ξ φ). The same equations as STEM's and most VBI codes' vertical coach (e.g.
/// Zhai, Vehicle–Track Coupled Dynamics, 2020, §2.2), with rigid wheel–rail contact.
fn coach_on_axles(p: &[f64], g: f64) -> LinearUnit {
    let (mass, inertia, lh, a) = (p[0], p[1], p[2], p[3]);
    let bogie = |b: usize| &p[4 + 7 * b..11 + 7 * b];
    let mut links = Vec::new();
    let mut contacts = Vec::new();
    let mut masses = vec![mass, inertia];
    for (b, xi) in [(0, lh), (1, -lh)] {
        let q = bogie(b);
        let (frame_mass, frame_inertia, wheelsets, kp, cp, ks, cs) = (q[0], q[1], q[2], q[3], q[4], q[5], q[6]);
        let (u, phi) = (2 + 2 * b, 3 + 2 * b);
        masses.extend([frame_mass, frame_inertia]);
        links.push(Link {
            upper: vec![(0, 1.0), (1, xi)],
            lower: Lower::Point(vec![(u, 1.0)]),
            stiffness: ks,
            damping: cs,
        });
        for (k, eta) in [(0, a), (1, -a)] {
            links.push(Link {
                upper: vec![(u, 1.0), (phi, eta)],
                lower: Lower::Rail(2 * b + k),
                stiffness: 0.5 * kp,
                damping: 0.5 * cp,
            });
            contacts.push(ContactSupport {
                static_load: (0.25 * mass + 0.5 * frame_mass + 0.5 * wheelsets) * g,
                unsprung_mass: 0.5 * wheelsets,
                body: Some(vec![(0, 1.0), (1, xi + eta)]),
            });
        }
    }
    LinearUnit { masses, links, contacts }
}

/// The units of a scenario's train, and the contact offsets.
pub fn units(s: &Scenario) -> Result<(Vec<UnitSpec>, Vec<f64>), String> {
    let offsets = s.contact_offsets();
    let mut units = Vec::new();
    match s.consist() {
        None => {
            for (i, v) in s.train.vehicle.iter().enumerate() {
                units.push(UnitSpec {
                    kind: Kind::SprungMass,
                    parameters: vec![v.mass, v.stiffness, v.damping, v.unsprung_mass],
                    contacts: vec![i],
                    coach: None,
                });
            }
            let n = s.train.vehicle.len();
            for (k, f) in s.train.force.iter().enumerate() {
                units.push(UnitSpec {
                    kind: Kind::Force,
                    parameters: vec![f.force],
                    contacts: vec![n + k],
                    coach: None,
                });
            }
        }
        Some(consist) => {
            for (j, coach) in consist.coaches.iter().enumerate() {
                let contacts = [2 * j, 2 * j + 1];
                match s.train.model {
                    TrainModel::OneDof => {
                        for (b, bogie) in coach.bogies.iter().enumerate() {
                            let p = vec![
                                0.5 * coach.body_mass,
                                bogie.secondary.stiffness,
                                bogie.secondary.damping,
                                bogie.frame_mass + bogie.wheelset_mass,
                            ];
                            units.push(UnitSpec {
                                kind: Kind::SprungMass,
                                parameters: p,
                                contacts: vec![contacts[b]],
                                coach: None,
                            });
                        }
                    }
                    TrainModel::TwoDof => {
                        for (b, bogie) in coach.bogies.iter().enumerate() {
                            let mut p = vec![0.5 * coach.body_mass];
                            p.extend(bogie_values(bogie));
                            units.push(UnitSpec {
                                kind: Kind::TwoDofBogie,
                                parameters: p,
                                contacts: vec![contacts[b]],
                                coach: None,
                            });
                        }
                    }
                    TrainModel::CoachAxles => {
                        let lh = 0.5 * (coach.bogies[1].offset - coach.bogies[0].offset);
                        let mut p = vec![coach.body_mass, coach.pitch_inertia, lh, 0.5 * s.wheelbase()];
                        p.extend(axle_bogie_values(&coach.bogies[0]));
                        p.extend(axle_bogie_values(&coach.bogies[1]));
                        units.push(UnitSpec {
                            kind: Kind::CoachAxles,
                            parameters: p,
                            contacts: (4 * j..4 * j + 4).collect(),
                            coach: Some(j),
                        });
                    }
                    TrainModel::Coach => {
                        let lh = 0.5 * (coach.bogies[1].offset - coach.bogies[0].offset);
                        let mut p = vec![coach.body_mass, coach.pitch_inertia, lh];
                        p.extend(bogie_values(&coach.bogies[0]));
                        p.extend(bogie_values(&coach.bogies[1]));
                        units.push(UnitSpec {
                            kind: Kind::Coach,
                            parameters: p,
                            contacts: contacts.to_vec(),
                            coach: Some(j),
                        });
                    }
                }
            }
        }
    }
    Ok((units, offsets))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn preset(model: &str) -> Vec<UnitSpec> {
        let text = format!(
            "[bridge]\nlength = 25.0\nEI = 1e10\nmass_per_length = 1e4\n[train]\nspeed = 34.7\nmodel = \"{model}\"\npreset = \"virm6\"\n"
        );
        units(&Scenario::parse(&text, "t").unwrap()).unwrap().0
    }

    fn frequencies(u: &UnitSpec) -> Vec<f64> {
        u.build(9.81).natural_frequencies()
    }

    /// Eqs. C.39–C.40: 0.95 Hz under a motor coach, 1.04 Hz under a trailer coach.
    #[test]
    fn one_dof_frequencies_of_c3_2() {
        let u = preset("1dof");
        assert!((frequencies(&u[0])[0] - 0.95).abs() < 0.005);
        assert!((frequencies(&u[2])[0] - 1.04).abs() < 0.005);
    }

    /// Eqs. C.27–C.38: motor coach on motor bogie 0.87/4.19 Hz, motor coach on trailer bogie
    /// 0.84/4.72 Hz (the thesis uses the trailer frame, 4970 kg), trailer on trailer 0.91/4.72 Hz, to
    /// 0.01 Hz. (Eq. C.33 evaluates to 4.713 Hz with the thesis's own numbers; it prints 4.72.)
    #[test]
    fn two_dof_frequencies_of_c3_1() {
        let u = preset("2dof");
        for (index, expected) in [(1, [0.87, 4.19]), (0, [0.84, 4.72]), (2, [0.91, 4.72])] {
            let f = frequencies(&u[index]);
            assert!(
                (f[0] - expected[0]).abs() < 0.01 && (f[1] - expected[1]).abs() < 0.01,
                "bogie {}: {f:?}",
                index + 1
            );
        }
    }

    /// C.3.3: the coach's frequencies; bounce and pitch of the body lie near the 2-DOF body modes.
    #[test]
    fn coach_has_four_modes() {
        let u = preset("coach");
        let f = frequencies(&u[0]);
        assert_eq!(f.len(), 4);
        assert!(f[0] > 0.5 && f[1] < 1.5 && f[3] > 4.0, "{f:?}");
    }
}
