#!/usr/bin/env bash
# `make fuzz`: writes the seed corpora, then runs each libFuzzer target of
# tests/fuzz for FUZZ_SECONDS (default 60) one after the other, and prints
# per target the executions and whether it found anything. Findings (crash-,
# leak-, timeout-, oom- files) land in BUILD_DIR/fuzz/findings/<target>/;
# the growing corpus stays in BUILD_DIR/fuzz/corpus/<target>/ between runs.
# Usage: scripts/fuzz.sh [BUILD_DIR] [TARGET...]   (default: every target)
# Exit status 1 when any target found something.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build-fuzz}"
shift || true
shared="${COMAND_SHARED:-$here/../shared}"
seconds="${FUZZ_SECONDS:-60}"
work="$build/fuzz"

# Inputs larger than the parser needs only slow the search down: a cut-down
# Bandai clip is 8 kB, a config 2.5 kB, an HDF5 object list a few dozen bytes.
declare -A max_len=(
  [npy]=4096 [bvh]=16384 [bvh_gzip]=8192 [captions]=2048 [captions_tsv]=4096
  [config]=4096 [timeline]=512 [word_vectors]=512 [word_vectors_json]=4096
  [hdf5_reader]=512)
targets=("$@")
if ((${#targets[@]} == 0)); then
  mapfile -t targets < <(printf '%s\n' "${!max_len[@]}" | sort)
fi

rm -rf "$work/seeds"
/usr/bin/python3 "$here/tests/fuzz/make_seeds.py" "$work/seeds" "$shared" "$here"
mkdir -p "$work/logs"

export OMP_WAIT_POLICY=PASSIVE
# The targets write their input to a scratch file per run: keep it in memory.
if [[ -z "${TMPDIR:-}" && -w /dev/shm ]]; then export TMPDIR=/dev/shm; fi
# Leaks count as findings; third-party leaks are suppressed by name only.
export ASAN_OPTIONS="detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1"
export LSAN_OPTIONS="suppressions=$here/tests/asan/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$here/tests/asan/ubsan.supp"

status=0
for t in "${targets[@]}"; do
  bin="$work/fuzz_$t"
  if [[ ! -x "$bin" ]]; then
    echo "fuzz: $bin is missing (make fuzz builds it)" >&2
    exit 1
  fi
  corpus="$work/corpus/$t"
  findings="$work/findings/$t"
  log="$work/logs/$t.log"
  mkdir -p "$corpus" "$findings"
  touch "$log.start"  # findings newer than this are from this run
  rc=0
  "$bin" -max_total_time="$seconds" -max_len="${max_len[$t]}" -timeout=10 \
    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$findings/" \
    "$corpus" "$work/seeds/$t" > "$log" 2>&1 || rc=$?
  # The last "#N" status line counts the executions, also after a crash.
  execs="$(grep -ao '^#[0-9][0-9]*' "$log" | tail -1 | tr -d '#')"
  units="$(find "$corpus" -type f | wc -l)"
  if ((rc == 0)); then
    printf 'fuzz: %-18s %10s execs in %ss, corpus %5d, no findings\n' \
      "$t" "${execs:-0}" "$seconds" "$units"
  else
    status=1
    summary="$(grep -m1 -E '^SUMMARY|ERROR: libFuzzer|==ERROR' "$log" || echo "exit $rc")"
    printf 'fuzz: %-18s %10s execs, FOUND: %s\n' "$t" "${execs:-0}" "$summary"
    find "$findings" -type f -newer "$log.start" -printf '      %p\n'
    echo "      log: $log"
  fi
done
exit "$status"
