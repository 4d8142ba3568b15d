#!/usr/bin/env python3
"""Where a library's calibration time went, one line per finished campaign.

    python3 scripts/campaign_cost.py soilunit.db

Markdown table: state, spheres, evaluations (density / strength / verify),
wall time of the campaign (soil unit stored minus campaign created), its split
into packing (density evaluations and the verification packings), triaxial
tests (consolidation + shearing of the strength and verification evaluations;
the first test on each calibration seed also packs its specimen) and overhead
(the rest: optimizer, database, summaries; the two clocks differ by up to 1 s), and the final D_rel and phi_peak
against their goals. Reads the library only (Python's sqlite3).
"""
import datetime
import json
import sqlite3
import sys


def seconds(a, b):
    fmt = "%Y-%m-%dT%H:%M:%SZ"
    return (datetime.datetime.strptime(b, fmt) - datetime.datetime.strptime(a, fmt)).total_seconds()


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    db = sqlite3.connect("file:%s?mode=ro" % sys.argv[1], uri=True)
    rows = db.execute(
        "SELECT c.id, c.name, c.created_at, s.created_at, s.row_json FROM campaigns c "
        "JOIN soil_units s ON s.campaign_id = c.id WHERE c.status = 'done' ORDER BY c.id").fetchall()
    print("| state | spheres | evaluations (density / strength / verify) | wall [min] | packing [min] "
          "| triaxial [min] | overhead [s] | D_rel [%] (goal) | phi_peak [deg] (goal) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for cid, name, started, stored, row_json in rows:
        row = json.loads(row_json)
        count = {"density": 0, "strength": 0, "verify": 0}
        packing = triaxial = 0.0
        for stage, params, wall in db.execute(
                "SELECT stage, params_json, wall_s FROM evaluations WHERE campaign_id = ?", (cid,)):
            count[stage] = count.get(stage, 0) + 1
            is_test = "test" in json.loads(params)
            if is_test:
                triaxial += wall
            else:
                packing += wall
        total = seconds(started, stored)
        goals = row.get("goals", {})

        def goal(key, digits):
            g = goals.get(key)
            if not g:
                return "-"
            std = row.get("uncertainty_std", {}).get(key)
            spread = " ± %.*f" % (digits, std) if std is not None else ""
            return "%.*f%s (%g ± %g)%s" % (digits, g["measured"], spread, g["value"], g["tolerance"],
                                           "" if g["met"] else " **missed**")

        print("| %s | %s | %d / %d / %d | %.1f | %.1f | %.1f | %.0f | %s | %s |" % (
            name, row.get("n_spheres", "-"), count["density"], count["strength"], count["verify"], total / 60,
            packing / 60, triaxial / 60, max(0.0, total - packing - triaxial), goal("D_rel_pct", 1),
            goal("phi_peak_deg", 2)))


if __name__ == "__main__":
    main()
