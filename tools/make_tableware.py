#!/usr/bin/env python3
"""Generates the pour's meshes as binary STL (run from the repository root; the output is committed):

    tools/make_tableware.py [--bpt ../shared/data/teapot.bpt] [--out scenes/meshes] [--steps 10]

teapot.stl  Newell's teapot (teapot.bpt, 32 bicubic Bezier patches) tessellated at --steps x --steps quads
            per patch; vertices welded (the collapsed rows at the knob and the bottom centre become fans,
            their zero-area triangles dropped); every patch oriented outward by ray parity; z x 1.3 for
            the real pot's proportions (README of the data); scaled so that the body holds 0.8 litre up
            to the spout opening; bottom at z = 0, body axis at x = y = 0. An open shell (the spout and
            handle pierce the body, the lid sits loose): the solver treats it as a wall of a thickness.
teapot_open.stl  the same pot at twice the density with the body opened into the spout (the body's
            triangles inside the spout and the spout's inside the body cut), for the filled pot that
            pours by tilting alone.
teapot_capped.stl  the same pot at twice the density with the spout closed across its channel at 60 % of
            its length (a fan across the ring there): what stands behind the cap is the pot, so an
            emitter just downstream of it feeds the spout's upper part as the tea in the pot would
            (scenes/teapot_effect.json).
teacup.stl  a cup for ~200 ml as one closed surface of revolution (outer wall, rounded rim, inner wall,
            inner floor, foot ring) with a wall of 3 mm, plus a closed ring handle (a separate closed
            component). Watertight: every edge is shared by exactly two triangles.
"""
import argparse
import math
import os
import struct


def read_bpt(path):
    with open(path) as f:
        tok = f.read().split()
    n, k, patches = int(tok[0]), 1, []
    for _ in range(n):
        k += 2  # "3 3"
        pts = []
        for _ in range(16):
            pts.append((float(tok[k]), float(tok[k + 1]), float(tok[k + 2])))
            k += 3
        patches.append(pts)
    return patches


def bern(t):
    s = 1 - t
    return (s * s * s, 3 * t * s * s, 3 * t * t * s, t * t * t)


def eval_patch(p, u, v):
    bu, bv = bern(u), bern(v)
    x = y = z = 0.0
    for i in range(4):
        for j in range(4):
            w = bu[i] * bv[j]
            q = p[4 * i + j]
            x += w * q[0]
            y += w * q[1]
            z += w * q[2]
    return (x, y, z)


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


class Welder:
    """Merges vertices closer than a tolerance (quantised keys)."""

    def __init__(self, tol):
        self.tol, self.keys, self.verts = tol, {}, []

    def add(self, p):
        key = tuple(round(c / self.tol) for c in p)
        if key not in self.keys:
            self.keys[key] = len(self.verts)
            self.verts.append(p)
        return self.keys[key]


def ray_hits(origin, d, tris, verts):
    """Moeller-Trumbore hit count along the ray."""
    hits = 0
    for a, b, c in tris:
        va, vb, vc = verts[a], verts[b], verts[c]
        e1, e2 = sub(vb, va), sub(vc, va)
        pv = cross(d, e2)
        det = dot(e1, pv)
        if abs(det) < 1e-12:
            continue
        inv = 1.0 / det
        tv = sub(origin, va)
        u = dot(tv, pv) * inv
        if u < 0 or u > 1:
            continue
        qv = cross(tv, e1)
        v = dot(d, qv) * inv
        if v < 0 or u + v > 1:
            continue
        if dot(e2, qv) * inv > 1e-9:
            hits += 1
    return hits


BODY_PATCHES = range(4, 12)
SPOUT_PATCHES = (16, 17)


def point_in_polygon(px, py, poly):
    inside = False
    for (ax, ay), (bx, by) in zip(poly, poly[1:] + poly[:1]):
        if (ay > py) != (by > py) and px < ax + (py - ay) * (bx - ax) / (by - ay):
            inside = not inside
    return inside


