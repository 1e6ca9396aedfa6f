//! Classic fourth-order Runge-Kutta with a fixed step.
//!
//! The workspace (four stage derivatives and one stage state) lives on the stack and is reused
//! for every step; the loop neither allocates nor validates. Time is `t = n * step`, never
//! accumulated (see [`integrate`] for its rounding). The first stage derivative `k1 = f(t_n, y_n)` is exactly the derivative at the
//! state the step starts from, so it is handed to the observer together with the corner record
//! of that evaluation: outputs cost no extra evaluation of the equations of motion.

use crate::error::Result;
use crate::model::{CornerRecord, Model, Scratch, State, NSTATE};

/// Receives every integration step: index `n`, time `t = n * step`, the state `y`, its
/// derivative `dy` and the corner record at `(t, y)`. Called for `n = 0 ..= steps`. An error
/// stops the integration and is returned.
pub trait Observer {
    /// Observe one step.
    fn observe(&mut self, n: u64, t: f64, y: &State, dy: &State, rec: &CornerRecord) -> Result<()>;
}

/// Integrate `model` from `y0` at `t = 0` for `steps` steps of `step` seconds and return the
/// final state.
pub fn integrate<O: Observer + ?Sized>(
    model: &Model,
    y0: State,
    step: f64,
    steps: u64,
    observer: &mut O,
) -> Result<State> {
    let mut y = y0;
    let mut k1 = [0.0; NSTATE];
    let mut k2 = [0.0; NSTATE];
    let mut k3 = [0.0; NSTATE];
    let mut k4 = [0.0; NSTATE];
    let mut tmp = [0.0; NSTATE];
    let mut scratch = Scratch::default();
    let mut rec = CornerRecord::default();
    let mut unused = CornerRecord::default();
    let half = 0.5 * step;
    let sixth = step / 6.0;
    // t_n = n * step, never accumulated. When the step is the reciprocal of a whole number
    // (1e-4 = 1 / 10 000) it is computed as n / 10 000 instead: the same time to within an ulp,
    // but correctly rounded, so that outputs read 0.009 rather than 0.009000000000000001.
    let rate = (1.0 / step).round();
    let whole_rate = rate >= 1.0 && (rate * step - 1.0).abs() < 1e-12;
    let time = |n: u64| {
        if whole_rate {
            n as f64 / rate
        } else {
            n as f64 * step
        }
    };
    for n in 0..steps {
        let t = time(n);
        model.deriv::<true>(t, &y, &mut k1, &mut scratch, &mut rec);
        observer.observe(n, t, &y, &k1, &rec)?;
        for i in 0..NSTATE {
            tmp[i] = y[i] + half * k1[i];
        }
        model.deriv::<false>(t + half, &tmp, &mut k2, &mut scratch, &mut unused);
        for i in 0..NSTATE {
            tmp[i] = y[i] + half * k2[i];
        }
        model.deriv::<false>(t + half, &tmp, &mut k3, &mut scratch, &mut unused);
        for i in 0..NSTATE {
            tmp[i] = y[i] + step * k3[i];
        }
        model.deriv::<false>(t + step, &tmp, &mut k4, &mut scratch, &mut unused);
        for i in 0..NSTATE {
            y[i] += sixth * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    let t = time(steps);
    model.deriv::<true>(t, &y, &mut k1, &mut scratch, &mut rec);
    observer.observe(steps, t, &y, &k1, &rec)?;
    Ok(y)
}
