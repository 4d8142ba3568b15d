#!/usr/bin/env python3
"""Draws the curves of a soilunit laboratory test as PNG files.

    scripts/plot_test.py OUT_DIR        # a `soilunit triaxial` or `soilunit shear` output folder

Triaxial: writes OUT_DIR/q_axial.png (q against axial strain),
OUT_DIR/volumetric.png (volumetric strain against axial strain) and
OUT_DIR/mohr.png (Mohr circles at peak with the K_f-line envelope); a membrane
test also OUT_DIR/barrel.png (each membrane ring's radius against its height,
after consolidation and at the end).
Direct shear: writes OUT_DIR/tau_displacement.png (shear stress and plate rise
against horizontal displacement) and OUT_DIR/envelope.png (peak shear stress
against normal stress with the Mohr-Coulomb line).
Needs python3-matplotlib (Debian package).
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


def plot_direct_shear(out, summary):
    tests = summary["tests"]
    fig, (ax_t, ax_v) = plt.subplots(2, 1, sharex=True, figsize=(6.4, 7.2))
    for t in tests:
        c = read_curve(out / t["curve_file"])
        label = f'{t["normal_stress_Pa"] / 1e3:g} kPa (e0 {t["e0"]:.3f})'
        mm = [1e3 * d for d in c["displacement_m"]]
        ax_t.plot(mm, [s / 1e3 for s in c["shear_stress_Pa"]], label=label)
        ax_v.plot(mm, [1e3 * v for v in c["vertical_displacement_m"]], label=label)
    ax_t.set(ylabel="shear stress [kPa]", title="Direct shear")
    ax_v.set(xlabel="horizontal displacement [mm]", ylabel="plate rise [mm] (dilation +)")
    for ax in (ax_t, ax_v):
        ax.grid(True, alpha=0.3)
        ax.legend()
    fig.savefig(out / "tau_displacement.png", dpi=120)

    fig_e, ax_e = plt.subplots()
    sigma = [t["normal_stress_Pa"] / 1e3 for t in tests]
    ax_e.plot(sigma, [t["tau_peak_Pa"] / 1e3 for t in tests], "o", label="peak (95th percentile)")
    ax_e.plot(sigma, [t["tau_max_Pa"] / 1e3 for t in tests], "^", label="maximum")
    c = summary["cohesion_Pa"] / 1e3
    phi = math.radians(summary["phi_peak_deg"])
    s_max = max(sigma) * 1.1
    ax_e.plot([0, s_max], [c, c + s_max * math.tan(phi)], "k--",
              label=f'phi = {summary["phi_peak_deg"]:.1f} deg, c = {c:.2f} kPa')
    ax_e.set(xlabel="normal stress [kPa]", ylabel="shear stress [kPa]", title="Mohr-Coulomb envelope")
    ax_e.set_xlim(left=0)
    ax_e.set_ylim(bottom=0)
    ax_e.grid(True, alpha=0.3)
    ax_e.legend()
    fig_e.savefig(out / "envelope.png", dpi=120)
    print(f"wrote {out}/tau_displacement.png, envelope.png")


def main(out_dir):
    out = Path(out_dir)
    summary = json.loads((out / "summary.json").read_text())
    if summary.get("test") == "direct_shear":
        plot_direct_shear(out, summary)
        return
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
        # Measured principal stresses at peak (a membrane test's sigma_3 is
        # the cell pressure plus the membrane's share); older files lack them.
        s3 = t.get("sigma3_peak_Pa", t["confining_Pa"]) / 1e3
        s1 = t.get("sigma1_peak_Pa", t["confining_Pa"] + t["q_peak_Pa"]) / 1e3
        centre, radius = (s1 + s3) / 2, (s1 - s3) / 2
        xs = [centre + radius * math.cos(a * math.pi / 100) for a in range(101)]
        ys = [radius * math.sin(a * math.pi / 100) for a in range(101)]
        ax_m.plot(xs, ys, label=f'{t["confining_Pa"] / 1e3:g} kPa')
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
    written = "q_axial.png, volumetric.png, mohr.png"
    barrels = [t for t in tests if "membrane" in t]
    if barrels:
        fig_b, ax_b = plt.subplots(figsize=(4, 6))
        for t in barrels:
            b = read_curve(out / t["membrane"]["barrel_file"])
            kpa = f'{t["confining_Pa"] / 1e3:g} kPa'
            ax_b.plot([1e3 * r for r in b["radius_consolidated_m"]], [1e3 * z for z in b["z_consolidated_m"]], ":",
                      label=f"{kpa}, consolidated")
            ax_b.plot([1e3 * r for r in b["radius_final_m"]], [1e3 * z for z in b["z_final_m"]], label=f"{kpa}, end")
        ax_b.set(xlabel="ring radius [mm]", ylabel="height [mm]", title="Membrane: the barrel")
        ax_b.grid(True, alpha=0.3)
        ax_b.legend(fontsize="small")
        fig_b.tight_layout()
        fig_b.savefig(out / "barrel.png", dpi=120)
        written += ", barrel.png"
    print(f"wrote {out}/{written}")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
