//! Unit tests of the codimensional operators (BRIEF §15).
