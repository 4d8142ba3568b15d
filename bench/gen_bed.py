#!/usr/bin/env python3
"""Start state of the settling-bed benchmark (bench/README.md) as a LAMMPS data file.

    python3 bench/gen_bed.py N [seed] [--out FILE]

Writes FILE (default: bed_N.data in the current folder) for read_data with
atom_style sphere (LAMMPS) or granular (LIGGGHTS):
    Atoms:      id type diameter density x y z
    Velocities: id vx vy vz wx wy wz

The state is a function of N and the seed only (default seed 12345):
  * box L x L x zhi with L = 0.1 m * sqrt(N / 20000), periodic in x and y, floor at z = 0;
  * sites of a simple-cubic lattice with nx = round(18 L / 0.1) sites per side (pitch L / nx,
    ~5.556 mm), the first N of them taken layer by layer (x fastest, then y, then z) from
    z = 3 mm up; zhi is 5 cm above the top layer;
  * every coordinate moved by a uniform offset in [-0.2, 0.2] mm and every velocity component
    drawn uniformly from [-0.05, 0.05] m/s; no spin.
The offsets keep neighbouring spheres (d = 5 mm) at least ~0.16 mm apart, across the periodic
faces as well, so nothing overlaps at the start. The draws come from Python's random.Random(seed)
in a fixed order per sphere (x, y, z offset, then vx, vy, vz), so the file is the same on every
machine; soilunit's `bench bed --seed` names the same number but builds its state itself.
"""
import argparse
import math
import random

RADIUS = 0.0025            # m
DENSITY = 2650.0           # kg/m^3
SITES_PER_DECIMETRE = 18   # lattice sites across 0.1 m
FLOOR_GAP = 0.003          # m, height of the lowest layer of centres
JITTER = 0.0002            # m, half-width of the uniform position offset
SPEED = 0.05               # m/s, half-width of the uniform velocity components
HEADROOM = 0.05            # m between the top layer and the box lid


def layout(n):
    """Box side, sites per side, pitch, layer count and box height for n spheres."""
    side = 0.1 * math.sqrt(n / 20000.0)
    per_side = int(round(side / (0.1 / SITES_PER_DECIMETRE)))
    pitch = side / per_side
    layers = -(-n // (per_side * per_side))
    top = FLOOR_GAP + (layers - 1) * pitch
    return side, per_side, pitch, layers, top, top + HEADROOM


def spheres(n, seed):
    """Yield (x, y, z, vx, vy, vz) for each sphere, in id order."""
    _, per_side, pitch, _, _, _ = layout(n)
    draw = random.Random(seed).uniform
    for site in range(n):
        layer, in_layer = divmod(site, per_side * per_side)
        row, col = divmod(in_layer, per_side)
        x = (col + 0.5) * pitch + draw(-JITTER, JITTER)
        y = (row + 0.5) * pitch + draw(-JITTER, JITTER)
        z = FLOOR_GAP + layer * pitch + draw(-JITTER, JITTER)
        v = [draw(-SPEED, SPEED) for _ in range(3)]
        yield (x, y, z, *v)


def write(n, seed, path):
    side, per_side, pitch, layers, top, zhi = layout(n)
    state = list(spheres(n, seed))
    with open(path, "w") as out:
        out.write(f"soilunit settling bed: N={n} R={RADIUS:g} rho={DENSITY:g} L={side:g} "
                  f"pitch={pitch:.6g} sites/side={per_side} layers={layers} seed={seed}\n\n")
        out.write(f"{n} atoms\n1 atom types\n\n")
        for lo_hi, hi in (("xlo xhi", side), ("ylo yhi", side), ("zlo zhi", zhi)):
            out.write(f"0.0 {hi:.10g} {lo_hi}\n")
        out.write("\nAtoms\n\n")
        for ident, (x, y, z, *_) in enumerate(state, start=1):
            out.write(f"{ident} 1 {2 * RADIUS:.6g} {DENSITY:.6g} {x:.10g} {y:.10g} {z:.10g}\n")
        out.write("\nVelocities\n\n")
        for ident, (*_, vx, vy, vz) in enumerate(state, start=1):
            out.write(f"{ident} {vx:.8g} {vy:.8g} {vz:.8g} 0 0 0\n")
    return side, per_side, pitch, layers, top, zhi


def main():
    cli = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    cli.add_argument("n", type=int, nargs="?", default=20000, help="number of spheres (default 20000)")
    cli.add_argument("seed", type=int, nargs="?", default=12345, help="random seed (default 12345)")
    cli.add_argument("--out", help="output file (default bed_N.data)")
    args = cli.parse_args()
    if args.n < 1:
        cli.error("N must be positive")
    path = args.out or f"bed_{args.n}.data"
    side, per_side, pitch, layers, top, zhi = write(args.n, args.seed, path)
    print(f"{path}: {args.n} spheres, box {side:.4f} m x {side:.4f} m x {zhi:.4f} m, "
          f"{per_side}x{per_side} sites per layer at {pitch * 1e3:.3f} mm, {layers} layers, "
          f"top layer at z = {top:.4f} m")


if __name__ == "__main__":
    main()
