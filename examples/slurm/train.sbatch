#!/usr/bin/env bash
# A distributed ho2 run under Slurm (docs/distributed.md): task 0 learns, the other
# tasks run runner.actors actor threads each. Requeued on preemption, it resumes from
# the run folder's newest checkpoint (Slurm sends SIGTERM first; ho2 writes a final
# checkpoint and every rank exits cleanly).
#   sbatch examples/slurm/train.sbatch configs/ball_in_cup_multitask_rhpo.toml runs/bic
#SBATCH --job-name=ho2
#SBATCH --ntasks=5                 # 1 learner + 4 actor ranks
#SBATCH --cpus-per-task=4          # the learner's threads; actors per rank: runner.actors
#SBATCH --time=24:00:00
#SBATCH --requeue                  # preempted or failed nodes: back in the queue
#SBATCH --signal=TERM@120          # SIGTERM 2 minutes before the time limit
#SBATCH --output=%x-%j.out
set -euo pipefail
config=${1:?experiment file}
run=${2:?run folder (on a filesystem every node sees)}
ho2=${HO2:-build/bin/ho2}

# The experiment file (or, resuming, the run folder) must be at the same path on every
# node; rank 0 sends the actor ranks its resolved experiment.
if [ -f "$run/config.toml" ] && ls "$run"/checkpoints/*.ho2ckpt > /dev/null 2>&1; then
  srun "$ho2" train --resume "$run"
else
  srun "$ho2" train "$config" --out "$run" --set runner.distributed=mpi --set runner.mode=async
fi
