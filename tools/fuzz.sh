#!/usr/bin/env bash
# Fuzz the scene loader and --set parser, the map loader and the font loader, with libFuzzer (clang,
# ASan, UBSan).
#
#   tools/fuzz.sh [SECONDS]        default 60; the corpus grows in build/fuzz/corpus
#
# Seeds: every scene in scenes/ and every bad-input case of the CLI tests; for the map loader every
# PGM there and in tests/fuzz/map_regressions. A finding is written to build/fuzz/crash-* (map-crash-*);
# keep it as tests/fuzz/regressions/<name> (tests/fuzz/map_regressions/<name>.pgm), replayed by CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
# quiet when the build succeeds; its whole log when it fails (clang warns where gcc does not)
log=$(mktemp)
if ! { cmake --preset fuzz && cmake --build --preset fuzz; } >"$log" 2>&1; then
  cat "$log" >&2
  rm -f "$log"
  echo "tools/fuzz.sh: the fuzz build (clang) failed; its log is above" >&2
  exit 1
fi
rm -f "$log"
corpus=build/fuzz/corpus
mkdir -p "$corpus"
find scenes tests/cli/bad tests/fuzz/regressions -type f \( -name '*.toml' -o -path '*regressions*' \) -exec cp {} "$corpus"/ \; 2>/dev/null || true
# half the time on the scene loader, a quarter each on the map loader and the font loader (seeded
# with the installed DejaVu Sans, when there is one)
font_seconds=$(( seconds / 4 > 0 ? seconds / 4 : 1 ))
map_seconds=$font_seconds
build/fuzz/tests/fuzz/fuzz_scene -max_total_time="$(( seconds - font_seconds - map_seconds > 0 ? seconds - font_seconds - map_seconds : 1 ))" \
  -dict=tests/fuzz/toml.dict -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix=build/fuzz/ "$corpus"
maps=build/fuzz/maps
mkdir -p "$maps"
find scenes tests/cli/bad tests/fuzz/map_regressions -type f -name '*.pgm' -exec cp {} "$maps"/ \;
build/fuzz/tests/fuzz/fuzz_map -max_total_time="$map_seconds" -max_len=100000 -timeout=10 -rss_limit_mb=2048 \
  -print_final_stats=1 -artifact_prefix=build/fuzz/map- "$maps"
fonts=build/fuzz/fonts
mkdir -p "$fonts"
cp /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf "$fonts"/ 2>/dev/null || true
exec build/fuzz/tests/fuzz/fuzz_font -max_total_time="$font_seconds" -max_len=800000 -timeout=10 \
  -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix=build/fuzz/font- "$fonts"
