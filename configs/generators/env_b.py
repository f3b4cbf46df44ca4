"""Generates Environment B's eight irregular convex prisms (seen from above).

The paper gives no layout, only "8 irregular prism obstacles, workspace
occupancy 35 %, multi-obstacle cross-distribution". This script fixed the
layout once (seeded); configs/env_b.toml holds its output, and the scenario
file, not this script, is the source of truth. Run: python3 env_b.py
"""
import math
import random

import sys
SEED = int(sys.argv[1]) if len(sys.argv) > 1 else 357
rng = random.Random(SEED)
CELL = 1000 / 3
# A 3x3 grid of cells minus the top-left one: eight obstacles whose gaps form
# crossing corridors, narrowest where two obstacles lean toward each other.
cells = [(i, j) for j in range(3) for i in range(3) if (i, j) != (0, 2)]
TARGET_AREA = 0.35 * 1000 * 1000 / len(cells)


def hull(points):
    pts = sorted(points)
    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return lower[:-1] + upper[:-1]


def area_centroid(poly):
    a = cx = cy = 0.0
    for (x0, y0), (x1, y1) in zip(poly, poly[1:] + poly[:1]):
        c = x0 * y1 - x1 * y0
        a += c
        cx += (x0 + x1) * c
        cy += (y0 + y1) * c
    a *= 0.5
    return a, (cx / (6 * a), cy / (6 * a))


polys = []
for (i, j) in cells:
    cx = (i + 0.5) * CELL + rng.uniform(-25, 25)
    cy = (j + 0.5) * CELL + rng.uniform(-25, 25)
    n = rng.randint(6, 8)
    base = rng.uniform(0, 2 * math.pi)
    stretch = rng.uniform(1.0, 1.5)
    pts = []
    for k in range(n):
        t = base + 2 * math.pi * k / n + rng.uniform(-0.3, 0.3)
        r = rng.uniform(0.7, 1.0)
        pts.append((r * stretch * math.cos(t), r / stretch * math.sin(t)))
    rot = rng.uniform(0, math.pi)
    pts = [(x * math.cos(rot) - y * math.sin(rot), x * math.sin(rot) + y * math.cos(rot)) for x, y in pts]
    poly = hull(pts)
    a, (gx, gy) = area_centroid(poly)
    s = math.sqrt(TARGET_AREA * rng.uniform(0.85, 1.15) / a)
    polys.append([(round(cx + s * (x - gx), 1), round(cy + s * (y - gy), 1)) for x, y in poly])

# Rescale the areas' jitter so the total is 35 % exactly (to 0.1 px rounding).
total = sum(area_centroid(p)[0] for p in polys)
k = math.sqrt(0.35e6 / total)
out = []
for p in polys:
    _, (gx, gy) = area_centroid(p)
    q = [(gx + k * (x - gx), gy + k * (y - gy)) for x, y in p]
    # Keep every prism inside the map (10 px margin) so occupancy is honest.
    dx = max(0, 10 - min(x for x, _ in q)) - max(0, max(x for x, _ in q) - 990)
    dy = max(0, 10 - min(y for _, y in q)) - max(0, max(y for _, y in q) - 990)
    out.append([(round(x + dx, 1), round(y + dy, 1)) for x, y in q])


def seg_dist(p, a, b):
    ax, ay = a; bx, by = b; px, py = p
    dx, dy = bx - ax, by - ay
    t = max(0, min(1, ((px - ax) * dx + (py - ay) * dy) / (dx * dx + dy * dy)))
    return math.hypot(px - ax - t * dx, py - ay - t * dy)


def poly_dist(p, q):
    return min(min(seg_dist(v, a, b) for a, b in zip(q, q[1:] + q[:1])) for v in p)


for idx, p in enumerate(out):
    print("[[world.obstacles]]")
    print('shape = "convex_polygon"')
    print(f'label = "prism-{idx + 1}"')
    print("vertices = [" + ", ".join(f"[{x:.1f}, {y:.1f}]" for x, y in p) + "]")
    print()
total = sum(area_centroid(p)[0] for p in out)
gaps = sorted(min(poly_dist(p, q), poly_dist(q, p)) for a, p in enumerate(out) for b, q in enumerate(out) if a < b)
print(f"# occupancy {total / 1e6:.4f}; narrowest gaps {[round(g) for g in gaps[:6]]}")
for name, pt in (("start", (50, 50)), ("goal", (950, 950))):
    print(f"# {name} clearance {min(min(seg_dist(pt, a, b) for a, b in zip(p, p[1:] + p[:1])) for p in out):.1f}")
