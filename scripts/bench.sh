#!/usr/bin/env bash
# `make bench`: runs every benchmark program, prints one Markdown table and
# records it in docs/benchmarks.md under a heading with the machine and the
# date (the newest run first; older runs are kept below it).
# Usage: scripts/bench.sh [BUILD_DIR]
set -euo pipefail
build="${1:-build}"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="$here/docs/benchmarks.md"
shared="${COMAND_SHARED:-$here/../shared}"
export COMAND_SHARED="$shared"

cpu="$(lscpu 2>/dev/null | sed -n 's/^Model name:[[:space:]]*//p' | head -1)"
machine="${cpu:-unknown CPU}, $(nproc) cores, $(free -g | awk '/^Mem:/ {print $2}') GiB RAM, $(. /etc/os-release && echo "$PRETTY_NAME")"
date_utc="$(date -u +%Y-%m-%d)"

rows=""
mapfile -t programs < <(find "$build/bench" -type f -perm -u+x -name 'comand_bench_*' 2>/dev/null | sort)
if ((${#programs[@]} == 0)); then
  echo "bench: no benchmark programs under $build/bench (run make build)" >&2
  exit 1
fi
for p in "${programs[@]}"; do
  echo "bench: running $(basename "$p")" >&2
  if ! r="$("$p")"; then
    echo "bench: $(basename "$p") failed" >&2
    exit 1
  fi
  rows+="$r"$'\n'
done

table="| suite | measurement | ours | reference | ratio |
| --- | --- | --- | --- | --- |
${rows%$'\n'}"
echo "$table"

section="## ${date_utc}: ${machine}

${table}
"
{
  echo "# Benchmarks"
  echo
  echo "Written by \`make bench\` (scripts/bench.sh); the newest run first. Each row"
  echo "compares against its reference in the same run where the reference can run"
  echo "here, else against the figure the issue gives (named in the row)."
  echo
  echo "$section"
  if [[ -f "$out" ]]; then
    # Keep earlier runs (everything from the first '## ' heading on).
    sed -n '/^## /,$p' "$out"
  fi
} > "$out.tmp$$"
mv "$out.tmp$$" "$out"
echo "bench: recorded in docs/benchmarks.md" >&2
