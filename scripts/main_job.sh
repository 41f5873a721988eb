#!/usr/bin/env bash
# The main job: the full pipeline on the default helicopter (X-Cell 60 class,
# heli_model/params/xcell60.yaml): `heliadapt pipeline --config examples/pipeline_helicopter.yaml`
# trims, linearizes, runs the coprime MFD with its compensators, designs every controller
# (gain files), flies them on the nonlinear helicopter and writes the comparison into out/
# (override with OUT=folder): trim.json, linearize.json, mfd.json, design.json, compare.json,
# gains_*.json, report.md, traces/*.csv, plots/*.svg. out/summary.txt keeps the human summary.
# Exits with the pipeline's code (0, 2 bad input, 3 numerical failure).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="$here/build/release/app/heliadapt"
out="${OUT:-$here/out}"
config="${CONFIG:-$here/examples/pipeline_helicopter.yaml}"
mkdir -p "$out"
summary="$out/summary.txt"
"$bin" info --model xcell60 --out "$out" > "$out/model_description.txt"
echo "== heliadapt pipeline --config ${config#$here/} --out ${out#$here/}" | tee "$summary"
code=0
"$bin" pipeline --config "$config" --out "$out" 2>&1 | tee -a "$summary" || code=${PIPESTATUS[0]}
echo "gain files:" | tee -a "$summary"
find "$out" -maxdepth 1 -name 'gains_*.json' | sort | sed "s|^$here/||" | tee -a "$summary"
echo "report: ${out#$here/}/report.md; summary: ${summary#$here/}"
exit "$code"
