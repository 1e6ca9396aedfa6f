//! Shard strings (`--shard K/N`) through `vdyn::sweep::Shard::parse`, and what a sweep does with
//! the shard: `check_fits` against a case count and the case indices it runs.
//!
//! Input: the shard text, optionally followed by a newline and a case count (a `usize`); without
//! one a few counts are tried.
//!
//! Checked: no panic; an accepted shard has `index < count`; it fits `total` cases exactly
//! when `count <= total`, and then its indices are `index, index + count, ...` below `total`,
//! as many as `ceil((total - index) / count)`; the shards of one count partition the cases.
#![no_main]

use libfuzzer_sys::fuzz_target;
use vdyn::sweep::Shard;

fn check(shard: Shard, total: usize) {
    let fits = shard.check_fits(total);
    assert_eq!(fits.is_ok(), shard.count <= total, "{shard:?} of {total}");
    if fits.is_err() {
        return;
    }
    // Bounded by the total tried (at most a few thousand cases).
    let indices: Vec<usize> = shard.indices(total).collect();
    let expected = (total - shard.index).div_ceil(shard.count);
    assert_eq!(indices.len(), expected, "{shard:?} of {total}");
    for (i, k) in indices.iter().enumerate() {
        assert_eq!(*k, shard.index + i * shard.count);
        assert!(*k < total);
    }
    if shard.count <= 64 {
        let all: usize = (0..shard.count)
            .map(|k| Shard::new(k, shard.count).unwrap().indices(total).count())
            .sum();
        assert_eq!(
            all, total,
            "the shards of {} do not partition {total} cases",
            shard.count
        );
    }
}

fuzz_target!(|data: &[u8]| {
    let Ok(input) = std::str::from_utf8(data) else {
        return;
    };
    let (text, total) = match input.split_once('\n') {
        Some((text, total)) => match total.trim().parse::<usize>() {
            Ok(t) => (text, Some(t.min(4096))),
            Err(_) => return,
        },
        None => (input, None),
    };
    let Ok(shard) = Shard::parse(text) else {
        return;
    };
    assert!(shard.index < shard.count, "{text:?} gave {shard:?}");
    assert_eq!(Shard::new(shard.index, shard.count), Some(shard));
    match total {
        Some(t) => check(shard, t),
        None => {
            for t in [0, 1, 2, 7, 1000] {
                check(shard, t);
            }
        }
    }
});
