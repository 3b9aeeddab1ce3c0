//! Writing then reading gives back the same file, bit for bit, for seeded random files.

use super::random;
use crate::stroke::{Event, StrokeFile};

#[test]
fn random_files_round_trip_losslessly() {
    let mut samples = 0;
    for seed in 0..300 {
        let file = random::file(seed);
        file.validate()
            .unwrap_or_else(|e| panic!("seed {seed}: generator made an invalid file: {e}"));
        let text = file.to_json_pretty();
        let again = StrokeFile::parse(&text, "random.json")
            .unwrap_or_else(|e| panic!("seed {seed}: {e}\n{text}"));
        assert_eq!(again, file, "seed {seed}");
        // Bit-exact (PartialEq would accept 0.0 for -0.0): the written text is a fixed point.
        assert_eq!(again.to_json_pretty(), text, "seed {seed}");
        for (a, b) in again.events.iter().zip(&file.events) {
            if let (Event::Stroke(a), Event::Stroke(b)) = (a, b) {
                samples += a.samples.len();
                for (p, q) in a.samples.iter().zip(&b.samples) {
                    assert_eq!(p.t.to_bits(), q.t.to_bits());
                    assert_eq!(p.x.to_bits(), q.x.to_bits());
                    assert_eq!(p.y.to_bits(), q.y.to_bits());
                }
            }
        }
        assert_eq!(again.duration(), file.duration());
    }
    assert!(samples > 1000, "only {samples} samples generated");
}

#[test]
fn written_files_put_one_sample_on_a_line() {
    let file = random::file(7);
    let text = file.to_json_pretty();
    assert!(text.starts_with("{\n  \"format\": \"furrow-strokes\",\n  \"version\": 1,\n"));
    let sample_lines = text
        .lines()
        .filter(|l| l.trim_start().starts_with("{\"t\": "))
        .count();
    let samples: usize = file
        .events
        .iter()
        .map(|e| match e {
            Event::Stroke(s) => s.samples.len(),
            _ => 0,
        })
        .sum();
    assert_eq!(sample_lines, samples, "{text}");
    assert!(text.contains("\"gravity\": ["), "{text}");
    assert!(!text.contains("\"gravity\": [\n"), "{text}");
}

#[test]
fn save_writes_atomically_and_load_reads_back() {
    let dir = std::env::temp_dir().join(format!("furrow-stroke-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("saved.json");
    let file = random::file(11);
    file.save(&path).unwrap();
    assert_eq!(StrokeFile::load(&path).unwrap(), file);
    assert!(!dir.join(".saved.json.tmp").exists());
    let mut bad = file.clone();
    bad.canvas.width = f64::NAN;
    let e = bad.save(dir.join("bad.json")).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "{}: canvas.width: not a finite number (NaN)",
            dir.join("bad.json").display()
        )
    );
    assert!(!dir.join("bad.json").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}
