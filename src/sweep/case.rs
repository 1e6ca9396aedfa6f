//! The outcome of one case of a sweep, as the parallel run gives it and as `sweep.json` and
//! `sweep.csv` hold it.

use crate::metrics::{DofStats, Flat, Warning};
use serde::{Deserialize, Serialize};

/// The outcome of one case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseResult {
    /// Case index.
    pub case: usize,
    /// Axis values, in axis order.
    pub values: Vec<f64>,
    /// `ok` or `failed`.
    pub status: CaseStatus,
    /// Why it failed; empty when ok.
    pub message: String,
    /// The case's warnings, as in its `summary.json` (empty when failed; files written before
    /// they were recorded have none).
    #[serde(default)]
    pub warnings: Vec<Warning>,
    /// Per-DOF statistics (absent when failed).
    pub dofs: Option<[DofStats; crate::model::DOF]>,
    /// Road holding and travel of every wheel, named as the sweep's `corner_columns`
    /// (absent when failed).
    #[serde(default)]
    pub corners: Option<Flat>,
    /// The spectral method's values of a case of a spectral sweep, named as the sweep's
    /// `corner_columns` ([`super::spectral_columns`]); absent from the cases of a time-domain
    /// sweep, and when failed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spectral: Option<Flat>,
}

/// Status of a case.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CaseStatus {
    /// Ran to the end (a spectral case: evaluated).
    Ok,
    /// Bad parameters for this case, or diverged.
    Failed,
}

impl CaseStatus {
    /// `ok` or `failed`, as in `sweep.csv` and `sweep.json`.
    pub fn name(self) -> &'static str {
        match self {
            CaseStatus::Ok => "ok",
            CaseStatus::Failed => "failed",
        }
    }
}
