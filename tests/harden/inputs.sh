#!/bin/sh
# Command lines nobody had tried: each is refused with status 2, its message exact, and
# nothing written (two -o flags started a study in the last folder named, silently).
#   inputs.sh TENTACLE WORK
set -u
BIN=$1 WORK=$2
fail() { echo "harden_inputs: FAIL: $*" >&2; exit 1; }
rm -rf "$WORK"
mkdir -p "$WORK"
cd "$WORK" || exit 1
refused() { # EXPECTED_FIRST_LINE ARGS...
    want=$1
    shift
    err=$("$BIN" "$@" 2>&1 >/dev/null)
    rc=$?
    [ $rc -eq 2 ] || fail "tentacle $* exited $rc, expected 2: $err"
    [ "$(echo "$err" | head -1)" = "$want" ] || fail "tentacle $* said: $err"
    [ -z "$(ls -A)" ] || fail "tentacle $* wrote: $(ls -A)"
}
refused "tentacle: -o 'b': an output folder is already given (-o 'a'); give one" doe -o a -o b
refused "tentacle: -o 'b': an output folder is already given (-o 'a'); give one" run -o a --output=b
refused "tentacle: -c 'y.ini': a configuration file is already given (-c 'x.ini'); give one, and change its keys with --set" run -c x.ini -c y.ini -o a
refused "tentacle: -o needs a value" run -o
# One number rule (decimal) for simulate's design values and the option engine: hexadecimal is refused.
refused "tentacle: simulate: design variable l = '0x1p-2' is not a decimal number" simulate l=0x1p-2 c=0.4 f=0.5 A=60
refused "tentacle: --set #1: [model.tentacle] b_stiff = 0x1p-1: the value is not a decimal number: expected a finite number in [0, 1000000000000]" simulate --set model.tentacle.b_stiff=0x1p-1 l=0.4 c=0.4 f=0.5 A=60
refused "tentacle: simulate: --fps '0x10' is not a number in (0, 100]" simulate --plot p --fps 0x10 l=0.4 c=0.4 f=0.5 A=60
refused "tentacle: simulate: --span '0x0:1' is not FROM:TO in seconds with FROM < TO" simulate --plot p --span 0x0:1 l=0.4 c=0.4 f=0.5 A=60
# A design too large for the machine's memory is refused (status 2) naming the setting, before
# the folder is made; one whose memory a limit refuses fails (status 1) with nothing written.
asan=$(ldd "$BIN" 2>/dev/null | grep -E "lib(a|ub)san" || true)
for cmd in doe run; do
    err=$("$BIN" $cmd --set sampler.factorial.levels=100 2>&1 >/dev/null)
    rc=$?
    [ $rc -eq 2 ] || fail "$cmd levels=100 exited $rc, expected 2: $err"
    case $err in
    "tentacle: --set #1: [sampler.factorial] levels = 100: 100000000 points in 4 dimensions need 66.9 GB to simulate, more than the "*" GB of this machine's memory (expected fewer points)") ;;
    *) fail "$cmd levels=100 said: $err" ;;
    esac
    [ -z "$(ls -A)" ] || fail "$cmd levels=100 wrote: $(ls -A)"
    # a sanitizer's runtime cannot map its shadow memory under ulimit -v: that build skips this
    if [ -n "$asan" ]; then
        echo "skip: $cmd levels=40 under ulimit -v (a sanitizer build)"
        continue
    fi
    err=$(ulimit -v 600000 && "$BIN" $cmd --set sampler.factorial.levels=40 2>&1 >/dev/null)
    rc=$?
    [ $rc -eq 1 ] || fail "$cmd levels=40 under ulimit -v exited $rc, expected 1: $err"
    [ "$err" = "tentacle: out of memory for simulating 2560000 designs (1.63 GB)" ] || fail "$cmd levels=40 said: $err"
    [ -z "$(ls -A)" ] || fail "$cmd levels=40 under ulimit -v wrote: $(ls -A)"
done
# A read-only user of a finished study's store (fit) adds no samples.db-wal or -shm to its
# folder and leaves samples.db's bytes as they were: only its model file is new.
"$BIN" doe --set sampler.factorial.levels=2 -o d -q >/dev/null 2>&1 || fail "doe levels=2 failed"
before=$(ls -A d | tr '\n' ' ')
[ "$before" = ".lock samples.csv samples.db study.ini " ] || fail "doe left: $before"
sum=$(cksum < d/samples.db)
"$BIN" fit d >/dev/null 2>&1 || fail "fit d failed"
after=$(ls -A d | tr '\n' ' ')
[ "$after" = ".lock samples.csv samples.db study.ini surrogate.mlp.model " ] || fail "fit left: $after"
[ "$(cksum < d/samples.db)" = "$sum" ] || fail "fit changed samples.db"
echo "harden_inputs: ok"
