//! Particle parents per output frame (`parents_NNNNN.json`), for the post-process
//! recolouring of paper §9: a particle's colour φ at frame f is the weighted sum of its
//! parents' colours at frame f − 1, so colours can be chosen after the simulation ran once.
//!
//! Format: `{"frame": f, "previous_particles": n_prev, "parents": [...]}` with one entry per
//! particle of frame f: an integer `i` when the particle is particle `i` of frame f − 1
//! unmixed, or a list of `[i, weight]` pairs (weights sum to 1; empty for a particle a
//! source emitted since).

use crate::complex::mutation::{Lineage, Parents};

/// The JSON text of one frame's parents.
pub fn lineage_json(frame: usize, previous_particles: usize, lineage: &Lineage) -> String {
    let mut s =
        format!("{{\"frame\":{frame},\"previous_particles\":{previous_particles},\"parents\":[");
    for (k, p) in lineage.parents.iter().enumerate() {
        if k > 0 {
            s.push(',');
        }
        match p {
            Parents::Itself(i) => s.push_str(&i.to_string()),
            Parents::Mixed(v) => {
                s.push('[');
                for (j, (i, w)) in v.iter().enumerate() {
                    if j > 0 {
                        s.push(',');
                    }
                    s.push_str(&format!("[{i},{w:e}]"));
                }
                s.push(']');
            }
        }
    }
    s.push_str("]}\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parents_are_valid_json_with_one_entry_per_particle() {
        let lin = Lineage {
            parents: vec![
                Parents::Itself(0),
                Parents::Mixed(vec![(0, 0.25), (1, 0.75)]),
                Parents::Mixed(Vec::new()),
            ],
        };
        let text = lineage_json(3, 2, &lin);
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(v["parents"].as_array().unwrap().len(), 3);
        assert_eq!(v["parents"][0], 0);
        assert_eq!(v["parents"][1][1][1].as_f64(), Some(0.75));
        assert_eq!(v["parents"][2].as_array().unwrap().len(), 0);
    }
}
