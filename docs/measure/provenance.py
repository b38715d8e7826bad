#!/usr/bin/env python3
"""docs/measure/provenance.py — what a set of published figures was measured
with: the date, graze's commit, the machine, the compiler and the audited
libraries' versions, as JSON on stdout. ./bootstrap.sh audit writes it into
the audit folder (provenance.json) before it runs, and
docs/measure/library-results.py puts it at the head of the page it makes.

Usage: provenance.py ROOT BUILD [NAME=VALUE ...]   (the pairs: the run's settings)
"""
import datetime
import json
import os
import platform
import subprocess
import sys


def run(*cmd, cwd=None):
    try:
        return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=30).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return ""


def first_line(path, key):
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            for line in f:
                if line.startswith(key):
                    return line.split(":", 1)[1].strip() if ":" in line else line.split("=", 1)[1].strip().strip('"')
    except OSError:
        pass
    return ""


def cmake_cache(build, key):
    try:
        with open(os.path.join(build, "CMakeCache.txt"), encoding="utf-8", errors="replace") as f:
            for line in f:
                if line.startswith(key + ":"):
                    return line.split("=", 1)[1].strip()
    except OSError:
        pass
    return ""


def main():
    root, build = sys.argv[1], sys.argv[2]
    settings = dict(a.split("=", 1) for a in sys.argv[3:] if "=" in a)
    commit = run("git", "rev-parse", "HEAD", cwd=root)
    dirty = bool(run("git", "status", "--porcelain", "--untracked-files=no", cwd=root))
    cxx = cmake_cache(build, "CMAKE_CXX_COMPILER")
    mem_kb = first_line("/proc/meminfo", "MemTotal").split()[0] if first_line("/proc/meminfo", "MemTotal") else ""
    packages = {}
    for p in ("libembree-dev", "libbullet-dev", "libode-dev", "libopenscenegraph-dev", "libcgal-dev", "libgmp-dev",
              "libmpfr-dev", "libboost-dev", "libgeos-dev", "libvtk9-dev", "libopen3d-dev", "nodejs", "python3"):
        v = run("dpkg-query", "-W", "-f=${Version}", p)
        if v:
            packages[p] = v
    npm = {}
    try:
        with open(os.path.join(root, "plugins", "js", "package-lock.json"), encoding="utf-8") as f:
            lock = json.load(f)
        # The packages the adapters name (package.json's dependencies), not
        # every package npm installed for them.
        pkgs = lock.get("packages", {})
        direct = pkgs.get("", {}).get("dependencies", {}) if isinstance(pkgs.get(""), dict) else {}
        for name in sorted(direct):
            info = pkgs.get("node_modules/" + name)
            if isinstance(info, dict) and "version" in info:
                npm[name] = info["version"]
    except (OSError, ValueError):
        pass
    out = {
        "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "commit": commit,
        "dirty": dirty,
        "machine": {
            "cpu": first_line("/proc/cpuinfo", "model name"),
            "cores": os.cpu_count(),
            "memory_gib": round(int(mem_kb) / 2**20, 1) if mem_kb.isdigit() else None,
            "kernel": platform.release(),
            "os": first_line("/etc/os-release", "PRETTY_NAME"),
        },
        "compiler": run(cxx, "--version").splitlines()[0] if cxx else "",
        "build_type": cmake_cache(build, "CMAKE_BUILD_TYPE"),
        "packages": packages,
        "npm": npm,
        "node": run("node", "--version"),
        "settings": settings,
    }
    json.dump(out, sys.stdout, indent=1)
    sys.stdout.write("\n")


main()
