#!/usr/bin/env python3
"""Worst-case stack of a Cortex-M image from -fstack-usage and its call graph.

Frames: the compiler's figure (-fstack-usage, read from the -fcallgraph-info=su files of
the build, keyed by assembler name) for every function compiled in this build; for library
functions (newlib, libgcc) the prologue of the linked code (push/stmdb/vpush/vstmdb/sub sp),
summed over the function, which can only over-estimate.
Call graph: every bl/blx/b to another function in the disassembly of the linked image, so
inlining and --gc-sections are accounted for exactly. Indirect calls have no static target:
the only ones allowed are the start-up code's calls of the .preinit_array/.init_array
entries (resolved from those sections) and those declared with --indirect; any other one
fails the check, as does recursion
(a cycle in the graph: DESIGN.md forbids it in firmware) and a dynamically sized frame.
Entry points: the vector table. The bound for the image is the reset path plus one
exception: the extended (FP) exception frame of 26 words and alignment (108 bytes) and the
deepest handler; handlers here never return and never nest (they report and exit).

Usage: check_stack.py --elf IMG --build-dir DIR --objdump TOOL --budget BYTES [--json OUT]
"""
import argparse
import bisect
import json
import pathlib
import re
import subprocess
import sys

EXCEPTION_FRAME_BYTES = 108
INSN = re.compile(r"^\s*([0-9a-f]+):\s+(\S+)\s*(.*)$")
FUNC = re.compile(r"^([0-9a-f]+) <(.+)>:$")
TARGET = re.compile(r"^([0-9a-f]+) <")
REGLIST = re.compile(r"\{([^}]*)\}")
CI_NODE = re.compile(r'node: \{ title: "([^"]+)" label: "([^"]*)"')
CI_SIZE = re.compile(r"\\n(\d+) bytes \(([a-z,]+)\)")


def strip_templates(name):
    while re.search(r"<[^<>]*>", name):
        name = re.sub(r"<[^<>]*>", "\0", name)
    return name.replace("\0", "<>")


def count_regs(text):
    m = REGLIST.search(text)
    if not m:
        return 0
    n = 0
    for part in m.group(1).split(","):
        part = part.strip()
        if "-" in part:
            a, b = part.split("-")
            n += int(b[1:]) - int(a[1:]) + 1
        elif part:
            n += 1
    return n


def parse_disassembly(text):
    funcs = {}  # name -> {"addr", "frame", "calls": set, "indirect": [addr], "dynamic": bool}
    cur = None
    for line in text.splitlines():
        m = FUNC.match(line)
        if m:
            cur = funcs.setdefault(m.group(2), {"addr": int(m.group(1), 16), "frame": 0,
                                                "calls": set(), "targets": set(),
                                                "indirect": [],
                                                "dynamic": False})
            continue
        m = INSN.match(line)
        if not m or cur is None:
            continue
        addr, op, args = m.group(1), m.group(2), m.group(3)
        base = op.split(".")[0]
        if base == "push":
            cur["frame"] += 4 * count_regs(args)
        elif base == "stmdb" and args.startswith("sp!"):
            cur["frame"] += 4 * count_regs(args)
        elif base in ("vpush", "vstmdb") and (base == "vpush" or args.startswith("sp!")):
            regs = count_regs(args)
            cur["frame"] += (8 if "d" in REGLIST.search(args).group(1) else 4) * regs
        elif base in ("sub", "subw") and re.match(r"sp, (sp, )?#", args):
            cur["frame"] += int(re.search(r"#(\d+)", args).group(1))
        elif base in ("sub", "subw") and re.match(r"sp, (sp, )?r", args):
            cur["dynamic"] = True
        elif base in ("bl", "blx", "b") or re.match(r"^b(eq|ne|cs|cc|mi|pl|vs|vc|hi|ls|ge|lt|gt|le|hs|lo)$", base):
            t = TARGET.match(args)
            if t:
                cur["targets"].add((int(t.group(1), 16), base in ("bl", "blx")))
            elif base in ("blx",) and args.startswith("r"):
                cur["indirect"].append(addr)
        elif base == "bx" and not args.startswith("lr"):
            cur["indirect"].append(addr)
    # Branch targets by address (objdump may label an address with any symbol, even an
    # absolute one such as __stack_size): the function containing the target is the callee.
    starts = sorted((v["addr"], k) for k, v in funcs.items())
    addrs = [x for x, _ in starts]
    for name, f in funcs.items():
        for t, is_call in f["targets"]:
            i = bisect.bisect_right(addrs, t) - 1
            # A call, or a branch to another function or to this one's start (tail call),
            # is an edge; a branch inside the function is control flow.
            if i >= 0 and (starts[i][1] != name or is_call or t == f["addr"]):
                f["calls"].add(starts[i][1])
    return funcs


