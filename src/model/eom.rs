//! Equations of motion, paper Eqs. (1)-(3), evaluated from the element forces at every call.
//! The forces come from [`super::tyre`] and [`super::suspension`], the corner kinematics from
//! [`super::geometry`], the wheel inputs from [`super::road`]; this file only assembles them.
//!
//! State layout (`NSTATE` = 14): displacements `x1 x2 x3 x4 xp theta1 theta2` (m, m, rad) followed
//! by their velocities, in the paper's DOF order (1 FL, 2 RL, 3 FR, 4 RR).
//!
//! Sign conventions (paper Eqs. (2)-(3)): suspension deflection `u_i - x_i` and tyre deflection
//! `x_i - z_i` are positive in extension; a positive force is tension. Positive `theta1` lowers the
//! front corners, positive `theta2` raises the left corners.

use super::geometry::{self, ChassisPoint, Kinematics};
use super::road::Road;
use super::suspension::{CornerSuspension, Hints};
use super::tyre::Tyre;
use super::variant::{Derivative, WithDerivative};
use super::vehicle::Vehicle;
use crate::curve::Curve;
use std::sync::Arc;

/// Number of mechanical degrees of freedom.
pub const DOF: usize = 7;
/// Length of the first-order state.
pub const NSTATE: usize = 2 * DOF;
/// A first-order state `[q, qdot]`.
pub type State = [f64; NSTATE];
/// Names of the DOFs in state order; the output files use these.
pub const DOF_NAMES: [&str; DOF] = ["x1", "x2", "x3", "x4", "xp", "theta1", "theta2"];

/// Per-corner quantities at one evaluation of the equations of motion, for outputs and
/// summaries.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CornerRecord {
    /// Road elevation under each wheel, m.
    pub z: [f64; 4],
    /// Road input rate, m/s.
    pub zdot: [f64; 4],
    /// Suspension deflection `u_i - x_i`, m (extension +).
    pub susp_defl: [f64; 4],
    /// Suspension deflection rate, m/s.
    pub susp_vel: [f64; 4],
    /// Suspension force `F_i2` (spring + damper), N (tension +).
    pub susp_force: [f64; 4],
    /// Tyre force `F_i1`, N (tension +).
    pub tire_force: [f64; 4],
    /// Tyre deflection `x_i - z_i`, m (extension +; negative in contact).
    pub tire_defl: [f64; 4],
    /// The stops' share of `susp_force`, N (tension +).
    pub stop_force: [f64; 4],
    /// The bump stop is engaged.
    pub bump_engaged: [bool; 4],
    /// The rebound stop is engaged.
    pub rebound_engaged: [bool; 4],
    /// The spring was evaluated outside its table.
    pub spring_outside: [bool; 4],
    /// The damper was evaluated outside its table.
    pub damper_outside: [bool; 4],
}

/// Mutable look-up hints carried from one evaluation to the next (curve segments, road profile
/// segments); they only make look-ups faster. The default is valid for any model; a scratch
/// filled by one model's evaluations is valid for that model only.
#[derive(Debug, Clone, Copy, Default)]
pub struct Scratch {
    suspension: [Hints; 4],
    road: [usize; 4],
}

/// The assembled model: a vehicle on a road at a constant speed, with the suspension elements
/// already scaled and (for the linear model) linearised.
#[derive(Debug, Clone)]
pub struct Model {
    vehicle: Vehicle,
    road: Road,
    kinematics: Kinematics,
    speed: f64,
    // Derived, per corner (FL, RL, FR, RR):
    inv_mass: [f64; 4],
    tyres: [Tyre; 4],
    suspensions: [CornerSuspension; 4],
    corners: [ChassisPoint; 4],
    inv_mp: f64,
    inv_iyy: f64,
    inv_ixx: f64,
    g: f64,
    wheelbase: f64,
    /// The road feature's [`super::road::Feature::support`].
    road_support: (f64, f64),
    /// Any corner has a travel stop.
    stops: bool,
    /// With tyre enveloping: the elevation each wheel follows (1 FL, 2 RL, 3 FR, 4 RR), over the
    /// road distance of its track; replaces the road's own elevation.
    enveloped: Option<Arc<[Curve; 4]>>,
}

impl Model {
    /// Assemble the model. `speed` is in m/s. Parameters are assumed validated (see
    /// [`crate::scenario`]).
    pub fn new(vehicle: Vehicle, road: Road, kinematics: Kinematics, speed: f64) -> Model {
        Model {
            inv_mass: std::array::from_fn(|i| 1.0 / vehicle.axle(i).unsprung_mass),
            tyres: std::array::from_fn(|i| vehicle.axle(i).tyre(vehicle.tire_contact)),
            suspensions: std::array::from_fn(|i| vehicle.axle(i).suspension()),
            corners: geometry::corners(&vehicle),
            inv_mp: 1.0 / vehicle.sprung_mass,
            inv_iyy: 1.0 / vehicle.pitch_inertia,
            inv_ixx: 1.0 / vehicle.roll_inertia,
            g: vehicle.gravity,
            wheelbase: vehicle.wheelbase(),
            road_support: road.feature.support(),
            stops: (0..4).any(|i| vehicle.axle(i).suspension().has_stops()),
            vehicle,
            road,
            kinematics,
            speed,
            enveloped: None,
        }
    }

