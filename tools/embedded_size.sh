#!/usr/bin/env bash
# Flash and RAM of the learner core on a module-class microcontroller:
# Cortex-M4F, freestanding, -nostdlib (libgcc only, for the soft-float
# helpers of double arithmetic), for gl_real = double and = float.
set -euo pipefail
cd "$(dirname "$0")/.."
CC=${ARM_CC:-arm-none-eabi-gcc}
if ! command -v "$CC" >/dev/null; then
  echo "embedded-size: $CC not found; run 'make deps' (Debian package gcc-arm-none-eabi)" >&2
  exit 1
fi
OUT=${BUILD:-build}/embedded
mkdir -p "$OUT"
SRC="controller_fmu/learner/gl_rng.c controller_fmu/learner/gl_learner.c controller_fmu/learner/gl_gait_table.c
     controller_fmu/learner/gl_atron_actions.c controller_fmu/learner/gl_iteration.c
     controller_fmu/learner/gl_cpg.c controller_fmu/learner/gl_climb.c
     controller_fmu/embedded/module_firmware.c"
FLAGS="-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 -Os -std=c99 -ffreestanding
       -Wall -Wextra -Werror -ffunction-sections -fdata-sections -Icontroller_fmu/learner"

size_of() { arm-none-eabi-nm -S -t d "$1" | awk -v s="$2" '$4 == s { print $2 + 0 }'; }
text_of() { # bytes of code of the given functions in the linked image
  arm-none-eabi-nm -S -t d "$1" | awk -v re="$2" '$3 ~ /[tT]/ && $4 ~ re { n += $2 } END { print n + 0 }'
}

echo "learner core on Cortex-M4F (arm-none-eabi-gcc $($CC -dumpversion), -Os, -ffreestanding -nostdlib)"
printf '%-8s %22s %24s %22s %18s %14s %12s\n' gl_real "flash: one process" "flash: whole core+demo" "RAM: one process" "RAM: gait table" \
  "flash: CPG" "RAM: CPG"
for real in double float; do
  elf="$OUT/module_firmware_$real.elf"
  # shellcheck disable=SC2086
  $CC $FLAGS -DGL_REAL=$real -nostdlib -Wl,--gc-sections -Wl,--entry=Reset_Handler \
      -o "$elf" $SRC -lgcc
  learner=$(text_of "$elf" '^(gl_learner_|gl_rng_|gl_hash32|greedy_action|epsilon_greedy|update_estimate|uses_init_phase|mix32)')
  cpg=$(text_of "$elf" '^(gl_cpg_|gl_climb_|gl_sin|gl_wrap_phase|gl_phase_|fresh|bound|perturb|spsa_|hill_reward)')
  total=$(arm-none-eabi-size -A "$elf" | awk '$1 == ".text" || $1 == ".rodata" || $1 == ".data" { n += $2 } END { print n }')
  printf '%-8s %16s bytes %18s bytes %16s bytes %12s bytes %8s bytes %6s bytes\n' "$real" "$learner" "$total" \
    "$(size_of "$elf" gl_size_learner)" "$(size_of "$elf" gl_size_gait_table)" "$cpg" \
    "$(( $(size_of "$elf" gl_size_cpg) + $(size_of "$elf" gl_size_climb) ))"
done
echo "one process = Algorithm 1 (gl_learner.c with its PRNG); code is shared by all processes of a module."
echo "RAM: one process = sizeof(gl_learner) with GL_MAX_ACTIONS = 8; gait table = all $(( 4 * 8 )) entries (GL_MAX_ENTRIES)."
echo "CPG = oscillator, coupling and phase words (gl_cpg.c) + hill climbing and SPSA (gl_climb.c); RAM: gl_cpg + gl_climb of one module."
