#!/usr/bin/env python3
"""Draws a `soilunit study` result: error against wall time, with the Pareto front.

    python3 scripts/plot_study.py OUT_DIR [--png FILE]

Reads OUT_DIR/study.csv and writes OUT_DIR/study.png (needs Debian's
python3-matplotlib). Two panels: |error of phi_peak| [deg] and |error of e0|
against the mean wall time per evaluation [s]. The finest setting is the
reference (error 0 by definition, drawn at the bottom edge); the dashed line is
the noise floor (seed-to-seed std at the finest setting) and the dotted one the
0.5 deg allowance. Settings on the Pareto front (no other setting is both
faster and more accurate) are joined by a line and labelled.
"""
import argparse
import csv
import os
import sys


def pareto(points):
    """Indices of the points not dominated in (wall, error), fastest first."""
    order = sorted(range(len(points)), key=lambda i: (points[i][0], points[i][1]))
    front, best = [], float("inf")
    for i in order:
        if points[i][1] < best:
            front.append(i)
            best = points[i][1]
    return front


def label(row):
    return "N%s I%s dt%s d%s" % (row["particles"], row["inertial_number"], row["time_step_factor"],
                                  row["local_damping"])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out_dir")
    parser.add_argument("--png", help="output file (default OUT_DIR/study.png)")
    args = parser.parse_args()
    path = os.path.join(args.out_dir, "study.csv")
    try:
        with open(path, newline="") as f:
            rows = [r for r in csv.DictReader(f) if int(r["seeds"]) > 0]
    except OSError as e:
        sys.exit("plot_study.py: cannot read %s: %s" % (path, e))
    if not rows:
        sys.exit("plot_study.py: %s has no stable setting to draw" % path)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(12, 5))
    panels = [("error_phi_peak_deg", "noise_phi_peak_deg", "|error of phi_peak| [deg]", 0.5),
              ("error_e0", "noise_e0", "|error of e0| [-]", None)]
    for ax, (key, noise_key, ylabel, allowance) in zip(axes, panels):
        pts = [(float(r["wall_s"]), float(r[key])) for r in rows]
        ax.scatter([p[0] for p in pts], [p[1] for p in pts], color="tab:blue", zorder=3)
        front = pareto(pts)
        ax.plot([pts[i][0] for i in front], [pts[i][1] for i in front], color="tab:red", label="Pareto front")
        for i in front:
            ax.annotate(label(rows[i]), pts[i], fontsize=7, xytext=(4, 4), textcoords="offset points")
        ax.axhline(float(rows[0][noise_key]), color="gray", linestyle="--",
                   label="noise floor (%s seeds)" % rows[0]["seeds"])
        if allowance is not None:
            ax.axhline(allowance, color="black", linestyle=":", label="%.1f deg allowed" % allowance)
        ax.set_xscale("log")
        ax.set_xlabel("wall time per evaluation [s]")
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("soilunit study: %s" % args.out_dir)
    fig.tight_layout()
    out = args.png or os.path.join(args.out_dir, "study.png")
    fig.savefig(out, dpi=120)
    print("wrote " + out)


if __name__ == "__main__":
    main()
