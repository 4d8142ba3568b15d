#!/usr/bin/env python3
"""Draws a `soilunit assemble` result: geostatic stresses and K0 against depth.

    python3 scripts/plot_geostatic.py OUT_DIR [--png FILE]

Reads OUT_DIR/revs.csv (the REVs on the axis) and OUT_DIR/grid.csv (the
grid's box REVs) and writes OUT_DIR/geostatic.png (needs Debian's
python3-matplotlib). Left: sigma_v and sigma_h [kPa] against depth [m], with
the overburden (weight above per area) and gamma * depth as lines, as in the
report's Figs. 4.3.1.3-4.3.1.4. Right: K0 against depth beside Jaky's
1 - sin(phi) of each REV's region (Fig. 4.3.1.5 plots sigma_h against
sigma_v; their ratio is K0).
"""
import argparse
import csv
import os
import sys


def read(path):
    try:
        with open(path, newline="") as f:
            return list(csv.DictReader(f))
    except OSError:
        return []


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out_dir")
    parser.add_argument("--png", help="output file (default OUT_DIR/geostatic.png)")
    args = parser.parse_args()
    sets = [(name, read(os.path.join(args.out_dir, name + ".csv"))) for name in ("revs", "grid")]
    sets = [(name, rows) for name, rows in sets if rows]
    if not sets:
        sys.exit("plot_geostatic.py: %s holds neither revs.csv nor grid.csv with rows" % args.out_dir)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 5), sharey=True)
    markers = {"revs": "o", "grid": "s"}
    for name, rows in sets:
        depth = [float(r["depth_m"]) for r in rows]
        m = markers[name]
        left.plot([float(r["sigma_zz_Pa"]) / 1e3 for r in rows], depth, m, label="sigma_v (%s)" % name)
        left.plot([float(r["sigma_h_Pa"]) / 1e3 for r in rows], depth, m, mfc="none", label="sigma_h (%s)" % name)
        k0 = [(float(r["K0"]), d) for r, d in zip(rows, depth) if r["K0"]]  # empty where sigma_v <= 0
        right.plot([k for k, _ in k0], [d for _, d in k0], m, label="K0 (%s)" % name)
        jaky = [(float(r["jaky_K0"]), d) for r, d in zip(rows, depth) if r["jaky_K0"]]
        if jaky:
            right.plot([j for j, _ in jaky], [d for _, d in jaky], "k" + m, ms=3, label="Jaky 1 - sin(phi) (%s)" % name)
    rows = sorted(sets[-1][1], key=lambda r: float(r["depth_m"]))
    depth = [float(r["depth_m"]) for r in rows]
    left.plot([float(r["overburden_Pa"]) / 1e3 for r in rows], depth, "k-", lw=1, label="overburden")
    left.plot([float(r["gamma_z_Pa"]) / 1e3 for r in rows], depth, "k--", lw=1, label="gamma * depth")
    left.set_xlabel("stress [kPa]")
    left.set_ylabel("depth below the surface [m]")
    right.set_xlabel("K0 = sigma_h / sigma_v [-]")
    left.invert_yaxis()
    for ax in (left, right):
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    png = args.png or os.path.join(args.out_dir, "geostatic.png")
    fig.savefig(png, dpi=120)
    print("wrote", png)


if __name__ == "__main__":
    main()
