#!/usr/bin/env python3
"""Draws the curves of a soilunit laboratory test as PNG files.

    scripts/plot_test.py OUT_DIR        # a `soilunit triaxial` output folder

writes OUT_DIR/q_axial.png (q against axial strain), OUT_DIR/volumetric.png
(volumetric strain against axial strain) and OUT_DIR/mohr.png (Mohr circles at
peak with the K_f-line envelope). Needs python3-matplotlib (Debian package).
"""
import csv
import json
import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_curve(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def main(out_dir):
    out = Path(out_dir)
    summary = json.loads((out / "summary.json").read_text())
    tests = summary["tests"]
    fig_q, ax_q = plt.subplots()
    fig_v, ax_v = plt.subplots()
    for t in tests:
        c = read_curve(out / t["curve_file"])
        label = f'{t["confining_Pa"] / 1e3:g} kPa (e0 {t["e0"]:.3f})'
        ax_q.plot([100 * e for e in c["axial_strain"]], [q / 1e3 for q in c["q_Pa"]], label=label)
        ax_v.plot([100 * e for e in c["axial_strain"]], [100 * v for v in c["volumetric_strain"]], label=label)
    ax_q.set(xlabel="axial strain [%]", ylabel="deviatoric stress q [kPa]", title="Triaxial compression")
    ax_v.set(xlabel="axial strain [%]", ylabel="volumetric strain [%] (compression +)")
    for ax in (ax_q, ax_v):
        ax.grid(True, alpha=0.3)
        ax.legend()
    fig_q.savefig(out / "q_axial.png", dpi=120)
    fig_v.savefig(out / "volumetric.png", dpi=120)

    fig_m, ax_m = plt.subplots()
    s_max = 0
    for t in tests:
        s3 = t["confining_Pa"] / 1e3
        s1 = s3 + t["q_peak_Pa"] / 1e3
        centre, radius = (s1 + s3) / 2, (s1 - s3) / 2
        xs = [centre + radius * math.cos(a * math.pi / 100) for a in range(101)]
        ys = [radius * math.sin(a * math.pi / 100) for a in range(101)]
        ax_m.plot(xs, ys, label=f"{s3:g} kPa")
        s_max = max(s_max, s1)
    phi = math.radians(summary["phi_peak_deg"])
    c = summary.get("cohesion_Pa", 0.0) / 1e3
    ax_m.plot([0, s_max], [c, c + s_max * math.tan(phi)], "k--",
              label=f'envelope phi = {summary["phi_peak_deg"]:.1f} deg, c = {c:.1f} kPa')
    ax_m.set(xlabel="normal stress [kPa]", ylabel="shear stress [kPa]", title="Mohr circles at peak")
    ax_m.set_aspect("equal")
    ax_m.grid(True, alpha=0.3)
    ax_m.legend()
    fig_m.savefig(out / "mohr.png", dpi=120)
    print(f"wrote {out}/q_axial.png, volumetric.png, mohr.png")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
