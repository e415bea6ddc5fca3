#!/usr/bin/env bash
# Fuzz the scene loader and --set parser, and the font loader, with libFuzzer (clang, ASan, UBSan).
#
#   tools/fuzz.sh [SECONDS]        default 60; the corpus grows in build/fuzz/corpus
#
# Seeds: every scene in scenes/ and every bad-input case of the CLI tests. A finding is written to
# build/fuzz/crash-*; keep it as tests/fuzz/regressions/<name> (replayed by CTest).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz >/dev/null
corpus=build/fuzz/corpus
mkdir -p "$corpus"
find scenes tests/cli/bad tests/fuzz/regressions -type f \( -name '*.toml' -o -path '*regressions*' \) -exec cp {} "$corpus"/ \; 2>/dev/null || true
# three quarters of the time on the scene loader, the rest on the font loader (seeded with the
# installed DejaVu Sans, when there is one)
font_seconds=$(( seconds / 4 > 0 ? seconds / 4 : 1 ))
build/fuzz/tests/fuzz/fuzz_scene -max_total_time="$(( seconds - font_seconds ))" -dict=tests/fuzz/toml.dict \
  -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix=build/fuzz/ "$corpus"
fonts=build/fuzz/fonts
mkdir -p "$fonts"
cp /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf "$fonts"/ 2>/dev/null || true
exec build/fuzz/tests/fuzz/fuzz_font -max_total_time="$font_seconds" -max_len=800000 -timeout=10 \
  -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix=build/fuzz/font- "$fonts"
