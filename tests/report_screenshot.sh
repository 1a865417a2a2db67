#!/usr/bin/env bash
# Screenshot of a rendered report (index.html) in headless Chromium, and a
# check that every image of the page loaded.
#
# Usage (from the repository root):
#   tests/report_screenshot.sh [REPORT_DIR] [OUT.png]
#
# REPORT_DIR: a folder written by `study run`, `study analyze` or
# `study report` (default: a fresh `study run studies/handover.toml` in a
# temporary folder). OUT.png: where to write the screenshot (default:
# report_screenshot.png in the current folder).
#
# Needs the Debian package `chromium` (apt-get install -y chromium) and, for
# the default folder, cargo. The report folder is copied to a temporary
# folder first, so it is never modified. Exit code 0 when every image
# loaded, 1 when one did not, 2 on bad usage or a missing tool.
# Not part of `cargo test`.

set -euo pipefail

dir="${1:-}"
out="${2:-report_screenshot.png}"
chromium="${CHROMIUM:-$(command -v chromium || command -v chromium-browser || true)}"
if [[ -z "$chromium" ]]; then
    echo "error: chromium not found; install it with: apt-get install -y chromium" >&2
    exit 2
fi

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

if [[ -z "$dir" ]]; then
    dir="$work/handover"
    cargo run --release --quiet -- run studies/handover.toml --out "$dir" --quiet
fi
if [[ ! -f "$dir/index.html" ]]; then
    echo "error: $dir/index.html does not exist; render the report first (study report $dir)" >&2
    exit 2
fi

# A copy of the folder with a check page: index.html plus a script that, once
# the page has loaded, writes how many images decoded into the DOM.
copy="$work/report"
cp -r "$dir" "$copy"
check="$copy/.image-check.html"
sed 's|</body>|<script>window.addEventListener("load", function () { var imgs = Array.from(document.images); var bad = imgs.filter(function (i) { return !(i.complete \&\& i.naturalWidth > 0); }).map(function (i) { return i.getAttribute("src"); }); document.body.setAttribute("data-images", imgs.length + " loaded=" + (imgs.length - bad.length) + " failed=" + bad.join(",")); });</script></body>|' \
    "$copy/index.html" > "$check"

flags=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking
       --disable-component-update --disable-sync --hide-scrollbars)

profile="$(mktemp -d -p "$work")"
"$chromium" "${flags[@]}" --user-data-dir="$profile" --virtual-time-budget=10000 --dump-dom \
    "file://$check" > "$work/dom.html" 2> "$work/chromium-dom.log" || true
summary="$(grep -o 'data-images="[^"]*"' "$work/dom.html" | head -n 1 || true)"
if [[ -z "$summary" ]]; then
    echo "error: the image check did not run (see chromium's log below)" >&2
    tail -n 20 "$work/chromium-dom.log" >&2
    exit 1
fi
echo "images: ${summary#data-images=}"

profile="$(mktemp -d -p "$work")"
"$chromium" "${flags[@]}" --user-data-dir="$profile" --virtual-time-budget=10000 \
    --screenshot="$work/shot.png" --window-size=1400,4000 "file://$copy/index.html" \
    > /dev/null 2> "$work/chromium-shot.log" || true
if [[ ! -s "$work/shot.png" ]]; then
    echo "error: no screenshot written (see chromium's log below)" >&2
    tail -n 20 "$work/chromium-shot.log" >&2
    exit 1
fi
cp "$work/shot.png" "$out"
echo "screenshot: $out"

# every image must have loaded
failed="${summary#*failed=}"
failed="${failed%\"}"
if [[ -n "$failed" ]]; then
    echo "error: images that did not load: $failed" >&2
    exit 1
fi
