#!/usr/bin/python3
"""Run the reference at the review designs and write results_<model>.json."""
import json, sys
from multiprocessing import Pool
import model_ref as M

DESIGNS = [(0.4, 0.4, 0.5, 60), (0.1, 0, 3, 135), (0.6, 1, 3, 135),
           (0.25, 0.7, 1.2, 30), (0.6, 0, 0.01, 5), (0.17, 0.815, 1.435, 67.5)]


def one(args):
    model, d, rtol, atol = args
    if model == "tentacle":
        r = M.Tentacle(*d).simulate(rtol=rtol, atol=atol)
        r.pop("sol")
    else:
        r = M.Legacy(*d).simulate()
    r["design"] = d
    print(model, d, r, flush=True)
    return r


if __name__ == "__main__":
    model = sys.argv[1]
    rtol = float(sys.argv[2]) if len(sys.argv) > 2 else 1e-10
    atol = float(sys.argv[3]) if len(sys.argv) > 3 else 1e-12
    sel = [int(i) for i in sys.argv[5].split(",")] if len(sys.argv) > 5 else range(len(DESIGNS))
    with Pool(int(sys.argv[4]) if len(sys.argv) > 4 else 2) as p:
        res = p.map(one, [(model, DESIGNS[i], rtol, atol) for i in sel], chunksize=1)
    tag = model if model == "legacy" else f"{model}_rtol{rtol:g}"
    if len(sys.argv) > 5:
        tag += "_sel" + sys.argv[5].replace(",", "")
    json.dump(res, open(f"results_{tag}.json", "w"), indent=1)
