#!/bin/sh
# The plugin SDK, end to end: install the build tree into a temporary prefix, build the example
# plugins (examples/plugins/) against it with find_package(tentacle) and with plain
# `pkg-config --cflags --libs tentacle`, load them with TENTACLE_PLUGIN_PATH and --plugin-path,
# check their values (check_plugins.c) and run a short study with each.
#
#   check_sdk.sh CMAKE BUILD_DIR SOURCE_DIR WORK_DIR CC
#
# Every failure says which step failed and where its log is; the work folder is kept then.
set -u
CMAKE=$1 BUILD=$2 SRC=$3 BASE=$4 CC=$5
mkdir -p "$BASE" || exit 1
W=$(mktemp -d "$BASE/sdk.XXXXXX") || { echo "sdk: FAIL: cannot make a folder in $BASE" >&2; exit 1; }
P=$W/prefix
fail() {
    echo "sdk: FAIL: $*" >&2
    echo "sdk: the work folder is kept: $W" >&2
    exit 1
}
# run LOG CMD...: runs CMD with its output in W/LOG; on failure shows the log's end.
run() {
    log=$W/$1
    shift
    if ! "$@" >"$log" 2>&1; then
        tail -n 30 "$log" >&2
        return 1
    fi
}
WARN="-Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Werror"
unset TENTACLE_PLUGIN_PATH

# 1. the SDK as installed
run install.log "$CMAKE" --install "$BUILD" --prefix "$P" ||
    fail "cmake --install $BUILD --prefix $P (log: $W/install.log)"
for f in bin/tentacle lib/libtentacle.so include/tentacle/plugin.h lib/pkgconfig/tentacle.pc \
         lib/cmake/tentacle/tentacleConfig.cmake lib/tentacle/plugins/waveforms.so; do
    [ -e "$P/$f" ] || fail "the install has no $f (in $P)"
done

