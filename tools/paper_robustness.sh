#!/usr/bin/env bash
# How seed-dependent are the paper's claims? Sweeps its eight runs over seeds (default 0..999),
# prints per claim the fraction of seeds for which it holds under first-hit and under settled,
# and compares the adaptive gain with the best constant gain that `vipro analyze` finds.
#
#   tools/paper_robustness.sh [VIPRO] [SEEDS]      e.g. tools/paper_robustness.sh build/release/vipro 0:999
set -euo pipefail
cd "$(dirname "$0")/.."
vipro=${1:-build/release/vipro}
seeds=${2:-0:999}
out=${OUT:-renders/robustness}
mkdir -p "$out"

# scene | claim in words | condition on the step s (first-hit or settling step; empty: none)
claims=(
  "01-constant-d00|constant d=0: consensus within 100 steps|s != \"\" && s <= 100"
  "02-constant-d10|constant d=10: slower, in (100, 400]|s != \"\" && s > 100 && s <= 400"
  "03-constant-d20|constant d=20: slower still, in (400, 1000]|s != \"\" && s > 400 && s <= 1000"
  "04-constant-d50|constant d=50: no consensus in 2000 steps|s == \"\""
  "05-constant-d70|constant d=70: no consensus in 2000 steps|s == \"\""
  "06-adaptive-d20|adaptive d=20: consensus within 1000 steps|s != \"\" && s <= 1000"
  "07-adaptive-d50|adaptive d=50: about 800 steps, in (700, 900]|s != \"\" && s > 700 && s <= 900"
  "08-adaptive-d70|adaptive d=70: fewer than 1300 steps|s != \"\" && s < 1300"
)

start=$(date +%s.%N)
for c in "${claims[@]}"; do
  scene=${c%%|*}
  "$vipro" sweep "scenes/paper/$scene.toml" --vary "seed=$seeds" --out "$out/$scene.csv" --quiet
done
end=$(date +%s.%N)

fraction() {  # csv column condition -> fraction of rows for which it holds
  awk -F, -v col="$2" "NR > 1 { s = \$col; n++; if ($3) k++ } END { printf \"%.3f\", k / n }" "$1"
}
printf '%-46s %9s %9s\n' "claim (seed 302 satisfies all)" "first-hit" "settled"
for c in "${claims[@]}"; do
  IFS='|' read -r scene words cond <<<"$c"
  printf '%-46s %9s %9s\n' "$words" "$(fraction "$out/$scene.csv" 4 "$cond")" "$(fraction "$out/$scene.csv" 6 "$cond")"
done
printf '(%s seeds x 8 runs in %.2f s)\n\n' "$(($(wc -l <"$out/01-constant-d00.csv") - 1))" "$(echo "$end - $start" | bc)"

median() {  # csv column -> median of the non-empty values, or "-"
  awk -F, -v col="$2" 'NR > 1 && $col != "" { print $col }' "$1" | sort -n | awk '{ v[NR] = $1 } END { if (NR == 0) print "-"; else print (NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2) }'
}
printf '%-6s %-26s %10s %12s %10s %12s\n' "delay" "gain" "converged" "median hit" "settled" "median settle"
for d in 20 50 70; do
  scene=$(ls scenes/paper/ | grep "adaptive-d$d")
  scene=${scene%.toml}
  best=$("$vipro" analyze "scenes/paper/$scene.toml" --json | grep -A12 '"best_constant"' | grep '"gain"' | head -1 | sed 's/[^0-9.e-]//g')
  "$vipro" sweep "scenes/paper/$scene.toml" --vary "seed=$seeds" --set gain.mode=constant --set "gain.value=$best" \
    --out "$out/best-constant-d$d.csv" --quiet
  for pair in "adaptive [0.02, 0.12]|$out/$scene.csv" "best constant $(printf '%.4f' "$best")|$out/best-constant-d$d.csv"; do
    label=${pair%%|*}
    file=${pair#*|}
    printf '%-6s %-26s %10s %12s %10s %12s\n' "$d" "$label" "$(fraction "$file" 3 's == "true"')" "$(median "$file" 4)" \
      "$(fraction "$file" 5 's == "true"')" "$(median "$file" 6)"
  done
done
