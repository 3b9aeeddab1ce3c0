"""Helpers of the stroke-file generators (generate_examples.py, generate_corpus.py)."""
def hdr(w, h, pigments, brushes, frame=0.05, seed=1, materials=None):
    return {"format": "furrow-strokes", "version": 1,
            "canvas": {"width": w, "height": h, "friction": 1.0},
            "simulation": {"cfl": 1.0, "max_dt": 0.001, "frame_interval": frame, "remesh": True},
            "materials": materials or [{"name": "paint", "preset": "brush-paint"}],
            "paint_material": "paint", "seed": seed, "pigments": pigments,
            "brushes": brushes, "events": []}
def samples(t0, t1, path, pressure, tilt=(20.0, 0.0), twist=0.0, n=None):
    n = n or max(8, int((t1 - t0) / 0.01) + 1)
    out = []
    for i in range(n):
        s = i / (n - 1)
        x, y = path(s)
        out.append({"t": round(t0 + s * (t1 - t0), 6), "x": round(x, 6), "y": round(y, 6),
                    "pressure": round(pressure(s), 4), "tilt": {"x": tilt[0], "y": tilt[1]},
                    "twist": twist})
    return {"type": "stroke", "reported": ["pressure", "tilt", "twist"], "samples": out}
def ramp(s, up=0.15, down=0.85, top=0.7):
    if s < up: return top * s / up
    if s > down: return top * (1 - s) / (1 - down)
    return top
def lerp(a, b):
    return lambda s: (a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1]))
