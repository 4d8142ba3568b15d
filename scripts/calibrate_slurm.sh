#!/usr/bin/env bash
# A Slurm batch script for a calibration campaign over MPI: rank 0 runs the
# campaigns and alone writes the library; every rank computes evaluations.
# Copy it, set the targets and the sizes, and submit it:
#
#   sbatch scripts/calibrate_slurm.sh
#
# Ranks help where there is independent work: the targets of the call (rank
# 0 runs them all at once), the calibration seeds of one objective call (2
# in targets/*.json), the points of one round when a target searches from
# several starts ("budget": {"starts": M}), the verification runs (one
# packing and one triaxial per verification seed, 3 seeds) and a full-size
# check's seeds. Each rank takes the next waiting job when it falls idle.
# One simplex is sequential, so ranks past targets x seeds x starts work
# only in verification. Submitting one job per target works too: each job
# holds its own campaign's lock, and SQLite serialises their writes to one
# library file (each waits up to 10 s for another's transaction).
# `soilunit calibrate ... --dry-run` prints the evaluations and core-hours
# first. The same run without Slurm, on the hosts of a hostfile:
#
#   mpirun --hostfile hosts -np 2 --map-by slot:PE=4 -x OMP_NUM_THREADS=4 \
#       ./build/soilunit calibrate targets/dense.json --db /shared/lib.db --threads 4
#
# Every node needs the same soilunit build (its version and commit are
# compared at start), and rank 0's node a local or reliably locked file
# system for the SQLite library (not NFS without locking).
#SBATCH --job-name=soilunit-calibrate
#SBATCH --ntasks=2
#SBATCH --cpus-per-task=4
#SBATCH --time=04:00:00
set -euo pipefail
export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
export OMP_PROC_BIND=close OMP_PLACES=cores
targets=(targets/dense.json targets/medium-dense.json)
./build/soilunit calibrate "${targets[@]}" --dry-run --db library.db --threads "$OMP_NUM_THREADS"
# srun starts the ranks through Slurm's PMI (OpenMPI built with Slurm
# support); `mpirun -np "$SLURM_NTASKS"` works as well inside the allocation.
# --kill-on-bad-exit: a rank that dies ends the job (the rerun resumes it).
srun --mpi=pmix --kill-on-bad-exit=1 ./build/soilunit calibrate "${targets[@]}" --db library.db --threads "$OMP_NUM_THREADS"
