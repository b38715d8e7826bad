#!/usr/bin/env python3
"""docs/measure/library-results.py — the libraries' results page
(docs/library-results.md) from one flagship audit: every library routine's
figures on every generator it ran, beside built-in routines of its family,
headed by the audit's provenance (date, commit, machine, compiler, library
versions). Markdown on stdout.

Usage: library-results.py AUDIT_DIR > docs/library-results.md
       (AUDIT_DIR: what ./bootstrap.sh audit wrote: one summary per generator
       and provenance.json)

The summaries are read as untrusted input: every name taken from them is
escaped for a Markdown table cell, and a summary that is not one is named on
stderr and skipped.
"""
import glob
import json
import math
import os
import re
import sys

# The built-in routines set beside the libraries, per family: a textbook
# routine and the family's robust one, in the libraries' types.
REFERENCE = {
    "sphere": ["textbook", "stable"],
    "plane": ["textbook", "compensated"],
    "polygon": ["moller-trumbore", "watertight"],
    "polyhedron": ["lecture", "division-free"],
    "box": ["slab-naive", "pbrt"],
    "mesh": ["moller-trumbore", "watertight"],
}
TYPES = ["f32", "f64"]
FAMILY_TITLES = {
    "mesh": "Triangle meshes",
    "sphere": "Spheres",
    "plane": "Planes",
    "polygon": "Polygons (single triangles)",
    "polyhedron": "Convex polyhedra",
    "box": "Boxes",
}


def cell(s):
    """Text from a summary, safe in a Markdown table cell."""
    s = re.sub(r"[\x00-\x1f\x7f]", " ", str(s))
    for ch in "\\`*_[]<>|":
        s = s.replace(ch, "\\" + ch)
    return s


def code(s):
    """A name from a summary as inline code, when it is a plain name."""
    s = str(s)
    if re.fullmatch(r"[A-Za-z0-9_./:@+#-]+", s):
        return "`" + s + "`"
    return cell(s)


def thousands(n):
    return f"{n:,}".replace(",", " ")


def pct(k, n):
    if not n:
        return "—"
    if k == 0:
        return "0"
    r = 100.0 * k / n
    digits = max(0, 1 - int(math.floor(math.log10(r))))
    # Never "100%" (or "0.0%") for a part: more digits until it is not.
    while k < n and digits < 6 and float(f"{r:.{digits}f}") >= 100:
        digits += 1
    return f"{r:.{digits}f}%"


def num(r, key):
    v = r.get(key, 0)
    return v if isinstance(v, (int, float)) and not isinstance(v, bool) else 0


def is_library(r):
    return "." in str(r.get("variant", "")) and "@" not in str(r.get("variant", ""))


def load(audit):
    out = []
    for path in sorted(glob.glob(os.path.join(audit, "*.json"))):
        name = os.path.basename(path)
        if name.startswith("report") or name == "provenance.json":
            continue
        try:
            with open(path, encoding="utf-8") as f:
                j = json.load(f)
            if j.get("schema") != "graze.run/1" or not isinstance(j.get("routines"), list):
                raise ValueError("not a graze.run/1 summary")
        except (OSError, ValueError) as e:
            print(f"library-results: {path}: skipped ({e})", file=sys.stderr)
            continue
        out.append(j)
    return out


def ns_of(summary, routine):
    t = summary.get("timing", {})
    t = t.get("routines", {}) if isinstance(t, dict) else {}
    v = t.get(routine, {}) if isinstance(t, dict) else {}
    v = v.get("ns_per_case") if isinstance(v, dict) else None
    if not isinstance(v, (int, float)) or isinstance(v, bool):
        return "—"
    return thousands(round(v)) if v >= 10 else f"{v:.1f}"


def provenance(audit):
    try:
        with open(os.path.join(audit, "provenance.json"), encoding="utf-8") as f:
            p = json.load(f)
        return p if isinstance(p, dict) else {}
    except (OSError, ValueError):
        return {}


