#!/usr/bin/env bash
# Runs rameno's libFuzzer targets (make fuzz; docs/RELIABILITY.md "Fuzzing").
#   scripts/fuzz.sh BUILD_DIR SECONDS [TARGET...]     default: every target of tests/fuzz
# Each target runs for SECONDS under nice -n 19 with its dictionary (tests/fuzz/dict/NAME.dict),
# its committed seed corpus (tests/fuzz/corpus/NAME, read only) and a scratch corpus in
# BUILD_DIR/fuzz-work/NAME/corpus that receives the new inputs, with a 2 GiB RSS limit and a
# 10-second limit per input. A crash, leak, timeout or out-of-memory input is written to
# BUILD_DIR/fuzz-work/NAME/ (crash-*, leak-*, timeout-*, oom-*), and the script fails once every
# target has run. FUZZ_LEDGER=FILE appends one line per target: date,target,seconds,execs,status.
set -uo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="$1"; seconds="$2"; shift 2
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(tsv trc c3d x3d vrml bvh joint_legacy joint_xml marker_set chain_file truth)
failed=()
for t in "${targets[@]}"; do
  exe="$build/fuzz/${t}_fuzz"
  work="$build/fuzz-work/$t"
  mkdir -p "$work/corpus"
  dict=()
  [ -f "$root/tests/fuzz/dict/$t.dict" ] && dict=(-dict="$root/tests/fuzz/dict/$t.dict")
  start=$(date +%s)
  nice -n 19 "$exe" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 \
    "${dict[@]}" -artifact_prefix="$work/" "$work/corpus" "$root/tests/fuzz/corpus/$t" > "$work/log" 2>&1
  rc=$?
  ran=$(( $(date +%s) - start ))
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/log" | tail -1)
  status=ok; [ $rc -ne 0 ] && status=failed
  printf 'fuzz %-12s %4ss %10s executions  %s\n' "$t" "$ran" "${execs:-?}" "$status"
  if [ $rc -ne 0 ]; then
    failed+=("$t")
    grep -E '^(==[0-9]+==ERROR|SUMMARY|.*runtime error|artifact_prefix|Test unit written)' "$work/log" | head -20
  fi
  [ -n "${FUZZ_LEDGER:-}" ] && echo "$(date -u +%Y-%m-%dT%H:%M:%SZ),$t,$ran,${execs:-0},$status" >> "$FUZZ_LEDGER"
done
if [ ${#failed[@]} -ne 0 ]; then
  echo "fuzz: ${failed[*]} failed; the inputs and logs are in $build/fuzz-work/" >&2
  exit 1
fi
