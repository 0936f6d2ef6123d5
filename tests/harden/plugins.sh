#!/bin/sh
# Third-party models nobody had tried (tests/fixtures/odd/), through the commands a user runs:
# names the loader refuses (each message exact, exit 1 from check-plugin, 2 from a study that
# selects it, no folder written), a model output named like a waveform's design variable in
# another case (exit 2, nothing written), studies on 1 output, 8 outputs, unusual names and units
# and 10 design variables (run, report, fit, plot exit 0, the header of samples.csv exact), and
# a finish that returns codes without a message (each failure stored with a message naming the
# model and the code); a features op that breaks its contract (refused by name before a study
# writes anything).
#   plugins.sh TENTACLE ODD_FIXTURE_DIR WORK SOURCE_DIR
set -u
BIN=$1 ODD=$2 WORK=$3 SRC=$4
fail() { echo "harden_plugins: FAIL: $*" >&2; exit 1; }
rm -rf "$WORK"
mkdir -p "$WORK"
cd "$WORK" || exit 1
cat > base.ini <<'INI'
[study]
seed = 3
progress = false
threads = 2

[waveform]
plugin = none

[sampler]
plugin = factorial
levels = 3

[surrogate]
plugin = mlp
hidden = 8
max_epochs = 60

[optimizer]
plugin = nsga2
population = 24
generations = 12

[active]
batch = 5
max_iterations = 2
verify = 6
sweep_points = 5
INI

# 1. Names the loader refuses: check-plugin says why (exit 1); a study selecting it exits 2.
expect_refused() { # VARIANT REASON
    so=$ODD/names/fx_oddname_$1.so
    out=$("$BIN" check-plugin "$so" 2>&1)
    rc=$?
    [ $rc -eq 1 ] || fail "check-plugin $so exited $rc, expected 1"
    [ "$out" = "FAIL $so: refused: model plugin 'fx-oddname-$1' $2" ] || fail "check-plugin $so printed: $out"
    err=$("$BIN" run --plugin-path "$ODD/names" -c base.ini --set model.plugin=fx-oddname-$1 -o "refused$1" 2>&1 >/dev/null)
    rc=$?
    [ $rc -eq 2 ] || fail "run on fx_oddname_$1 exited $rc, expected 2: $err"
    case "$err" in *"$so: refused: model plugin 'fx-oddname-$1' $2"*) ;; *) fail "run on fx_oddname_$1 said: $err" ;; esac
    [ ! -e "refused$1" ] || fail "run on fx_oddname_$1 wrote refused$1"
}
expect_refused 1 "has an output named 'mean thrust', which has a character other than a letter, a digit, '_' or '-'"
expect_refused 2 "has an output named 'a,b\"c', which has a character other than a letter, a digit, '_' or '-'"
expect_refused 3 "has an output named 'long_name_long_name_long_name_long_name_long_name_long_name_long', which is longer than 63 bytes"
expect_refused 4 "has an output named 'status', which is one of the core's own columns (in any case)"
expect_refused 5 "has a design variable named 'x', which is one of the core's own columns (in any case)"
expect_refused 6 "has a design variable named 'Iteration', which is one of the core's own columns (in any case)"
expect_refused 7 "names design variable 'p' and output 'P' alike (names must differ in more than case)"
expect_refused 8 "has the default bounds [1, 0.5] for design variable 'p' (expected finite, lo <= hi)"
expect_refused 11 "has an option named 'plugin', which is the key that selects the plugin"
expect_refused 12 "has an option named 'a.b', which has a character other than a letter, a digit, '_' or '-'"

out=$("$BIN" check-plugin "$ODD/names/fx_oddname_10.so" 2>&1)
[ "$out" = "FAIL $ODD/names/fx_oddname_10.so: refused: model plugin 'fx.odd name': its name has a character other than a letter, a digit, '_' or '-'" ] ||
    fail "check-plugin fx_oddname_10.so printed: $out"

# An init that fails naming no option: the message says the plugin ran at its defaults, not a
# --set the user did not give (check-plugin's own choice of the model was named "--set #1").
err=$("$BIN" check-plugin --plugin-path "$ODD" fx-initfail 2>&1 >/dev/null)
rc=$?
[ $rc -eq 1 ] || fail "check-plugin fx-initfail exited $rc, expected 1: $err"
[ "$err" = "tentacle: [model] fx-initfail at its defaults: model plugin 'fx-initfail' failed to initialise: invalid argument, option, configuration or design" ] ||
    fail "check-plugin fx-initfail said: $err"

