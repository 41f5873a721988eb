#!/usr/bin/env bash
# Installs the build into a temporary prefix and builds two consumers with find_package(heliadapt):
# a minimal one, and the C++ quick start (docs/cpp_quickstart.md), which it runs.
set -euo pipefail
build_dir="$1"; source_dir="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" >/dev/null
# The consumer is built with the same compiler and link flags as the installed libraries: a
# sanitizer build (the asan preset) installs instrumented static libraries that only link into
# an instrumented program.
flag() { sed -n "s/^$1:[A-Z]*=//p" "$build_dir/CMakeCache.txt"; }
cmake -S "$source_dir/tests/e2e/package_consumer" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_CXX_FLAGS="$(flag CMAKE_CXX_FLAGS)" -DCMAKE_EXE_LINKER_FLAGS="$(flag CMAKE_EXE_LINKER_FLAGS)" >/dev/null
cmake --build "$work/build" >/dev/null
consumer_output="$("$work/build/consumer")"
echo "$consumer_output"
grep -qE "heliadapt [0-9.]+ u" <<<"$consumer_output" || { echo "the consumer's output is not as expected" >&2; exit 1; }
# The C++ quick start (docs/cpp_quickstart.md) on the main job's configuration.
"$work/build/quickstart" "$source_dir/examples/pipeline_helicopter.yaml" "$work/quickstart_out"
test -s "$work/quickstart_out/report.md"
# The installed program finds its shipped data in its own prefix (share/heliadapt), wherever it
# runs from.
info="$(cd "$work" && "$work/prefix/bin/heliadapt" info --model mambo --json)"
grep -q "\"$work/prefix/share/heliadapt/heli_model/params/mambo.yaml\"" <<<"$info" ||
  { echo "installed heliadapt did not read mambo from its prefix:" >&2; grep -m3 params <<<"$info" >&2; exit 1; }
# The installed program loads the MAT writer from its own prefix (lib/.../heliadapt) only when a
# .mat file is asked for, and links neither libmatio (with HDF5 and libcurl) nor libcrypto.
plugin="$(find "$work/prefix" -name 'libheliadapt_matio.so')"
test -n "$plugin" || { echo "the MAT plugin was not installed" >&2; exit 1; }
if ldd "$work/prefix/bin/heliadapt" | grep -E 'libmatio|libhdf5|libcurl|libcrypto' >&2; then
  echo "the installed heliadapt links libraries only the MAT export needs" >&2; exit 1
fi
(cd "$work" && "$work/prefix/bin/heliadapt" design --config "$source_dir/examples/design_lq_forward.yaml" \
  --out "$work/mat_out" >/dev/null)
test -s "$work/mat_out/gains_lq_forward.mat" ||
  { echo "installed heliadapt did not write the MAT file" >&2; exit 1; }
