//! The 7-DOF full-vehicle model of the paper, one file per concern: vehicle parameters
//! ([`vehicle`]), chassis geometry and point kinematics ([`geometry`]), the tyre ([`tyre`]), the
//! suspension ([`suspension`]), road inputs ([`road`]) and the equations of motion that assemble
//! them ([`eom`]), with its variants chosen at compile time ([`variant`]).

pub mod eom;
pub mod geometry;
pub mod rest;
pub mod road;
pub mod suspension;
pub mod switching;
pub mod tyre;
pub mod variant;
pub mod vehicle;

pub use eom::{CornerRecord, Model, Scratch, State, DOF, DOF_NAMES, NSTATE};
pub use geometry::{ChassisPoint, Kinematics};
pub use rest::{rest_state, Reference};
pub use road::{Feature, Road, Side};
pub use suspension::{CornerSuspension, Stop};
pub use switching::{ModelSwitches, NoSwitches, Switches};
pub use tyre::{Contact, Tyre};
pub use variant::{Derivative, Variant, WithDerivative};
pub use vehicle::{Axle, Vehicle};
