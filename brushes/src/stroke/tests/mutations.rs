//! Seeded random damage to valid files (the in-CI cousin of `brushes/fuzz`): the reader never
//! panics, and whatever it still accepts writes back and re-reads to an equal file.

use super::random::{self, Rng};
use crate::stroke::StrokeFile;

/// Bytes that make interesting JSON damage.
const TOKENS: &[&str] = &[
    "{",
    "}",
    "[",
    "]",
    ",",
    ":",
    "\"",
    "-",
    "0",
    "1e999",
    "NaN",
    "null",
    "true",
    "\"t\"",
    "\"type\"",
    "\"stroke\"",
    "\"reload\"",
    "\"samples\"",
    "[]",
    "{}",
    "-1",
    "0.5",
    "\\u0000",
];

fn mutate(r: &mut Rng, text: &str) -> String {
    let mut s = text.to_string();
    for _ in 0..1 + r.next_u64() % 4 {
        let len = s.len();
        let at = |r: &mut Rng, s: &str| {
            let mut i = (r.next_u64() % (s.len() as u64 + 1)) as usize;
            while !s.is_char_boundary(i) {
                i -= 1;
            }
            i
        };
        match r.next_u64() % 4 {
            0 if len > 0 => {
                let i = at(r, &s);
                let j = (i + 1 + (r.next_u64() % 8) as usize).min(len);
                let j = (j..=len).find(|&j| s.is_char_boundary(j)).unwrap_or(len);
                s.replace_range(i..j, "");
            }
            1 => {
                let i = at(r, &s);
                s.insert_str(i, TOKENS[(r.next_u64() % TOKENS.len() as u64) as usize]);
            }
            2 => {
                let i = at(r, &s);
                s.truncate(i);
            }
            _ => {
                // Swap a digit for another (keeps the file plausible, often still valid).
                let digits: Vec<usize> = s
                    .match_indices(|c: char| c.is_ascii_digit())
                    .map(|m| m.0)
                    .collect();
                if !digits.is_empty() {
                    let i = digits[(r.next_u64() % digits.len() as u64) as usize];
                    let d = (b'0' + (r.next_u64() % 10) as u8) as char;
                    s.replace_range(i..i + 1, &d.to_string());
                }
            }
        }
    }
    s
}

#[test]
fn damaged_files_give_errors_or_round_trip() {
    let mut r = Rng::new(0xf0f0);
    let (mut accepted, mut rejected) = (0, 0);
    for seed in 0..40 {
        let text = random::file(seed).to_json_pretty();
        for _ in 0..50 {
            let bad = mutate(&mut r, &text);
            match StrokeFile::parse(&bad, "damaged.json") {
                Ok(f) => {
                    accepted += 1;
                    let again = StrokeFile::parse(&f.to_json_pretty(), "again.json").unwrap();
                    assert_eq!(again, f);
                }
                Err(e) => {
                    rejected += 1;
                    let shown = e.to_string();
                    assert!(shown.starts_with("damaged.json: "), "{shown}");
                    assert!(!e.message.is_empty());
                }
            }
        }
    }
    assert!(
        accepted > 50 && rejected > 500,
        "accepted {accepted}, rejected {rejected}"
    );
}
