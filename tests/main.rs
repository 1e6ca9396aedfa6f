//! The integration tests, built as one test binary (one link instead of one per file): each
//! file of this folder is a module, `common` the helpers they share. Run one file's tests with
//! `cargo test --release --test integration <module>::`, e.g. `figures::`.

mod common;

mod adaptive;
mod analyses_api;
mod analysis;
mod api;
mod cli;
mod comfort;
mod contact;
mod figures;
mod hardening;
mod history;
mod interrupts;
mod output_sets;
mod paper_model;
mod psd;
mod ride;
mod roads;
mod rough_edges;
mod scenario_format;
mod spectral;
mod spectral_sweep;
mod statistical;
mod sweep;
mod sweep_figures;
mod text;
mod validation;
mod warnings;
