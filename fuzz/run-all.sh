#!/usr/bin/env bash
# Runs every fuzz target (or those named after SECONDS) for SECONDS (default 600) each, one
# after another on one core, then minimises its corpus (fuzz/corpus/TARGET, kept in the repo).
# Needs cargo-fuzz (`cargo install cargo-fuzz`) and a nightly toolchain. Logs: fuzz/logs/.
set -euo pipefail
cd "$(dirname "$0")"
seconds=${1:-600}
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  mapfile -t targets < <(cargo +nightly fuzz list)
fi
mkdir -p logs
dictionary() {
  case "$1" in
    robot | arcs | hexapod_geometry | design_task) echo "-dict=dict/ron.dict" ;;
    points | measurements) echo "-dict=dict/csv.dict" ;;
    obj) echo "-dict=dict/obj.dict" ;;
  esac
}
for target in "${targets[@]}"; do
  # shellcheck disable=SC2046 # the dictionary option is one word or none
  cargo +nightly fuzz run -O "$target" -- -max_total_time="$seconds" -rss_limit_mb=2048 \
    -timeout=10 -max_len=65536 -print_final_stats=1 $(dictionary "$target") \
    >"logs/$target.log" 2>&1 || true
  grep -E "^#[0-9]+ +DONE|stat::number_of_executed_units|Done [0-9]+ runs|ERROR|panicked" \
    "logs/$target.log" || true
  cargo +nightly fuzz cmin -O "$target" >"logs/$target.cmin.log" 2>&1 || true
done
