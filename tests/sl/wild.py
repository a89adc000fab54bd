#!/usr/bin/env python3
"""Compile every .sl under a folder with slc and tell why the failures fail.

    wild.py --slc build/slc/slc [--slrun build/libslvm/slrun] DIR [DIR...] [-I dir]...
            [-D name]... [-v] [-j N]

Each DIR is one collection (a folder of real-world shaders kept outside the
repository, e.g. /tmp/wild/rmr).  Every folder inside it that holds a .h
file (or a .sl another file includes) is passed as -I, after the shader's own folder (slc searches that one
first anyway), so `#include "noises.h"` finds the collection's header
whichever sub-folder it sits in.  A shader counts as compiled only when slc
exits 0 *and* writes a non-empty .slo; exit 0 without a file, a crash, a
hang (60 s) are failures of their own kind.

With --slrun, every shader that compiled also runs on slrun's 4 x 4 plane (no
lights, no textures): a load or run error, or a crash, is a failure too ("runs: ...").

Failures are grouped by their first error message with the quoted names and
numbers taken out ("unknown function 'foo'" and "unknown function 'bar'" are
one cause), most frequent first; -v lists the files of each cause.
Exit status: 0 when every shader compiled, 1 otherwise, 2 on bad usage.
"""
import argparse
import collections
import concurrent.futures
import os
import re
import subprocess
import sys
import tempfile

ERROR_RE = re.compile(r"^(?P<where>[^:\n]*(?::\d+:\d+)?): error: (?P<msg>.*)$")


def include_dirs(root):
    """Folders under root holding a header, sorted so runs are repeatable."""
    dirs = set()
    for d, _, files in os.walk(root):
        if any(f.endswith((".h", ".sl")) for f in files):
            dirs.add(d)
    return sorted(dirs)


def cause_of(msg):
    """The message with what varies between shaders taken out."""
    msg = re.sub(r"'[^']*'", "'…'", msg)
    msg = re.sub(r"\(did you mean[^)]*\)", "", msg)
    msg = re.sub(r"\b\d+(\.\d+)?\b", "N", msg)
    return msg.strip()


def run_slo(slrun, slo):
    """None when slrun loads and runs slo, else why not."""
    try:
        r = subprocess.run([slrun, "-g", "4", "4", slo], stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, timeout=60)
    except subprocess.TimeoutExpired:
        return "runs: hang (60 s)"
    if r.returncode < 0:
        return "runs: crash (signal %d)" % -r.returncode
    if r.returncode != 0:
        lines = [l for l in r.stdout.decode("utf-8", "replace").splitlines() if l.strip()]
        return "runs: " + cause_of(lines[0] if lines else "exit %d" % r.returncode)
    return None


def compile_one(slc, path, incs, defines, tmp, slrun=None):
    out = os.path.join(tmp, re.sub(r"[^A-Za-z0-9_.-]", "_", path) + ".slo")
    args = [slc]
    for d in defines:
        args += ["-D", d]
    args += ["-I", os.path.dirname(path) or "."]
    for i in incs:
        args += ["-I", i]
    args += ["-o", out, path]
    try:
        r = subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           timeout=60)
    except subprocess.TimeoutExpired:
        return path, "hang (60 s)", ""
    text = r.stdout.decode("utf-8", "replace")
    wrote = os.path.exists(out) and os.path.getsize(out) > 0
    ran = run_slo(slrun, out) if slrun and wrote and r.returncode == 0 else None
    if os.path.exists(out):
        os.unlink(out)
    if r.returncode < 0:
        return path, "crash (signal %d)" % -r.returncode, text
    first = None
    for line in text.splitlines():
        m = ERROR_RE.match(line)
        if m:
            first = m
            break
    if r.returncode == 0 and wrote and not first:
        return path, ran, ran or text
    if r.returncode == 0 and not wrote:
        return path, "exit 0 without a .slo", text
    if r.returncode == 0:
        return path, "exit 0 with an error printed", text
    if wrote:
        return path, "exit %d but a .slo written" % r.returncode, text
    if not first:
        return path, "exit %d without an error line" % r.returncode, text
    return path, cause_of(first.group("msg")), "%s: %s" % (first.group("where"), first.group("msg"))


INCLUDE_RE = re.compile(r'^\s*#\s*include\s*[<"]([^">]+)[">]', re.M)


def included_names(paths):
    """Base names of the files some file of the collection #includes."""
    names = set()
    for p in paths:
        try:
            with open(p, encoding="latin-1") as f:
                names.update(os.path.basename(n) for n in INCLUDE_RE.findall(f.read()))
        except OSError:
            pass
    return names


def run_collection(opts, root):
    every = sorted(os.path.join(d, f) for d, _, files in os.walk(root)
                   for f in files if f.endswith((".sl", ".h")))
    # a .sl that another file #includes is a header (RMR's rmannotes.sl), not a shader
    headers = included_names(every)
    shaders = [p for p in every if p.endswith(".sl") and os.path.basename(p) not in headers]
    incs = include_dirs(root) + list(opts.include)
    results = []
    with tempfile.TemporaryDirectory(prefix="wild-") as tmp, \
            concurrent.futures.ThreadPoolExecutor(max_workers=opts.jobs) as pool:
        futs = [pool.submit(compile_one, opts.slc, p, incs, opts.define, tmp, opts.slrun) for p in shaders]
        for f in futs:
            results.append(f.result())
    ok = [r for r in results if r[1] is None]
    bad = [r for r in results if r[1] is not None]
    causes = collections.defaultdict(list)
    for path, cause, detail in bad:
        causes[cause].append((path, detail))
    n = len(results)
    pct = 100.0 * len(ok) / n if n else 0.0
    print("%s: %d shaders, %d compiled (%.1f %%), %d failed" % (root, n, len(ok), pct, len(bad)))
    if causes:
        print("  %5s  %s" % ("files", "first error"))
        for cause, items in sorted(causes.items(), key=lambda kv: (-len(kv[1]), kv[0])):
            print("  %5d  %s" % (len(items), cause))
            shown = items if opts.verbose else items[:1]
            for path, detail in shown:
                print("         %s%s" % (os.path.relpath(path, root),
                                        ("  (" + detail + ")") if detail and "\n" not in detail else ""))
    return len(ok), n


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--slc", required=True, help="the slc to run")
    ap.add_argument("--slrun", help="also run each compiled shader with this slrun")
    ap.add_argument("-I", dest="include", action="append", default=[], help="more include folders")
    ap.add_argument("-D", dest="define", action="append", default=[], help="defines for every shader")
    ap.add_argument("-v", dest="verbose", action="store_true", help="list every failing file")
    ap.add_argument("-j", dest="jobs", type=int, default=2, help="compiles at once (default 2)")
    ap.add_argument("dirs", nargs="+", help="collections: folders of .sl files")
    opts = ap.parse_args()
    if not os.access(opts.slc, os.X_OK):
        print("wild.py: cannot run slc '%s'" % opts.slc, file=sys.stderr)
        return 2
    total_ok = total = 0
    for d in opts.dirs:
        if not os.path.isdir(d):
            print("wild.py: no folder '%s'" % d, file=sys.stderr)
            return 2
        ok, n = run_collection(opts, d)
        total_ok += ok
        total += n
    if len(opts.dirs) > 1:
        print("all: %d shaders, %d compiled (%.1f %%)" % (total, total_ok, 100.0 * total_ok / total if total else 0))
    return 0 if total_ok == total else 1


if __name__ == "__main__":
    sys.exit(main())
