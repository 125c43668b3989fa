#!/bin/bash
# Ten cars learn one road (issue 16's "done when", map part; README "Ten cars with the
# estimator"): experiments/estimate_upload_iso_c.toml driven N times into one map file, each car
# with its own sensor noise seed (100 + k), its own GNSS error (gnss_sigma 3 m, seed k + GOFF)
# and, if BIAS_k="body wheel deflection" is set, its own sensor biases; then the map and every
# pass against the true road (scripts/ten_passes_eval.py).
#     cargo xtask fmu --platform linux64 && cargo build --release -p master --bin qcar
#     bash scripts/ten_passes.sh target/results/ten_passes 10
# LP=1.0 evaluates wavelengths from 1 m (the 0.5-20 Hz band at 20 m/s) to the 20 m high-pass.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
dir=$(mkdir -p "$1" && cd "$1" && pwd)
n=${2:-10}
qcar=${QCAR:-$root/target/release/qcar}
python=${PYTHON:-$root/.venv/bin/python}
src=$root/experiments/estimate_upload_iso_c.toml
rm -f "$dir"/map.sqlite* "$dir/gnss.txt"
for k in $(seq 1 "$n"); do
  v=BIAS_$k; b=(${!v:-0.02 0.05 5e-4})
  sed -e "s|\.\./target/fmu|$root/target/fmu|" \
      -e "s|^seed = 7$|seed = $((100 + k))|" \
      -e "s|bias = 0.02,|bias = ${b[0]},|" -e "s|bias = 0.05,|bias = ${b[1]},|" -e "s|bias = 5e-4,|bias = ${b[2]},|" \
      -e "s|^map = .*|map = \"$dir/map.sqlite\"|" -e "s|^vehicle_id = .*|vehicle_id = \"car-$k\"|" \
      -e "s|^gnss_offset = .*|gnss_sigma = 3.0\ngnss_seed = $((k + ${GOFF:-0}))|" \
      -e "s|^file = .*|file = \"$dir/run$k.csv\"|" -e "s|^interval = .*|interval = 1e-3|" \
      "$src" > "$dir/run$k.toml"
  "$qcar" run "$dir/run$k.toml" 2> "$dir/run$k.err" > /dev/null
  grep -o "GNSS error [-0-9.]* m" "$dir/run$k.err" | awk '{print $3}' >> "$dir/gnss.txt"
  echo "car $k: $(grep -o 'status [a-z]*, offset found [-0-9.]* m, confidence [0-9.]*' "$dir/run$k.err")" >&2
done
"$python" "$root/scripts/ten_passes_eval.py" "$dir/map.sqlite" "$dir" "$n"
