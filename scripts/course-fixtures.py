#!/usr/bin/env python3
"""Writes the two synthetic inputs of docs/course.md whose truth is known, deterministically:

- fixtures/course/short-arc-1.csv … short-arc-5.csv: five sets of 20 "clicks" (x, y in pixels)
  on 15 degrees of a circle of radius 1000 px (curvature 1.0e-3 /px, the size of the course's
  images), each click off the curve by Gaussian noise of sigma 1.5 px (seeds 1…5): what the
  course's `ginput` gives on a short section.
- fixtures/course/synthetic-tube.png: a 640x480 camera-like image of a two-section tube over a
  dark plate with a light grid of 100 px pitch (5 mm): a gold outer section 8 px wide,
  curvature -1/1250 /px over 340 px, then a thin inner section 4 px wide, curvature -1/850 /px
  over 380 px (pixel coordinates, y down; negative = counter-clockwise on screen, as in the
  real images). No noise, so that the PNG stays small.

Standard library only (zlib for the PNG). Run from the repository root:
    python3 scripts/course-fixtures.py
"""
import math
import random
import struct
import zlib

SHORT_ARC = "fixtures/course/short-arc-{}.csv"
IMAGE = "fixtures/course/synthetic-tube.png"

# the tube of the synthetic image: (curvature 1/px, length px, radius px, colour)
SECTIONS = [(-1.0 / 1250.0, 340.0, 4.0, (225, 185, 80)), (-1.0 / 850.0, 380.0, 2.0, (200, 165, 170))]
START = (40.0, 465.0)
HEADING = math.radians(-15.0)  # direction of travel on screen (y down): up and to the right


def short_arc(seed):
    rng = random.Random(seed)
    radius, centre = 1000.0, (500.0, 1300.0)
    span = math.radians(15.0)
    lines = [f"# 20 clicks on 15 degrees of a circle of radius 1000 px (centre 500,1300), "
             f"sigma 1.5 px, seed {seed}: scripts/course-fixtures.py", "x,y"]
    for i in range(20):
        t = -math.pi / 2 - span / 2 + span * i / 19
        x = centre[0] + radius * math.cos(t) + rng.gauss(0.0, 1.5)
        y = centre[1] + radius * math.sin(t) + rng.gauss(0.0, 1.5)
        lines.append(f"{x:.2f},{y:.2f}")
    with open(SHORT_ARC.format(seed), "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")


def centreline():
    """Samples every 0.25 px: (x, y, section index); and the end point."""
    x, y = START
    heading = HEADING
    samples = []
    for index, (k, length, _, _) in enumerate(SECTIONS):
        s = 0.0
        while s <= length:
            a = heading + k * s
            samples.append((x + (math.sin(a) - math.sin(heading)) / k,
                            y + (math.cos(heading) - math.cos(a)) / k, index))
            s += 0.25
        a = heading + k * length
        x, y = x + (math.sin(a) - math.sin(heading)) / k, y + (math.cos(heading) - math.cos(a)) / k
        heading = a
    return samples, (x, y)


def image():
    w, h = 640, 480
    pixels = []
    for y in range(h):
        row = []
        for x in range(w):
            grid = (x - 20) % 100 < 3 or (y - 40) % 100 < 3
            shade = int(8 * x / w)  # a gentle illumination gradient
            row.append([185 + shade] * 3 if grid else [48 + shade, 46 + shade, 50 + shade])
        pixels.append(row)
    best = {}
    samples, _ = centreline()
    for (cx, cy, index) in samples:
        r = SECTIONS[index][2]
        for py in range(int(cy - r - 2), int(cy + r + 3)):
            for px in range(int(cx - r - 2), int(cx + r + 3)):
                if 0 <= px < w and 0 <= py < h:
                    d = math.hypot(px - cx, py - cy)
                    if d < best.get((px, py), (1e9, 0))[0]:
                        best[(px, py)] = (d, index)
    for (px, py), (d, index) in best.items():
        r, colour = SECTIONS[index][2], SECTIONS[index][3]
        coverage = min(max(r + 0.5 - d, 0.0), 1.0)
        light = 1.0 - 0.35 * min(d / r, 1.0) ** 2  # a round tube: brighter along its axis
        bg = pixels[py][px]
        pixels[py][px] = [round(bg[c] * (1 - coverage) + colour[c] * light * coverage) for c in range(3)]
    raw = b"".join(b"\x00" + bytes(v for p in row for v in p) for row in pixels)

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    with open(IMAGE, "wb") as f:
        f.write(png)


if __name__ == "__main__":
    for seed in range(1, 6):
        short_arc(seed)
    image()
    samples, end = centreline()
    print(f"tube from {START[0]:.0f},{START[1]:.0f} to {end[0]:.0f},{end[1]:.0f} (pixels)")
