#!/usr/bin/env bash
# Times `study analyze` on 300 metrics × 60 rows (20 participants × 3 within
# levels), with and without figures, and pingouin's loop of the same 300
# repeated-measures ANOVAs, in one run. Run from the repository root after
# `cargo build --release`:
#   bash benches/wide/run.sh
# Each timing is the best of three whole-process runs (wall clock).
set -euo pipefail
BIN=${BIN:-target/release/study}
[ -x "$BIN" ] || BIN="${CARGO_TARGET_DIR:-target}/release/study"
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
python3 - "$WORK/wide300.csv" <<'PY'
import random, sys
random.seed(1)
n, k, m = 20, 3, 300
with open(sys.argv[1], "w") as f:
    f.write("participant,condition," + ",".join(f"m{j:03d}" for j in range(m)) + "\n")
    for i in range(n):
        base = [random.gauss(0, 1) for _ in range(m)]
        for c in range(k):
            f.write(f"p{i},c{c}," + ",".join(f"{base[j] + 0.3 * c * (j % 3 == 0) + random.gauss(0, 1):.4f}" for j in range(m)) + "\n")
PY
METRICS=$(head -1 "$WORK/wide300.csv" | cut -d, -f3-)
best() {  # best of three wall-clock seconds of "$@"
  local b=999
  for _ in 1 2 3; do
    local s e
    s=$(date +%s.%N); "$@" > /dev/null 2>&1; e=$(date +%s.%N)
    b=$(python3 -c "print(min($b, $e - $s))")
  done
  printf '%.2f' "$b"
}
ARGS=(analyze "$WORK/wide300.csv" --design within --subject participant --factor condition --metrics "$METRICS" --force -q)
with=$(best "$BIN" "${ARGS[@]}" --out "$WORK/with")
without=$(best "$BIN" "${ARGS[@]}" --out "$WORK/without" --no-figures)
pg=$(best python3 -c "
import pandas as pd, pingouin as pg
d = pd.read_csv('$WORK/wide300.csv')
for m in [c for c in d.columns if c.startswith('m')]:
    pg.rm_anova(data=d, dv=m, within='condition', subject='participant', correction=True)
")
echo "study analyze, 300 metrics x 60 rows, with figures:    $with s"
echo "study analyze, 300 metrics x 60 rows, --no-figures:    $without s"
echo "pingouin rm_anova loop over the 300 metrics (no figures): $pg s"
python3 -c "print(f'ratio pingouin / study --no-figures: {$pg / $without:.1f}x; pingouin / study with figures: {$pg / $with:.1f}x')"
