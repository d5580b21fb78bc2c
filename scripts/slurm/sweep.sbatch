#!/bin/bash
# A fiberdem sweep over 4 nodes: 8 cases at a time per node, 4 threads each
# (32-core nodes). Resubmit the same script to continue an interrupted sweep.
#SBATCH --job-name=fiberdem-sweep
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=8
#SBATCH --cpus-per-task=4
#SBATCH --time=24:00:00
#SBATCH --signal=TERM@120
#SBATCH --output=sweep-%j.log
set -u
SWEEP=${SWEEP:-data/sweeps/mu_ff.toml}
OUT=${OUT:-$HOME/sweeps/mu_ff}          # on the shared filesystem
# Each case uses cpus-per-task threads: set threads = 4 in the sweep file.
export OMP_PROC_BIND=close OMP_PLACES=cores
# srun starts the ranks (PMIx); OpenMPI's mpirun works as well:
#   mpirun --map-by ppr:8:node:pe=4 fiberdem sweep "$SWEEP" --out "$OUT"
srun --cpu-bind=cores fiberdem sweep "$SWEEP" --out "$OUT"
rc=$?
echo "fiberdem sweep exit code $rc (0 all finished, 1 some case failed or interrupted, 2 bad input)"
exit $rc
