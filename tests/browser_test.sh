#!/usr/bin/env bash
# The report in a real browser: `mcswift demo` writes index.html, headless
# Chromium (Debian's `chromium`) loads it, and the page's own self-check says
# how many images it has, how many failed to decode, how many have no size,
# and how many references leave the file. All but the first must be zero.
set -euo pipefail
mcswift="$1"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
command -v chromium >/dev/null || { echo "browser test: chromium is not installed (scripts/setup.sh installs it)"; exit 1; }
"$mcswift" demo --out "$out/demo" >/dev/null
dom="$(timeout 120 chromium --headless --no-sandbox --disable-gpu --user-data-dir="$out/profile" \
        --virtual-time-budget=10000 --dump-dom "file://$out/demo/index.html" 2>/dev/null)"
check="$(grep -o 'id="selfcheck">[^<]*' <<<"$dom" | sed 's/.*>//')"
echo "browser self-check: ${check:-<none: the page did not run its check>}"
[[ "$check" =~ images=([0-9]+)\ broken=0\ zero_size=0\ external=0 ]] || exit 1
(( BASH_REMATCH[1] >= 10 )) || { echo "too few images: ${BASH_REMATCH[1]}"; exit 1; }
grep -q '<h2 id="diagnosis">Diagnosis</h2>' <<<"$dom" || { echo "no diagnosis section"; exit 1; }
echo "browser test passed"