# 2. An output named like the waveform's design variable but for case (SQLite's columns ignore it).
err=$("$BIN" run --plugin-path "$ODD/names" -c base.ini --set model.plugin=fx-oddname-9 --set waveform.plugin=sawtooth -o clash 2>&1 >/dev/null)
rc=$?
[ $rc -eq 2 ] || fail "run fx-oddname-9 with sawtooth exited $rc, expected 2: $err"
[ "$(echo "$err" | tail -1)" = "tentacle: design variable 'A' of the waveform 'sawtooth' and output 'a' of the model 'fx-oddname-9' are named alike (names must differ in more than case)" ] ||
    fail "run fx-oddname-9 with sawtooth said: $err"
[ ! -e clash ] || fail "run fx-oddname-9 with sawtooth wrote its folder"
"$BIN" run --plugin-path "$ODD/names" -c base.ini --set model.plugin=fx-oddname-9 -o noclash >noclash.log 2>&1 ||
    fail "run fx-oddname-9 without a waveform failed: $(cat noclash.log)"

# 3. Studies on the models that load: every command a user runs on the folder exits 0.
study() { # MODEL SAMPLES_CSV_HEADER
    "$BIN" run --plugin-path "$ODD" -c base.ini --set model.plugin=$1 -o "$1" >"$1.log" 2>&1 || fail "run $1: $(tail -3 "$1.log")"
    h=$(head -1 "$1/samples.csv")
    [ "$h" = "$2" ] || fail "$1: samples.csv header $h, expected $2"
    "$BIN" report "$1" >"$1.report" 2>&1 || fail "report $1: $(cat "$1.report")"
    grep -q "^final hypervolume: " "$1.report" || fail "report $1 has no final hypervolume"
    rm -rf "$1/figures"
    "$BIN" plot --plugin-path "$ODD" "$1" >"$1.plot" 2>&1 || fail "plot $1: $(cat "$1.plot")"
    [ -s "$1/figures/fig5.svg" ] || fail "plot $1 drew no fig5.svg"
}
study fx-one "id,p,y1,status,message,steps,rhs_evals,wall_s,iteration"
study fx-eight "id,p,q,o1,o2,o3,o4,o5,o6,o7,o8,status,message,steps,rhs_evals,wall_s,iteration"
study fx-names "id,p,q,mean_thrust,μ_Ω,a-b,long_name_long_name_long_name_long_name_long_name_long_name_lon,nounit,status,message,steps,rhs_evals,wall_s,iteration"
grep -qx "run: iteration 1: the hypervolume is 0: no front design is better than the reference point (o1 = 0, o2 = 0, o3 = 0) in every objective, so the stopping rule sees no progress; set \[active\] hv_reference" fx-eight.log ||
    fail "run fx-eight (o3 minimised, all above the reference 0) did not warn of its hypervolume of 0: $(cat fx-eight.log)"
grep -q "hypervolume is 0" fx-one.log && fail "run fx-one warned of a hypervolume of 0"
# Tables pad by display width, not bytes: μ_Ω (3 columns, 5 bytes) and µW (2, 3) line up.
grep -qxF "  μ_Ω          0.000  1.000                         0.1      1.20            0.3                                                                 1.40     0.5" fx-names.report ||
    fail "report fx-names: Table 3's row of μ_Ω is not aligned: $(grep "^  μ_Ω " fx-names.report)"
grep -qxF "  μ_Ω [µW]                                                             0.2036  1.20  0.6837" fx-names.report ||
    fail "report fx-names: Table 4's row of μ_Ω [µW] is not aligned: $(grep "^  μ_Ω " fx-names.report)"
"$BIN" fit fx-names --plugin-path "$ODD" >fit.log 2>&1 || fail "fit fx-names: $(cat fit.log)"
grep -qxF "  μ_Ω                -0.39450      0.59044       0.6057" fit.log || fail "fit fx-names: the row of μ_Ω is not aligned: $(cat fit.log)"
"$BIN" plugins --plugin-path "$ODD" fx-names >names.txt 2>&1 || fail "plugins fx-names: $(cat names.txt)"
grep -qxF "  μ_Ω              µW       maximised" names.txt || fail "plugins fx-names: the output μ_Ω is not aligned: $(cat names.txt)"
out=$("$BIN" simulate --plugin-path "$ODD" --set model.plugin=fx-names --set waveform.plugin=none p=0.5 q=0.5 2>&1) ||
    fail "simulate fx-names: $out"
echo "$out" | grep -qxF "μ_Ω                       0.6 µW" || fail "simulate fx-names: the output μ_Ω is not aligned: $out"
echo "$out" | grep -qxF "nounit                   0.75 -" || fail "simulate fx-names: the output without a unit: $out"
# ten variables, two levels each (1024 designs), one iteration
"$BIN" doe --plugin-path "$ODD" -c base.ini --set model.plugin=fx-ten --set sampler.levels=2 -o ten >ten.log 2>&1 ||
    fail "doe fx-ten: $(tail -3 ten.log)"
n=$(($(wc -l < ten/samples.csv) - 1))
[ $n -eq 1024 ] || fail "doe fx-ten stored $n designs, expected 1024"

