#!/usr/bin/env bash
# Wall-clock cost of the `study` binary as the work grows: `study run` of the
# handover study for n = 15 … 15 000 participants, and `study power` for
# growing replications and cohort sizes. Prints one line per command: the
# mean and standard deviation of the wall time (hyperfine) and the cost per
# participant or per replication, which stays flat when the cost is linear.
# Then the thread scaling of `study power`: wall and CPU time with 1 and
# `THREADS` threads, the speed-up and the cores kept busy (CPU / wall).
#
# Wall times need an idle machine: with other jobs running, the kernel's
# autogroup scheduling (/proc/sys/kernel/sched_autogroup_enabled) gives each
# job an equal share of the cores whatever its thread count, so the speed-up
# then measures the load rather than the program.
# The load average is printed with every table.
#
# Usage, from anywhere:  bash benches/scaling.sh [STUDY_BINARY]
# (default: $CARGO_TARGET_DIR/release/study, else target/release/study;
# build it first with cargo build --release). Needs hyperfine.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/.." && pwd)"
bin="${1:-${CARGO_TARGET_DIR:-$root/target}/release/study}"
study="$root/studies/handover.toml"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
threads="${THREADS:-2}"

# mean and sd (s) of a command, from hyperfine's JSON export
time_cmd() {
  local runs="$1"; shift
  hyperfine --style none --warmup 1 --runs "$runs" --export-json "$tmp/h.json" "$@" >/dev/null 2>&1
  python3 -c 'import json,sys; r=json.load(open(sys.argv[1]))["results"][0]; print(r["mean"], r["stddev"] or 0.0)' "$tmp/h.json"
}

echo "load average: $(cut -d' ' -f1-3 /proc/loadavg), threads: $threads"
printf '%-58s %12s %16s\n' "command" "wall (s)" "per unit"
for n in 15 150 1500 15000; do
  runs=10; [[ $n -ge 1500 ]] && runs=3
  read -r mean sd < <(time_cmd "$runs" "$bin run $study --n $n --threads $threads --quiet --force --out $tmp/run")
  printf '%-58s %6.3f ± %-5.3f %10.1f µs/participant\n' "study run handover --n $n" "$mean" "$sd" \
    "$(python3 -c "print($mean / $n * 1e6)")"
done
for spec in "15 500" "15 1000" "15 2000" "30 500" "60 500"; do
  read -r n reps <<<"$spec"
  read -r mean sd < <(time_cmd 2 "$bin power $study --n $n --reps $reps --threads $threads --quiet --force --out $tmp/power")
  printf '%-58s %6.3f ± %-5.3f %10.3f ms/replication\n' "study power handover --n $n --reps $reps" "$mean" "$sd" \
    "$(python3 -c "print($mean / $reps * 1e3)")"
done

# thread scaling: wall and CPU (user + sys) seconds of one run per thread count
reps="${SCALING_REPS:-4000}"
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
printf '%-58s %10s %10s %8s %10s\n' "study power handover --n 15 --reps $reps" "wall (s)" "CPU (s)" "busy" "speed-up"
wall1=""
for t in 1 "$threads"; do
  /usr/bin/time -f "%e %U %S" -o "$tmp/time" "$bin" power "$study" --n 15 --reps "$reps" --threads "$t" --quiet --force \
    --out "$tmp/power" >/dev/null 2>&1
  read -r wall user sys <"$tmp/time"
  [[ -z "$wall1" ]] && wall1="$wall"
  printf '%-58s %10.2f %10.2f %8.2f %9.2fx\n' "  --threads $t" "$wall" "$(python3 -c "print($user + $sys)")" \
    "$(python3 -c "print(($user + $sys) / $wall)")" "$(python3 -c "print($wall1 / $wall)")"
done
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
