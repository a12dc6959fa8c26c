#!/usr/bin/env bash
# The figures of docs/reproduction.md: the authors' TAC 2014 study (scenarios/tac2014_authors.toml)
# beside the derived law with the designer's gains (scenarios/tac2014_derived.toml), and the
# variants between them that say where each difference comes from. Prints one Markdown row per
# run: RMS e1 per joint after 20 s (mrad), max |u| per joint (N m).
# Usage: scripts/reproduction.sh [path/to/satrise]   (default: cargo run -q -p satrise --)
set -euo pipefail
cd "$(dirname "$0")/.."
sat=("${1:-}")
if [[ -z "${sat[0]}" ]]; then sat=(cargo run -q -p satrise --); fi
dir=crates/satrise-sim/scenarios
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
row() { # name file
    "${sat[@]}" run "$2" --out "$tmp/out" > /dev/null 2> /dev/null
    python3 - "$1" "$tmp/out/metrics.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[2]))
m = m.get("metrics", m)
r, u = m["rms_e1_joint"], m["max_u"]
print(f"| {sys.argv[1]} | {1e3*r[0]:.3f} | {1e3*r[1]:.3f} | {u[0]:.3f} | {u[1]:.3f} |")
PY
}
variant() { # name base sed-expression
    sed -e "$3" "$dir/$2" > "$tmp/v.toml"
    row "$1" "$tmp/v.toml"
}
echo "| run | RMS e1_1 after 20 s (mrad) | RMS e1_2 (mrad) | max abs u_1 (N m) | max abs u_2 (N m) |"
echo "|---|---|---|---|---|"
row "A: the authors' study (tac2014_authors.toml)" "$dir/tac2014_authors.toml"
variant "B: A with ks = 1" tac2014_authors.toml 's/^ks = 0.1 .*/ks = 1.0/'
variant "C: A with ks = 1 and the designer's alpha3, gamma2, beta" tac2014_authors.toml \
    's/^ks = 0.1 .*/ks = 1.0/; s/^alpha3 = .*/alpha3 = 23.25/; s/^gamma2 = .*/gamma2 = [22.5, 22.5]/; s/^beta = .*/beta = 7.394745846525862/'
variant "D: the derived law with the authors' gains (gamma2 = 20)" tac2014_derived.toml \
    's/^alpha3 = .*/alpha3 = 10.0/; s/^gamma2 = .*/gamma2 = 20.0/; s/^beta = .*/beta = 3.0/'
row "E: the derived law with the designer's gains (tac2014_derived.toml)" "$dir/tac2014_derived.toml"
variant "F: E with the true model (Assumption 4 holds)" tac2014_derived.toml \
    's/^p1 = 5.473/p1 = 3.473/; s/^p2 = 2.193/p2 = 0.193/; s/^p3 = 1.242/p3 = 0.242/'
