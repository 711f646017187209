#!/usr/bin/env bash
# Line coverage of each reader's source by its fuzz target's corpus (make fuzz-coverage;
# docs/RELIABILITY.md "Fuzzing").
#   scripts/fuzz_coverage.sh BUILD_DIR [EXTRA_CORPUS_ROOT]
# BUILD_DIR holds the targets built with -DRAMENO_FUZZ=ON -DRAMENO_FUZZ_COVERAGE=ON. Each target
# runs once over every file of tests/fuzz/corpus/NAME (and EXTRA_CORPUS_ROOT/NAME/corpus when
# given, e.g. build-fuzz/fuzz-work), -runs=0, writing a raw profile; llvm-profdata merges it and
# llvm-cov reports the lines of the reader's own source files (src/io/...) that ran.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="$1"; extra="${2:-}"
profdata=$(command -v llvm-profdata-14 || command -v llvm-profdata)
cov=$(command -v llvm-cov-14 || command -v llvm-cov)
declare -A sources=(
  [tsv]="qualisys_tsv.cpp" [trc]="trc.cpp" [c3d]="c3d.cpp" [x3d]="hanim_x3d.cpp hanim.cpp"
  [vrml]="hanim_vrml.cpp hanim.cpp" [bvh]="bvh.cpp" [joint_legacy]="joint_description.cpp"
  [joint_xml]="joint_description.cpp" [marker_set]="marker_set.cpp" [chain_file]="chain_file.cpp" [truth]="truth.cpp")
printf '%-12s %-28s %6s %8s %8s\n' target source files lines covered
for t in tsv trc c3d x3d vrml bvh joint_legacy joint_xml marker_set chain_file truth; do
  out="$build/coverage/$t"; rm -rf "$out"; mkdir -p "$out"
  dirs=("$root/tests/fuzz/corpus/$t")
  [ -n "$extra" ] && [ -d "$extra/$t/corpus" ] && dirs+=("$extra/$t/corpus")
  files=$(find "${dirs[@]}" -type f | wc -l)
  # An input that still crashes the target ends the run early (its profile is then partial): say so.
  if ! LLVM_PROFILE_FILE="$out/%p.profraw" "$build/fuzz/${t}_fuzz" -runs=0 "${dirs[@]}" > "$out/log" 2>&1; then
    echo "$t: the target stopped on an input (see $out/log); coverage up to it" >&2
  fi
  "$profdata" merge -sparse "$out"/*.profraw -o "$out/merged.profdata"
  srcs=(); for s in ${sources[$t]}; do srcs+=("$root/src/io/$s"); done
  "$cov" report "$build/fuzz/${t}_fuzz" -instr-profile="$out/merged.profdata" "${srcs[@]}" > "$out/report.txt"
  # The report's columns: Filename Regions Missed Cover Functions Missed Executed Lines Missed Cover ...
  for s in ${sources[$t]}; do
    awk -v f="$s" -v t="$t" -v n="$files" '$1 ~ "/"f"$" || $1 == f { printf "%-12s %-28s %6s %8s %8s\n", t, "src/io/"f, n, $8, $10 }' "$out/report.txt"
  done
done
