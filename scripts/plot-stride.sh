#!/usr/bin/env bash
# One stride of Table 7.3's subject 2 (58 kg, 0.67 Hz, realistic plant + wearer, FSR reference) per
# law, from talus-sim CSV traces: the original reference, the reference with the subject's stride
# plan and the shaped reference, the heel with the shipped configuration (the plan), without the
# plan and with reference.shaping on, and the motor current against its limit; and the tracking floor's stride (talus-sim --table 7.3 --floor-csv): the best any
# controller could do on the actuator, with its force against both limits. Needs gnuplot
# (Debian: gnuplot-nox); the tests do not.
#   scripts/plot-stride.sh [BUILD_DIR] [OUT_DIR]     (defaults build/release, docs/img)
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
BUILD="${1:-$ROOT/build/release}"
OUT="${2:-$ROOT/docs/img}"
SIM="$BUILD/bin/talus-sim"
command -v gnuplot >/dev/null || { echo "plot-stride.sh: gnuplot not found (apt-get install gnuplot-nox)" >&2; exit 2; }
[[ -x "$SIM" ]] || { echo "plot-stride.sh: $SIM not built" >&2; exit 2; }
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
mkdir -p "$OUT"
CFG="$ROOT/config/controller.yaml"
# Copies of the shipped controller.yaml (file paths made absolute) without the stride plan: with
# shaping on, and on the reference itself.
copy_without_plan() {  # extra sed args...
  sed -e "s|motor_file: plant/|motor_file: $ROOT/config/plant/|" \
      -e "s|params_file: controller/|params_file: $ROOT/config/controller/|" \
      -e "s|^\(  plan_file:\) .*|\1 \"\"|" "$@" "$CFG"
}
copy_without_plan -e 's|^\(    enabled:\) false|\1 true|' > "$TMP/shaped.yaml"
grep -q '^    enabled: true' "$TMP/shaped.yaml" || { echo "plot-stride.sh: reference.shaping.enabled not found in $CFG" >&2; exit 2; }
copy_without_plan > "$TMP/noplan.yaml"
grep -q '^  plan_file: ""' "$TMP/noplan.yaml" || { echo "plot-stride.sh: reference.plan_file not found in $CFG" >&2; exit 2; }
STRIDE=12  # the 13th stride (0-based): the phase model and the learned phase at detection have converged
run() {  # law config out.csv
  "$SIM" --controller-config "$2" --law "$1" --plant realistic --layer wearer=1 --weight 58 --stride 1.4925 \
    --cycles 14 --start-at-rest --grf-scale 1 --reference fsr --dt 0.001 --warmup-strides 2 --quiet --out "$TMP/full.csv" >/dev/null
  # One stride: phase [%], target, shaped, heel, current [A], limit [A]
  awk -F, -v s="$STRIDE" 'NR==1{for(i=1;i<=NF;i++)c[$i]=i; next}
       $c["stride"]==s {printf "%.3f %.6f %.6f %.6f %.4f %.4f\n", 100*$c["phase"], 1e3*$c["target_z_m"], 1e3*$c["ref_z_m"],
                        1e3*$c["x2_m"], $c["motor_current_a"], $c["current_limit_a"]}' "$TMP/full.csv" > "$3"
}
for law in adaptive pid; do
  run "$law" "$CFG" "$TMP/$law-plain.dat"
  run "$law" "$TMP/shaped.yaml" "$TMP/$law-shaped.dat"
  run "$law" "$TMP/noplan.yaml" "$TMP/$law-noplan.dat"
  gnuplot <<GP
set terminal pngcairo size 1000,760 font ",11"
set output "$OUT/stride-$law.png"
set multiplot layout 2,1 title "Table 7.3 subject 2 (58 kg, 0.67 Hz, wearer): one stride, law $law"
set grid
set key outside right
set ylabel "heel z [mm]"
set xrange [0:100]
plot "$TMP/$law-plain.dat" u 1:2 w l lw 2 lc rgb "black" t "reference", \
     "$TMP/$law-plain.dat" u 1:3 w l lw 2 dt 2 lc rgb "#2ca02c" t "with the stride plan", \
     "$TMP/$law-shaped.dat" u 1:3 w l lw 2 dt 2 lc rgb "gray40" t "shaped reference", \
     "$TMP/$law-plain.dat" u 1:4 w l lw 1.5 lc rgb "#1f77b4" t "heel (shipped: plan)", \
     "$TMP/$law-noplan.dat" u 1:4 w l lw 1.5 lc rgb "#ff7f0e" t "heel (no plan)", \
     "$TMP/$law-shaped.dat" u 1:4 w l lw 1.5 lc rgb "#d62728" t "heel (shaped ref.)"
set xlabel "the reference's gait phase [% of the stride]"
set ylabel "motor current [A]"
set yrange [-6:6]
plot "$TMP/$law-plain.dat" u 1:5 w l lw 1.5 lc rgb "#1f77b4" t "shipped: plan", \
     "$TMP/$law-noplan.dat" u 1:5 w l lw 1.5 lc rgb "#ff7f0e" t "no plan", \
     "$TMP/$law-shaped.dat" u 1:5 w l lw 1.5 lc rgb "#d62728" t "shaped ref.", \
     "$TMP/$law-plain.dat" u 1:6 w l lw 1 dt 3 lc rgb "black" t "+-limit", \
     "$TMP/$law-plain.dat" u 1:(-\$6) w l lw 1 dt 3 lc rgb "black" notitle
unset multiplot
GP
  echo "wrote $OUT/stride-$law.png"
done

# The tracking floor of subject 2: the reference it chose (the wearer's gait at the best timing),
# its heel, and its force against the current limit and the back-EMF line.
"$SIM" --table 7.3 --quiet --cycles 1 --warmup-strides 1 --controller-config "$CFG" --floor-csv "$TMP/floor.csv" >/dev/null
awk -F, 'NR>1 {printf "%.3f %.6f %.6f %.3f %.3f %.3f %.3f\n", 100*$1, 1e3*$2, 1e3*$3, $4, $7, $8, $9}' \
  "$TMP/floor.csv" > "$TMP/floor.dat"
gnuplot <<GP
set terminal pngcairo size 1000,900 font ",11"
set output "$OUT/stride-floor.png"
set multiplot layout 3,1 title "Table 7.3 subject 2 (58 kg, 0.67 Hz, wearer): the tracking floor, one stride"
set grid
set key outside right
set xrange [0:100]
set ylabel "heel z [mm]"
plot "$TMP/floor.dat" u 1:2 w l lw 2 lc rgb "black" t "reference", \
     "$TMP/floor.dat" u 1:3 w l lw 1.5 lc rgb "#2ca02c" t "heel (floor)"
set ylabel "nut force [N]"
plot "$TMP/floor.dat" u 1:4 w l lw 1.5 lc rgb "#2ca02c" t "F", \
     "$TMP/floor.dat" u 1:5 w l lw 1 dt 3 lc rgb "black" t "+-current limit", \
     "$TMP/floor.dat" u 1:(-\$5) w l lw 1 dt 3 lc rgb "black" notitle
set xlabel "the wearer's gait phase [% of the stride]"
set ylabel "F + emf v [N]"
plot "$TMP/floor.dat" u 1:6 w l lw 1.5 lc rgb "#2ca02c" t "back-EMF line", \
     "$TMP/floor.dat" u 1:7 w l lw 1 dt 3 lc rgb "black" t "+-bus voltage", \
     "$TMP/floor.dat" u 1:(-\$7) w l lw 1 dt 3 lc rgb "black" notitle
unset multiplot
GP
echo "wrote $OUT/stride-floor.png"
