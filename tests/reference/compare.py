#!/usr/bin/python3
"""Compare results_*.json of run_all.py with the C binary. Prints a markdown table.
usage: compare.py tentacle results_tentacle_rtol1e-08.json [C-binary]
       compare.py legacy   results_legacy.json [C-binary]"""
import json, subprocess, sys

model, path = sys.argv[1], sys.argv[2]
B = sys.argv[3] if len(sys.argv) > 3 else "/work/main/build-ref/bin/tentacle"
C_SETS = {"tentacle": [["--set", "integrator.rtol=1e-8", "--set", "integrator.atol=1e-10"]],
          "legacy": [["--set", "model.plugin=tentacle-legacy"],
                     ["--set", "model.plugin=tentacle-legacy", "--set", "integrator.max_step=1e-3"]]}


def c_run(d, extra):
    l, c, f, A = d
    out = subprocess.run([B, "simulate", f"l={l}", f"c={c}", f"f={f}", f"A={A}", "--json"] + extra,
                         capture_output=True, text=True, check=True).stdout
    r = json.loads(out)
    return r["thrust_mN"], r["velocity_cms"]


rel = lambda a, b: (b - a) / abs(a)
hdr = "| design (l,c,f,A) | ref T [mN] | C T [mN] | rel | ref v [cm/s] | C v [cm/s] | rel |"
for extra in C_SETS[model]:
    print("C options:", " ".join(extra))
    print(hdr); print("|---" * 7 + "|")
    for r in json.load(open(path)):
        d = tuple(r["design"])
        T, v = c_run(d, extra)
        print(f"| {d} | {r['thrust_mN']:.7g} | {T:.7g} | {rel(r['thrust_mN'], T):+.1e} "
              f"| {r['velocity_cms']:.7g} | {v:.7g} | {rel(r['velocity_cms'], v):+.1e} |")
    print()
