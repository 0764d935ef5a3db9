#!/usr/bin/env bash
# Physics timings (make bench-physics): simulated seconds per wall second
# for every robot in the physics-only mode, and microseconds per physics
# step against the number of modules, with merged rigid groups (profile
# ussr) and with USSR's fixed joints (ussr-fixed). Single-threaded; runs
# free (never throttled). Usage: bench_physics.sh path/to/sim_host
#
# First, before/after: microseconds per step of each robot size with its
# default profile against the defaults before issue 14 (ussr-legacy,
# ussr-mtran), interleaved, the best of BENCH_ROUNDS
# rounds (default 3) of the steps' CPU time, so that load from other
# processes counts least.
# `bench_physics.sh SIM_HOST speed` prints only that table.
set -euo pipefail
host=${1:?usage: bench_physics.sh SIM_HOST [speed]}
only=${2:-}
cd "$(dirname "$0")/.."
dur=${BENCH_DURATION:-30}
rounds=${BENCH_ROUNDS:-3}

us_per_step() { # robot steps profile -> CPU microseconds per step
    "$host" --bench-step "$1" --steps "$2" --profile "$3" | sed -nE 's/.*cpu_us_per_step ([0-9.]+).*/\1/p'
}

speed_table() {
    local specs=("robots/atron-crawler.yaml 3000" "robots/atron-millipede-L12.yaml 2000"
                 "robots/atron-millipede-L20.yaml 1000" "robots/atron-millipede-L36.yaml 600"
                 "robots/mtran-walker.yaml 600")
    local -A best_old best_new prof_new prof_old mods
    for spec in "${specs[@]}"; do
        set -- $spec
        local line
        line=$("$host" --bench-step "$1" --steps 1)
        prof_new[$1]=$(sed -nE 's/.*profile ([a-z-]+) .*/\1/p' <<<"$line")
        mods[$1]=$(sed -nE 's/.*modules ([0-9]+).*/\1/p' <<<"$line")
        # Before: the defaults before issue 14 (ussr-legacy is the ussr of
        # then, ussr-mtran is unchanged).
        if [[ $(basename "$1") == mtran-* ]]; then prof_old[$1]=ussr-mtran; else prof_old[$1]=ussr-legacy; fi
    done
    for ((r = 0; r < rounds; r++)); do
        for spec in "${specs[@]}"; do
            set -- $spec
            local a b
            a=$(us_per_step "$1" "$2" "${prof_old[$1]}")
            b=$(us_per_step "$1" "$2" "${prof_new[$1]}")
            best_old[$1]=$(awk -v x="$a" -v y="${best_old[$1]:-1e99}" 'BEGIN { print (x < y) ? x : y }')
            best_new[$1]=$(awk -v x="$b" -v y="${best_new[$1]:-1e99}" 'BEGIN { print (x < y) ? x : y }')
        done
    done
    echo "== CPU microseconds per physics step, before (legacy settings) and after (defaults),"
    echo "   robot holding its pose, best of $rounds interleaved rounds (CPU time: a busy"
    echo "   machine's waits for a core do not count)"
    printf "%-22s %7s %-32s %9s %9s %7s\n" robot modules "profile before -> after" before after ratio
    for spec in "${specs[@]}"; do
        set -- $spec
        printf "%-22s %7s %-32s %9s %9s %6.2fx\n" "$(basename "$1" .yaml)" "${mods[$1]}" \
            "${prof_old[$1]} -> ${prof_new[$1]}" "${best_old[$1]}" "${best_new[$1]}" \
            "$(awk -v a="${best_old[$1]}" -v b="${best_new[$1]}" 'BEGIN { print a / b }')"
    done
}

speed_table
[[ $only == speed ]] && exit 0
echo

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
        "$(echo "$a" | sed -nE 's/.* us_per_step ([0-9.]+).*/\1/p')" \
        "$(echo "$b" | sed -nE 's/.* us_per_step ([0-9.]+).*/\1/p')"
done
echo
echo "ODE $(pkg-config --modversion ode) double precision; ussr: dt 0.01 s, quickstep 15 iterations;"
echo "ussr-mtran: dt 0.005 s, exact dWorldStep (M-TRAN rows show the same profile twice)."
