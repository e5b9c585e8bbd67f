#!/usr/bin/env python3
"""clang-tidy over the translation units of a compile database, with a result cache.

Usage: clang_tidy_cached.py BUILD_DIR FILE_REGEX [-j N] [--log FILE]

Every translation unit whose path matches FILE_REGEX is checked with the repository's
.clang-tidy files; a finding is an error (exit 1, the findings on stdout). A clean result is
remembered under a key made of everything the result depends on:
  - the clang-tidy version and the arguments this script passes it,
  - the content of every .clang-tidy file of the repository,
  - the translation unit's compile command (without its output file),
  - the path and content of every file the translation unit includes, as the clang
    preprocessor finds them now (`clang++ -M` with the same flags, run every time).
Paths inside the build directory and the repository enter the key relative to them, so a
second clone of the same commit finds the results of the first; everything outside (the
compilers, the system headers) enters as it is.
Change any of those and the unit is checked again; findings are never cached. The cache lives
in $ANTSM_TIDY_CACHE, else $XDG_CACHE_HOME/antsm/clang-tidy, else ~/.cache/antsm/clang-tidy;
`ANTSM_TIDY_CACHE=off` disables it. Entries unused for 30 days are removed.
"""

import argparse
import concurrent.futures
import hashlib
import json
import os
import re
import shlex
import subprocess
import sys
import threading
import time
from pathlib import Path

EXTRA_ARGS = ["--quiet", "--extra-arg=-Wno-unknown-warning-option"]
FINDING = re.compile(r"(warning|error):")
MAX_AGE_S = 30 * 24 * 3600


def cache_dir():
    explicit = os.environ.get("ANTSM_TIDY_CACHE")
    if explicit == "off":
        return None
    if explicit:
        return Path(explicit)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(Path.home(), ".cache")
    return Path(base) / "antsm" / "clang-tidy"


def tool_version(tool):
    out = subprocess.run([tool, "--version"], capture_output=True, text=True, check=True)
    return out.stdout


def repo_config_digest(root):
    files = subprocess.run(["git", "ls-files", "-co", "--exclude-standard", "--", "*.clang-tidy"],
                           cwd=root, capture_output=True, text=True, check=True).stdout.split()
    h = hashlib.sha256()
    for name in sorted(files):
        h.update(name.encode() + b"\0")
        h.update((root / name).read_bytes() + b"\0")
    return h.hexdigest()


def compile_args(entry):
    if "arguments" in entry:
        return list(entry["arguments"])
    return shlex.split(entry["command"])


def without_output(args):
    out, skip = [], False
    for a in args:
        if skip:
            skip = False
            continue
        if a == "-o":
            skip = True
            continue
        if a.startswith("-o") and len(a) > 2:
            continue
        out.append(a)
    return out


def dependencies(entry, args):
    """The files the unit includes now, as clang's preprocessor resolves them."""
    cmd = ["clang++"] + args[1:] + ["-Wno-unknown-warning-option", "-M", "-MF", "-"]
    res = subprocess.run(cmd, cwd=entry["directory"], capture_output=True, text=True)
    if res.returncode != 0:
        return None
    text = res.stdout.replace("\\\n", " ")
    _, _, deps = text.partition(":")
    return deps.split()


_file_digests = {}


def file_digest(path):
    """sha256 of a file's content, read once per run (Eigen's headers recur in every unit)."""
    digest = _file_digests.get(path)
    if digest is None:
        digest = hashlib.sha256(path.read_bytes()).digest()
        _file_digests[path] = digest
    return digest


class Places:
    """Writes the build directory and the repository as <build> and <src> (the build
    directory first: it is usually inside the repository)."""

    def __init__(self, build, root):
        self.pairs = [(str(build), "<build>"), (str(root), "<src>")]

    def text(self, s):
        for prefix, name in self.pairs:
            s = s.replace(prefix, name)
        return s


