#!/usr/bin/env bash
# The biaxial test at sigma3 = 0.25, 0.5, 1 and 2 MPa, breakable and unbreakable, on the same
# specimen (the default configuration otherwise; issue 11, "the seed's findings measured").
#
#   benchmarks/sigma3_study.sh BUILD_DIR/examples/sbfdem OUT_DIR
#
# Writes OUT_DIR/{breakable,unbreakable}/ (each the outputs of one `sbfdem biaxial` study, a
# sigma3_<kPa>kPa/ directory per stress), OUT_DIR/sigma3_study.md (the table of
# benchmarks/RESULTS.md) and OUT_DIR/q_axial_strain_sigma3.png (the README's figure; gnuplot).
set -euo pipefail
prog=$(realpath "$1")
out=$2
here=$(dirname "$(realpath "${BASH_SOURCE[0]}")")
mkdir -p "$out"
for mode in breakable unbreakable; do
  enabled=$([ "$mode" = breakable ] && echo true || echo false)
  cat >"$out/$mode.json" <<JSON
{"confining_stresses": [0.25e6, 0.5e6, 1e6, 2e6], "breakage": {"enabled": $enabled}}
JSON
done
# The two studies are independent: one per core.
"$prog" biaxial "$out/breakable.json" --out "$out/breakable" --quiet >"$out/breakable.log" 2>&1 &
pid=$!
"$prog" biaxial "$out/unbreakable.json" --out "$out/unbreakable" --quiet >"$out/unbreakable.log" 2>&1
wait "$pid"
python3 "$here/sigma3_study.py" "$out"
