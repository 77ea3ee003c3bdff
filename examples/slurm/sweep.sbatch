#!/usr/bin/env bash
# A sweep as a SLURM job array: each array task runs one shard of the plan into the shared
# sweep directory. `ftma sweep run` reads SLURM_ARRAY_TASK_ID (normalised by
# SLURM_ARRAY_TASK_MIN and SLURM_ARRAY_TASK_STEP, so --array=1-8 or 0-14:2 work too) and
# SLURM_ARRAY_TASK_COUNT, and logs which shard it took. Shard i runs members i, i+n, i+2n, ...
#
# The binary: `cargo install --path .` (from a checkout) puts ftma in ~/.cargo/bin; it holds
# the project's aircraft and presets, so the nodes need no checkout (SPEC may be a file of
# your own or an embedded spec's name, e.g. sweeps/smoke-lr-lambda). JSBSim's own aircraft
# come from the jsbsim Python package (FTMA_PYTHON names a Python that has it).
#
#   ftma sweep plan configs/sweeps/smoke-lr-lambda.toml    # check the plan and its size first
#   sbatch examples/slurm/sweep.sbatch                      # then submit
#   ftma sweep collect runs/smoke-lr-lambda                 # when done: results.csv
#   ftma plot runs/smoke-lr-lambda                          # and the figures
#
# Preemption and time limits: SLURM sends SIGTERM (here 120 s before the limit, and on
# preemption); ftma stops after the current trial, saves the in-progress members' state and
# exits 75. The task requeues itself and the rerun skips finished members and continues the
# others from their saved state. A second signal ends ftma at once (exit 1). --time-budget
# (5 minutes under --time here) stops the same way without relying on the signal reaching
# ftma.
#SBATCH --job-name=ftma-sweep
#SBATCH --array=0-7%4
#SBATCH --cpus-per-task=8
#SBATCH --mem=4G
#SBATCH --time=02:00:00
#SBATCH --signal=TERM@120
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=logs/ftma-sweep_%A_%a.out

set -uo pipefail
SPEC=${SPEC:-configs/sweeps/smoke-lr-lambda.toml}
OUT=${OUT:-runs/$(basename "$SPEC" .toml)}
FTMA=${FTMA:-ftma}
mkdir -p logs "$OUT"

# Every task writes only its own members' directories; the sweep directory must be on a file
# system all nodes share. --threads matches the CPUs SLURM gave the task.
srun "$FTMA" sweep run "$SPEC" --out "$OUT" --threads "${SLURM_CPUS_PER_TASK:-1}" --time-budget "${TIME_BUDGET:-01:55:00}" &
pid=$!
# Forward SIGTERM to ftma (bash defers traps while it waits on a foreground command).
trap 'kill -TERM $pid 2>/dev/null' TERM
wait $pid
rc=$?
wait $pid 2>/dev/null
case $rc in
  0)  echo "shard done" ;;
  75) echo "interrupted with state saved: requeueing"
      scontrol requeue "${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}" ;;
  2|3) echo "usage or config error (exit $rc): not retrying" ;;
  *)  echo "failed (exit $rc)" ;;
esac
exit $rc
