#!/usr/bin/env bash
# Physics timings (make bench-physics): simulated seconds per wall second
# for every robot in the physics-only mode, and microseconds per physics
# step against the number of modules, with merged rigid groups (profile
# ussr) and with USSR's fixed joints (ussr-fixed). Single-threaded; runs
# free (never throttled). Usage: bench_physics.sh path/to/sim_host
set -euo pipefail
host=${1:?usage: bench_physics.sh SIM_HOST}
cd "$(dirname "$0")/.."
dur=${BENCH_DURATION:-30}

echo "== physics-only: random actions for ${dur} s of simulated time"
printf "%-24s %8s %-11s %12s %10s\n" robot modules profile sim_s/wall_s com_cm/s
for r in robots/*.yaml; do
    # Exit 3 (NaN or exploding velocities) still has timings to show.
    out=$("$host" --physics-only --robot "$r" --gait robots/gaits/random-actions.yaml \
          --duration "$dur" 2>/dev/null || true)
    name=$(basename "$r" .yaml)
    mods=$("$host" --check "$r" | sed -E 's/.*, ([0-9]+) modules.*/\1/')
    prof=$(echo "$out" | sed -nE 's/.*profile ([a-z-]+) .*/\1/p')
    rtf=$(echo "$out" | sed -nE 's/.*realtime_factor ([0-9.]+).*/\1/p')
    v=$(echo "$out" | sed -nE 's/^com_velocity_mps ([0-9.]+).*/\1/p')
    printf "%-24s %8s %-11s %12s %10s\n" "$name" "$mods" "$prof" "$rtf" "$(awk -v v="$v" 'BEGIN { printf "%.2f", v * 100 }')"
done

echo
echo "== microseconds per physics step (robot holding its pose, 3000 steps)"
printf "%-24s %8s %14s %14s\n" robot modules "ussr(merged)" ussr-fixed
for r in robots/mtran-caterpillar.yaml robots/atron-crawler.yaml robots/atron-millipede-L*.yaml; do
    name=$(basename "$r" .yaml)
    if [[ $name == mtran-* ]]; then profs="ussr-mtran ussr-mtran"; else profs="ussr ussr-fixed"; fi
    set -- $profs
    a=$("$host" --bench-step "$r" --steps 3000 --profile "$1")
    b=$("$host" --bench-step "$r" --steps 3000 --profile "$2")
    mods=$(echo "$a" | sed -nE 's/.*modules ([0-9]+).*/\1/p')
    printf "%-24s %8s %14s %14s\n" "$name" "$mods" \
        "$(echo "$a" | sed -nE 's/.*us_per_step ([0-9.]+).*/\1/p')" \
        "$(echo "$b" | sed -nE 's/.*us_per_step ([0-9.]+).*/\1/p')"
done
echo
echo "ODE $(pkg-config --modversion ode) double precision; ussr: dt 0.01 s, quickstep 15 iterations;"
echo "ussr-mtran: dt 0.005 s, exact dWorldStep (M-TRAN rows show the same profile twice)."
