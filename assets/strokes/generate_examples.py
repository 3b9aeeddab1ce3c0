"""Writes the example stroke files flat-stroke, round-dab, two-pigment-mix and letters-drag
(the golden-image set of tests/golden with demo and glob-drag). The JSON files are the
source the tests read; this script only documents how their samples were made. Run it from
assets/strokes/."""
import json, math
from generate_examples_lib import hdr, samples, ramp, lerp

# 1. One flat-brush stroke of loaded red paint on the bare canvas.
f = hdr(0.03, 0.015, ["cadmium_red"],
        [{"id": "flat", "preset": "flat", "overrides": {"fibers": {"count": 40}}}])
f["events"] = [
    {"type": "load_brush", "pigments": {"cadmium_red": 1.0}, "amount": 1.2e-8},
    samples(0.0, 0.4, lerp((0.007, 0.0075), (0.024, 0.0075)), ramp, tilt=(20.0, 0.0), twist=90.0)]
json.dump(f, open("flat-stroke.json", "w"), indent=1)

# 2. A round-brush dab: pressed with a ramp from 0 to full and lifted, barely moving.
f = hdr(0.015, 0.015, ["ultramarine"], [{"id": "round", "preset": "round"}])
f["events"] = [
    {"type": "load_brush", "pigments": {"ultramarine": 1.0}, "amount": 6e-9},
    samples(0.0, 0.3, lerp((0.0070, 0.0075), (0.0080, 0.0075)),
            lambda s: min(1.0, s / 0.7) if s < 0.85 else (1 - s) / 0.15, tilt=(10.0, 0.0))]
json.dump(f, open("round-dab.json", "w"), indent=1)

# 3. Two pigments mixed: a yellow and a blue glob side by side, a round brush zigzags through both.
f = hdr(0.02, 0.015, ["ultramarine", "cadmium_yellow"], [{"id": "round", "preset": "round"}])
def zig(s):
    return (0.005 + 0.010 * s, 0.0075 + 0.002 * math.sin(2 * math.pi * 2 * s))
f["events"] = [
    {"type": "place_paint", "shape": {"kind": "glob", "center": [0.0085, 0.0075], "radius": 0.002, "height": 0.0012},
     "pigments": {"cadmium_yellow": 1.0}},
    {"type": "place_paint", "shape": {"kind": "glob", "center": [0.0115, 0.0075], "radius": 0.002, "height": 0.0012},
     "pigments": {"ultramarine": 1.0}},
    samples(0.0, 0.45, zig, lambda s: ramp(s, 0.1, 0.9, 0.8), tilt=(15.0, 0.0), n=46)]
json.dump(f, open("two-pigment-mix.json", "w"), indent=1)

# 5. Painted letters dragged through (paper Figure 11): the letter A (mask) in red,
#    one flat-brush stroke across it. (Paint is laid on the bare canvas: placed paint may not
#    overlap other paint.)
f = hdr(0.02, 0.02, ["cadmium_red"],
        [{"id": "flat", "preset": "flat", "overrides": {"fibers": {"count": 40}}}])
f["events"] = [
    {"type": "place_paint", "shape": {"kind": "mask", "path": "../masks/letter-a.png", "min": [0.004, 0.004], "max": [0.016, 0.016], "thickness": 0.0004},
     "pigments": {"cadmium_red": 1.0}},
    samples(0.0, 0.4, lerp((0.003, 0.010), (0.017, 0.010)), ramp, tilt=(20.0, 0.0), twist=90.0)]
json.dump(f, open("letters-drag.json", "w"), indent=1)

# The embedded demo (`furrow replay` with no file): two painted shapes, an L of cadmium red
# and a bar of ultramarine with a glob of titanium white, dragged through by one flat-brush
# stroke and dabbed with a round brush.
f = hdr(0.03, 0.02, ["titanium_white", "ultramarine", "cadmium_red"],
        [{"id": "flat", "preset": "flat", "overrides": {"fibers": {"count": 40}}},
         {"id": "round", "preset": "round"}], frame=1 / 30, seed=20150812)
f["events"] = [
    {"type": "place_paint", "shape": {"kind": "polygons", "thickness": 0.0004, "polygons": [
        [[0.004, 0.004], [0.012, 0.004], [0.012, 0.007], [0.007, 0.007], [0.007, 0.016], [0.004, 0.016]]]},
     "pigments": {"cadmium_red": 1.0}},
    {"type": "place_paint", "shape": {"kind": "polygons", "thickness": 0.0004, "polygons": [
        [[0.016, 0.004], [0.026, 0.004], [0.026, 0.008], [0.016, 0.008]]]},
     "pigments": {"ultramarine": 0.8, "titanium_white": 0.2}},
    samples(0.0, 0.45, lerp((0.003, 0.0055), (0.027, 0.0055)), ramp, tilt=(20.0, 0.0), twist=90.0),
    {"type": "brush_change", "brush": "round"},
    {"type": "load_brush", "pigments": {"titanium_white": 1.0}, "amount": 3e-9},
    samples(0.6, 0.85, lerp((0.020, 0.013), (0.022, 0.0135)),
            lambda s: min(0.8, s / 0.5) if s < 0.85 else 0.8 * (1 - s) / 0.15, tilt=(10.0, 0.0)),
]
json.dump(f, open("demo.json", "w"), indent=1)
