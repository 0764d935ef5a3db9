#!/usr/bin/env bash
# Cost of the co-simulation against the physics alone, measured in one run:
# sim_host times its ODE steps inside the run, so the ratio compares the
# same robot, gait and settings.  Usage: tools/bench_cosim.sh SIM_HOST
set -euo pipefail
cd "$(dirname "$0")/.."
HOST=${1:-build/bin/sim_host}
OUT=${BUILD:-build}/bench
mkdir -p "$OUT"
EXP=tools/experiments/crawler-learning.yaml
echo "co-simulation cost (ussr profile, dt 0.01 s, communication step 0.05 s, 30 iterations of 7 s)"
printf '%-34s %7s %10s %11s %10s %9s\n' robot modules "wall s" "physics s" "overhead" "x real"
for spec in "robots/atron-crawler.yaml build/fmus/atron_basic.fmu" \
            "robots/atron-millipede3.yaml build/fmus/atron_gait_table.fmu" \
            "robots/atron-millipede-L20.yaml build/fmus/atron_basic.fmu" \
            "robots/atron-millipede-L36.yaml build/fmus/atron_basic.fmu"; do
  set -- $spec
  line=$("$HOST" --experiment "$EXP" --robot "$1" --fmu "$2" --iterations 30 --out "$OUT/run" --overwrite | tail -1)
  wall=$(sed -E 's/.* in ([0-9.]+) s, .*/\1/' <<<"$line")
  phys=$(sed -E 's/.*, ([0-9.]+) s of it in physics.*/\1/' <<<"$line")
  rtf=$(sed -E 's/.* ([0-9]+)x real time.*/\1/' <<<"$line")
  mods=$("$HOST" --check "$1" | sed -E 's/.*, ([0-9]+) modules.*/\1/')
  printf '%-34s %7s %10s %11s %9.1f%% %9s\n' "$1" "$mods" "$wall" "$phys" \
    "$(awk -v w="$wall" -v p="$phys" 'BEGIN { print 100 * (w - p) / p }')" "$rtf"
done

# Wall times move with whatever else the machine runs; instruction counts do
# not. Under callgrind, the instructions of the whole run against those inside
# ph_world_step (the physics) give the same ratio, free of load noise.
if command -v valgrind >/dev/null; then
  echo
  echo "co-simulation cost in instructions (valgrind --tool=callgrind, 10 iterations)"
  printf '%-34s %7s %14s %14s %10s\n' robot modules "run Ir" "physics Ir" "overhead"
  for spec in "robots/atron-crawler.yaml build/fmus/atron_basic.fmu" \
              "robots/atron-millipede3.yaml build/fmus/atron_gait_table.fmu"; do
    set -- $spec
    valgrind -q --tool=callgrind --callgrind-out-file="$OUT/callgrind.out" \
      "$HOST" --experiment "$EXP" --robot "$1" --fmu "$2" --iterations 10 --out "$OUT/run" --overwrite --quiet
    incl=$(callgrind_annotate --inclusive=yes "$OUT/callgrind.out" | tr -d ,)
    run=$(awk '/ sim_host\/cosim\/cs_run.c:cs_run / { print $1; exit }' <<<"$incl")
    phys=$(awk '/ sim_host\/ph_world.c:ph_world_step / { print $1; exit }' <<<"$incl")
    mods=$("$HOST" --check "$1" | sed -E 's/.*, ([0-9]+) modules.*/\1/')
    printf '%-34s %7s %14s %14s %9.1f%%\n' "$1" "$mods" "$run" "$phys" \
      "$(awk -v r="$run" -v p="$phys" 'BEGIN { print 100 * (r - p) / p }')"
  done
fi