def cut_spout_hole(patches, verts, per_patch):
    """Opens the body where the spout joins it, in Newell's units (before the stretch): the spout's
    triangles inside the body and the body's triangles inside the spout go. Only triangles wholly
    inside are cut, so what is left overlaps by up to one triangle and leaves no gap to leak through."""
    # The body is a surface of revolution: its radius as a function of height, interpolated between
    # dense samples of its profile (every sample's distance from the axis, sorted by height).
    prof = sorted((z, math.hypot(x, y)) for k in BODY_PATCHES for i in range(81)
                  for x, y, z in [eval_patch(patches[k], i / 80, 0.0), eval_patch(patches[k], 0.0, i / 80)])

    def body_radius(z):
        for (za, ra), (zb, rb) in zip(prof, prof[1:]):
            if za <= z <= zb and zb - za > 1e-9:
                return ra + (rb - ra) * (z - za) / (zb - za)
        return 0.0

    # The spout's cross-sections near the body: rings along the parameter in which x grows, each as its
    # mean x and its outline in the (y, z) plane (the rings there stand upright, across the x axis).
    p16 = patches[SPOUT_PATCHES[0]]
    along_u = abs(eval_patch(p16, 1, 0.5)[0] - eval_patch(p16, 0, 0.5)[0]) > abs(
        eval_patch(p16, 0.5, 1)[0] - eval_patch(p16, 0.5, 0)[0])
    rings = []
    for i in range(31):
        t = 0.3 * i / 30  # the first 30 % of the spout's length reaches well outside the body
        pts = []
        for k in SPOUT_PATCHES:
            half = [eval_patch(patches[k], t, c / 24) if along_u else eval_patch(patches[k], c / 24, t)
                    for c in range(25)]
            pts += half if not pts else list(reversed(half)) if dist2(half[0], pts[-1]) > dist2(half[-1], pts[-1]) else half
        mean_x = sum(q[0] for q in pts) / len(pts)
        rings.append((mean_x, [(q[1], q[2]) for q in pts]))

    def inside_spout(p):
        if p[0] < rings[0][0] - 0.05:
            return False
        mx, poly = min(rings, key=lambda r: abs(r[0] - p[0]))
        return abs(mx - p[0]) < 0.1 and point_in_polygon(p[1], p[2], poly)

    out, cut_body, cut_spout = [], 0, 0
    for k, tris in enumerate(per_patch):
        kept = []
        for t in tris:
            ps = [verts[v] for v in t]
            if k in BODY_PATCHES and all(q[0] > 0 and inside_spout(q) for q in ps):
                cut_body += 1
            elif k in SPOUT_PATCHES and all(math.hypot(q[0], q[1]) < body_radius(q[2]) - 1e-3 for q in ps):
                cut_spout += 1
            else:
                kept.append(t)
        out.append(kept)
    print(f"teapot spout hole: {cut_body} body triangles and {cut_spout} spout triangles cut")
    return out


def dist2(a, b):
    return (a[0] - b[0]) ** 2 + (a[1] - b[1]) ** 2 + (a[2] - b[2]) ** 2


def spout_cap(patches, weld, steps, u):
    """A fan across the spout's ring at parameter u (a multiple of 1 / steps, so it shares the ring's
    welded vertices): the two spout patches each give half the ring."""
    ring = [weld.add(eval_patch(patches[k], u, j / steps)) for k in SPOUT_PATCHES for j in range(steps + 1)]
    pts = [weld.verts[k] for k in ring]
    centre = weld.add(tuple(sum(q[c] for q in pts) / len(pts) for c in range(3)))
    return [(centre, a, b) for a, b in zip(ring, ring[1:] + ring[:1]) if len({centre, a, b}) == 3]