def head(p):
    m = p.get("machine", {}) if isinstance(p.get("machine"), dict) else {}
    commit = str(p.get("commit", ""))
    rows = [
        ("date", cell(p.get("date", "not recorded"))),
        ("graze", (code(commit[:12]) if commit else "not recorded") + (" with uncommitted changes" if p.get("dirty") else "")),
        ("machine", cell(", ".join(str(x) for x in [m.get("cpu"), f"{m.get('cores')} cores" if m.get("cores") else None,
                                                      f"{m.get('memory_gib')} GiB" if m.get("memory_gib") else None,
                                                      m.get("os"), "Linux " + str(m.get("kernel")) if m.get("kernel") else None]
                                  if x))),
        ("compiler", cell(f"{p.get('compiler', '')} ({p.get('build_type', '')})")),
    ]
    pk = p.get("packages", {}) if isinstance(p.get("packages"), dict) else {}
    if pk:
        rows.append(("Debian packages", ", ".join(f"{cell(k)} {cell(v)}" for k, v in sorted(pk.items()))))
    npm = p.get("npm", {}) if isinstance(p.get("npm"), dict) else {}
    if npm:
        rows.append(("npm packages", ", ".join(f"{cell(k)} {cell(v)}" for k, v in sorted(npm.items())) +
                     (f" (Node {cell(p.get('node'))})" if p.get("node") else "")))
    s = p.get("settings", {}) if isinstance(p.get("settings"), dict) else {}
    if s:
        rows.append(("cases", cell(", ".join(f"{k} {v}" for k, v in sorted(s.items())))))
    out = ["| measured with | |", "|---|---|"]
    out += [f"| {k} | {v} |" for k, v in rows]
    return out


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    audit = sys.argv[1]
    summaries = load(audit)
    lines = [
        "# Library results",
        "",
        "[graze](../README.md) · [docs](README.md) · [the libraries](libraries.md)",
        "",
        "Every library routine's figures from one flagship audit, beside built-in routines of its family",
        "(a textbook one and the family's robust one). This page is made by",
        "`python3 docs/measure/library-results.py AUDIT > docs/library-results.md`, AUDIT being the folder",
        "`./bootstrap.sh audit` wrote (`GRAZE_AUDIT_DIR`, by default `audit/`): re-measured by running both,",
        "never edited by hand. What each adapter calls, its contract, and the headline findings confirmed",
        "by replay are in [the libraries](libraries.md); what each figure means is in the",
        "[reference](reference.md).",
        "",
    ]
    lines += head(provenance(audit))
    families = {}
    for s in summaries:
        for r in s["routines"]:
            if isinstance(r, dict) and is_library(r):
                families.setdefault(str(r.get("family")), []).append(s)
                break
    for fam in sorted(families, key=lambda f: list(FAMILY_TITLES).index(f) if f in FAMILY_TITLES else 99):
        lines += ["", "## " + cell(FAMILY_TITLES.get(fam, fam)), ""]
        gens = [s for s in summaries if any(isinstance(r, dict) and r.get("family") == fam and is_library(r)
                                            for r in s["routines"])]
        ref = [f"{fam}/{v}/{t}" for v in REFERENCE.get(fam, []) for t in TYPES]
        if fam == "mesh":  # the generated meshes first, then the models read from files
            gens.sort(key=lambda s: (":" in str(s.get("generator")), str(s.get("generator"))))
            lines += mesh_tables(gens, ref)
        else:
            lines += rate_table(gens, fam, ref)
    lines += versions_table(summaries)
    lines += [
        "",
        "A rate is of the strict cases a routine was judged on (the boundary cases, where the exact answer",
        "is a touch, are not counted against it); a case outside a routine's declared contract",
        "(`GRAZE_NO_INSIDE`, `GRAZE_CULL_BACK`, a range it states) is counted beside it, not judged. `ns a case` is the",
        "routine's own time (a plugin's timed by its worker, call by call; the built-ins by graze), the",
        "median over chunks: noisy, the machine's other work included. — means not run or not measured;",
        "\"not applicable\": the routine applies to none of the generator's cases (a box routine on a",
        "polyhedron that is not a box; an f32 routine where no input survives rounding to f32).",
    ]
    print("\n".join(lines))


def mesh_tables(gens, ref):
    out = []
    for s in gens:
        rs = [r for r in s["routines"] if isinstance(r, dict) and (is_library(r) or r.get("routine") in ref)]
        rs.sort(key=lambda r: (not is_library(r), str(r.get("routine"))))
        out += ["", f"### {code(s.get('generator'))} ({thousands(num(s, 'count'))} cases, seed {cell(s.get('seed'))})", "",
                "| routine | seams | cracks | double reports | false hits | false misses | outside contract | crashes, timeouts | bits max | ns a case |",
                "|---|---|---|---|---|---|---|---|---|---|"]
        for r in rs:
            name = code(r.get("routine")) + ("" if is_library(r) else " (built-in)")
            seams = num(r, "seams")
            bits = r.get("bits", {}).get("max") if isinstance(r.get("bits"), dict) else None
            out.append("| " + " | ".join([
                name, thousands(seams),
                f"{thousands(num(r, 'cracks'))} ({pct(num(r, 'cracks'), seams)})" if num(r, "cracks") else "0",
                f"{thousands(num(r, 'double_reports'))} ({pct(num(r, 'double_reports'), seams)})" if num(r, "double_reports") else "0",
                thousands(num(r, "false_hit")), thousands(num(r, "false_miss")), thousands(num(r, "outside_contract")),
                f"{thousands(num(r, 'crashes'))}, {thousands(num(r, 'timeouts'))}",
                f"{bits:.1f}" if isinstance(bits, (int, float)) else "—", ns_of(s, r.get("routine"))]) + " |")
    return out


