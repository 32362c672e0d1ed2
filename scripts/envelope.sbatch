#!/bin/bash
# An envelope study as a Slurm job array: one array task per shard of the case list, each
# running the stateless command line once per case. cases.txt has one case per line:
# DATA.json MACH DENSITY (one data file per mass case). Shard it, then submit:
#
#   split -n l/100 -d -a 3 cases.txt shard.      # shard.000 .. shard.099
#   sbatch --array=0-99 scripts/envelope.sbatch   # one envelope.NNN.jsonl per shard
#   cat envelope.*.jsonl > envelope.jsonl         # one JSON object per case, naming its file
#
# Outside Slurm the same script runs one shard: SLURM_ARRAY_TASK_ID=3 bash scripts/envelope.sbatch
#SBATCH --job-name=flutterlab-envelope
#SBATCH --cpus-per-task=1
#SBATCH --time=00:30:00
set -u
shard=$(printf 'shard.%03d' "${SLURM_ARRAY_TASK_ID:?run as a Slurm array task or set SLURM_ARRAY_TASK_ID}")
out=$(printf 'envelope.%03d.jsonl' "$SLURM_ARRAY_TASK_ID")
: > "$out"
status=0
while read -r data mach density; do
  [ -z "$data" ] && continue
  flutterlab analyze "$data" --mach "$mach" --density "$density" --threads "${SLURM_CPUS_PER_TASK:-1}" --jsonl >> "$out" || status=2
done < "$shard"
exit $status
