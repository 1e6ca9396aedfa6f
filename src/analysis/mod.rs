//! Linear analysis of the model: the linearisation once ([`linear`]), and on top of it the static
//! equilibrium ([`equilibrium`]), modes ([`modes`]) and frequency response ([`frf`]).
//! The spectral method on random roads ([`spectral`]) builds on the frequency response.

pub mod equilibrium;
pub mod frf;
pub mod linear;
pub mod modes;
pub mod plausibility;
pub mod spectral;
pub mod warnings;

pub use equilibrium::static_equilibrium;
pub use linear::{
    jacobian, one_sided_eigenvalues, rest_state, Difference, Linearisation, StateMatrix,
};
