#!/usr/bin/env python3
"""docs/measure/compare-audits.py A B [--new-ok] — whether two flagship
audits (the folders ./bootstrap.sh audit writes) have the same figures:
every per-generator summary equal with its timing fields aside, routine by
routine (matched by name), and the same findings in campaign.db. Prints each
difference; exit 0 when there is none. A change that moves no figure (a
redesign) is checked with it. With --new-ok, routines only B has (an audit
that gained an adapter) and their findings are listed, not differences, and
the summaries' running count of the store's findings is left aside."""
import json
import sqlite3
import sys
from pathlib import Path

TIMING = {"seconds", "timing", "threads", "db", "decisions", "created", "ns_per_case", "cases_per_second"}


def strip(v):
    if isinstance(v, dict):
        out = {k: strip(x) for k, x in v.items() if k not in TIMING}
        rs = v.get("routines")
        if isinstance(rs, list) and all(isinstance(r, dict) and "routine" in r for r in rs):
            out["routines"] = {r["routine"]: strip(r) for r in rs}  # matched by name, not position
        return out
    if isinstance(v, list):
        return [strip(x) for x in v]
    return v


def diff(a, b, where, out):
    if type(a) != type(b):
        out.append(f"{where}: {a!r:.80} against {b!r:.80}")
    elif isinstance(a, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                out.append(f"{where}.{k}: only in {'B' if k not in a else 'A'}")
            else:
                diff(a[k], b[k], f"{where}.{k}", out)
    elif isinstance(a, list):
        if len(a) != len(b):
            out.append(f"{where}: {len(a)} items against {len(b)}")
        for i, (x, y) in enumerate(zip(a, b)):
            diff(x, y, f"{where}[{i}]", out)
    elif a != b:
        out.append(f"{where}: {a!r:.80} against {b!r:.80}")


def findings(db):
    con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    rows = con.execute("SELECT signature, routine, generator, reason, bits, case_json FROM findings").fetchall()
    con.close()
    return {r[0]: r[1:] for r in rows}


def main():
    args = [x for x in sys.argv[1:] if x != "--new-ok"]
    new_ok = "--new-ok" in sys.argv[1:]
    a, b = Path(args[0]), Path(args[1])
    out, new = [], set()
    for p in (a, b):
        try:
            prov = json.load(open(p / "provenance.json"))
            print(f"{p}: commit {prov.get('commit', '?')[:12]}{' (with changes)' if prov.get('dirty') else ''}, {prov.get('date', '?')}")
        except (OSError, ValueError):
            pass
    names = sorted(p.name for p in a.glob("*.json") if not p.name.startswith("report") and p.name != "provenance.json")
    known = set()
    for n in names:
        if not (b / n).exists():
            out.append(f"{n}: not in {b}")
            continue
        sa, sb = strip(json.load(open(a / n))), strip(json.load(open(b / n)))
        ra, rb = sa.get("routines", {}), sb.get("routines", {})
        known |= set(ra)
        if new_ok and isinstance(ra, dict) and isinstance(rb, dict):
            new |= set(rb) - set(ra)
            sb["routines"] = {k: v for k, v in rb.items() if k in ra}
            sa.pop("findings", None), sb.pop("findings", None)
        diff(sa, sb, n, out)
    fa, fb = findings(a / "campaign.db"), findings(b / "campaign.db")
    if new_ok:  # the findings of routines A never ran
        fb = {k: v for k, v in fb.items() if v[0] in known}
    for s in sorted(set(fa) ^ set(fb))[:20]:
        out.append(f"finding {s}: only in {'A' if s in fa else 'B'} ({(fa.get(s) or fb.get(s))[:3]})")
    if new:
        print(f"routines only in B (not compared): {len(new)}, " + ", ".join(sorted(new)[:12]) + (" ..." if len(new) > 12 else ""))
    for s in sorted(set(fa) & set(fb)):
        if fa[s] != fb[s]:
            out.append(f"finding {s}: differs")
    for line in out[:200]:
        print(line)
    print(f"{len(names)} summaries, {len(fa)} and {len(fb)} findings: "
          f"{'identical figures' if not out else str(len(out)) + ' differences'}")
    return 0 if not out else 1


if __name__ == "__main__":
    sys.exit(main())
