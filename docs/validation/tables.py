#!/usr/bin/env python3
"""The tables of docs/VALIDATION.md, generated from a committed fit.json (issue 23 item 8).

    python3 docs/validation/tables.py            # rewrite the generated blocks in place
    python3 docs/validation/tables.py --check    # exit 1 (with a diff) when they disagree

Each generated block sits between `<!-- generated: NAME from PATH -->` and
`<!-- end generated -->` in the document; PATH (relative to the document) is the fit.json
it is made from. Nothing else in the document is touched. Python 3 standard library only.
"""
import argparse
import difflib
import json
import math
import os
import re
import sys

# The paper's values (docs/MODEL.md section 7), beside ours.
PAPER = {
    "phi_C": {0.0: "0.843", 0.2: "0.825", 2.0: "0.795 (0.794-0.798, N = 1000-4000)"},
    "phi_S": {0.0: "= phi_C (mu < 0.4)", 0.2: "= phi_C (mu < 0.4)", 2.0: "< phi_C (mu > 0.4)"},
    "phi_L": {0.0: "> phi_C", 0.2: "> phi_C", 2.0: "> phi_C"},
    "inverse_A": {0.2: "0.4", 0.4: "0.3", 0.8: "0.3", 2.0: "0.3"},
    "inverse_B": {0.4: "0.5", 1.2: "0.25", 2.0: "0.25"},
    "inverse_B_P": {0.4: "0.9", 1.2: "0.25", 2.0: "0.25"},
    "Z_c": {0.0: "4", 2.0: "approaching 3"},
}


def num(e, digits=4):
    """value +- stderr, with the flags fit.json sets."""
    if e is None:
        return "not fitted"
    if e.get("fixed"):
        return "%s (held)" % fmt(e["value"], digits)
    s = "%s +- %s" % (fmt(e["value"], digits), fmt(e["stderr"], 2))
    if e.get("at_bound"):
        s += " (at bound)"
    if e.get("at_data_edge"):
        s += " (at data edge: a bound)"
    return s


def fmt(x, digits):
    if x is None:
        return "nan"
    if x == 0 or not math.isfinite(x):
        return "%g" % x
    return "%.*g" % (digits, x)


def reasons(fit, quantity, mu):
    for n in fit.get("not_fitted", []):
        if n["quantity"] == quantity and n.get("mu") == mu:
            return "not fitted: " + n["reason"].split(";")[0]
    return "not fitted"


def numbers_table(fit):
    rows = ["| quantity | mu | paper | ours |", "|---|---|---|---|"]
    for q, label in [("phi_C", "phi_C"), ("phi_S", "phi_S"), ("phi_L", "phi_L"), ("A", "A (printed convention)"),
                     ("inverse_A", "1/A (the caption's)"), ("A_from_S_over_P", "A from (S/P)(mu) / (S/P)(0)"),
                     ("inverse_B", "1/B (S)"), ("inverse_B_P", "1/B (P)"), ("B_over_B_P", "B_S / B_P"),
                     ("B_over_B_P_from_S_over_P", "B_S / B_P from the liquid S/P"), ("Z_c", "Z_c (no rattlers)")]:
        for m in fit["per_mu"]:
            mu = m["mu"]
            if q not in m and q in ("A_from_S_over_P", "B_over_B_P", "B_over_B_P_from_S_over_P", "inverse_A", "inverse_B",
                                    "inverse_B_P") and mu == fit["per_mu"][0]["mu"]:
                continue  # relative to the smallest mu: nothing to show there
            ours = num(m[q]) if q in m else reasons(fit, q.replace("inverse_", "").replace("_P", ""), mu)
            rows.append("| %s | %g | %s | %s |" % (label, mu, PAPER.get(q, {}).get(mu, "-"), ours))
    for key, label, paper in [("beta", "beta (free)", "1"), ("zeta", "zeta (free)", "1/2"),
                              ("lambda", "lambda (free)", "4 (5.0 +- 0.4, Vagberg et al. 2016)")]:
        rows.append("| %s | all | %s | %s |" % (label, paper, num(fit.get(key))))
    return rows