def unit_key(entry, base_digest, places):
    args = without_output(compile_args(entry))
    deps = dependencies(entry, args)
    if deps is None:
        return None
    h = hashlib.sha256(base_digest.encode())
    h.update(places.text("\0".join(args)).encode() + b"\0")
    for dep in deps:
        path = (Path(entry["directory"]) / dep).resolve()
        try:
            digest = file_digest(path)
        except OSError:
            return None
        h.update(places.text(str(path)).encode() + b"\0")
        h.update(digest)
    return h.hexdigest()


def check_unit(entry, build, tool, base_digest, cache, places):
    key = unit_key(entry, base_digest, places) if cache else None
    marker = cache / key if key else None
    if marker is not None and marker.exists():
        marker.touch()
        return entry["file"], True, "", 0.0
    t0 = time.monotonic()
    res = subprocess.run([tool, "-p", str(build)] + EXTRA_ARGS + [entry["file"]],
                         capture_output=True, text=True)
    output = res.stdout + res.stderr
    clean = res.returncode == 0 and not FINDING.search(output)
    if clean and marker is not None:
        tmp = marker.with_suffix(".tmp%d.%d" % (os.getpid(), threading.get_ident()))
        try:
            tmp.write_text(entry["file"] + "\n")
            tmp.replace(marker)
        except OSError:
            pass  # a full or read-only cache only costs the next run time
    return entry["file"], False, "" if clean else output, time.monotonic() - t0


def prune(cache):
    now = time.time()
    for p in cache.iterdir():
        try:
            if now - p.stat().st_mtime > MAX_AGE_S:
                p.unlink()
        except OSError:
            pass


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("build")
    ap.add_argument("file_regex")
    ap.add_argument("-j", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--log", help="write every unit's full clang-tidy output here")
    ap.add_argument("--tool", default="clang-tidy")
    opts = ap.parse_args()

    build = Path(opts.build).resolve()
    db_path = build / "compile_commands.json"
    try:
        db = json.loads(db_path.read_text())
    except (OSError, ValueError) as err:
        sys.exit("clang-tidy: cannot read the compile database %s: %s" % (db_path, err))
    pattern = re.compile(opts.file_regex)
    # A source compiled into two targets (the firmware and its no-malloc twin) appears twice;
    # clang-tidy checks a file with the first command the database has for it.
    entries, seen = [], set()
    for e in db:
        if pattern.search(e["file"]) and e["file"] not in seen:
            seen.add(e["file"])
            entries.append(e)
    if not entries:
        sys.exit("clang-tidy: no translation unit of %s matches %s" % (db_path, opts.file_regex))

    root = Path(__file__).resolve().parent.parent
    base_digest = hashlib.sha256(
        (tool_version(opts.tool) + "\0" + " ".join(EXTRA_ARGS) + "\0" +
         repo_config_digest(root)).encode()).hexdigest()
    places = Places(build, root)
    cache = cache_dir()
    if cache is not None:
        try:
            cache.mkdir(parents=True, exist_ok=True)
            prune(cache)
        except OSError as err:
            print("clang-tidy: no result cache (%s: %s); checking every unit" % (cache, err))
            cache = None

    hits, failures, log = 0, [], []
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, opts.j)) as pool:
        futures = [pool.submit(check_unit, e, build, opts.tool, base_digest, cache, places)
                   for e in entries]
        for fut in concurrent.futures.as_completed(futures):
            name, hit, output, seconds = fut.result()
            hits += hit
            if output:
                failures.append((name, output))
            log.append("%s: %s\n%s" % (
                name, "clean from the cache" if hit else "checked in %.1f s" % seconds, output))
    if opts.log:
        tmp = Path(opts.log + ".tmp")
        tmp.write_text("\n".join(sorted(log)))
        tmp.replace(opts.log)
    for name, output in sorted(failures):
        print("== %s\n%s" % (name, output))
    summary = "%d translation units, %d checked, %d clean from the cache" % (
        len(entries), len(entries) - hits, hits)
    if failures:
        print("clang-tidy: findings in %d of %s" % (len(failures), summary), file=sys.stderr)
        return 1
    print("clang-tidy: clean (%s)" % summary)
    return 0


if __name__ == "__main__":
    sys.exit(main())