# 4. finish returning a positive code or a negative one without a message: each failure is
#    stored with a message naming the model and the code.
"$BIN" doe --plugin-path "$ODD" -c base.ini --set model.plugin=fx-codes --set sampler.levels=5 -o codes >codes.log 2>&1 ||
    fail "doe fx-codes: $(cat codes.log)"
got=$(grep -c ',unsupported,model fx-codes: finish returned -7 without a message,' codes/samples.csv)
[ "$got" -eq 10 ] || fail "fx-codes: $got designs with -7 and its message, expected 10: $(cat codes/samples.csv)"
got=$(grep -c ',error,model fx-codes: finish returned 1 (positive: finish returns 0 or a negative status),' codes/samples.csv)
[ "$got" -eq 10 ] || fail "fx-codes: $got designs with the positive code and its message, expected 10"
[ "$(grep -Ec ',(unsupported|error),,' codes/samples.csv)" -eq 0 ] || fail "fx-codes: a failure without a message in samples.csv"
out=$("$BIN" simulate --plugin-path "$ODD" --set model.plugin=fx-codes --set waveform.plugin=none p=0.1 q=0.5 2>&1)
rc=$?
[ $rc -eq 1 ] || fail "simulate fx-codes exited $rc, expected 1"
case "$out" in *"the simulation failed (unsupported): model fx-codes: finish returned -7 without a message"*) ;; *) fail "simulate fx-codes said: $out" ;; esac
# 5. --timeseries of a model without a series op: exit 2 before the file is created.
err=$("$BIN" simulate --plugin-path "$ODD" --set model.plugin=fx-eight --set waveform.plugin=none p=0.5 q=0.5 --timeseries ts.csv 2>&1)
rc=$?
[ $rc -eq 2 ] || fail "simulate --timeseries on fx-eight exited $rc, expected 2"
[ "$err" = "tentacle: simulate: --timeseries ts.csv: the model 'fx-eight' has no time series (its plugin has no series op)" ] ||
    fail "simulate --timeseries on fx-eight said: $err"
[ ! -e ts.csv ] || fail "simulate --timeseries on fx-eight created ts.csv"
# 6. A careless optimizer and surrogate (fx_oddkinds.so, every optional op NULL): a point outside
#    the box, NaN, no point or another dimension, NaN predictions, a fit failing without a
#    message: each stops the study with exit 1 and a message naming the fault, before anything
#    is simulated from it.
sed -e 's/^hidden = 8$//' -e 's/^max_epochs = 60$//' -e 's/^population = 24$//' -e 's/^generations = 12$//' base.ini > plain.ini
badrun() { # NAME EXPECTED_LAST_LINE SETTINGS...
    name=$1 want=$2
    shift 2
    "$BIN" run --plugin-path "$ODD" -c plain.ini --set model.plugin=fx-eight "$@" -o "$name" >/dev/null 2>"$name.err"
    rc=$?
    [ $rc -eq 1 ] || fail "$name: run exited $rc, expected 1: $(cat "$name.err")"
    [ "$(tail -1 "$name.err")" = "$want" ] || fail "$name: run said: $(tail -1 "$name.err")"
    n=$(($(wc -l < "$name/samples.csv") - 1))
    [ $n -eq $DOE ] || fail "$name: $n designs in samples.csv, expected the $DOE of the design of experiments"
}
DOE=9
O="--set optimizer.plugin=fx-badopt --set optimizer.fx-badopt.mode"
badrun opt-outside "tentacle: iteration 1: optimising on the surrogate: the optimizer returned point 0 with p = 2, outside its bounds [0, 1]" $O=outside
badrun opt-nan "tentacle: iteration 1: optimising on the surrogate: the optimizer returned point 0 with p = nan, outside its bounds [0, 1]" $O=nan
badrun opt-empty "tentacle: iteration 1: optimising on the surrogate: the optimizer returned no point (n = 0)" $O=empty
badrun opt-dim "tentacle: iteration 1: optimising on the surrogate: the optimizer returned points of 3 variables and 3 objectives, expected 2 and 3" $O=wrongdim
DOE=3
badrun opt-fixed "tentacle: iteration 1: optimising on the surrogate: the optimizer returned point 0 with q = 2, outside its bounds [0, 1]" $O=outside --set design.p=0.5
DOE=9
S="--set surrogate.plugin=fx-badsurr --set surrogate.fx-badsurr.mode"
badrun surr-nan "tentacle: iteration 1: optimising on the surrogate: nsga2: evaluating generation 0: surrogate fx-badsurr predicted the mean nan for output 1 of 3 (not a finite figure)" $S=nan
badrun surr-fit "tentacle: iteration 1: fitting the surrogate: surrogate fx-badsurr: fit: returned -6 (an integrator, optimizer or fit failed) without a message" $S=fitfail
"$BIN" run --plugin-path "$ODD" -c plain.ini --set model.plugin=fx-eight $O=good $S=good -o good-kinds >good-kinds.log 2>&1 ||
    fail "fx-badopt and fx-badsurr in their good modes: $(tail -3 good-kinds.log)"
