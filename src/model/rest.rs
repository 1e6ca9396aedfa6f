//! The vehicle at rest: the state of given displacements and zero velocities, and what a run's
//! wheel figures are measured against there (static tyre loads and suspension deflections,
//! stop positions).

use super::{Contact, Model, State, DOF, NSTATE};

/// The state at rest at the given displacements.
pub fn rest_state(q: &[f64; DOF]) -> State {
    let mut y = [0.0; NSTATE];
    y[..DOF].copy_from_slice(q);
    y
}

/// What a run's wheel figures are measured against: the vehicle at rest in static equilibrium.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Reference {
    /// Contact model of the tyres.
    pub contact: Contact,
    /// Tyre load at rest (compression +), N.
    pub static_load: [f64; 4],
    /// Suspension deflection at rest (extension +), m.
    pub static_deflection: [f64; 4],
    /// Bump stop positions (deflection), m.
    pub bump_at: [Option<f64>; 4],
    /// Rebound stop positions (deflection), m.
    pub rebound_at: [Option<f64>; 4],
}

impl Reference {
    /// The reference of `model` resting at displacements `q` (its static equilibrium).
    pub fn at_rest(model: &Model, q: &[f64; DOF]) -> Reference {
        let rec = model.record(0.0, &rest_state(q));
        let s = model.suspensions();
        Reference {
            contact: model.vehicle().tire_contact,
            static_load: rec.tire_force.map(|f| 0.0 - f),
            static_deflection: rec.susp_defl,
            bump_at: std::array::from_fn(|i| s[i].bump_stop.as_ref().map(|b| b.at)),
            rebound_at: std::array::from_fn(|i| s[i].rebound_stop.as_ref().map(|r| r.at)),
        }
    }
}
