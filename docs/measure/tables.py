"""docs/measure/tables.py — what the measurement scripts' tables share: a
`graze run --json` summary's routines by name, and a routine × generator
Markdown grid. The scripts put this folder on sys.path (their first argument
to python3)."""
import json
import os


def load(d, name):
    """The routines of summary d/NAME.json, by name."""
    with open(os.path.join(d, name + ".json")) as f:
        return {r["routine"]: r for r in json.load(f)["routines"]}


def grid(runs, gens, cell, names=None, heading=lambda g: f"`{g}`"):
    """Prints a table: a row per routine (names, default the first
    generator's), a column per generator, cell(summary or None) in each."""
    names = names or list(runs[gens[0]])
    print("| routine | " + " | ".join(heading(g) for g in gens) + " |")
    print("|---|" + "---|" * len(gens))
    for n in names:
        print(f"| `{n}` | " + " | ".join(cell(runs[g].get(n)) for g in gens) + " |")
