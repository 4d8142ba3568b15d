#!/usr/bin/env python3
"""The report's geostatic case (Sec. 4.3, Tables 4.3.1.1-4.3.1.2) over its eight frictions.

    python3 scripts/report_column_sweep.py [--mu 0.1,0.2,...] [--jobs 2] [--out out/report_column]
                                           [--seed N] [--settle KEY=VALUE ...]

For each Coulomb friction it writes a copy of configs/assembly/report_column_mu_0.3.json with the
unit's mu_sliding set, runs `soilunit assemble` on it (one thread each, --jobs at a time), and
then writes OUT/table.csv and prints a Markdown table: spheres, steps, wall time, H_s, the body's
porosity (V_void / V_total, as Table 4.3.1.2), the inner slab's (regions.csv) and the tile's
(its isotropic packing, e/(1+e) of summary.json's tiles), each REV's
sigma_v and K0, beside the report's H_s and porosity from tests/data/reference. The column is
shorter than the report's (edit z_m in the scene) and filled to a height rather than with a
number of spheres, so its H_s is the region's: the table gives instead the height that the
report's solids (V_solid = 8.24e-2 m3 in the same cylinder) would fill at the slab's porosity.
The body's porosity includes its floor and surface layers, which a 0.7 m column dilutes 25 times
more; the slab's leaves them out. --reuse keeps a case whose summary.json exists and whose
saved scene equals the new one (its description aside) and whose tile finished its packing.
--seed sets the scene's tile seed (default: the scene's own, 1); a case given a seed runs into
its own folder (mu_M_seed_N) and its table into table_seed_N.csv. --settle sets a key of the scene's
"settle" object (configs/README.md) in every case, e.g. the stop rule's unbalanced_force_tolerance.
"""
import argparse
import concurrent.futures
import csv
import json
import math
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


REPORT_SOLID_M3 = 8.24e-2  # Table 4.3.1.2, every friction
REPORT_RADIUS_M = 0.25     # the cylinder that holds it (V_total / H_s = 0.196 m2)


