#!/usr/bin/env python3
"""docs/measure/compare-audits.py A B — whether two flagship audits (the
folders ./bootstrap.sh audit writes) have the same figures: every
per-generator summary equal with its timing fields aside, and the same
findings in campaign.db. Prints each difference; exit 0 when there is none.
A change that moves no figure (a redesign) is checked with it."""
import json
import sqlite3
import sys
from pathlib import Path

TIMING = {"seconds", "timing", "threads", "db", "decisions", "created", "ns_per_case", "cases_per_second"}


def strip(v):
    if isinstance(v, dict):
        return {k: strip(x) for k, x in v.items() if k not in TIMING}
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
    a, b = Path(sys.argv[1]), Path(sys.argv[2])
    out = []
    names = sorted(p.name for p in a.glob("*.json") if not p.name.startswith("report"))
    for n in names:
        if not (b / n).exists():
            out.append(f"{n}: not in {b}")
            continue
        diff(strip(json.load(open(a / n))), strip(json.load(open(b / n))), n, out)
    fa, fb = findings(a / "campaign.db"), findings(b / "campaign.db")
    for s in sorted(set(fa) ^ set(fb))[:20]:
        out.append(f"finding {s}: only in {'A' if s in fa else 'B'} ({(fa.get(s) or fb.get(s))[:3]})")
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