    /// The model with the wheels following `tracks` (1 FL, 2 RL, 3 FR, 4 RR; elevation against
    /// road distance) instead of the road's elevation under them: tyre enveloping.
    pub fn with_enveloped_road(mut self, tracks: [Curve; 4]) -> Model {
        self.enveloped = Some(Arc::new(tracks));
        self
    }

    /// The elevations the wheels follow with tyre enveloping, if any.
    pub fn enveloped_road(&self) -> Option<&[Curve; 4]> {
        self.enveloped.as_deref()
    }

    /// Wheel inputs at time `t`: elevations (m) and rates (m/s) of wheels 1 FL, 2 RL, 3 FR, 4 RR.
    #[inline(always)]
    pub(crate) fn wheel_inputs(&self, t: f64, segments: &mut [usize; 4]) -> ([f64; 4], [f64; 4]) {
        match &self.enveloped {
            None => {
                self.road
                    .inputs_within(t, self.speed, self.wheelbase, segments, self.road_support)
            }
            Some(tracks) => {
                let front = self.speed * t;
                let rear = super::road::rear_distance(front, self.wheelbase);
                let s = [front, rear, front, rear];
                let mut z = [0.0; 4];
                let mut zd = [0.0; 4];
                for i in 0..4 {
                    let (h, slope) =
                        super::road::smooth_profile_at(&tracks[i], s[i], &mut segments[i]);
                    z[i] = h;
                    zd[i] = self.speed * slope;
                }
                (z, zd)
            }
        }
    }

    /// The same model with every spring replaced by its equivalent linear rate.
    pub fn with_linear_springs(&self) -> Model {
        Model {
            enveloped: self.enveloped.clone(),
            ..Model::new(
                self.vehicle.with_linear_springs(),
                self.road.clone(),
                self.kinematics,
                self.speed,
            )
        }
    }

    /// The same model with each corner's suspension and tyre replaced (the equivalent linear
    /// model of a statistical linearisation); the vehicle it was built from stays.
    pub fn with_elements(&self, suspensions: [CornerSuspension; 4], tyres: [Tyre; 4]) -> Model {
        Model {
            stops: suspensions.iter().any(CornerSuspension::has_stops),
            suspensions,
            tyres,
            ..self.clone()
        }
    }

    /// The vehicle the model was built from.
    pub fn vehicle(&self) -> &Vehicle {
        &self.vehicle
    }

    /// The road.
    pub fn road(&self) -> &Road {
        &self.road
    }

    /// Speed, m/s.
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// Corner kinematics in use.
    pub fn kinematics(&self) -> Kinematics {
        self.kinematics
    }

    /// The corners as chassis points (1 FL, 2 RL, 3 FR, 4 RR).
    pub fn corners(&self) -> &[ChassisPoint; 4] {
        &self.corners
    }

    /// The suspensions (1 FL, 2 RL, 3 FR, 4 RR).
    pub fn suspensions(&self) -> &[CornerSuspension; 4] {
        &self.suspensions
    }

    /// The tyres (1 FL, 2 RL, 3 FR, 4 RR).
    pub fn tyres(&self) -> &[Tyre; 4] {
        &self.tyres
    }

    /// The mass matrix diagonal in DOF order: `m1 m2 m3 m4 m_p I_yy I_xx`.
    pub fn mass_diagonal(&self) -> [f64; DOF] {
        self.vehicle.mass_diagonal()
    }

