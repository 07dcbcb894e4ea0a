#!/usr/bin/env bash
# Installs the build into a temporary prefix, builds tests/install/consumer against it and runs
# it (ctest install_consumer_test). Usage: consumer_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1 source=$2
work=$(mktemp -d /tmp/cogrec_install.XXXXXX)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
test -f "$work/prefix/lib/cmake/cogrec/cogrecConfig.cmake"
test -f "$work/prefix/include/cogrec/recognition/recognizer.h"
if find "$work/prefix/include/cogrec" -path '*sim*' -o -path '*hw*' | grep -q .; then
  echo "install_consumer_test: the install holds sim/ or hw/ headers" >&2
  exit 1
fi
cmake -S "$source/tests/install/consumer" -B "$work/consumer" -G Ninja \
  -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release > "$work/configure.log" 2>&1 ||
  { cat "$work/configure.log" >&2; exit 1; }
cmake --build "$work/consumer" > "$work/build.log" 2>&1 || { cat "$work/build.log" >&2; exit 1; }
"$work/consumer/consumer"