def teapot(bpt, steps, litres, open_spout=False, cap_at=None, scale=None):
    patches = read_bpt(bpt)
    weld = Welder(1e-5)
    per_patch = []
    for p in patches:
        grid = [[weld.add(eval_patch(p, i / steps, j / steps)) for j in range(steps + 1)] for i in range(steps + 1)]
        tris = []
        for i in range(steps):
            for j in range(steps):
                a, b, c, d = grid[i][j], grid[i + 1][j], grid[i + 1][j + 1], grid[i][j + 1]
                for t in ((a, b, c), (a, c, d)):
                    if len(set(t)) == 3:  # collapsed rows (knob, bottom centre) give zero-area triangles
                        tris.append(t)
        per_patch.append(tris)
    if cap_at is not None:
        per_patch.append(spout_cap(patches, weld, steps, round(cap_at * steps) / steps))
    verts = weld.verts
    all_tris = [t for tris in per_patch for t in tris]
    # Outward by ray parity: a ray from just outside a patch's triangles along their normal crosses the
    # (nearly closed) pot an even number of times when the normal points out. Majority of 5 triangles.
    oriented = []
    for tris in per_patch:
        votes = 0
        for t in tris[:: max(1, len(tris) // 5)][:5]:
            a, b, c = (verts[k] for k in t)
            n = cross(sub(b, a), sub(c, a))
            ln = math.sqrt(dot(n, n))
            if ln == 0:
                continue
            n = (n[0] / ln, n[1] / ln, n[2] / ln)
            cen = ((a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3, (a[2] + b[2] + c[2]) / 3)
            o = (cen[0] + 1e-4 * n[0], cen[1] + 1e-4 * n[1], cen[2] + 1e-4 * n[2])
            votes += 1 if ray_hits(o, n, all_tris, verts) % 2 == 0 else -1
        oriented.append(tris if votes >= 0 else [(a, c, b) for a, b, c in tris])
    if open_spout:
        oriented = cut_spout_hole(patches, verts, oriented)
    oriented = [t for tris in oriented for t in tris]
    # Real proportions, then scale so the body holds `litres` up to the spout opening (z = 2.4 before the
    # stretch): the body is a surface of revolution, V = int pi r(z)^2 dz, r from the body patches.
    verts = [(x, y, 1.3 * z) for x, y, z in verts]
    zs = 2.4 * 1.3
    nslab = 200
    vol = 0.0
    for k in range(nslab):
        z = (k + 0.5) * zs / nslab
        # the largest radius of a body vertex near this height, off the spout and handle (|y| large there)
        r = max((math.hypot(x, y) for x, y, vz in verts if abs(vz - z) < zs / 40 and abs(y) > 0.5 * math.hypot(x, y)),
                default=0.0)
        vol += math.pi * r * r * zs / nslab
    if scale is None:
        scale = (litres * 1e-3 / vol) ** (1.0 / 3.0)
    verts = [(x * scale, y * scale, z * scale) for x, y, z in verts]
    return verts, oriented, scale


def revolve(profile, segments):
    """Closed surface of revolution about z from a closed profile [(r, z)] listed with the solid on its
    left when walked; r = 0 points become poles."""
    verts, index = [], {}
    tris = []

    def vid(k, s):
        r, z = profile[k]
        if r == 0.0:
            key = ("pole", k)
            if key not in index:
                index[key] = len(verts)
                verts.append((0.0, 0.0, z))
            return index[key]
        key = (k, s % segments)
        if key not in index:
            a = 2 * math.pi * (s % segments) / segments
            index[key] = len(verts)
            verts.append((r * math.cos(a), r * math.sin(a), z))
        return index[key]

    n = len(profile)
    for k in range(n):
        k2 = (k + 1) % n
        for s in range(segments):
            a, b, c, d = vid(k, s), vid(k2, s), vid(k2, s + 1), vid(k, s + 1)
            for t in ((a, b, c), (a, c, d)):
                if len(set(t)) == 3:
                    tris.append(t)
    return verts, tris


def torus_arc(center_x, center_z, major, minor, seg_major, seg_minor):
    """A closed torus in the xz-plane around (center_x, 0, center_z) (the handle ring)."""
    verts, tris = [], []
    for i in range(seg_major):
        a = 2 * math.pi * i / seg_major
        cx, cz = center_x + major * math.cos(a), center_z + major * math.sin(a)
        for j in range(seg_minor):
            b = 2 * math.pi * j / seg_minor
            # tube circle in the plane spanned by the ring's radial direction and y
            rx, rz = math.cos(a), math.sin(a)
            verts.append((cx + minor * math.cos(b) * rx, minor * math.sin(b), cz + minor * math.cos(b) * rz))
    for i in range(seg_major):
        for j in range(seg_minor):
            a = i * seg_minor + j
            b = ((i + 1) % seg_major) * seg_minor + j
            c = ((i + 1) % seg_major) * seg_minor + (j + 1) % seg_minor
            d = i * seg_minor + (j + 1) % seg_minor
            tris += [(a, c, b), (a, d, c)]
    return verts, tris


def teacup():
    """~200 ml cup: inner radius 38 mm at the rim, 30 mm at the floor, 55 mm deep inside, wall 3 mm."""
    w, h_in, r_top, r_bot, floor = 0.003, 0.055, 0.038, 0.030, 0.006
    prof_in = []
    prof_out = []
    n = 16
    for k in range(n + 1):
        t = k / n
        z = floor + h_in * t
        r = r_bot + (r_top - r_bot) * t ** 1.5  # a gently flaring bowl
        prof_in.append((r, z))
        prof_out.append((r + w, z))
    # Walk: foot centre -> foot ring -> outer wall up -> rim -> inner wall down -> inner floor centre.
    profile = [(0.0, 0.0), (r_bot - 0.004, 0.0), (r_bot - 0.004 + 0.002, 0.0)]
    profile += [(r_bot - 0.002, 0.003), (r_bot + w, floor)]
    profile += prof_out[1:]
    profile += [(r_top + 0.5 * w, floor + h_in + 0.0015)]  # rounded rim
    profile += list(reversed(prof_in))[:-1]
    profile += [(r_bot, floor), (0.0, floor)]
    # Revolved with the solid on the left: reverse if the area sign says the walk runs clockwise in (r, z).
    area = sum(a[0] * b[1] - b[0] * a[1] for a, b in zip(profile, profile[1:] + profile[:1]))
    if area > 0:
        profile = list(reversed(profile))
    verts, tris = revolve(profile, 64)
    # Handle: a ring on the -x side, half buried in the wall.
    hv, ht = torus_arc(-(r_top + 0.012), floor + 0.03, 0.016, 0.0045, 32, 12)
    off = len(verts)
    verts += hv
    tris += [(a + off, b + off, c + off) for a, b, c in ht]
    # Make the body outward by signed volume.
    vol = sum(dot(verts[a], cross(verts[b], verts[c])) for a, b, c in tris[: len(tris) - len(ht)]) / 6.0
    if vol < 0:
        tris = [(a, c, b) for a, b, c in tris[: len(tris) - len(ht)]] + tris[len(tris) - len(ht):]
    return verts, tris, sum(math.pi * r * r * h_in / n for r, _ in prof_in[1:])


def write_stl(path, verts, tris, header):
    with open(path, "wb") as f:
        f.write(header.encode()[:80].ljust(80, b" "))
        f.write(struct.pack("<I", len(tris)))
        for a, b, c in tris:
            va, vb, vc = verts[a], verts[b], verts[c]
            n = cross(sub(vb, va), sub(vc, va))
            ln = math.sqrt(dot(n, n)) or 1.0
            f.write(struct.pack("<12fH", n[0] / ln, n[1] / ln, n[2] / ln, *va, *vb, *vc, 0))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bpt", default=os.path.join("..", "shared", "data", "teapot.bpt"))
    ap.add_argument("--out", default=os.path.join("scenes", "meshes"))
    ap.add_argument("--steps", type=int, default=10)
    ap.add_argument("--litres", type=float, default=0.8)
    args = ap.parse_args()
    if not os.path.exists(args.bpt):
        raise SystemExit(f"make_tableware: {args.bpt} not found; pass --bpt PATH to Newell's teapot.bpt")
    os.makedirs(args.out, exist_ok=True)
    v, t, scale = teapot(args.bpt, args.steps, args.litres)
    plain_scale = scale
    write_stl(os.path.join(args.out, "teapot.stl"), v, t, f"teapour teapot {args.litres} l, Newell x{scale:.5f}")
    print(f"teapot.stl: {len(t)} triangles, {len(v)} vertices, scale {scale:.5f} m per Newell unit, "
          f"height {max(p[2] for p in v):.3f} m, spout opening near x = {3.0 * scale:.3f} m, z = {2.4 * 1.3 * scale:.3f} m")
    # The filled pot's mesh: the same pot, finer, with the body opened into the spout.
    v, t, scale = teapot(args.bpt, 2 * args.steps, args.litres, open_spout=True)
    write_stl(os.path.join(args.out, "teapot_open.stl"), v, t,
              f"teapour teapot {args.litres} l, spout open, Newell x{scale:.5f}")
    print(f"teapot_open.stl: {len(t)} triangles, {len(v)} vertices")
    # The teapot-effect scene's pot: finer, the spout capped at 60 % of its length, at teapot.stl's scale
    # (the finer body's volume estimate differs by 5 %), so that the two scenes pour from the same pot.
    v, t, _ = teapot(args.bpt, 2 * args.steps, args.litres, cap_at=0.6, scale=plain_scale)
    write_stl(os.path.join(args.out, "teapot_capped.stl"), v, t,
              f"teapour teapot {args.litres} l, spout capped, Newell x{plain_scale:.5f}")
    print(f"teapot_capped.stl: {len(t)} triangles, {len(v)} vertices")
    v, t, vol = teacup()
    write_stl(os.path.join(args.out, "teacup.stl"), v, t, "teapour teacup")
    print(f"teacup.stl: {len(t)} triangles, inside volume to the rim {vol * 1e6:.0f} ml")


if __name__ == "__main__":
    main()
