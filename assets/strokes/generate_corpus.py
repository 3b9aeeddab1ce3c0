"""Writes the painting corpus: glaze (three thin layers of different pigments), wet-on-wet
(two colours blended by a loaded brush) and round-word (a loaded round brush writing "hi").
The JSON files are the source the tests read; this script documents how they were made.
Run it from assets/strokes/."""
import json, math
from generate_examples_lib import hdr, samples, ramp, lerp

# Glaze: three thin layers, each offset from the last, of three pigments; then the paint
# settles for a moment. Where all three overlap the paint is one sheet 0.24 mm thick.
f = hdr(0.03, 0.02, ["cadmium_yellow", "cadmium_red", "ultramarine"], [{"id": "round", "preset": "round"}])
f["events"] = [
    {"type": "place_paint", "shape": {"kind": "layer", "min": [0.004, 0.004], "max": [0.018, 0.016], "thickness": 8e-5},
     "pigments": {"cadmium_yellow": 1.0}},
    {"type": "place_paint", "shape": {"kind": "layer", "min": [0.008, 0.006], "max": [0.022, 0.018], "thickness": 8e-5},
     "pigments": {"cadmium_red": 0.6}},
    {"type": "place_paint", "shape": {"kind": "layer", "min": [0.012, 0.002], "max": [0.026, 0.014], "thickness": 8e-5},
     "pigments": {"ultramarine": 0.5}},
    {"type": "wait", "duration": 0.2}]
json.dump(f, open("glaze.json", "w"), indent=1)

# Wet on wet: a yellow and a blue layer side by side; a flat brush loaded with white strokes
# back and forth across the seam, blending them.
f = hdr(0.03, 0.02, ["cadmium_yellow", "ultramarine", "titanium_white"],
        [{"id": "flat", "preset": "flat", "overrides": {"fibers": {"count": 40}}}])
def seam(s):
    return (0.015 + 0.006 * math.sin(2 * math.pi * 1.5 * s), 0.005 + 0.010 * s)
f["events"] = [
    {"type": "place_paint", "shape": {"kind": "layer", "min": [0.004, 0.003], "max": [0.015, 0.017], "thickness": 3e-4},
     "pigments": {"cadmium_yellow": 1.0}},
    {"type": "place_paint", "shape": {"kind": "layer", "min": [0.015, 0.003], "max": [0.026, 0.017], "thickness": 3e-4},
     "pigments": {"ultramarine": 1.0}},
    {"type": "load_brush", "pigments": {"titanium_white": 1.0}, "amount": 4e-9},
    samples(0.0, 0.45, seam, lambda s: ramp(s, 0.1, 0.9, 0.6), tilt=(15.0, 0.0), n=46)]
json.dump(f, open("wet-on-wet.json", "w"), indent=1)

# A loaded round brush writing "hi": the h's stem, its arch and leg, the i's stem, its dot.
f = hdr(0.045, 0.04, ["ultramarine"], [{"id": "round", "preset": "round", "overrides": {"fibers": {"count": 60}}}])
def arch_leg(s):
    if s < 0.6:
        a = math.pi * (1 - s / 0.6)
        return (0.017 + 0.005 * math.cos(a), 0.019 + 0.006 * math.sin(a))
    u = (s - 0.6) / 0.4
    return (0.022, 0.019 - u * 0.013)
press = lambda s: ramp(s, 0.15, 0.85, 0.6)
f["events"] = [
    {"type": "load_brush", "pigments": {"ultramarine": 1.0}, "amount": 1.5e-8},
    samples(0.0, 0.35, lerp((0.012, 0.034), (0.012, 0.006)), press, tilt=(10.0, 0.0)),
    samples(0.45, 0.85, arch_leg, press, tilt=(10.0, 0.0), n=41),
    samples(0.95, 1.2, lerp((0.032, 0.022), (0.032, 0.006)), press, tilt=(10.0, 0.0)),
    samples(1.3, 1.42, lerp((0.032, 0.0295), (0.0321, 0.0296)), lambda s: 0.5 * math.sin(math.pi * s), tilt=(5.0, 0.0)),
    {"type": "wait", "duration": 0.05}]
json.dump(f, open("round-word.json", "w"), indent=1)