    /// Time derivative of the state, paper Eqs. (1)-(3): `dy = f(t, y)`.
    ///
    /// The platform's generalised forces are `-J^T F` with `J` the corner Jacobian of Eq. (2); with
    /// small-angle kinematics `J` is constant and this is exactly Eq. (1). With `RECORD` the
    /// corner quantities are written to `rec`; without, `rec` is left alone.
    #[inline(always)]
    pub fn deriv<const RECORD: bool>(
        &self,
        t: f64,
        y: &State,
        dy: &mut State,
        scratch: &mut Scratch,
        rec: &mut CornerRecord,
    ) {
        /// One evaluation, for whichever variant.
        struct Once<'a, const RECORD: bool> {
            t: f64,
            y: &'a State,
            dy: &'a mut State,
            scratch: &'a mut Scratch,
            rec: &'a mut CornerRecord,
        }
        impl<const RECORD: bool> WithDerivative for Once<'_, RECORD> {
            type Output = ();
            #[inline(always)]
            fn with<D: Derivative>(self, eqs: D) {
                eqs.deriv::<RECORD>(self.t, self.y, self.dy, self.scratch, self.rec);
            }
        }
        self.with_variant(Once::<RECORD> {
            t,
            y,
            dy,
            scratch,
            rec,
        });
    }

    /// True with the exact (sin/cos) corner kinematics.
    #[inline(always)]
    pub fn exact_kinematics(&self) -> bool {
        self.kinematics == Kinematics::Exact
    }

    /// True when any corner has a travel stop.
    #[inline(always)]
    pub fn has_stops(&self) -> bool {
        self.stops
    }

    /// [`Model::deriv`] with the model's variant chosen at compile time (through
    /// [`Model::with_variant`]): `EXACT` must be [`Model::exact_kinematics`] and `STOPS`
    /// [`Model::has_stops`] (`STOPS = true` is also right without stops, only slower).
    #[inline(always)]
    pub(super) fn deriv_as<const RECORD: bool, const EXACT: bool, const STOPS: bool>(
        &self,
        t: f64,
        y: &State,
        dy: &mut State,
        scratch: &mut Scratch,
        rec: &mut CornerRecord,
    ) {
        debug_assert_eq!(EXACT, self.exact_kinematics());
        debug_assert!(STOPS || !self.has_stops());
        let (q, qd) = y.split_at(DOF);
        let trig = if EXACT {
            [q[5].sin_cos(), q[6].sin_cos()]
        } else {
            [(0.0, 1.0); 2]
        };
        let (z, zd) = self.wheel_inputs(t, &mut scratch.road);
        let mut f2s = [0.0; 4];
        let mut pitch_terms = [0.0; 4];
        let mut roll_terms = [0.0; 4];
        for i in 0..4 {
            let (u, j1, j2) = self.corners[i].displacement::<EXACT>(q, trig);
            let ud = qd[4] + j1 * qd[5] + j2 * qd[6];
            let defl = u - q[i];
            let vel = ud - qd[i];
            // Eq. (3): suspension (i2) and tyre (i1) forces.
            let (f2, stop) =
                self.suspensions[i].force_with::<STOPS>(defl, vel, &mut scratch.suspension[i]);
            let tire_defl = q[i] - z[i];
            let f1 = self.tyres[i].force(tire_defl, qd[i] - zd[i]);
            // Eq. (1), unsprung masses: m_i x_i'' = F_i2 - F_i1 - m_i g.
            dy[DOF + i] = (f2 - f1) * self.inv_mass[i] - self.g;
            f2s[i] = f2;
            pitch_terms[i] = j1 * f2;
            roll_terms[i] = j2 * f2;
            if RECORD {
                rec.z[i] = z[i];
                rec.zdot[i] = zd[i];
                rec.susp_defl[i] = defl;
                rec.susp_vel[i] = vel;
                rec.susp_force[i] = f2;
                rec.tire_force[i] = f1;
                rec.tire_defl[i] = tire_defl;
                rec.stop_force[i] = stop;
                (rec.bump_engaged[i], rec.rebound_engaged[i]) = if STOPS {
                    self.suspensions[i].engaged(defl)
                } else {
                    (false, false)
                };
                (rec.spring_outside[i], rec.damper_outside[i]) =
                    self.suspensions[i].outside(defl, vel);
            }
        }
        // Left (1, 2) and right (3, 4) corners are summed apart and then added, so that a
        // left-right symmetric state gives exactly zero roll moment in floating point.
        let pair_sum = |v: [f64; 4]| (v[0] + v[1]) + (v[2] + v[3]);
        let sum_f = pair_sum(f2s);
        let pitch = pair_sum(pitch_terms);
        let roll = pair_sum(roll_terms);
        dy[..DOF].copy_from_slice(qd);
        // Eq. (1), platform: bounce, pitch (Euler about y'), roll (Euler about x').
        dy[DOF + 4] = -sum_f * self.inv_mp - self.g;
        dy[DOF + 5] = -pitch * self.inv_iyy;
        dy[DOF + 6] = -roll * self.inv_ixx;
    }

    /// `f(t, y)` without hints or records, for set-up code (equilibrium, linearisation).
    pub fn eval(&self, t: f64, y: &State) -> State {
        let mut dy = [0.0; NSTATE];
        self.deriv::<false>(
            t,
            y,
            &mut dy,
            &mut Scratch::default(),
            &mut CornerRecord::default(),
        );
        dy
    }

    /// The corner record at `(t, y)`.
    pub fn record(&self, t: f64, y: &State) -> CornerRecord {
        let mut dy = [0.0; NSTATE];
        let mut rec = CornerRecord::default();
        self.deriv::<true>(t, y, &mut dy, &mut Scratch::default(), &mut rec);
        rec
    }

    /// Mechanical energy relative to the undeflected state at rest: kinetic, spring and tyre
    /// strain (integrals of the element curves from zero deflection), and gravity potential.
    /// Conserved when damping and road input are zero.
    pub fn energy(&self, t: f64, y: &State) -> f64 {
        let (q, qd) = y.split_at(DOF);
        let m = self.mass_diagonal();
        let kinetic: f64 = (0..DOF).map(|i| 0.5 * m[i] * qd[i] * qd[i]).sum();
        let rec = self.record(t, y);
        let strain: f64 = (0..4)
            .map(|i| {
                self.suspensions[i].energy(rec.susp_defl[i]) + self.tyres[i].energy(q[i] - rec.z[i])
            })
            .sum();
        let gravity: f64 = (0..5).map(|i| m[i] * self.g * q[i]).sum();
        kinetic + strain + gravity
    }
}