def is_compiler_id(path):
    return any(part.startswith("CompilerId") for part in path.parts)


def compiler_frames(build_dir):
    frames = {}
    for ci in pathlib.Path(build_dir).rglob("*.ci"):
        if is_compiler_id(ci):
            continue  # CMake's compiler-identification program has a main() of its own
        for m in CI_NODE.finditer(ci.read_text(errors="replace")):
            s = CI_SIZE.search(m.group(2))
            if s:
                name = m.group(1).split(":")[-1]
                size, kind = int(s.group(1)), s.group(2)
                old = frames.get(name, (0, "static"))
                frames[name] = (max(size, old[0]), kind if size >= old[0] else old[1])
    return frames


def objects_without_call_graph(build_dir):
    """The C++ objects of the build (compiled with -fcallgraph-info=su) whose .ci file is
    missing; CMake's compiler-identification objects are not part of any image."""
    missing = []
    for pattern in ("*.cpp.obj", "*.cpp.o"):
        for o in pathlib.Path(build_dir).rglob(pattern):
            if is_compiler_id(o):
                continue
            if not o.with_suffix(".ci").exists():
                missing.append(o)
    return sorted(missing)


def section_words(objdump, elf, section):
    out = subprocess.run([objdump, "-s", "-j", section, elf], capture_output=True, text=True)
    words = []
    for line in out.stdout.splitlines():
        m = re.match(r"^ ([0-9a-f]{4,8}) ((?:[0-9a-f]{2,8} ?){1,4})", line)
        if m:
            for w in m.group(2).split():
                if len(w) == 8:
                    words.append(int.from_bytes(bytes.fromhex(w), "little"))
    return words


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--elf", required=True)
    ap.add_argument("--build-dir", required=True)
    ap.add_argument("--objdump", default="arm-none-eabi-objdump")
    ap.add_argument("--budget", type=int, required=True, help="reserved stack, bytes")
    ap.add_argument("--indirect", action="append", default=[], metavar="FUNC=REGEX",
                    help="declare the targets of FUNC's indirect calls: every function whose "
                         "name matches REGEX (e.g. a test runner's registered tests)")
    ap.add_argument("--report", default="",
                    help="also print the bound of every function whose assembler name matches "
                         "this regex (the node and law entry points when not inlined)")
    ap.add_argument("--cxxfilt", default="arm-none-eabi-c++filt")
    ap.add_argument("--json")
    a = ap.parse_args()
    declared = dict(x.split("=", 1) for x in a.indirect)

    dis = subprocess.run([a.objdump, "-d", "--no-show-raw-insn", a.elf], capture_output=True,
                         text=True, check=True).stdout
    funcs = parse_disassembly(dis)
    by_addr = {v["addr"]: k for k, v in funcs.items()}
    cframes = compiler_frames(a.build_dir)
    errors = [f"{o}: no call-graph file {o.with_suffix('.ci').name} beside it; the frames of "
              "its functions would be guessed from prologues. Was the object restored by a "
              "compiler cache that does not keep -fcallgraph-info files (ccache < 4.10)? "
              "Rebuild without one (-DANTSM_CCACHE=OFF)"
              for o in objects_without_call_graph(a.build_dir)]
    init_targets = [by_addr.get(w & ~1) for w in section_words(a.objdump, a.elf, ".preinit_array")
                    + section_words(a.objdump, a.elf, ".init_array")]
    for name, f in funcs.items():
        if name in cframes:
            f["frame_source"] = "compiler"
            if cframes[name][1] not in ("static", "dynamic,bounded"):
                errors.append(f"{name}: frame is dynamically sized ({cframes[name][1]})")
            f["frame"] = cframes[name][0]
        else:
            f["frame_source"] = "prologue"
        if f["dynamic"]:
            errors.append(f"{name}: stack pointer moved by a register (alloca/VLA)")
        if f["indirect"]:
            if name == "antsm_reset_c" and all(init_targets):
                f["calls"].update(init_targets)
            elif name in declared:
                f["calls"].update(n for n in funcs if re.search(declared[name], n))
            else:
                errors.append(f"{name}: indirect call at 0x{f['indirect'][0]} has no static target")

    vectors = section_words(a.objdump, a.elf, ".vectors")
    entries = sorted({by_addr.get(w & ~1) for w in vectors[1:] if w} - {None})
    if "Reset_Handler" not in entries:
        errors.append(f"no Reset_Handler in the vector table (entries: {entries})")

    memo, on_path = {}, []

    def worst(name):
        if name in memo:
            return memo[name]
        if name in on_path:
            cycle = on_path[on_path.index(name):] + [name]
            errors.append("recursion (firmware forbids it): " + " -> ".join(cycle))
            return 0, [name]
        f = funcs.get(name)
        if f is None:
            errors.append(f"call to {name}, which is not in the image's disassembly")
            memo[name] = (0, [name])
            return memo[name]
        on_path.append(name)
        best, path = 0, []
        for c in sorted(f["calls"]):
            d, p = worst(c)
            if d > best:
                best, path = d, p
        on_path.pop()
        memo[name] = (f["frame"] + best, [name] + path)
        return memo[name]

    results = {e: worst(e) for e in entries}
    thread = results.get("Reset_Handler", (0, []))
    handlers = [(d, p) for e, (d, p) in results.items() if e != "Reset_Handler"]
    handler = max(handlers, default=(0, []))
    total = thread[0] + EXCEPTION_FRAME_BYTES + handler[0]
    main_bound = worst("main")[0] if "main" in funcs else 0

    def short(n):
        return n if len(n) < 70 else n[:67] + "..."

    print(f"stack: {a.elf}")
    for e, (d, p) in sorted(results.items(), key=lambda kv: -kv[1][0]):
        print(f"  entry {e:<28} {d:6d} B")
    print(f"  main (part of Reset_Handler)      {main_bound:6d} B")
    reported = {}
    if a.report:
        names = sorted(n for n in funcs if re.search(a.report, n))
        demangled = subprocess.run([a.cxxfilt], input="\n".join(names), capture_output=True,
                                   text=True).stdout.splitlines() if names else []
        for n, d in zip(names, demangled):
            reported[d] = worst(n)[0]
        for d, b in sorted(reported.items(), key=lambda kv: -kv[1]):
            print(f"  function {short(strip_templates(d)):<60} {b:6d} B")
    print("  deepest path from Reset_Handler:")
    for n in thread[1]:
        f = funcs.get(n, {"frame": 0, "frame_source": "?"})
        print(f"    {f['frame']:5d} B ({f['frame_source']:8s}) {short(n)}")
    compiled = sum(1 for f in funcs.values() if f["frame_source"] == "compiler")
    print(f"  frames: {compiled} from -fstack-usage, {len(funcs) - compiled} from prologues")
    print(f"  bound: reset path {thread[0]} + exception frame {EXCEPTION_FRAME_BYTES} + "
          f"deepest handler {handler[0]} = {total} B; reserved {a.budget} B")
    if total > a.budget:
        errors.append(f"worst-case stack {total} B exceeds the reserved {a.budget} B")
    if a.json:
        pathlib.Path(a.json).write_text(json.dumps({
            "elf": a.elf, "entries": {e: d for e, (d, _) in results.items()},
            "main": main_bound, "functions": reported, "total": total, "budget": a.budget,
            "path": thread[1], "errors": errors}, indent=1))
    for e in sorted(set(errors)):
        print(f"  ERROR: {e}", file=sys.stderr)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
