#!/usr/bin/env bash
# Times the statistics of benches/stats.rs in study (criterion), pingouin and
# R on the same data (benches/data/rm_n15_k4.csv), one after the other in one
# run, and prints each peer's time and its ratio to study's.
#
# Usage, from anywhere:  bash benches/peers/peers.sh [--no-rust]
#   --no-rust   reuse the criterion estimates of an earlier `cargo bench --bench stats`
# Needs python3 with pandas and pingouin, and Rscript with afex. Criterion's
# results are read from $CARGO_TARGET_DIR/criterion (default target/criterion).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
data="$root/benches/data/rm_n15_k4.csv"
target="${CARGO_TARGET_DIR:-$root/target}"

if [[ "${1:-}" != "--no-rust" ]]; then
  (cd "$root" && cargo bench --bench stats) >&2
fi
r_json="$(mktemp)"
trap 'rm -f "$r_json"' EXIT
Rscript "$here/peers.R" "$data" > "$r_json"
python3 "$here/peers.py" "$data" "$r_json" "$target/criterion"
