//! Fixed-step integration and the observer interface through which results stream out.

pub mod rk4;

pub use rk4::{integrate, Observer};
