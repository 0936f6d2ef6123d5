#!/bin/sh
# A C++ plugin out of the tree (tests/sdk/cxx): install the build tree into a temporary
# prefix, build cxxwave.cpp and cxxmangled.cpp with find_package(tentacle) under -Wall -Wextra
# -pedantic -Werror for C++11 and C++20 (the oldest and the first with designated initialisers), load cxxwave (`tentacle plugins cxxwave`) and
# check that cxxmangled is refused with the message about C++ name mangling.
#
#   check_cxx.sh CMAKE BUILD_DIR SOURCE_DIR WORK_DIR CXX
set -u
CMAKE=$1 BUILD=$2 SRC=$3 BASE=$4 CXX=$5
mkdir -p "$BASE" || exit 1
W=$(mktemp -d "$BASE/cxx.XXXXXX") || { echo "cxx: FAIL: cannot make a folder in $BASE" >&2; exit 1; }
P=$W/prefix
fail() {
    echo "cxx: FAIL: $*" >&2
    echo "cxx: the work folder is kept: $W" >&2
    exit 1
}
unset TENTACLE_PLUGIN_PATH
"$CMAKE" --install "$BUILD" --prefix "$P" >"$W/install.log" 2>&1 ||
    fail "cmake --install $BUILD --prefix $P (log: $W/install.log)"
for std in 11 20; do
    B=$W/build$std
    "$CMAKE" -S "$SRC/tests/sdk/cxx" -B "$B" -DCMAKE_PREFIX_PATH="$P" -DCMAKE_CXX_COMPILER="$CXX" \
        -DCMAKE_CXX_STANDARD=$std -DCMAKE_CXX_STANDARD_REQUIRED=ON >"$W/configure$std.log" 2>&1 ||
        fail "configuring tests/sdk/cxx for C++$std (log: $W/configure$std.log)"
    "$CMAKE" --build "$B" >"$W/build$std.log" 2>&1 ||
        { tail -n 30 "$W/build$std.log" >&2; fail "building the C++ plugin as C++$std with -Wall -Wextra -pedantic -Werror (log: $W/build$std.log)"; }
    grep -q -- "-std=c++$std" "$B/CMakeFiles/cxxwave.dir/flags.make" ||
        fail "the C++$std build did not use -std=c++$std"
done
B=$W/build11
out=$("$P/bin/tentacle" plugins cxxwave --plugin-path "$B" 2>&1) ||
    fail "tentacle plugins cxxwave --plugin-path $B: $out"
echo "$out" | grep -q "^waveform cxxwave" || fail "tentacle plugins cxxwave does not list it: $out"
echo "$out" | grep -q "gain" || fail "tentacle plugins cxxwave does not show the option gain: $out"
want="$B/cxxmangled.so: refused: no entry symbol 'tn_plugin_entry', but a C++-mangled '_Z15tn_plugin_entryv' (define it with TN_PLUGIN_DEFINE, or declare it extern \"C\")"
out=$("$P/bin/tentacle" plugins --plugin-path "$B" 2>&1)
echo "$out" | grep -qxF "  $want" || fail "tentacle plugins does not list the mangled plugin as refused with: $want
got:
$out"
out=$("$P/bin/tentacle" simulate --plugin-path "$B" --set waveform.plugin=cxxwave --set waveform.gain=2 \
      --json l=0.4 c=0.4 f=0.5 A=60 2>&1) || fail "a simulation with the C++ waveform: $out"
echo "$out" | grep -q '"thrust_mN"' || fail "the simulation with the C++ waveform gave no thrust: $out"
echo "cxx: ok (C++11 and C++20 with -Wall -Wextra -pedantic -Werror, loaded, simulated, mangled entry refused)"
rm -rf "$W"
