//! The model's variants (corner kinematics, travel stops), chosen once and at compile time.
//!
//! A loop over the equations of motion is written once, generic over a [`Derivative`], and
//! [`Model::with_variant`] holds the one `match` over the variants that picks its monomorphised
//! copy: every evaluation inside the loop is the variant's own code, with no dispatch, no
//! trigonometry for the small-angle kinematics and no stop look-ups without stops.

use super::eom::{CornerRecord, Model, Scratch, State};

/// The equations of motion of one model variant, `dy = f(t, y)` (paper Eqs. (1)-(3)).
pub trait Derivative: Copy {
    /// The model.
    fn model(&self) -> &Model;

    /// The time derivative at `(t, y)` into `dy`; with `RECORD` the corner quantities into
    /// `rec` (without, `rec` is left alone). As [`Model::deriv`], without its dispatch.
    fn deriv<const RECORD: bool>(
        &self,
        t: f64,
        y: &State,
        dy: &mut State,
        scratch: &mut Scratch,
        rec: &mut CornerRecord,
    );
}

/// A model with its variant as type parameters: `EXACT` corner kinematics (sin/cos) and `STOPS`
/// (some corner has a travel stop). Made only by [`Model::with_variant`], which keeps them true
/// to the model.
#[derive(Debug, Clone, Copy)]
pub struct Variant<'m, const EXACT: bool, const STOPS: bool>(&'m Model);

impl<const EXACT: bool, const STOPS: bool> Derivative for Variant<'_, EXACT, STOPS> {
    #[inline(always)]
    fn model(&self) -> &Model {
        self.0
    }

    #[inline(always)]
    fn deriv<const RECORD: bool>(
        &self,
        t: f64,
        y: &State,
        dy: &mut State,
        scratch: &mut Scratch,
        rec: &mut CornerRecord,
    ) {
        self.0
            .deriv_as::<RECORD, EXACT, STOPS>(t, y, dy, scratch, rec);
    }
}

/// Work done with a model's equations of motion, whichever its variant: the body of a generic
/// function that [`Model::with_variant`] calls with the variant's [`Derivative`].
pub trait WithDerivative {
    /// What the work returns.
    type Output;

    /// Do the work with `eqs`.
    fn with<D: Derivative>(self, eqs: D) -> Self::Output;
}

impl Model {
    /// Do `work` with the equations of this model's variant, monomorphised for it: the one
    /// place where the variant is matched.
    #[inline(always)]
    pub fn with_variant<W: WithDerivative>(&self, work: W) -> W::Output {
        match (self.exact_kinematics(), self.has_stops()) {
            (false, false) => work.with(Variant::<false, false>(self)),
            (false, true) => work.with(Variant::<false, true>(self)),
            (true, false) => work.with(Variant::<true, false>(self)),
            (true, true) => work.with(Variant::<true, true>(self)),
        }
    }
}
