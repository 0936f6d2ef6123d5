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
echo "harden_inputs: ok"