def quality_table(fit):
    rows = ["| fit | chi2 / ndf | errors scaled (S, P, Z residual scale; then all) | S-P residual correlation |",
            "|---|---|---|---|"]
    for key, label in [("solid_collapse", "solid, free exponents"), ("solid_collapse_fixed_exponents", "solid, beta = 1, zeta = 1/2"),
                       ("liquid_collapse", "liquid, free lambda"), ("liquid_collapse_fixed_exponent", "liquid, lambda = 4")]:
        f = fit["fits"].get(key, {})
        if "quality" not in f:
            rows.append("| %s | not fitted: %s | - | - |" % (label, f.get("failure", "-")))
            continue
        q = f["quality"]
        rs = q.get("residual_scale", {})
        scale = "%s, %s, %s; %s" % (fmt(rs.get("S", 1), 3), fmt(rs.get("P", 1), 3), fmt(rs.get("Z", 1), 3),
                                    fmt(q.get("errors_scaled_by", 1), 3))
        rho = q.get("residual_correlation", {}).get("S_P")
        rows.append("| %s | %s / %d = %s | %s | %s |" % (label, fmt(q["chi2"], 3), q["ndf"], fmt(q["reduced_chi2"], 3),
                                                         scale, "-" if rho is None else fmt(rho, 2)))
    return rows


def selection_table(fit):
    rows = ["| collapse | points used | points left out | why (first reason, count) |", "|---|---|---|---|"]
    for key, label in [("solid_collapse", "solid"), ("liquid_collapse", "liquid")]:
        f = fit["fits"].get(key, {})
        ex = f.get("excluded", [])
        counts = {}
        for x in ex:
            r = re.sub(r"(?<=[ =(])[-+]?\d[\d.e+-]*", "#", x["reason"])
            counts[r] = counts.get(r, 0) + 1
        why = "; ".join("%s (%d)" % (r, n) for r, n in sorted(counts.items(), key=lambda t: -t[1])) or "-"
        rows.append("| %s | %d | %d | %s |" % (label, len(f.get("points", [])), len(ex), why))
    return rows


def hysteresis_table(fit):
    rows = ["| mu | phi | alpha | sweeps | hysteretic |", "|---|---|---|---|---|"]
    for h in fit.get("hysteresis", []):
        rows.append("| %g | %g | %s | %d | %s |" % (h["mu"], h["phi"], num(h["alpha"], 3), h["samples"],
                                                     "yes" if h["hysteretic"] else "no"))
    return rows


def friction_table(fit):
    rows = ["| mu | S / P on the jammed solid branch | points | chi2 / ndf of a phi-independent S / P |", "|---|---|---|---|"]
    for l in fit.get("macroscopic_friction_solid_level", []):
        c = l["constancy"]
        rows.append("| %g | %s | %d | %s / %d |" % (l["mu"], num(l["S_over_P"], 3), l["points"], fmt(c["chi2"], 3), c["ndf"]))
    return rows


TABLES = {"numbers": numbers_table, "quality": quality_table, "selection": selection_table,
          "hysteresis": hysteresis_table, "friction": friction_table}
BLOCK = re.compile(r"(<!-- generated: (\w+) from (\S+) -->\n)(.*?)(<!-- end generated -->)", re.S)


def render(doc_path):
    text = open(doc_path).read()
    base = os.path.dirname(os.path.abspath(doc_path))

    def one(m):
        name, src = m.group(2), m.group(3)
        if name not in TABLES:
            raise SystemExit("%s: unknown generated table %r" % (doc_path, name))
        with open(os.path.join(base, src)) as f:
            fit = json.load(f)
        return m.group(1) + "\n".join(TABLES[name](fit)) + "\n" + m.group(5)

    return text, BLOCK.sub(one, text)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    ap.add_argument("--doc", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "VALIDATION.md"))
    ap.add_argument("--check", action="store_true", help="exit 1 when the document's tables differ from the fit.json")
    a = ap.parse_args(argv)
    old, new = render(a.doc)
    if not BLOCK.search(old):
        print("%s: no generated blocks" % a.doc, file=sys.stderr)
        return 1
    if a.check:
        if old != new:
            sys.stdout.writelines(difflib.unified_diff(old.splitlines(True), new.splitlines(True), a.doc, "from fit.json"))
            print("%s: tables disagree with their fit.json; run python3 docs/validation/tables.py" % a.doc, file=sys.stderr)
            return 1
        return 0
    if old != new:
        open(a.doc, "w").write(new)
    return 0


if __name__ == "__main__":
    sys.exit(main())
