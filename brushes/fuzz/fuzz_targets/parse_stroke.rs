//! Fuzz target: arbitrary bytes through `StrokeFile::parse`.
//!
//! Properties checked on every input: parsing never panics (it returns a `StrokeError` for
//! anything invalid, including non-UTF-8 text, which is refused before parsing); whatever
//! parses writes back and re-parses to an equal file, whose written text is a fixed point;
//! and a driver built from it gives poses without panicking.
#![no_main]

use furrow_brushes::driver::{BrushDriver, DriverGeometry};
use furrow_brushes::stroke::StrokeFile;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(file) = StrokeFile::parse(text, "fuzz.json") else {
        return;
    };
    let written = file.to_json_pretty();
    let again = StrokeFile::parse(&written, "written.json")
        .unwrap_or_else(|e| panic!("a parsed file must re-parse after writing: {e}\n{written}"));
    assert_eq!(again, file);
    assert_eq!(again.to_json_pretty(), written);
    let duration = file.duration();
    if let Ok(driver) = BrushDriver::new(&file, DriverGeometry::new(0.02, 0.004)) {
        for t in [-1.0, 0.0, 0.5 * duration, duration, duration + 1.0] {
            let _ = driver.pose(t);
            let _ = driver.next_breakpoint(t);
        }
    }
});
