//! `.npy` histories (`history.npy`, as `vdyn plot` reads them back) through
//! `vdyn::output::parse_npy`.
//!
//! Checked: no panic, no allocation beyond the input's size; an accepted file has at least one
//! column, every column of type `<f8`, and its values are whole rows of those columns, all of
//! the bytes after the header.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(h) = vdyn::output::parse_npy(data) else {
        return;
    };
    assert!(!h.names.is_empty());
    assert_eq!(h.values.len() % h.names.len(), 0);
    assert!(h.values.len() * 8 <= data.len());
    // The values are the file's last bytes, little-endian.
    let tail = &data[data.len() - h.values.len() * 8..];
    for (v, b) in h.values.iter().zip(tail.chunks_exact(8)) {
        assert_eq!(v.to_bits(), u64::from_le_bytes(b.try_into().unwrap()));
    }
});
