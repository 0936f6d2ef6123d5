#!/bin/sh
# Start-up (issue 17): each command loads only what it needs, and the plugin cache never changes
# what a command shows.
# - with a warm cache, `config` and `plugins NAME` load no plugin file (the descriptors' snapshots
#   and the inits' verdicts come from the cache), and `simulate` only the model's, waveform's and
#   integrator's; with a cold one `config` loads the six selected plugins' files and no other;
#   a cache without snapshots (an older one) loads the file of `plugins NAME`, as before, and
#   enters the snapshot;
#   `--version`, `config`, `simulate` and `plugins NAME` load neither libmpi, PLplot, giflib,
#   OpenBLAS, libgsl, SQLite, NLopt, libtentacle-host (the host is linked into the command) nor
#   libjansson (LD_DEBUG=files: "calling init: FILE"), which simulate --json and config -c FILE
#   load on their first JSON call; a study whose acquisition searches with NLopt (ehvi)
#   loads the modules tentacle-nlopt.so and tentacle-store.so and no libtentacle-host, and
#   without tentacle-nlopt.so stops with exit 1 naming the module's file; `simulate --plot`
#   loads tentacle-plot.so and no libtentacle-host;
# - the listing, `plugins NAME` and `config --set KIND.plugin=NAME` for every plugin, `config`,
#   `config --all`, `plugins --markdown` and configurations
#   refused by a plugin's init or by its option table are byte for byte the same (with the exit
#   status) with the cache off, with a cold cache and with a warm one;
# - a cached plugin file replaced by another plugin shows the new descriptor (the old name is
#   gone), touched is loaded again once, replaced by a broken file is refused (exit 2, the
#   loader's reason), and a garbage cache file is ignored, as is the part of one cut short or
#   with NULs in its lines.
#   check_startup.sh TENTACLE FIXTURE_DIR TMP
set -u
BIN=$1 FIX=$2 TMP=$3
fail() { echo "startup: FAIL: $*" >&2; exit 1; }
rm -rf "$TMP"
mkdir -p "$TMP" || fail "cannot create $TMP"
TMP=$(cd "$TMP" && pwd)
export TENTACLE_PLUGIN_CACHE="$TMP/cache.tsv"
inits() { LD_DEBUG=files "$@" 2>&1 >/dev/null | sed -n 's/.*calling init: //p'; }

# 1. The same outputs with the cache off, cold and warm.
for args in "plugins" "plugins tentacle" "plugins cvode-bdf" "plugins sawtooth" "plugins mlp" "config" "config --all" \
            "plugins --markdown" "config --set optimizer.population=6" "config --set surrogate.mlp.hidden=0" \
            "config --set sampler.plugin=lhs --set optimizer.nsga2.population=6" \
            "simulate l=0.4 c=0.4 f=0.5 A=60 --set optimizer.population=6"; do
    ref=$(TENTACLE_PLUGIN_CACHE=off $BIN $args 2>&1; echo "rc=$?")
    rm -f "$TMP/cache.tsv"
    cold=$($BIN $args 2>&1; echo "rc=$?")
    warm=$($BIN $args 2>&1; echo "rc=$?")
    [ "$ref" = "$cold" ] || fail "'$args': a cold cache changes the output"
    [ "$ref" = "$warm" ] || fail "'$args': a warm cache changes the output"
    echo "ok: '$args' the same without, with a cold and with a warm cache"
