#!/usr/bin/env bash
# Cost per particle-step against N on a settled bed, soilunit beside LAMMPS
# gran/hooke/history (the fastest peer), one thread on CPU 0, alternating.
# Settling 320,000 spheres would take most of an hour per run, so both codes
# settle the 20,000-sphere bed of bench/README.md, tile it K x K in the
# periodic plane (N = 20,000 K^2), drop the contact history, re-equilibrate
# untimed and time the settled bed (the protocol behind the peers' 80,000-sphere
# rows in bench/README.md). K = 1 is the control: the same protocol at 20,000.
#
#   scripts/bench_scaling.sh [rounds=2] [tiles="1 2 4"] [timed_k1=20000] [timed=5000]
#
# Needs: build/soilunit (scripts/setup.sh) and `apt-get install lammps`.
set -euo pipefail
cd "$(dirname "$0")/.."
rounds="${1:-2}"
tiles="${2:-1 2 4}"
timed_k1="${3:-20000}"   # more steps at 20,000: the same seconds of timing as the big beds, less noise
timed="${4:-5000}"
n="${BASE_N:-20000}" settle="${SETTLE:-40000}" reeq=2000  # BASE_N, SETTLE: smaller for a smoke run
bench="$(pwd)/bench"
soilunit="$(pwd)/build/soilunit"
lammps_in="$bench/lammps_bed_tiled.in"
out="$(pwd)/bench_out/scaling"
mkdir -p "$out"
cd "$out"
python3 "$bench/gen_bed.py" "$n" > /dev/null
rm -f "settled_lammps_hh_N${n}.data"  # LAMMPS settles once per invocation, with this invocation's SETTLE
results="$out/results.tsv"
[[ -f $results ]] || printf "round\tcode\tN\ttimed_steps\tparticle_steps_per_s\tseconds\tnote\n" > "$results"

steps_for() { [[ $1 == 1 ]] && echo "$timed_k1" || echo "$timed"; }

soil() {  # round tile
  local steps line
  steps=$(steps_for "$2")
  line=$(OMP_NUM_THREADS=1 taskset -c 0 "$soilunit" bench bed --particles "$n" --settle-steps "$settle" \
         --tile "$2" --reequilibrate-steps "$reeq" --steps "$steps" | tail -1)
  echo "$line" > "soilunit_r$1_tile$2.json"
  python3 - "$1" "$line" >> "$results" <<'PY'
import json, sys
r, j = sys.argv[1], json.loads(sys.argv[2])
print(f"{r}\tsoilunit\t{j['particles']}\t{j['steps']}\t{j['particle_steps_per_s']:.4g}\t{j['seconds']:.2f}\t"
      f"best block {j['best_block_particle_steps_per_s']:.4g}; RSS {j['peak_rss_bytes']/1e6:.0f} MB; "
      f"CN {j['coordination']:.2f}; porosity {j['porosity']:.3f}")
PY
}

lammps() {  # round tile
  local steps settled=0 tag="lammps_hh_N${n}_tile$2"
  steps=$(steps_for "$2")
  [[ -f settled_lammps_hh_N${n}.data ]] && settled=1
  /usr/bin/time -f "%M" -o "rss_$tag" taskset -c 0 lmp -in "$lammps_in" -var N "$n" -var tile "$2" \
    -var settle "$settle" -var reeq "$reeq" -var meas "$steps" -var setup_done "$settled" -screen none > /dev/null
  local loop
  loop=$(grep -E "^Loop time of .* for ${steps} steps" "log.$tag" | tail -1 | awk '{print $4}')
  python3 -c "n=$n*$2*$2; print('$1\tlammps_hh\t%d\t$steps\t%.4g\t%.2f\tRSS %.0f MB' % (n, n*$steps/$loop, $loop, $(cat "rss_$tag")/1e3))" \
    >> "$results"
}

for round in $(seq 1 "$rounds"); do
  for k in $tiles; do
    soil "$round" "$k"
    lammps "$round" "$k"
  done
done
column -t -s $'\t' "$results"
