#!/usr/bin/env python3
"""The pile of benchmarks/dem_pile.hpp as a LAMMPS data file for body rounded/polygon.

N irregular hexagons (circumradius R = 0.5 m, each vertex at R (1 + u), u uniform in
[-0.015, 0.015]) on a honeycomb lattice with sqrt(N) columns, pointed top and bottom, in a box of
inner width w sqrt(N) + w / 2 (w = sqrt(3) R), 2650 kg/m^3, each hexagon 3 % smaller (see main). The lattice and the jitter's
distribution are those of dem_pile.hpp; the draws come from Python's generator (seed 1), so the
piles are alike, not bit-identical. Usage: make_pile.py N DATA_FILE (prints the box width).
"""
import math
import random
import sys


def hexagon(centre, r, rng, shrink):
    v = []
    for i in range(6):
        s = shrink * r * (1 + rng.uniform(-0.015, 0.015))
        v.append((centre[0] + s * math.cos((2 * i + 1) * math.pi / 6), centre[1] + s * math.sin((2 * i + 1) * math.pi / 6)))
    return v


def area_centroid_inertia(v, density):
    """Area, centroid and polar moment about the centroid (per unit thickness) of a CCW polygon."""
    a2 = cx = cy = 0.0
    for (x0, y0), (x1, y1) in zip(v, v[1:] + v[:1]):
        t = x0 * y1 - x1 * y0
        a2 += t
        cx += t * (x0 + x1)
        cy += t * (y0 + y1)
    area = a2 / 2
    c = (cx / (3 * a2), cy / (3 * a2))
    j = 0.0
    for (x0, y0), (x1, y1) in zip(v, v[1:] + v[:1]):
        x0, y0, x1, y1 = x0 - c[0], y0 - c[1], x1 - c[0], y1 - c[1]
        t = x0 * y1 - x1 * y0
        j += t * (x0 * x0 + x0 * x1 + x1 * x1 + y0 * y0 + y0 * y1 + y1 * y1)
    return area, c, density * j / 12


def main():
    n, path = int(sys.argv[1]), sys.argv[2]
    r, density, rounded = 0.5, 2650.0, 0.02  # rounded: the vertex circles' diameter [m]
    # Grown back by the rounding: LAMMPS 2021's pair style keeps at most 4 contacts per pair in a
    # fixed array (it aborts on stack smashing with the pile's initial overlaps), so the hexagons
    # start 3 % smaller and settle into contact under gravity.
    shrink = 0.97
    w = math.sqrt(3) * r
    columns = math.ceil(math.sqrt(n))
    width = w * columns + w / 2
    rows = math.ceil(n / columns)
    height = r + 1.5 * r * rows + r
    rng = random.Random(1)
    atoms, bodies = [], []
    for k in range(n):
        c, row = k % columns, k // columns
        centre = (w / 2 + w * c + (w / 2 if row % 2 else 0.0), r + 1.5 * r * row)
        v = hexagon(centre, r, rng, shrink)
        area, cm, izz = area_centroid_inertia(v, density)
        atoms.append(f"{k + 1} 1 1 {density * area:.10g} {cm[0]:.12g} {cm[1]:.12g} 0")
        coords = " ".join(f"{x - cm[0]:.12g} {y - cm[1]:.12g} 0" for x, y in v)
        bodies.append(f"{k + 1} 1 {6 + 3 * 6 + 1}\n6\n{izz / 2:.10g} {izz / 2:.10g} {izz:.10g} 0 0 0\n{coords}\n{rounded}")
    with open(path, "w") as out:
        out.write(f"hexagon pile, {n} bodies (sbfdem benchmarks/lammps/make_pile.py)\n\n")
        out.write(f"{n} atoms\n{n} bodies\n1 atom types\n\n")
        out.write(f"-1 {width + 1:.12g} xlo xhi\n-1 {2 * height + 10:.12g} ylo yhi\n-0.5 0.5 zlo zhi\n\n")
        out.write("Atoms\n\n" + "\n".join(atoms) + "\n\nBodies\n\n" + "\n".join(bodies) + "\n")
    print(f"{width:.12g}")


if __name__ == "__main__":
    main()
