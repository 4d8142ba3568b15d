#!/usr/bin/env python3
"""Where a library's calibration time went, one line per finished campaign.

    python3 scripts/campaign_cost.py soilunit.db [--seconds]

Markdown table: state, spheres, evaluations (density / strength / verify),
wall time of the campaign (soil unit stored minus campaign created), its split
into packing (density evaluations and the verification packings),
consolidation and shearing (each triaxial evaluation's wall time split in
proportion to its consolidation and shear steps; the first evaluation on each
calibration seed also packs its specimen, which counts with them; evaluations
stored before the steps were recorded count whole under shearing) and overhead
(the rest: optimizer, database, summaries; the two clocks differ by up to
1 s); then the row's full-size check (its wall time and delta phi_peak), and
the final D_rel and phi_peak against their goals. --seconds gives every time
column in seconds (one decimal) instead of minutes. Reads the library only
(Python's sqlite3).
"""
import datetime
import json
import sqlite3
import sys


def seconds(a, b):
    fmt = "%Y-%m-%dT%H:%M:%SZ"
    return (datetime.datetime.strptime(b, fmt) - datetime.datetime.strptime(a, fmt)).total_seconds()


def main():
    args = [a for a in sys.argv[1:] if a != "--seconds"]
    if len(args) != 1:
        sys.exit(__doc__)
    unit, per_unit = ("s", 1.0) if "--seconds" in sys.argv[1:] else ("min", 60.0)
    db = sqlite3.connect("file:%s?mode=ro" % args[0], uri=True)
    has_full_size = db.execute(
        "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = 'full_size_checks'").fetchone()[0] > 0
    rows = db.execute(
        "SELECT c.id, c.name, c.created_at, s.created_at, s.row_json, s.id FROM campaigns c "
        "JOIN soil_units s ON s.campaign_id = c.id WHERE c.status = 'done' ORDER BY c.id").fetchall()
    print(("| state | spheres | evaluations (density / strength / verify) | wall [{u}] | packing [{u}] "
           "| consolidation [{u}] | shearing [{u}] | overhead [s] | full-size check [{u}] (dphi_peak) "
           "| D_rel [%] (goal) | phi_peak [deg] (goal) |").format(u=unit))
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for cid, name, started, stored, row_json, unit_id in rows:
        row = json.loads(row_json)
        count = {"density": 0, "strength": 0, "verify": 0}
        packing = consolidation = shearing = 0.0
        for stage, params, results, wall in db.execute(
                "SELECT stage, params_json, results_json, wall_s FROM evaluations WHERE campaign_id = ?", (cid,)):
            if stage == "warm-start":  # the surrogate's suggestion, not a lab test
                continue
            count[stage] = count.get(stage, 0) + 1
            if "test" not in json.loads(params):
                packing += wall
                continue
            tests = json.loads(results).get("tests", {})
            c = sum(t.get("consolidation_steps", 0) for t in tests.values())
            sh = sum(t.get("shear_steps", 0) for t in tests.values())
            if c + sh <= 0:
                shearing += wall
                continue
            consolidation += wall * c / (c + sh)
            shearing += wall * sh / (c + sh)
        total = seconds(started, stored)
        goals = row.get("goals", {})
        full = "-"
        if has_full_size:
            check = db.execute("SELECT wall_s, delta_phi_peak_deg, particles FROM full_size_checks "
                               "WHERE soil_unit_id = ? ORDER BY id DESC LIMIT 1", (unit_id,)).fetchone()
            if check:
                full = "%.1f (%+.2f deg, %d spheres)" % (check[0] / per_unit, check[1], check[2])

        def goal(key, digits):
            g = goals.get(key)
            if not g:
                return "-"
            std = row.get("uncertainty_std", {}).get(key)
            spread = " ± %.*f" % (digits, std) if std is not None else ""
            return "%.*f%s (%g ± %g)%s" % (digits, g["measured"], spread, g["value"], g["tolerance"],
                                           "" if g["met"] else " **missed**")

        print("| %s | %s | %d / %d / %d | %.1f | %.1f | %.1f | %.1f | %.0f | %s | %s | %s |" % (
            name, row.get("n_spheres", "-"), count["density"], count["strength"], count["verify"], total / per_unit,
            packing / per_unit, consolidation / per_unit, shearing / per_unit,
            max(0.0, total - packing - consolidation - shearing), full, goal("D_rel_pct", 1),
            goal("phi_peak_deg", 2)))


if __name__ == "__main__":
    main()