def wilson(k, n, z=1.959964):
    """The Wilson score interval of k of n (95%)."""
    if n == 0:
        return 0.0, 1.0
    p = k / n
    den = 1 + z * z / n
    c = (p + z * z / (2 * n)) / den
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    return max(0.0, c - h), min(1.0, c + h)


def newcombe(k1, n1, k2, n2):
    """p1 − p2 and its 95% interval by Newcombe's hybrid score method (his
    method 10, from the two Wilson intervals), for independent samples."""
    p1, p2 = k1 / n1, k2 / n2
    l1, u1 = wilson(k1, n1)
    l2, u2 = wilson(k2, n2)
    d = p1 - p2
    return d, d - math.sqrt((p1 - l1) ** 2 + (u2 - p2) ** 2), d + math.sqrt((u1 - p1) ** 2 + (p2 - l2) ** 2)


def versions_table(summaries):
    """Two versions of one library side by side (routines named …-rNNN that
    differ in that suffix alone): each failure figure on each generator both
    ran, with the difference and its interval."""
    rows = []
    for s in summaries:
        by = {}
        for r in s["routines"]:
            if not isinstance(r, dict) or not is_library(r):
                continue
            m = re.fullmatch(r"(.+)-r(\d+)(/f\d+)", str(r.get("routine", "")))
            if m:
                by.setdefault((m.group(1), m.group(3)), []).append((int(m.group(2)), r))
        for (base, typ), vs in sorted(by.items()):
            if len(vs) != 2:
                continue
            (va, a), (vb, b) = sorted(vs, key=lambda x: x[0])
            if num(a, "seams") or num(b, "seams"):
                fig, ka, na, kb, nb = "cracks of seams", num(a, "cracks"), num(a, "seams"), num(b, "cracks"), num(b, "seams")
            else:
                fig, ka, na, kb, nb = ("misclassified", num(a, "misclassified"), num(a, "strict"), num(b, "misclassified"),
                                       num(b, "strict"))
            if not na or not nb or (ka == 0 and kb == 0):
                continue
            d, lo, hi = newcombe(kb, nb, ka, na)
            pp = lambda x: f"{100 * x:+.3f}"
            rows.append("| " + " | ".join([
                code(f"{base}-rNNN{typ}"), code(s.get("generator")), fig,
                f"{thousands(ka)} of {thousands(na)} ({pct(ka, na)})", f"{thousands(kb)} of {thousands(nb)} ({pct(kb, nb)})",
                f"{pp(d)} [{pp(lo)}, {pp(hi)}]"]) + " |")
            names = (va, vb)
    if not rows:
        return []
    return ["", "## One library, two versions", "",
            f"Where an adapter runs two versions of a library side by side (three.js r{names[0]} and r{names[1]}: "
            "before and after its watertight triangle test), each figure either version fails on, on the same",
            "cases, and the change from the older to the newer in percentage points with its 95% interval",
            "(Newcombe's hybrid score interval for two proportions, from their Wilson intervals: made for",
            "independent samples, so conservative here, where both versions ran the same cases).", "",
            f"| routine | generator | figure | r{names[0]} | r{names[1]} | change, points [95%] |",
            "|---|---|---|---|---|---|"] + rows


def rate_table(gens, fam, ref):
    names = []
    for s in gens:
        for r in s["routines"]:
            if isinstance(r, dict) and (is_library(r) or r.get("routine") in ref) and r.get("routine") not in names:
                names.append(r.get("routine"))
    lib = sorted(n for n in names if n not in ref)
    names = lib + [n for n in ref if n in names]
    out = ["Misclassified, of the strict cases judged (and the count); a note where cases were outside the",
           "routine's contract or it crashed. Each generator's count and seed in its header.", "",
           "| routine | " + " | ".join(f"{code(s.get('generator'))} ({thousands(num(s, 'count'))})" for s in gens) + " |",
           "|---|" + "---|" * len(gens)]
    for n in names:
        row = [code(n) + ("" if n in lib else " (built-in)")]
        for s in gens:
            r = next((x for x in s["routines"] if isinstance(x, dict) and x.get("routine") == n), None)
            if r is None:
                row.append("—")
                continue
            k, strict = num(r, "misclassified"), num(r, "strict")
            if strict == 0:  # no case it applies to, or every case outside its contract
                c = "none judged" if num(r, "outside_contract") else "not applicable"
            else:
                c = f"{pct(k, strict)} ({thousands(k)} of {thousands(strict)})" if k else f"0 of {thousands(strict)}"
            notes = []
            if num(r, "outside_contract"):
                notes.append(f"{thousands(num(r, 'outside_contract'))} outside its contract")
            if num(r, "crashes") or num(r, "timeouts"):
                notes.append(f"{thousands(num(r, 'crashes'))} crashes, {thousands(num(r, 'timeouts'))} timeouts")
            row.append(c + (f"; {'; '.join(notes)}" if notes else ""))
        out.append("| " + " | ".join(row) + " |")
    return out


main()
