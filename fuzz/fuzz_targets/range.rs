//! Sweep range strings (`--stiffness 0.7..1.3`, `--set KEY=0.5..1.5:0.25`, `a,b,c`) through
//! `vdyn::sweep::parse_range` and `parse_values`.
//!
//! Input: the range text, optionally followed by a newline and the `--step` value (any text
//! `f64` parses: `0`, `-1`, `nan`, `inf` included); without one the command line's default
//! 0.1 and two other steps are tried.
//!
//! Checked: no panic; every value accepted is finite, there is at least one and at most
//! `MAX_CASES`; `parse_range` accepts exactly what `parse_values` accepts with every value
//! > 0, and returns the same values; a `START..END` range ends at END (to its tolerance).
#![no_main]

use libfuzzer_sys::fuzz_target;
use vdyn::sweep::{parse_range, parse_values, MAX_CASES};

fn check(text: &str, step: f64) {
    let values = parse_values(text, step);
    let factors = parse_range(text, step);
    if let Ok(v) = &values {
        assert!(
            !v.is_empty() && v.len() <= MAX_CASES,
            "{text:?}: {} values",
            v.len()
        );
        assert!(v.iter().all(|x| x.is_finite()), "{text:?}: {v:?}");
        if let Some((start, rest)) = text.split_once("..") {
            let end = rest.split_once(':').map_or(rest, |r| r.0);
            let (start, end): (f64, f64) =
                (start.trim().parse().unwrap(), end.trim().parse().unwrap());
            let step = match rest.split_once(':') {
                Some((_, s)) => s.trim().parse().unwrap(),
                None => step,
            };
            let last = *v.last().unwrap();
            let scale = start.abs().max(end.abs());
            let tolerance = 1e-6 * step + 1e-9 * scale + 1e-12;
            assert!(
                (last - end).abs() <= tolerance,
                "{text:?} (step {step}): the grid ends at {last}, not at END {end}"
            );
        }
    }
    match (&values, &factors) {
        (Ok(v), Ok(f)) => {
            assert_eq!(v, f, "{text:?}");
            assert!(f.iter().all(|x| *x > 0.0), "{text:?}: {f:?}");
        }
        (Ok(v), Err(_)) => assert!(v.iter().any(|x| *x <= 0.0), "{text:?}: {v:?} refused"),
        (Err(_), Ok(_)) => panic!("parse_range accepted {text:?}, parse_values did not"),
        (Err(_), Err(_)) => {}
    }
}

fuzz_target!(|data: &[u8]| {
    let Ok(input) = std::str::from_utf8(data) else {
        return;
    };
    match input.split_once('\n') {
        Some((text, step)) => {
            if let Ok(step) = step.trim().parse::<f64>() {
                check(text, step);
            }
        }
        None => {
            for step in [0.1, 1e-3, 0.25] {
                check(input, step);
            }
        }
    }
});
