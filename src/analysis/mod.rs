//! Linear analysis of the model: the linearisation once ([`linear`]), and on top of it the static
//! equilibrium ([`equilibrium`]), modes ([`modes`]) and frequency response ([`frf`]).
//! Whether the equilibrium is stable ([`stability`]) names the growing motion as modes are named.
//! The spectral method on random roads ([`spectral`]) builds on the frequency response, with
//! nonlinear elements replaced by their statistical linearisation ([`statistical`]).

pub mod equilibrium;
pub mod frf;
pub mod linear;
pub mod modes;
pub mod spectral;
pub mod stability;
pub mod statistical;

pub use equilibrium::static_equilibrium;
pub use linear::{jacobian, one_sided_eigenvalues, Difference, Linearisation, StateMatrix};
