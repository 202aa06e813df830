#!/usr/bin/env python3
"""Markdown tables from tools/bench/table1.sh's eval.json files (issue 13's Done-when)."""
import json
import pathlib
import sys

out = pathlib.Path(sys.argv[1])
runs = sorted(p for p in out.iterdir() if (p / "eval.json").is_file())
print("| corpus | selected (CV E) | CV closure | closed V / PSV / selected | open V | SV | PSV | sv-map | psv-map "
      "| tau sv / psv | open selected | selected / V | closure: selected / PSV | V >= SV-map >= PSV-map | %Acc |")
print("| --- " * 15 + "|")
ok_all = True
for run in runs:
    e = json.loads((run / "eval.json").read_text())
    sel = e["default_method"]
    cv = e["cross_validation"]
    o, c, lc = e["open"], e["closed"], e["lip_closure"]["open"]
    ratio = o[sel] / o["v"]
    closure_ok = lc[sel] <= lc["psv"]
    order = o["v"] >= o["sv-map"] >= o["psv-map"]
    ok_all &= ratio <= 0.95 and closure_ok and order
    taus = cv.get("method_shrinkage", {})
    tau = lambda m: "-" if m not in taus else "none" if taus[m] >= 1e8 else f"{taus[m]:g}"
    setting = f"shrinkage {cv['shrinkage']:g}" if "map" in sel else f"ridge {cv['ridge']:g}" if "mge" in sel else ""
    print(f"| {run.name} | {sel} {setting} ({cv['error_mm']:.3f}) | {cv['closure_mm']:.3f} "
          f"| {c['v']:.3f} / {c['psv']:.3f} / {c[sel]:.3f} "
          f"| {o['v']:.3f} | {o['sv']:.3f} | {o['psv']:.3f} | {o['sv-map']:.3f} | {o['psv-map']:.3f} "
          f"| {tau('sv-map')} / {tau('psv-map')} "
          f"| {o[sel]:.3f} | {ratio:.3f} | {lc[sel]:.3f} / {lc['psv']:.3f} | {'yes' if order else 'NO'} "
          f"| {e['phone_accuracy']:.1f} |")
print()
print("All Done-when conditions hold (selected <= 0.95 V, closure <= PSV, smoothed order):",
      "yes" if ok_all else "NO")
