#!/bin/sh
# Usage: install_and_build_template.sh CMAKE BUILD_DIR TEMPLATE_SOURCE_DIR CXX_COMPILER
#
# 1. `cmake --install BUILD_DIR --component ho2` into a fresh temporary prefix (the
#    framework only: libho2.so, the ho2 program, headers and the CMake package).
# 2. Copies plugins/template out of the source tree and configures and builds it as a
#    project of its own with -DCMAKE_PREFIX_PATH=<prefix> (find_package(ho2)).
# 3. Loads the result with the INSTALLED ho2: `ho2 plugins --path` lists the four
#    template plugins from the out-of-tree build, `ho2 conformance` passes.
set -eu
cmake=$1
build_dir=$2
template_src=$3
cxx=$4

tmp=$(mktemp -d "${TMPDIR:-/tmp}/ho2-install-test.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
prefix=$tmp/prefix

step() { printf '\n== %s\n' "$*"; }
fail() { printf 'FAIL: %s\n' "$*" >&2; exit 1; }

step "install the framework into $prefix"
"$cmake" --install "$build_dir" --prefix "$prefix" --component ho2
ho2=$prefix/bin/ho2
[ -x "$ho2" ] || fail "the ho2 program was not installed"
config=$(find "$prefix" -name ho2Config.cmake)
[ -n "$config" ] || fail "ho2Config.cmake was not installed"

step "the installed ho2 runs from the prefix: libho2.so comes from $prefix"
ldd "$ho2" | grep 'libho2\.so' | grep -q "$prefix/" || { ldd "$ho2"; fail "the installed ho2 does not load the installed libho2.so"; }

step "the package needs no private dependency of libho2.so"
targets=$(dirname "$config")/ho2Targets.cmake
if grep -Eq 'tomlplusplus|CLI11|doctest|mujoco|Bullet' "$targets"; then
  fail "ho2Targets.cmake names a private dependency: $(grep -E 'tomlplusplus|CLI11|doctest|mujoco|Bullet' "$targets")"
fi

step "configure and build the template out of tree"
cp -R "$template_src" "$tmp/my_plugin"
"$cmake" -S "$tmp/my_plugin" -B "$tmp/build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_COMPILER="$cxx"
"$cmake" --build "$tmp/build" -j2
plugin=$tmp/build/libho2_template.so
[ -f "$plugin" ] || fail "the out-of-tree build made no $plugin"

# The installed ho2 must not pick up the source tree's build of the same plugins:
# run it where the build tree's plugin folder is hidden, as on a machine that has
# only the installation (a private mount namespace, when the kernel allows one).
run_installed() {
  if [ -d "$build_dir/plugins" ] && unshare --user --map-root-user --mount true 2>/dev/null; then
    mkdir -p "$tmp/empty"
    unshare --user --map-root-user --mount sh -c 'mount --bind "$1" "$2" && shift 2 && exec "$@"' \
      sh "$tmp/empty" "$build_dir/plugins" "$@"
  else
    "$@"
  fi
}

step "ho2 plugins --path $tmp/build"
run_installed "$ho2" plugins --path "$tmp/build" > "$tmp/plugins.txt" || { cat "$tmp/plugins.txt"; fail "ho2 plugins failed"; }
cat "$tmp/plugins.txt"
for entry in "simulator template_simulator" "policy template_policy" "inference template_inference" \
             "optimizer template_optimizer"; do
  kind=${entry% *}
  name=${entry#* }
  grep -Eq "^$kind +$name" "$tmp/plugins.txt" || fail "ho2 plugins does not list $kind $name"
done
[ "$(grep -c "$plugin" "$tmp/plugins.txt")" -eq 4 ] || fail "the four plugins are not all from $plugin"

step "ho2 conformance $plugin"
run_installed "$ho2" conformance "$plugin"

step "cmake --install of the out-of-tree plugin targets the installation's plugin folder"
# Staged under DESTDIR, so that a wrong destination shows up here instead of being
# written to the system.
DESTDIR=$tmp/stage "$cmake" --install "$tmp/build"
staged=$(find "$tmp/stage" -name libho2_template.so)
[ "$staged" = "$tmp/stage$prefix/lib/ho2/plugins/libho2_template.so" ] \
  || fail "the plugin was installed to '${staged#"$tmp/stage"}', not $prefix/lib/ho2/plugins"
echo "install test passed"
