//! The 7-DOF full-vehicle model of the paper, one file per concern: vehicle parameters
//! ([`vehicle`]), chassis geometry and point kinematics ([`geometry`]), the tyre ([`tyre`]), the
//! suspension ([`suspension`]), road inputs ([`road`]) and the equations of motion that assemble
//! them ([`eom`]).

pub mod eom;
pub mod geometry;
pub mod rest;
pub mod road;
pub mod suspension;
pub mod switching;
pub mod tyre;
pub mod vehicle;

pub use eom::{CornerRecord, Model, Scratch, State, DOF, DOF_NAMES, NSTATE};
pub use geometry::{ChassisPoint, Kinematics};
pub use rest::{rest_state, Reference};
pub use road::{Feature, Road, Side};
pub use suspension::{CornerSuspension, Stop};
pub use switching::ModelSwitches;
pub use tyre::{Contact, Tyre};
pub use vehicle::{Axle, Vehicle};
