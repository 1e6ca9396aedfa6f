//! The CSV reader of `vdyn comfort` (`vdyn::comfort::CsvSignal`): a header with a `t` column
//! and an acceleration column, streamed through the ISO 2631-1 weighting.
//!
//! Input: the first byte picks the column (`a`, or the header's second name) and the rate
//! (the file's own, 1 kHz or 2 kHz, or one past the bound); the rest is the CSV text.
//!
//! Checked: no panic, no allocation past the fuzzer's limit and no hang whatever the time steps
//! (the rate, the resampling factor and the magnitudes are bounded before the filter is
//! built); an accepted signal covers at least the minimum duration and gives finite,
//! non-negative metrics with crest = peak / aw.
#![no_main]

use libfuzzer_sys::fuzz_target;
use vdyn::comfort::{Axis, CsvSignal, MIN_DURATION_S};

fuzz_target!(|data: &[u8]| {
    let Some((&pick, text)) = data.split_first() else {
        return;
    };
    let rate_hz = match pick & 3 {
        0 => None,
        1 => Some(1000.0),
        2 => Some(2000.0),
        _ => Some(2.0e6),
    };
    let column = if pick & 4 == 0 {
        "a".to_string()
    } else {
        // The header's second name, whatever it is.
        let header = text.split(|&b| b == b'\n').next().unwrap_or_default();
        String::from_utf8_lossy(header)
            .split(',')
            .nth(1)
            .unwrap_or("a")
            .to_string()
    };
    let axis = Axis::ALL[usize::from(pick >> 3) % Axis::ALL.len()];
    let signal = CsvSignal {
        path: "fuzz.csv".into(),
        column,
        time_column: vdyn::comfort::TIME_COLUMN.into(),
        axis,
        rate_hz,
    };
    let Ok(ev) = signal.evaluate_reader(text) else {
        return;
    };
    let m = ev.metrics;
    assert!(m.duration_s >= MIN_DURATION_S * 0.99, "{m:?}");
    for v in [m.aw, m.vdv, m.mtvv, m.crest, m.peak] {
        assert!(v.is_finite() && v >= 0.0, "{m:?}");
    }
    if m.aw > 0.0 {
        assert!((m.crest - m.peak / m.aw).abs() <= 1e-9 * m.crest.max(1.0), "{m:?}");
    }
});