def run_one(mu, out_root, binary, reuse, settle, seed):
    scene = json.load(open(os.path.join(ROOT, "configs/assembly/report_column_mu_0.3.json")))
    scene["description"] = "report_column_mu_0.3.json with mu_sliding %g (scripts/report_column_sweep.py)" % mu
    scene.setdefault("settle", {}).update(settle)
    if settle:
        scene["description"] += "; settle " + ", ".join("%s %s" % kv for kv in sorted(settle.items()))
    scene["regions"][0]["unit"]["mu_sliding"] = mu
    if seed is not None:
        scene["seed"] = seed
        scene["description"] += "; tile seed %d" % seed
    scene["regions"][0]["unit"]["lab_config"] = os.path.join(ROOT, "configs/assembly/table_4_3_1_1_unit.json")
    case = os.path.join(out_root, "mu_%g" % mu + ("" if seed is None else "_seed_%d" % seed))
    scene_path = case + ".json"
    # A case is kept only if it ran the same scene (its description aside): a
    # table must not mix stop rules.
    if reuse and os.path.exists(os.path.join(case, "summary.json")) and os.path.exists(scene_path):
        with open(scene_path) as f:
            ran = json.load(f)
        with open(os.path.join(case, "summary.json")) as f:
            tiles = json.load(f).get("tiles", [])  # older runs did not record their tile's packing
        if ({k: v for k, v in ran.items() if k != "description"} == {k: v for k, v in scene.items() if k != "description"}
                and tiles and all(t["packing_converged"] for t in tiles)):
            return mu, 0, case
    os.makedirs(out_root, exist_ok=True)
    # A failed run leaves an earlier run's folder as it was: its summary must not
    # pass for this scene's.
    if os.path.exists(os.path.join(case, "summary.json")):
        os.remove(os.path.join(case, "summary.json"))
    with open(scene_path, "w") as f:
        json.dump(scene, f, indent=1)
    with open(case + ".log", "w") as log:
        rc = subprocess.call([binary, "assemble", scene_path, "--out", case, "--threads", "1"],
                             stdout=log, stderr=subprocess.STDOUT, env=dict(os.environ, OMP_NUM_THREADS="1"))
    return mu, rc, case


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mu", default="0.1,0.2,0.3,0.4,0.5,0.6,0.7,0.8")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--out", default="out/report_column")
    parser.add_argument("--soilunit", default=os.path.join(ROOT, "build/soilunit"))
    parser.add_argument("--seed", type=int, default=None, help="the tiles' seed (default: the scene's)")
    parser.add_argument("--reuse", action="store_true", help="keep cases already run into --out with the same scene")
    parser.add_argument("--settle", action="append", default=[], metavar="KEY=VALUE",
                        help="set settle.KEY to the number VALUE in every case's scene")
    args = parser.parse_args()
    if args.seed is not None and args.seed < 0:
        parser.error("--seed %d: expected a whole number >= 0" % args.seed)
    settle = {}
    for item in args.settle:
        key, sep, value = item.partition("=")
        try:
            number = float(value)
            # A whole number stays one: the scene reader wants max_steps as an integer.
            settle[key] = int(number) if number.is_integer() else number
        except (ValueError, OverflowError):
            sep = ""
        if not sep or not key or not math.isfinite(settle.get(key, 0)):
            parser.error("--settle %r: expected KEY=NUMBER (a finite number), e.g. unbalanced_force_tolerance=0.01" % item)
    mus = sorted(float(m) for m in args.mu.split(","))
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        done = list(pool.map(lambda m: run_one(m, args.out, args.soilunit, args.reuse, settle, args.seed), mus))
    report = {row["mu"]: row for row in
              json.load(open(os.path.join(ROOT, "tests/data/reference/geostatic_tables_4_3_1.json")))["rows"]}
    rows = []
    for mu, rc, case in done:
        if rc != 0:
            print("mu %g: soilunit assemble exited %d (see %s.log)" % (mu, rc, case), file=sys.stderr)
            continue
        s = json.load(open(os.path.join(case, "summary.json")))
        g = s["geostatic"]
        revs = g["revs"]
        rows.append({
            "mu": mu, "spheres": g["particles"], "steps": s["settle"]["steps"],
            "soft_start_steps": s["settle"]["soft_start_steps"], "wall_s": round(s["wall_s"], 1),
            "H_s_m": g["surface_height_m"], "porosity": g["porosity"],
            "slab_porosity": g["regions"][0]["porosity"],
            "tile_porosity": s["tiles"][0]["void_ratio"] / (1 + s["tiles"][0]["void_ratio"]),
            "H_report_solids_m": REPORT_SOLID_M3 / (math.pi * REPORT_RADIUS_M ** 2 * (1 - g["regions"][0]["porosity"])),
            "report_H_s_m": report.get(mu, {}).get("height_m"), "report_porosity": report.get(mu, {}).get("porosity"),
            "sigma_v_kPa": ";".join("%.3f" % (r["sigma_zz_Pa"] / 1e3) for r in revs),
            "K0": ";".join("%.3f" % r["K0"] if r["K0"] is not None else "" for r in revs),
        })
    if not rows:
        sys.exit("report_column_sweep.py: no case finished")
    table = "table.csv" if args.seed is None else "table_seed_%d.csv" % args.seed
    with open(os.path.join(args.out, table), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    print("| mu | spheres | steps (soft) | wall s | H_s m | porosity | slab | tile | report's | H for the report's solids m |"
          " report's H_s m | REVs sigma_v kPa | REVs K0 |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print("| %g | %d | %d (%d) | %.0f | %.4f | %.4f | %.4f | %.4f | %s | %.3f | %s | %s | %s |" % (
            r["mu"], r["spheres"], r["steps"], r["soft_start_steps"], r["wall_s"], r["H_s_m"], r["porosity"],
            r["slab_porosity"], r["tile_porosity"], r["report_porosity"], r["H_report_solids_m"], r["report_H_s_m"], r["sigma_v_kPa"],
            r["K0"]))
    return 0 if len(rows) == len(done) else 1


if __name__ == "__main__":
    sys.exit(main())
