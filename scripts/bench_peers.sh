#!/usr/bin/env bash
# Runs the settling-bed benchmark of bench/README.md in soilunit and in the
# peers (LAMMPS, LIGGGHTS from Debian), alternating, one at a time, and prints
# a table of particle-steps/s for the timed phase. Single-thread runs are
# pinned to CPU 0 like the peers' reference figures in bench/README.md.
#
#   scripts/bench_peers.sh [N=20000] [settle=40000] [timed=5000]
#
# Needs: build/soilunit (scripts/setup.sh) and `apt-get install lammps liggghts`.
set -euo pipefail
cd "$(dirname "$0")/.."
n="${1:-20000}"
settle="${2:-40000}"
timed="${3:-5000}"
bench="$(pwd)/bench"
soilunit="$(pwd)/build/soilunit"
out="$(pwd)/bench_out"
mkdir -p "$out"
cd "$out"
python3 "$bench/gen_bed.py" "$n" > /dev/null
results="$out/results_N${n}.tsv"
printf "run\tthreads\tparticle_steps_per_s\tseconds\tnote\n" > "$results"

soil() {  # tag threads rolling
  local tag=$1 threads=$2 rolling=$3 pin=()
  [[ $threads == 1 ]] && pin=(taskset -c 0)
  local line
  line=$(OMP_NUM_THREADS=$threads OMP_PROC_BIND=true "${pin[@]}" "$soilunit" bench bed --particles "$n" \
         --settle-steps "$settle" --steps "$timed" --rolling "$rolling" | tail -1)
  echo "$line" > "soilunit_${tag}.json"
  python3 - "$tag" "$threads" "$line" >> "$results" <<'PY'
import json, sys
tag, threads, line = sys.argv[1], sys.argv[2], json.loads(sys.argv[3])
print(f"soilunit_{tag}\t{threads}\t{line['particle_steps_per_s']:.4g}\t{line['seconds']:.2f}\t"
      f"porosity {line['porosity']:.3f} CN {line['coordination']:.2f} h {line['surface_height_m']:.4f}")
PY
}

peer() {  # tag logfile command...  (the peers' inputs write their own log file)
  local tag=$1 log=$2; shift 2
  taskset -c 0 "$@" > "peer_${tag}.out" 2>&1
  local loop
  loop=$(cat "peer_${tag}.out" "$log" 2>/dev/null | grep -E "^Loop time of .* for ${timed} steps" | tail -1 | awk '{print $4}')
  python3 -c "print('$tag\t1\t%.4g\t%.2f\t' % ($n*$timed/$loop, $loop))" >> "$results"
}

peer lammps_hh "log.lammps_hh_N${n}" lmp -in "$bench/lammps_bed.in" -var N "$n" -var model hh -var settle "$settle" \
  -var meas "$timed" -screen none -log none
soil norolling 1 0
peer lammps_grroll "log.lammps_grroll_N${n}" lmp -in "$bench/lammps_bed.in" -var N "$n" -var model grroll -var settle "$settle" \
  -var meas "$timed" -screen none -log none
soil rolling 1 0.1
peer liggghts_roll0 "log.liggghts_roll0_N${n}" liggghts -in "$bench/liggghts_bed.in" -var N "$n" -var roll 0 -var settle "$settle" \
  -var meas "$timed" -log none
peer liggghts_roll1 "log.liggghts_roll1_N${n}" liggghts -in "$bench/liggghts_bed.in" -var N "$n" -var roll 1 -var settle "$settle" \
  -var meas "$timed" -log none
soil norolling_2t 2 0
soil rolling_2t 2 0.1
column -t -s $'\t' "$results"
