#!/bin/bash
# wrsim batch on a Slurm cluster: one MPI rank per node, each running one case per core.
# The batch directory must be on a file system every node sees (cases/<row>/ files are written
# by the node that ran the case; the journal and results.csv by rank 0).
# Submit with: sbatch examples/batch/slurm.sh      (resubmitting after a kill or a time-out
# continues the same batch: --resume runs only the rows not yet committed)
#SBATCH --job-name=wrsim-study
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=32
#SBATCH --time=02:00:00
#SBATCH --output=wrsim-study-%j.log
set -euo pipefail
STUDY=${STUDY:-$PWD/study}
RESUME=""
[ -f "$STUDY/journal" ] && RESUME="--resume"
# srun starts the ranks (Open MPI built with Slurm/PMIx support); with Open MPI's own
# launcher use: mpirun -np "$SLURM_NNODES" --map-by ppr:1:node --bind-to none wrsim batch ...
srun --cpu-bind=none wrsim batch examples/batch/study.csv --out "$STUDY" $RESUME \
    --command random --jobs "$SLURM_CPUS_PER_TASK" \
    -- --spectrum cnossos-cast-iron+cnossos-rail --track continuous
