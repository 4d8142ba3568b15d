#!/usr/bin/env python3
"""Tabulate the peers' runs of the settling-bed benchmark (bench/README.md).

    python3 bench/analyze.py TAG [TAG ...]      # e.g. lammps_hh_N20000 liggghts_roll1_N20000

Run it in the folder the decks ran in: for each TAG it reads log.TAG (written by
bench/lammps_bed.in or bench/liggghts_bed.in) and final_TAG.dump, and prints two
rows of a markdown table, one for the settling run and one for the timed run.

From the log: loop time, steps and atom count of each `run` ("Loop time of ..."),
"% CPU use" (LAMMPS only), "Neighbor list builds", the kinetic energy (third
thermo column) on the last thermo row of each run, and the deck's closing
"RESULT <tag> meanCN <cn> KE <ke>" line.

From the dump, with A = Lx Ly and Vp the volume of one sphere:
  h_s     surface height: the box cut into about 1 cm x 1 cm columns, the highest
          z + R in each column that holds a sphere, averaged over those columns
  z_max+R the top of the highest sphere
  bulk    porosity of the interior slab 0.03 m < z < h_s - 0.03 m, counting the
          centres in it: 1 - count Vp / (A (h_s - 0.06 m))
  bed     porosity of the whole bed up to h_s: 1 - N Vp / (A h_s)
"""
import math
import re
import sys

LOOP = re.compile(r"Loop time of (\S+) on \d+ procs for (\d+) steps with (\d+) atoms")
CPU = re.compile(r"\s*([\d.]+)% CPU use")
BUILDS = re.compile(r"Neighbor list builds = (\d+)")
RESULT = re.compile(r"RESULT \S+ meanCN (\S+) KE (\S+)")
NAN = float("nan")


def read_log(path):
    """One dict per `run` in the log, plus the RESULT figures (empty if absent)."""
    runs, cpu, builds, result = [], [], [], {}
    ke = None           # KE on the latest thermo row
    rows = False        # inside a thermo block
    with open(path) as log:
        for line in log:
            words = line.split()
            loop = LOOP.match(line)
            if loop:
                runs.append({"seconds": float(loop.group(1)), "steps": int(loop.group(2)),
                             "atoms": int(loop.group(3)), "ke": ke})
                rows = False
            elif CPU.match(line):
                cpu.append(float(CPU.match(line).group(1)))
            elif BUILDS.match(line):
                builds.append(int(BUILDS.match(line).group(1)))
            elif RESULT.match(line):
                cn, kev = RESULT.match(line).groups()
                result = {"cn": float(cn), "ke": float(kev)}
            elif words[:1] == ["Step"]:
                rows = True
            elif rows and len(words) >= 3 and words[0].lstrip("-").isdigit():
                try:
                    ke = float(words[2])
                except ValueError:
                    pass
    for run, share in zip(runs, cpu):
        run["cpu"] = share
    for run, count in zip(runs, builds):
        run["builds"] = count
    return runs, result


def read_dump(path):
    """Box bounds in x and y and the (x, y, z, radius) of every sphere."""
    with open(path) as dump:
        lines = dump.read().splitlines()
    box = next(i for i, l in enumerate(lines) if l.startswith("ITEM: BOX BOUNDS"))
    xlo, xhi = (float(v) for v in lines[box + 1].split()[:2])
    ylo, yhi = (float(v) for v in lines[box + 2].split()[:2])
    head = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    names = lines[head].split()[2:]
    pick = [names.index(c) for c in ("x", "y", "z", "radius")]
    spheres = []
    for line in lines[head + 1:]:
        cols = line.split()
        if len(cols) == len(names):
            spheres.append(tuple(float(cols[k]) for k in pick))
    return (xlo, xhi), (ylo, yhi), spheres


def bed_geometry(path):
    (xlo, xhi), (ylo, yhi), spheres = read_dump(path)
    lx, ly = xhi - xlo, yhi - ylo
    area = lx * ly
    radius = spheres[0][3]
    vp = 4.0 / 3.0 * math.pi * radius ** 3
    cols = max(1, int(round(lx / 0.01)))   # the same count across y
    tops = {}
    for x, y, z, r in spheres:
        key = (int((x - xlo) / lx * cols) % cols, int((y - ylo) / ly * cols) % cols)
        tops[key] = max(tops.get(key, -1.0), z + r)
    h_s = sum(tops.values()) / len(tops)
    lo, hi = 0.03, h_s - 0.03
    inside = sum(1 for _, _, z, _ in spheres if lo < z < hi)
    return {"h_s": h_s,
            "z_top": max(z for _, _, z, _ in spheres) + radius,
            "bulk": 1.0 - inside * vp / (area * (hi - lo)),
            "bed": 1.0 - len(spheres) * vp / (area * h_s)}


HEADER = ("| tag | phase | steps | loop time (s) | particle-steps/s | CPU% | nlist builds | KE end (J) "
          "| mean CN (contact/atom) | h_surface (m) | z_max+R (m) | porosity bulk | porosity bed |")


def rows(tag):
    runs, result = read_log("log." + tag)
    geo = bed_geometry("final_%s.dump" % tag)
    for phase, run in zip(("settle", "measured"), runs[:2]):
        if phase == "measured":
            bed = "%.3f | %.4f | %.4f | %.3f | %.3f" % (result.get("cn", NAN), geo["h_s"], geo["z_top"],
                                                        geo["bulk"], geo["bed"])
        else:
            bed = " | | | | "
        rate = run["atoms"] * run["steps"] / run["seconds"]
        yield "| %s | %s | %d | %.2f | %.3e | %.1f | %d | %.2e | %s |" % (
            tag, phase, run["steps"], run["seconds"], rate, run.get("cpu", NAN), run["builds"],
            run["ke"] or NAN, bed)


def main(tags):
    if not tags:
        sys.exit(__doc__)
    print(HEADER)
    print("|" + "---|" * HEADER.count(" | ") + "---|")
    for tag in tags:
        for row in rows(tag):
            print(row)


if __name__ == "__main__":
    main(sys.argv[1:])
