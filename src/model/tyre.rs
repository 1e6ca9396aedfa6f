//! The tyre: a linear spring-damper between the wheel and the road, paper Eq. (3). The one home
//! of the tyre force and its strain energy.

/// Vertical tyre parameters of one wheel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tyre {
    /// Vertical stiffness `k_i1`, N/m (> 0).
    pub stiffness: f64,
    /// Vertical damping `c_i1`, N s/m (>= 0).
    pub damping: f64,
}

impl Tyre {
    /// Tyre force `F_i1 = k_i1 (x_i - z_i) + c_i1 (x_i' - z_i')`, N, tension positive, from the
    /// deflection `x_i - z_i` (m, extension positive) and its rate (m/s). Paper Eq. (3): the
    /// tyre may pull.
    #[inline(always)]
    pub fn force(&self, deflection: f64, rate: f64) -> f64 {
        self.stiffness * deflection + self.damping * rate
    }

    /// Strain energy at `deflection`, J.
    pub fn energy(&self, deflection: f64) -> f64 {
        0.5 * self.stiffness * deflection * deflection
    }
}
