#!/usr/bin/env python3
"""tests/docs/check_links.py — the front door's promises, checked: the README
is at most 250 lines, every page in docs/ is linked from the README or from
docs/README.md (the index the README links), and every relative link in the
README, the changelog and docs/*.md names a file that exists (and, with a
#fragment, a heading that exists in it).

Usage: check_links.py ROOT   (exit 1, naming each problem, if any fails)
"""
import os
import re
import sys

root = os.path.abspath(sys.argv[1])
problems = []
LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")


def slug(heading):
    """GitHub's anchor for a heading: lower case, punctuation dropped, spaces as hyphens."""
    h = re.sub(r"[`*_]", "", heading.strip().lower())
    h = re.sub(r"[^\w\- ]", "", h)
    return h.replace(" ", "-")


def anchors(path):
    out, fence = set(), False
    with open(path, encoding="utf-8") as f:
        for line in f:
            if line.startswith("```"):
                fence = not fence
            elif not fence and line.startswith("#"):
                out.add(slug(line.lstrip("#")))
    return out


def links(path):
    out, fence = [], False
    with open(path, encoding="utf-8") as f:
        for n, line in enumerate(f, 1):
            if line.startswith("```"):
                fence = not fence
                continue
            if fence:
                continue
            for m in LINK.finditer(re.sub(r"`[^`]*`", "", line)):
                out.append((n, m.group(1)))
    return out


readme = os.path.join(root, "README.md")
with open(readme, encoding="utf-8") as f:
    n = sum(1 for _ in f)
if n > 250:
    problems.append(f"README.md: {n} lines (the front door is at most 250)")

pages = [os.path.join(root, "README.md"), os.path.join(root, "CHANGELOG.md")]
docs = os.path.join(root, "docs")
pages += sorted(os.path.join(docs, p) for p in os.listdir(docs) if p.endswith(".md"))
linked = set()
for page in pages:
    for line, target in links(page):
        if re.match(r"[a-z]+:", target):  # http:, https:, mailto:
            continue
        file, _, frag = target.partition("#")
        dest = os.path.normpath(os.path.join(os.path.dirname(page), file)) if file else page
        where = f"{os.path.relpath(page, root)}:{line}"
        if not os.path.exists(dest):
            problems.append(f"{where}: the link {target} names no file")
            continue
        if page in (pages[0], os.path.join(docs, "README.md")):
            linked.add(dest)
        if frag and dest.endswith(".md") and frag not in anchors(dest):
            problems.append(f"{where}: the link {target} names no heading in {os.path.relpath(dest, root)}")

for page in pages[2:]:
    if os.path.basename(page) != "README.md" and page not in linked:
        problems.append(f"{os.path.relpath(page, root)}: linked from neither README.md nor docs/README.md")
if os.path.join(docs, "README.md") not in linked:
    problems.append("docs/README.md: not linked from README.md")

for p in problems:
    print("check_links: " + p)
sys.exit(1 if problems else 0)
