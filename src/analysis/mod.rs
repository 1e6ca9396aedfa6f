//! Linear analysis of the model: the linearisation once ([`linear`]), and on top of it the static
//! equilibrium ([`equilibrium`]), modes ([`modes`]) and frequency response ([`frf`]).

pub mod equilibrium;
pub mod frf;
pub mod linear;
pub mod modes;

pub use equilibrium::static_equilibrium;
pub use linear::{
    jacobian, one_sided_eigenvalues, rest_state, Difference, Linearisation, StateMatrix,
};
