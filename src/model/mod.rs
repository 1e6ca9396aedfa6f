//! The 7-DOF full-vehicle model of the paper: vehicle parameters ([`vehicle`]), road inputs
//! ([`road`]) and the equations of motion ([`eom`]).

pub mod eom;
pub mod road;
pub mod vehicle;

pub use eom::{CornerRecord, Kinematics, Model, Scratch, State, DOF, DOF_NAMES, NSTATE};
pub use road::{Feature, Road, Side};
pub use vehicle::{Axle, Vehicle};
