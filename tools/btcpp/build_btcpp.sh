#!/usr/bin/env bash
# Build BehaviorTree.CPP 4.10.0 from a source tree you provide, and the reference runner against it.
#
#   tools/btcpp/build_btcpp.sh BTCPP_SRC [BUILD_DIR]
#
# BTCPP_SRC is a checkout of https://github.com/BehaviorTree/BehaviorTree.CPP at tag 4.10.0
# (commit 879522c75cce); nothing of it is copied into this repository. BUILD_DIR (default
# build/btcpp) receives BT.CPP's build and install (BUILD_DIR/install), the runner
# (BUILD_DIR/runner/pegbt_btcpp_runner) and BUILD_DIR/commit, the commit it was built from.
# BT.CPP is configured as the goldens were made: Release, Groot2 interface on (it needs ZeroMQ:
# libzmq3-dev), tests, examples and tools off. With BTCPP_INSTALL set to an existing install
# prefix, BT.CPP is not built again and only the runner is.
set -euo pipefail

if [[ $# -lt 1 || ! -f "$1/CMakeLists.txt" ]]; then
  echo "usage: $0 BTCPP_SRC [BUILD_DIR]  (BTCPP_SRC: a BehaviorTree.CPP 4.10.0 source tree)" >&2
  exit 2
fi
src=$(cd "$1" && pwd)
build=$(mkdir -p "${2:-build/btcpp}" && cd "${2:-build/btcpp}" && pwd)
here=$(cd "$(dirname "$0")" && pwd)
jobs=${JOBS:-2}

version=$(sed -n 's/^project(behaviortree_cpp VERSION \([0-9.]*\).*/\1/p' "$src/CMakeLists.txt")
if [[ "$version" != "4.10.0" ]]; then
  echo "$0: $src is BehaviorTree.CPP ${version:-of no known version}, the goldens are 4.10.0's" >&2
  exit 2
fi
git -C "$src" rev-parse HEAD 2>/dev/null >"$build/commit" || echo "unknown (not a git checkout)" >"$build/commit"

prefix=${BTCPP_INSTALL:-}
if [[ -z "$prefix" ]]; then
  prefix="$build/install"
  cmake -S "$src" -B "$build/build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX="$prefix" \
    -DBTCPP_GROOT_INTERFACE=ON -DBTCPP_SQLITE_LOGGING=OFF \
    -DBTCPP_EXAMPLES=OFF -DBTCPP_BUILD_TOOLS=OFF -DBUILD_TESTING=OFF
  cmake --build "$build/build" -j "$jobs"
  cmake --install "$build/build"
fi
cmake -S "$here" -B "$build/runner" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build/runner" -j "$jobs"
echo "built $build/runner/pegbt_btcpp_runner against BehaviorTree.CPP $version ($(cat "$build/commit"))"