# 7. An integrator that breaks its contract: returns 0 without observing, observes an output
#    time twice or past the end (the model's arrays are indexed by it), fails without a
#    message: each simulation fails (exit 1) with a message naming the integrator.
I="--set integrator.plugin=fx-badinteg --set integrator.fx-badinteg.mode"
badsim() { # MODE EXPECTED
    out=$("$BIN" simulate --plugin-path "$ODD" --set model.plugin=fx-eight --set waveform.plugin=none $I=$1 p=0.5 q=0.5 2>&1)
    rc=$?
    [ $rc -eq 1 ] || fail "simulate with fx-badinteg mode $1 exited $rc, expected 1: $out"
    [ "$out" = "tentacle: simulate: the simulation failed (solver): integrator fx-badinteg: $2" ] ||
        fail "simulate with fx-badinteg mode $1 said: $out"
}
badsim skip "returned 0 after observing 0 of 1 output times"
badsim twice "observed output time 0 where 1 was due (of 1)"
badsim past "observed output time 1 where 0 was due (of 1)"
badsim nomsg "solve returned -6 (an integrator, optimizer or fit failed) without a message"
"$BIN" simulate --plugin-path "$ODD" --set model.plugin=fx-eight --set waveform.plugin=none $I=good p=0.5 q=0.5 >/dev/null 2>&1 ||
    fail "simulate with fx-badinteg in its good mode failed"
# 8. A model's setup with observation times out of order or past t1, or an infinite span.
badshape() { # MODE EXPECTED
    out=$("$BIN" simulate --plugin-path "$ODD" --set model.plugin=fx-badshape --set waveform.plugin=none --set model.fx-badshape.mode=$1 p=0.5 q=0.5 2>&1)
    rc=$?
    [ $rc -eq 1 ] || fail "simulate fx-badshape mode $1 exited $rc, expected 1: $out"
    [ "$out" = "tentacle: simulate: the simulation failed (plugin): model fx-badshape: $2" ] || fail "simulate fx-badshape mode $1 said: $out"
}
badshape unsorted "setup gave observation time 1 = 0.5, expected above 1 and at most t1 = 1"
badshape beyond "setup gave observation time 1 = 2, expected above 0.5 and at most t1 = 1"
badshape infinite "setup gave neq = 1, nobs = 2, span [0, inf], nquad = 0"
# 9. A features op (ABI 2.3) that breaks its contract: a value outside [0, 1], NaN, or more
#    features than it declared. A study with [active] features = true refuses it before anything
#    is written (exit 2, the model and the value named); check-plugin names it (exit 1). In its
#    good mode the study runs and its model file carries the feature.
badfeat() { # MODE EXPECTED
    err=$("$BIN" run --plugin-path "$ODD" -c base.ini --set model.plugin=fx-badfeatures --set model.fx-badfeatures.mode=$1 \
        --set active.features=true -o "feat$1" 2>&1 >/dev/null)
    rc=$?
    [ $rc -eq 2 ] || fail "run fx-badfeatures mode $1 exited $rc, expected 2: $err"
    [ "$err" = "tentacle: model 'fx-badfeatures': $2" ] || fail "run fx-badfeatures mode $1 said: $err"
    [ ! -e "feat$1" ] || fail "run fx-badfeatures mode $1 wrote feat$1"
}
badfeat range "feature 1 of the design 1, ... is 1.5, expected a value in [0, 1]"
badfeat nan "feature 1 of the design 1, ... is nan, expected a value in [0, 1]"
badfeat count "its features op gave 2 features of the design 0, ..., expected 1"
out=$("$BIN" check-plugin --plugin-path "$ODD" fx-badfeatures --set model.fx-badfeatures.mode=count 2>&1)
rc=$?
[ $rc -eq 1 ] || fail "check-plugin fx-badfeatures mode count exited $rc, expected 1"
echo "$out" | grep -qx "FAIL model 'fx-badfeatures': features: model 'fx-badfeatures': its features op gave 2 features of the design 0, ..., expected 1" ||
    fail "check-plugin fx-badfeatures mode count said: $out"
"$BIN" run --plugin-path "$ODD" -c base.ini --set model.plugin=fx-badfeatures --set active.features=true -o featgood \
    >featgood.log 2>&1 || fail "run fx-badfeatures in its good mode: $(cat featgood.log)"
grep -qx "features fx-badfeatures 1" featgood/surrogate.model || fail "fx-badfeatures: no features line in surrogate.model"
echo "harden_plugins: ok"