# The plugin headers need no GSL (random streams are tn_rng), and nothing asks plugins for it.
if grep -n "include <gsl" "$P"/include/tentacle/*.h >"$W/gsl-includes.log"; then
    fail "installed headers include GSL headers: $(cat "$W/gsl-includes.log")"
fi

# 2. each example with find_package(tentacle) and tentacle_add_plugin, a fresh folder each
for ex in pulse-waveform quadratic-surrogate pitching-plate; do
    run "$ex-configure.log" "$CMAKE" -S "$SRC/examples/plugins/$ex" -B "$W/$ex" \
        -DCMAKE_PREFIX_PATH="$P" -DCMAKE_C_COMPILER="$CC" -DCMAKE_C_FLAGS="-Werror" ||
        fail "configuring examples/plugins/$ex against $P (log: $W/$ex-configure.log)"
    run "$ex-build.log" "$CMAKE" --build "$W/$ex" ||
        fail "building examples/plugins/$ex (warnings are errors; log: $W/$ex-build.log)"
done
[ -f "$W/pulse-waveform/pulse.so" ] || fail "the pulse example built no pulse.so"
[ -f "$W/quadratic-surrogate/quadratic.so" ] || fail "the quadratic example built no quadratic.so"
[ -f "$W/pitching-plate/plate.so" ] || fail "the pitching-plate example built no plate.so"

# 3. `tentacle plugins NAME` finds them through TENTACLE_PLUGIN_PATH
TENTACLE_PLUGIN_PATH=$W/pulse-waveform:$W/quadratic-surrogate:$W/pitching-plate
export TENTACLE_PLUGIN_PATH
run plugins-pulse.log "$P/bin/tentacle" plugins pulse ||
    fail "tentacle plugins pulse with TENTACLE_PLUGIN_PATH=$TENTACLE_PLUGIN_PATH (log: $W/plugins-pulse.log)"
grep -q "^waveform pulse" "$W/plugins-pulse.log" ||
    fail "tentacle plugins pulse does not list a waveform named pulse (log: $W/plugins-pulse.log)"
grep -q "width" "$W/plugins-pulse.log" ||
    fail "tentacle plugins pulse does not show the design variable width (log: $W/plugins-pulse.log)"
grep -q "$W/pulse-waveform/pulse.so" "$W/plugins-pulse.log" ||
    fail "tentacle plugins pulse did not load it from the example's build folder (log: $W/plugins-pulse.log)"
run plugins-quadratic.log "$P/bin/tentacle" plugins quadratic ||
    fail "tentacle plugins quadratic with TENTACLE_PLUGIN_PATH=$TENTACLE_PLUGIN_PATH (log: $W/plugins-quadratic.log)"
grep -q "^surrogate quadratic" "$W/plugins-quadratic.log" ||
    fail "tentacle plugins quadratic does not list a surrogate named quadratic (log: $W/plugins-quadratic.log)"
grep -q "lambda" "$W/plugins-quadratic.log" ||
    fail "tentacle plugins quadratic does not show the option lambda (log: $W/plugins-quadratic.log)"

# 4. plain pkg-config against the installed prefix: a one-file plugin and a program, with cc.
# The .pc file finds its prefix relative to itself, so a tree installed with --prefix anywhere
# works as it is.
PKG_CONFIG_PATH=$P/lib/pkgconfig
export PKG_CONFIG_PATH
PC="pkg-config"
FLAGS=$($PC --cflags --libs tentacle 2>"$W/pkg-config.log") ||
    fail "pkg-config --cflags --libs tentacle with PKG_CONFIG_PATH=$PKG_CONFIG_PATH: $(cat "$W/pkg-config.log")"
case "$FLAGS" in
*gsl*) fail "pkg-config --cflags --libs tentacle gives '$FLAGS', which asks for GSL" ;;
*"-I$P/lib/pkgconfig/../../include"*"-ltentacle"*) ;;
*) fail "pkg-config --cflags --libs tentacle gives '$FLAGS', expected -I$P/lib/pkgconfig/../../include ... -ltentacle" ;;
esac
mkdir -p "$W/pc"
# shellcheck disable=SC2086
run cc-pulse.log "$CC" -std=c11 $WARN -fPIC -shared -fvisibility=hidden -o "$W/pc/pulse.so" \
    "$SRC/examples/plugins/pulse-waveform/pulse.c" $FLAGS -lm ||
    fail "cc of pulse.c with \$(pkg-config --cflags --libs tentacle) (log: $W/cc-pulse.log)"
case "$FLAGS" in
*tentacle-host*) fail "pkg-config --libs tentacle gives '$FLAGS': plugins must not link the host" ;;
esac
HOSTFLAGS=$($PC --cflags --libs tentacle-host 2>"$W/pkg-config-host.log") ||
    fail "pkg-config --cflags --libs tentacle-host: $(cat "$W/pkg-config-host.log")"
# shellcheck disable=SC2086
run cc-check.log "$CC" -std=c11 $WARN -o "$W/pc/check_plugins" "$SRC/tests/sdk/check_plugins.c" \
    $HOSTFLAGS -Wl,-rpath,"$P/lib" -lm ||
    fail "cc of tests/sdk/check_plugins.c with pkg-config (log: $W/cc-check.log)"
run plugins-path.log env -u TENTACLE_PLUGIN_PATH "$P/bin/tentacle" plugins pulse --plugin-path "$W/pc" ||
    fail "tentacle plugins pulse --plugin-path $W/pc (log: $W/plugins-path.log)"
grep -q "$W/pc/pulse.so" "$W/plugins-path.log" ||
    fail "--plugin-path $W/pc did not load the pkg-config-built pulse.so (log: $W/plugins-path.log)"

# 5. the plugins' values: the pkg-config-built pulse, the CMake-built quadratic
run check-plugins.log "$W/pc/check_plugins" "$W/pc" "$W/quadratic-surrogate" ||
    fail "check_plugins: the example plugins' values (log: $W/check-plugins.log)"

# 6. figures 1 and 2 of one simulation with the out-of-tree waveform, and the shapes
run plot-pulse.log "$P/bin/tentacle" simulate --set waveform.plugin=pulse --set model.t_end=4 \
    l=0.4 c=0.4 f=0.5 A=60 width=0.5 --plot "$W/plot-pulse" ||
    fail "tentacle simulate --set waveform.plugin=pulse ... --plot (log: $W/plot-pulse.log)"
for fig in fig1.png fig1.svg fig2.png fig2.svg shapes.png shapes.svg; do
    [ -s "$W/plot-pulse/$fig" ] || fail "simulate --plot with pulse wrote no $fig (in $W/plot-pulse)"
done

# 7. a short study with each
CHEAP="--set sampler.levels=2 --set model.t_end=2 --set active.max_iterations=2
       --set active.batch=4 --set active.verify=4 --set optimizer.population=16
       --set optimizer.generations=10 --set study.progress=false"
# shellcheck disable=SC2086
run run-pulse.log "$P/bin/tentacle" run --set waveform.plugin=pulse $CHEAP -o "$W/study-pulse" ||
    fail "tentacle run --set waveform.plugin=pulse (log: $W/run-pulse.log)"
[ -f "$W/study-pulse/summary.json" ] || fail "the pulse study wrote no summary.json (in $W/study-pulse)"
[ -f "$W/study-pulse/samples.csv" ] || fail "the pulse study wrote no samples.csv (in $W/study-pulse)"
[ -s "$W/study-pulse/figures/best_thrust_mN_fig1.png" ] && [ -s "$W/study-pulse/figures/best_velocity_cms_fig2.png" ] ||
    fail "the pulse study drew no figures 1 and 2 of its best designs (in $W/study-pulse/figures)"
head -n 1 "$W/study-pulse/samples.csv" | tr ',' '\n' | grep -qx width ||
    fail "the pulse study's samples.csv has no width column: $(head -n 1 "$W/study-pulse/samples.csv")"
# shellcheck disable=SC2086
run run-quadratic.log "$P/bin/tentacle" run --set surrogate.plugin=quadratic $CHEAP -o "$W/study-quadratic" ||
    fail "tentacle run --set surrogate.plugin=quadratic (log: $W/run-quadratic.log)"
[ -f "$W/study-quadratic/summary.json" ] ||
    fail "the quadratic study wrote no summary.json (in $W/study-quadratic)"
grep -q '"surrogate": *"quadratic"' "$W/study-quadratic/summary.json" ||
    fail "the quadratic study's summary.json does not name the surrogate quadratic"
grep -q "^quadratic 1" "$W/study-quadratic/surrogate.model" ||
    fail "the quadratic study's surrogate.model holds no quadratic payload"

# 7. the out-of-tree model: its outputs in `plugins`, a short study with its three objectives,
# then report and plot on it.
run plugins-plate.log "$P/bin/tentacle" plugins plate ||
    fail "tentacle plugins plate (log: $W/plugins-plate.log)"
for want in "^model plate" "^  thrust_N  *N  *maximised$" "^  speed_cms  *cm/s  *maximised$" \
            "^  efficiency  *-  *maximised$" "^  chord  *\[0.02, 0.2\] m" "^options (section \[model.plate\]):$"; do
    grep -q "$want" "$W/plugins-plate.log" ||
        fail "tentacle plugins plate has no line matching '$want' (log: $W/plugins-plate.log)"
done
# shellcheck disable=SC2086
run run-plate.log "$P/bin/tentacle" run --set model.plugin=plate $CHEAP -o "$W/study-plate" ||
    fail "tentacle run --set model.plugin=plate (log: $W/run-plate.log)"
[ "$(head -n 1 "$W/study-plate/samples.csv")" = "id,chord,span,f,A,thrust_N,speed_cms,efficiency,status,message,steps,rhs_evals,wall_s,iteration" ] ||
    fail "the plate study's samples.csv header is '$(head -n 1 "$W/study-plate/samples.csv")'"
hdr=$(head -n 1 "$W/study-plate/pareto.csv")
for col in chord span f A thrust_N_pred speed_cms_pred efficiency_pred thrust_N_sim speed_cms_sim efficiency_sim; do
    echo "$hdr" | tr ',' '\n' | grep -qx "$col" || fail "the plate study's pareto.csv has no column $col: $hdr"
done
# report and plot follow the plate's declared outputs, variables and units (3 objectives)
run report-plate.log "$P/bin/tentacle" report "$W/study-plate" ||
    fail "tentacle report on the plate study (log: $W/report-plate.log)"
for col in "chord [m]" "span [m]" "f [Hz]" "thrust [N]" "speed [cm/s]" "efficiency [-]"; do
    grep -qF "$col" "$W/report-plate.log" || fail "tentacle report shows no '$col' (log: $W/report-plate.log)"
done
if grep -q "mW" "$W/report-plate.log"; then fail "tentacle report on the plate study says mW"; fi
run plot-plate.log "$P/bin/tentacle" plot "$W/study-plate" ||
    fail "tentacle plot on the plate study (log: $W/plot-plate.log)"
for f in fig4 fig5 fig6 fig7; do
    [ -s "$W/study-plate/figures/$f.png" ] || fail "tentacle plot wrote no $f.png for the plate study"
done
# the same model with two of its outputs as objectives: thrust is reported only
# shellcheck disable=SC2086
run run-plate2.log "$P/bin/tentacle" run --set model.plugin=plate --set "study.objectives=speed_cms:max efficiency:max" \
    $CHEAP -o "$W/study-plate2" || fail "the plate study with 2 objectives (log: $W/run-plate2.log)"
hdr=$(head -n 1 "$W/study-plate2/pareto.csv")
[ "${hdr#chord,span,f,A,speed_cms_pred,efficiency_pred,speed_cms_sim,efficiency_sim,thrust_N_sim}" != "$hdr" ] ||
    fail "the 2-objective plate study's pareto.csv header is '$hdr'"
run report-plate2.log "$P/bin/tentacle" report "$W/study-plate2" ||
    fail "tentacle report on the 2-objective plate study (log: $W/report-plate2.log)"
grep -q "^  speed  " "$W/report-plate2.log" && grep -q "^  efficiency  " "$W/report-plate2.log" ||
    fail "table 3 of the 2-objective plate study has no speed and efficiency rows (log: $W/report-plate2.log)"
if grep -q "^  thrust  " "$W/report-plate2.log"; then fail "table 3 has a row for thrust, which is not an objective"; fi
grep -qF "thrust [N]" "$W/report-plate2.log" || fail "the report of the 2-objective plate study omits thrust [N]"
run plot-plate2.log "$P/bin/tentacle" plot "$W/study-plate2" ||
    fail "tentacle plot on the 2-objective plate study (log: $W/plot-plate2.log)"
[ -s "$W/study-plate2/figures/fig5.png" ] || fail "no fig5.png for the 2-objective plate study"

echo "sdk: ok (install, find_package and pkg-config builds, plugin path, values, three studies)"
rm -rf "$W"
