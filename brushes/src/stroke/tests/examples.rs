//! Every example in `assets/strokes/` reads, validates and round-trips.

use std::path::PathBuf;

use crate::stroke::{Event, StrokeFile};

fn examples() -> Vec<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../assets/strokes");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    files.sort();
    files
}

#[test]
fn every_example_round_trips() {
    let files = examples();
    assert!(files.len() >= 2, "examples: {files:?}");
    for path in files {
        let file = StrokeFile::load(&path).unwrap_or_else(|e| panic!("{e}"));
        let text = file.to_json_pretty();
        let again = StrokeFile::parse(&text, "written.json")
            .unwrap_or_else(|e| panic!("{}: written form: {e}\n{text}", path.display()));
        assert_eq!(again, file, "{}", path.display());
        assert_eq!(again.to_json_pretty(), text, "{}", path.display());
    }
}

#[test]
fn the_demo_example_has_the_documented_timeline() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../assets/strokes/studio.json");
    let file = StrokeFile::load(path).unwrap();
    assert_eq!(file.duration(), 2.1);
    let tl = file.timeline().unwrap();
    assert_eq!(tl.duration(), 2.1);
    let spans: Vec<(usize, usize, f64, f64)> = tl
        .strokes()
        .iter()
        .map(|s| (s.event, s.brush, s.start, s.end))
        .collect();
    assert_eq!(
        spans,
        vec![(5, 0, 0.2, 0.45), (9, 1, 0.8, 1.0), (11, 0, 1.3, 1.6)]
    );
    use crate::stroke::Action::*;
    let actions: Vec<_> = tl
        .entries()
        .iter()
        .map(|e| (e.time, e.event, e.action))
        .collect();
    assert_eq!(
        actions,
        vec![
            (0.0, 0, PlacePaint),
            (0.0, 1, PlacePaint),
            (0.0, 2, PlacePaint),
            (0.0, 3, LoadBrush { brush: 0 }),
            (0.2, 5, StrokeStart { brush: 0 }),
            (0.45, 5, StrokeEnd { brush: 0 }),
            (0.75, 7, BrushChange { brush: 1 }),
            (0.75, 8, LoadBrush { brush: 1 }),
            (0.8, 9, StrokeStart { brush: 1 }),
            (1.0, 9, StrokeEnd { brush: 1 }),
            (1.0, 10, Reload { brush: 1, load: 8 }),
            (1.3, 11, BrushChange { brush: 0 }),
            (1.3, 11, StrokeStart { brush: 0 }),
            (1.6, 11, StrokeEnd { brush: 0 }),
        ]
    );
    assert_eq!(tl.brush_at(0.7), Some(0));
    assert_eq!(tl.brush_at(0.75), Some(1));
    assert_eq!(tl.brush_at(1.3), Some(0));
    assert_eq!(tl.between(0.75, 1.0).len(), 3);
    assert!(matches!(file.events[10], Event::Reload));
    // Paths for the brush-preset module.
    let paths: Vec<String> = file.brush_overrides().map(|(p, _)| p).collect();
    assert_eq!(paths, ["brushes[0].overrides", "brushes[1].overrides"]);
    assert_eq!(
        StrokeFile::override_path(0, "stiffness_scale"),
        "brushes[0].overrides.stiffness_scale"
    );
}
