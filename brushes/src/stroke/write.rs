//! Writing stroke files: JSON with the header first, f64 written shortest-round-trip (so a
//! read-back is bit-exact), and a layout meant for people and diffs: objects and arrays of
//! containers one entry per line, but arrays of scalars (`[0.0, 0.0, -9.81]`) and samples
//! (`{"t": 0.1, "x": 0.02, "y": 0.03}`, and anything nested at the same depth or deeper) on
//! one line each.

use std::io::{self, Write};

use serde::Serialize;
use serde_json::ser::{CompactFormatter, Formatter};

use super::migrate::{CURRENT_VERSION, FORMAT};
use super::model::StrokeFile;

/// The header and the body, in this key order.
#[derive(Serialize)]
struct Written<'a> {
    format: &'static str,
    version: u64,
    #[serde(flatten)]
    file: &'a StrokeFile,
}

/// Containers opened at this nesting depth or deeper (the root object is depth 1; a sample
/// object is depth 5: root → `events` → event → `samples` → sample) go on one line.
const ONE_LINE_DEPTH: usize = 5;

/// `file` as JSON text, ending in a newline.
pub(crate) fn to_json(file: &StrokeFile) -> String {
    let mut out = Vec::new();
    let mut ser = serde_json::Serializer::with_formatter(&mut out, Layout::default());
    let written = Written {
        format: FORMAT,
        version: CURRENT_VERSION,
        file,
    };
    // Writing these types into memory cannot fail: every map key is a string and the writer
    // is a Vec. (Non-finite f64 are written as `null`; `validate` rejects them beforehand.)
    written
        .serialize(&mut ser)
        .expect("a StrokeFile always serializes");
    out.push(b'\n');
    String::from_utf8(out).expect("serde_json writes UTF-8")
}

/// An open container.
#[derive(Clone, Copy)]
struct Frame {
    /// Written on one line.
    one_line: bool,
    /// An array whose layout waits for its first element.
    undecided: bool,
    /// Entries written so far.
    count: usize,
}

/// A [`Formatter`] with the layout of the module docs.
#[derive(Default)]
struct Layout {
    stack: Vec<Frame>,
}

impl Layout {
    fn newline<W: ?Sized + Write>(&self, w: &mut W, depth: usize) -> io::Result<()> {
        w.write_all(b"\n")?;
        for _ in 0..depth {
            w.write_all(b"  ")?;
        }
        Ok(())
    }

    /// Called before any value: an undecided array takes its layout from its first element
    /// (one line if it is a scalar) and writes the line break that element needs.
    fn settle<W: ?Sized + Write>(&mut self, w: &mut W, scalar: bool) -> io::Result<()> {
        let depth = self.stack.len();
        if let Some(top) = self.stack.last_mut()
            && top.undecided
        {
            top.undecided = false;
            top.one_line = scalar;
            if !scalar {
                self.newline(w, depth)?;
            }
        }
        Ok(())
    }

    fn open(&mut self, one_line: bool, undecided: bool) {
        let one_line = one_line
            || self.stack.last().is_some_and(|f| f.one_line)
            || self.stack.len() + 1 >= ONE_LINE_DEPTH;
        self.stack.push(Frame {
            one_line,
            undecided: undecided && !one_line,
            count: 0,
        });
    }

    fn entry<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        let depth = self.stack.len();
        let Some(top) = self.stack.last_mut() else {
            return Ok(());
        };
        let (first, one_line, undecided) = (top.count == 0, top.one_line, top.undecided);
        top.count += 1;
        if !first {
            w.write_all(b",")?;
        }
        if one_line {
            if !first {
                w.write_all(b" ")?;
            }
        } else if !undecided {
            self.newline(w, depth)?;
        }
        Ok(())
    }

    fn close<W: ?Sized + Write>(&mut self, w: &mut W, bracket: &[u8]) -> io::Result<()> {
        let frame = self.stack.pop().unwrap_or(Frame {
            one_line: true,
            undecided: false,
            count: 0,
        });
        if !frame.one_line && !frame.undecided && frame.count > 0 {
            self.newline(w, self.stack.len())?;
        }
        w.write_all(bracket)
    }
}

macro_rules! scalar {
    ($($name:ident($t:ty)),* $(,)?) => {$(
        fn $name<W: ?Sized + Write>(&mut self, w: &mut W, v: $t) -> io::Result<()> {
            self.settle(w, true)?;
            CompactFormatter.$name(w, v)
        }
    )*};
}

impl Formatter for Layout {
    scalar!(
        write_bool(bool),
        write_i8(i8),
        write_i16(i16),
        write_i32(i32),
        write_i64(i64),
        write_i128(i128),
        write_u8(u8),
        write_u16(u16),
        write_u32(u32),
        write_u64(u64),
        write_u128(u128),
        write_f32(f32),
        write_f64(f64),
        write_number_str(&str),
        write_raw_fragment(&str),
    );

    fn write_null<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.settle(w, true)?;
        CompactFormatter.write_null(w)
    }

    fn begin_string<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        // Keys are strings too; `settle` only acts on an array awaiting its first element.
        self.settle(w, true)?;
        CompactFormatter.begin_string(w)
    }

    fn begin_array<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.settle(w, false)?;
        self.open(false, true);
        w.write_all(b"[")
    }

    fn end_array<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.close(w, b"]")
    }

    fn begin_array_value<W: ?Sized + Write>(&mut self, w: &mut W, _first: bool) -> io::Result<()> {
        self.entry(w)
    }

    fn end_array_value<W: ?Sized + Write>(&mut self, _w: &mut W) -> io::Result<()> {
        Ok(())
    }

    fn begin_object<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.settle(w, false)?;
        self.open(false, false);
        w.write_all(b"{")
    }

    fn end_object<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.close(w, b"}")
    }

    fn begin_object_key<W: ?Sized + Write>(&mut self, w: &mut W, _first: bool) -> io::Result<()> {
        self.entry(w)
    }

    fn end_object_key<W: ?Sized + Write>(&mut self, _w: &mut W) -> io::Result<()> {
        Ok(())
    }

    fn begin_object_value<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        w.write_all(b": ")
    }

    fn end_object_value<W: ?Sized + Write>(&mut self, _w: &mut W) -> io::Result<()> {
        Ok(())
    }
}
