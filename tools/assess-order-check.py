# usage: python3 tools/assess-order-check.py DIR/summary.json (a series written by gspm assess with several --input)
# Independent fit of the observed orders of a series' summary.json: numpy polyfit of ln L1 on
# ln(1/N), the slope's standard error from the residuals, and the two-sided 95 % Student-t
# quantile (tabulated), compared with the orders gspm wrote.
import json, sys
import numpy as np
# two-sided 95 % Student-t quantiles t_{0.975, df} from the standard tables (df = 1..6)
T975 = {1: 12.706204736, 2: 4.302652730, 3: 3.182446305, 4: 2.776445105, 5: 2.570581836, 6: 2.446911851}
d = json.load(open(sys.argv[1]))
n = np.array(d["particles"], float)
x = np.log(1.0 / n)
for q in ["rho", "v", "p", "e"]:
    l1 = np.array([s["errors"][q]["l1"] for s in d["states"]])
    y = np.log(l1)
    (slope, icpt) = np.polyfit(x, y, 1)
    res = y - (slope * x + icpt)
    se = np.sqrt(res @ res / (len(x) - 2) / ((x - x.mean()) @ (x - x.mean())))
    t = T975[len(x) - 2]
    pw = np.diff(y) / np.diff(x)
    g = d["orders"][q]
    print(f"{q}: numpy {slope:.15f} [{slope - t*se:.15f}, {slope + t*se:.15f}] pairwise {np.round(pw, 12).tolist()}")
    print(f"{q}: gspm  {g['value']:.15f} [{g['ci_low']:.15f}, {g['ci_high']:.15f}] pairwise {np.round(g['pairwise'], 12).tolist()}")
    print(f"   |diff| slope {abs(slope - g['value']):.1e} lo {abs(slope - t*se - g['ci_low']):.1e} hi {abs(slope + t*se - g['ci_high']):.1e} pairwise {np.max(np.abs(pw - np.array(g['pairwise']))):.1e}")