done
# every plugin's descriptor, read back from its snapshot: `plugins NAME` (names, version,
# summary, outputs, design variables, options with their help, defaults and bounds) and
# `config` selecting it (its options written, its init's verdict) as with the cache off
$BIN plugins >/dev/null 2>&1
names=$(TENTACLE_PLUGIN_CACHE=off $BIN plugins 2>/dev/null | awk 'NR > 1 && NF > 1 && $1 ~ /^(model|waveform|integrator|sampler|surrogate|optimizer)$/ {print $1 ":" $2}')
[ -n "$names" ] || fail "plugins lists no plugin"
for kn in $names; do
    kind=${kn%%:*} name=${kn#*:}
    ref=$(TENTACLE_PLUGIN_CACHE=off $BIN plugins "$name" 2>&1; echo "rc=$?")
    warm=$($BIN plugins "$name" 2>&1; echo "rc=$?")
    [ "$ref" = "$warm" ] || fail "'plugins $name': the snapshot shows another output"
    ref=$(TENTACLE_PLUGIN_CACHE=off $BIN config --set "$kind.plugin=$name" 2>&1; echo "rc=$?")
    $BIN config --set "$kind.plugin=$name" >/dev/null 2>&1
    warm=$($BIN config --set "$kind.plugin=$name" 2>&1; echo "rc=$?")
    [ "$ref" = "$warm" ] || fail "'config --set $kind.plugin=$name': the snapshot gives another output"
done
echo "ok: every plugin ($(echo $names | wc -w)) shows and configures the same from its snapshot"
[ -s "$TMP/cache.tsv" ] || fail "no cache written to $TMP/cache.tsv"
grep -q "/waveforms.so	" "$TMP/cache.tsv" || fail "the cache has no entry for waveforms.so"

# 2. What each command loads: cold, then warm.
rm -f "$TMP/cache.tsv"
loaded=$(inits $BIN config)
for so in tentacle.so waveforms.so sundials.so samplers.so mlp.so nsga2.so; do
    echo "$loaded" | grep -q "/plugins/$so\$" || fail "config (cold cache) did not load $so: $loaded"
done
echo "ok: config with a cold cache loads the six selected plugins' files"
loaded=$(inits $BIN config)
for so in gp.so nlopt.so gsl.so testproblems.so; do
    echo "$loaded" | grep -q "/plugins/$so\$" && fail "config loaded $so, which it does not need"
done
n=$(echo "$loaded" | grep -c "/plugins/")
[ "$n" = 0 ] || fail "config with a warm cache loaded $n plugin files, expected none: $loaded"
echo "ok: config with a warm cache loads no plugin file"
# a new option value: the init runs once (the file loaded), then its verdict is cached
inits $BIN config --set optimizer.population=8 | grep -q "/plugins/nsga2.so\$" || fail "config did not run nsga2's init on a new population"
n=$(inits $BIN config --set optimizer.population=8 | grep -c "/plugins/")
[ "$n" = 0 ] || fail "config --set optimizer.population=8 loaded $n plugin files the second time, expected none"
echo "ok: a new option state loads the plugin once, to run its init, and then no more"
loaded=$(inits $BIN simulate l=0.4 c=0.4 f=0.5 A=60 --set integrator.max_steps=1)
for so in tentacle.so waveforms.so sundials.so; do
    echo "$loaded" | grep -q "/plugins/$so\$" || fail "simulate did not load $so: $loaded"
done
n=$(echo "$loaded" | grep -c "/plugins/")
[ "$n" = 3 ] || fail "simulate loaded $n plugin files, expected 3 (the model's, waveform's and integrator's): $loaded"
echo "$loaded" | grep -q "libsundials_arkode" && fail "simulate with cvode-bdf loads ARKODE"
echo "ok: simulate loads the model's, waveform's and integrator's files only (not ARKODE for cvode-bdf)"
for args in "--version" "config" "plugins tentacle" "plugins mlp" "simulate l=0.4 c=0.4 f=0.5 A=60 --set integrator.max_steps=1"; do
    libs=$(inits $BIN $args)
    for lib in libmpi libplplot libgif libopenblas libgsl libsqlite3 libnlopt tentacle-nlopt libtentacle-host libjansson; do
        echo "$libs" | grep -q "$lib" && fail "'$args' loads $lib"
    done
done
echo "ok: --version, config, plugins NAME and simulate load neither libmpi, PLplot, giflib, OpenBLAS, libgsl, SQLite, NLopt, libtentacle-host nor libjansson"
# jansson is loaded by the first JSON call: simulate --json, and a configuration file read (its
# duplicate keys are found through a jansson object)
for args in "simulate l=0.4 c=0.4 f=0.5 A=60 --set model.t_end=0.05 --json" "config -c $(cd "$(dirname "$0")/../.." && pwd)/examples/studies/quick.ini"; do
    inits $BIN $args | grep -q "libjansson" || fail "'$args' did not load libjansson"
    $BIN $args >/dev/null 2>&1 || fail "'$args' failed"
done
printf '[study]\nseed = 1\nseed = 2\n' >"$TMP/dup.ini"
out=$($BIN config -c "$TMP/dup.ini" 2>&1)
rc=$?
[ $rc = 2 ] || fail "a key given twice: exit $rc, expected 2"
[ "$out" = "tentacle: $TMP/dup.ini:3: [study] seed = 2: the key is given twice (first at line 2)" ] || fail "a key given twice: $out"
echo "ok: simulate --json and config -c FILE load libjansson on their first JSON call (a key given twice is refused, exit 2)"
libs=$(inits $BIN run --set model.plugin=branin-currin --set waveform.plugin=none --set sampler.plugin=lhs \
       --set sampler.lhs.count=8 --set surrogate.plugin=gp --set optimizer.nsga2.population=8 \
       --set optimizer.nsga2.generations=2 --set active.strategy=ehvi --set active.batch=2 --set active.max_iterations=2 \
       --set active.hv_reference='18 6' --set active.hv_scale=1 --set active.polish=false --set active.verify=0 --set study.progress=false -o "$TMP/acq")
echo "$libs" | grep -q "/lib/tentacle/tentacle-nlopt.so\$" || fail "an ehvi study did not load tentacle-nlopt.so: $libs"
# the host is linked into the command: its modules do not bring a second copy (libtentacle-host)
echo "$libs" | grep -q "/lib/tentacle/tentacle-store.so\$" || fail "an ehvi study did not load tentacle-store.so: $libs"
echo "$libs" | grep -q "libtentacle-host" && fail "a study loads libtentacle-host beside the command's own host: $libs"
[ -s "$TMP/acq/pareto.csv" ] || fail "the ehvi study wrote no pareto.csv"
echo "ok: an ehvi study loads tentacle-nlopt.so (its acquisition's local search) and tentacle-store.so, not libtentacle-host"
libs=$(inits $BIN simulate l=0.4 c=0.4 f=0.5 A=60 --set model.t_end=0.05 --plot "$TMP/figs")
echo "$libs" | grep -q "/lib/tentacle/tentacle-plot.so\$" || fail "simulate --plot did not load tentacle-plot.so: $libs"
echo "$libs" | grep -q "libtentacle-host" && fail "simulate --plot loads libtentacle-host beside the command's own host: $libs"
ls "$TMP/figs" | grep -q . || fail "simulate --plot wrote no figure in $TMP/figs"
echo "ok: simulate --plot loads tentacle-plot.so, not libtentacle-host"
# the NLopt module missing (a copy of the libraries without it, ahead on LD_LIBRARY_PATH): exit 1, naming it
LIBS=$(dirname "$(echo "$libs" | grep "/libtentacle\.so" | head -1)")
mkdir -p "$TMP/tree/lib/tentacle"
cp -P "$LIBS"/libtentacle*.so* "$TMP/tree/lib/" && cp "$LIBS/tentacle/tentacle-store.so" "$TMP/tree/lib/tentacle/" || fail "cannot copy $LIBS"
LD_LIBRARY_PATH="$TMP/tree/lib" $BIN run --set model.plugin=branin-currin --set waveform.plugin=none --set sampler.plugin=lhs \
       --set sampler.lhs.count=8 --set surrogate.plugin=gp --set optimizer.nsga2.population=8 \
       --set optimizer.nsga2.generations=2 --set active.strategy=ehvi --set active.batch=2 --set active.max_iterations=2 \
       --set active.hv_reference='18 6' --set active.hv_scale=1 --set active.polish=false --set active.verify=0 \
       --set study.progress=false -o "$TMP/acq_nomodule" >"$TMP/out" 2>&1
rc=$?
[ $rc = 1 ] || fail "an ehvi study without tentacle-nlopt.so: exit $rc, expected 1: $(cat "$TMP/out")"
grep -q "^tentacle: iteration 1: the ehvi batch: acquisition: the NLopt module $TMP/tree/lib/tentacle/tentacle-nlopt.so cannot be loaded: $TMP/tree/lib/tentacle/tentacle-nlopt.so: cannot open shared object file" "$TMP/out" \
    || fail "an ehvi study without tentacle-nlopt.so: $(cat "$TMP/out")"
echo "ok: an ehvi study without tentacle-nlopt.so stops with exit 1, naming the module"
for name in tentacle mlp; do
    n=$(inits $BIN plugins $name | grep -c "/plugins/")
    [ "$n" = 0 ] || fail "plugins $name loaded $n plugin files with a warm cache, expected none"
done
echo "ok: plugins NAME loads no plugin file with a warm cache"
# a cache without the snapshots (as an older core wrote it): the plugin's file is loaded
ref=$($BIN plugins tentacle 2>&1)
{ head -1 "$TMP/cache.tsv"; tail -n +2 "$TMP/cache.tsv" | cut -f1-3; } >"$TMP/cache.old"
mv "$TMP/cache.old" "$TMP/cache.tsv"
[ "$(inits $BIN plugins tentacle | grep -c "/plugins/")" = 1 ] || fail "plugins tentacle without snapshots did not load tentacle.so alone"
[ "$($BIN plugins tentacle 2>&1)" = "$ref" ] || fail "plugins tentacle without snapshots shows another output"
[ "$(inits $BIN plugins tentacle | grep -c "/plugins/")" = 0 ] || fail "plugins tentacle loaded a file again after its entry got its snapshot"
echo "ok: without snapshots, plugins tentacle loads tentacle.so alone, shows the same, and then caches the snapshot"

# 3. A cached file replaced, touched, broken.
D="$TMP/plugins"
mkdir -p "$D"
cp "$FIX/fx_good.so" "$D/x.so"
$BIN plugins fx-good --plugin-path "$D" >"$TMP/out" 2>&1 || fail "plugins fx-good: $(cat "$TMP/out")"
grep -q "^waveform fx-good 0.0.1" "$TMP/out" || fail "plugins fx-good: $(cat "$TMP/out")"
grep -q "^$D/x.so	[^	]*	2:fx-good	" "$TMP/cache.tsv" || fail "x.so not cached as fx-good: $(grep x.so "$TMP/cache.tsv")"
# listed, not loaded, by a command that does not need it; loaded again once touched
inits $BIN config --plugin-path "$D" | grep -q "$D/x.so" && fail "config loaded the cached x.so"
sleep 0.01
touch "$D/x.so"
inits $BIN config --plugin-path "$D" | grep -q "$D/x.so" || fail "config did not load x.so after a touch"
inits $BIN config --plugin-path "$D" | grep -q "$D/x.so" && fail "config loaded x.so again after re-caching it"
echo "ok: a touched plugin file is loaded again, once"
# replaced by another plugin (a model with other names)
rm -f "$D/x.so"
cp "$FIX/models/fx_abc.so" "$D/x.so"
new=$(TENTACLE_PLUGIN_CACHE=off $BIN plugins --plugin-path "$D" 2>&1 | grep "$D/x.so" | awk '{print $2}' | head -1)
[ -n "$new" ] || fail "fx_abc.so lists no plugin"
$BIN plugins fx-good --plugin-path "$D" >"$TMP/out" 2>&1
rc=$?
[ $rc = 2 ] || fail "plugins fx-good after the replacement: exit $rc, expected 2: $(cat "$TMP/out")"
grep -q "no plugin named 'fx-good'" "$TMP/out" || fail "plugins fx-good after the replacement: $(cat "$TMP/out")"
$BIN plugins "$new" --plugin-path "$D" >"$TMP/out" 2>&1 || fail "plugins $new: $(cat "$TMP/out")"
grep -q "file: $D/x.so" "$TMP/out" || fail "plugins $new does not show x.so: $(cat "$TMP/out")"
echo "ok: a replaced plugin file shows its new descriptor ($new), the old name is gone"
# replaced by a broken file: refused at once, loudly, with the loader's reason
rm -f "$D/x.so"
cp "$FIX/fx_major.so" "$D/x.so"
$BIN plugins fx-major --plugin-path "$D" >"$TMP/out" 2>&1
rc=$?
[ $rc = 2 ] || fail "plugins fx-major: exit $rc, expected 2: $(cat "$TMP/out")"
grep -q "$D/x.so: refused: built for plugin ABI 3" "$TMP/out" || fail "plugins fx-major: $(cat "$TMP/out")"
$BIN plugins --plugin-path "$D" 2>/dev/null | grep -q "^  $D/x.so: refused: built for plugin ABI 3" || fail "the listing does not show x.so refused"
grep -q "^$D/x.so	.*	[0-9]:fx-major" "$TMP/cache.tsv" && fail "the refused x.so was cached"
echo "ok: a plugin file replaced by a broken one is refused with the loader's reason"

# 4. A garbage cache is ignored (and replaced).
printf 'garbage\n\001\002\n' >"$TMP/cache.tsv"
out=$($BIN plugins tentacle 2>&1) || fail "plugins tentacle with a garbage cache: $out"
echo "$out" | grep -q "^model tentacle " || fail "plugins tentacle with a garbage cache: $out"
head -1 "$TMP/cache.tsv" | grep -q "^# tentacle .* plugin cache, ABI " || fail "the garbage cache was not replaced"
echo "ok: a garbage cache file is ignored and rewritten"
# a warm cache cut in the middle of a line (its last entry truncated), or with a NUL in a line:
# the same outputs as without a cache, and the cut entry rewritten
for args in "config" "plugins tentacle" "plugins mlp"; do
    ref=$(TENTACLE_PLUGIN_CACHE=off $BIN $args 2>&1; echo "rc=$?")
    $BIN $args >/dev/null 2>&1
    size=$(wc -c <"$TMP/cache.tsv")
    head -c $((size * 2 / 3)) "$TMP/cache.tsv" >"$TMP/cache.cut" && mv "$TMP/cache.cut" "$TMP/cache.tsv"
    cut=$($BIN $args 2>&1; echo "rc=$?")
    [ "$ref" = "$cut" ] || fail "'$args' with a truncated cache shows another output"
    [ "$($BIN $args 2>&1; echo "rc=$?")" = "$ref" ] || fail "'$args' after a truncated cache shows another output"
    tr '{' '\000' <"$TMP/cache.tsv" >"$TMP/cache.nul" && mv "$TMP/cache.nul" "$TMP/cache.tsv"
    nul=$($BIN $args 2>&1; echo "rc=$?")
    [ "$ref" = "$nul" ] || fail "'$args' with NULs in the cache shows another output"
done
n=$(tail -n +2 "$TMP/cache.tsv" | wc -l)
[ "$n" -ge 10 ] || fail "the cache was not rewritten after a truncation: $n entries"
echo "ok: a truncated cache, or one with NULs, gives the same outputs and is rewritten"

# 5. A cache of many other files (every build tree run once) is cut back when next written: the
# entries this command used first and all kept, then the others, 128 in all.
M="$TMP/many"
mkdir -p "$M"
i=0
while [ $i -lt 200 ]; do
    : >"$M/f$i.so"
    printf '%s\t1 2 3 4 5 6 7\t2:fx-many%d\n' "$M/f$i.so" $i >>"$TMP/cache.tsv"
    i=$((i + 1))
done
[ "$(tail -n +2 "$TMP/cache.tsv" | wc -l)" -gt 200 ] || fail "the many entries were not appended"
D2="$TMP/plugins2"
mkdir -p "$D2"
cp "$FIX/fx_good.so" "$D2/y.so"
$BIN plugins --plugin-path "$D2" >/dev/null 2>&1 || fail "plugins --plugin-path $D2"
n=$(tail -n +2 "$TMP/cache.tsv" | wc -l)
[ "$n" = 128 ] || fail "the cache holds $n entries after its write, expected 128"
grep -q "^$D2/y.so	" "$TMP/cache.tsv" || fail "the new entry y.so is not in the cut cache"
grep -q "/waveforms.so	" "$TMP/cache.tsv" || fail "the cut cache lost waveforms.so, which the command used"
first=$(sed -n 2p "$TMP/cache.tsv" | cut -f1)
case "$first" in "$M"/*) fail "the cut cache starts with an unused entry ($first)" ;; esac
echo "ok: a cache of many other files is cut to 128 entries, those used kept first"
echo "startup: all passed"
