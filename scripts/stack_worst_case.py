#!/usr/bin/env python3
"""Worst-case stack depth of a firmware image, from GCC's call graph.

  scripts/stack_worst_case.py ELF --ci DIR [--ci DIR...] --root REGEX [--root REGEX...] [--max BYTES]

Reads every .ci file under each DIR (GCC -fcallgraph-info=su: frame sizes and
call edges per function), adds the functions the compiler did not see
(newlib, libgcc) from the ELF's disassembly (push/stmdb/vpush/sub sp in the
prologue, bl/b.w targets as calls), and prints, for the first function whose
name matches each REGEX, the deepest path as `regex,bytes,path` (bytes is
`inlined` when no function matches: the compiler folded it into its caller;
with --max that fails, since the budget would be checked on nothing).
Fails (exit 1) on recursion, an indirect call, or a dynamic frame:
then no static bound exists and the report must not claim one.
"""
import argparse
import os
import re
import subprocess
import sys

NODE = re.compile(r'node: \{ title: "([^"]+)" label: "([^"]*)"')
EDGE = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
FRAME = re.compile(r'\\n(\d+) bytes \((static|dynamic|dynamic,bounded)\)')


def symbol(title):
    """The ELF symbol of a call-graph node: internal functions are titled
    `file:symbol` (mangled names contain no colon)."""
    return title.rsplit(":", 1)[-1]


def read_call_graph(ci_dirs):
    frames, edges = {}, {}
    for base, _, files in (w for d in ci_dirs for w in os.walk(d)):
        for f in files:
            if not f.endswith(".ci"):
                continue
            text = open(os.path.join(base, f), encoding="utf-8", errors="replace").read()
            for title, label in NODE.findall(text):
                m = FRAME.search(label)
                if m:
                    if m.group(2) != "static":
                        sys.exit(f"stack: {title} has a {m.group(2)} frame: no static bound")
                    frames[symbol(title)] = int(m.group(1))
            for src, dst in EDGE.findall(text):
                edges.setdefault(symbol(src), set()).add(symbol(dst))
    return frames, edges


def demangle(symbols):
    out = subprocess.run(["arm-none-eabi-c++filt"], input="\n".join(symbols), check=True,
                         capture_output=True, text=True).stdout.splitlines()
    return dict(zip(symbols, out))


PUSH = re.compile(r"\b(?:push|stmdb\s+sp!,)\s*\{([^}]*)\}")
VPUSH = re.compile(r"\bvpush\s*\{([^}]*)\}")
SUBSP = re.compile(r"\bsub[w]?(?:\.w)?\s+sp,\s*(?:sp,\s*)?#(\d+)")
PREDEC = re.compile(r"\bstr[d]?(?:\.w)?\s+[^\[]*\[sp, #-(\d+)\]!")
# Calls, tail calls and conditional branches into another function (libgcc's
# assembly also jumps into the middle of its neighbours).
CALL = re.compile(r"\bb(?:l|[a-z]{2})?(?:\.[nw])?\s+[0-9a-f]+ <([^>+]+)(?:\+0x[0-9a-f]+)?>")


def count_regs(regs):
    n = 0
    for part in regs.split(","):
        part = part.strip()
        if "-" in part:
            a, b = part.split("-")
            n += int(b[1:]) - int(a[1:]) + 1
        elif part:
            n += 1
    return n


def read_disassembly(elf):
    """Frame size and direct calls of every function in the ELF, from objdump."""
    out = subprocess.run(["arm-none-eabi-objdump", "-d", "--no-show-raw-insn", elf],
                         check=True, capture_output=True, text=True).stdout
    frames, edges, current = {}, {}, None
    for line in out.splitlines():
        m = re.match(r"^[0-9a-f]+ <([^>]+)>:$", line)
        if m:
            current = m.group(1)
            frames[current] = 0
            edges[current] = set()
            continue
        if current is None:
            continue
        if m := PUSH.search(line):
            frames[current] += 4 * count_regs(m.group(1))
        elif m := VPUSH.search(line):
            regs = m.group(1)
            frames[current] += (4 if "s" in regs else 8) * count_regs(regs)
        elif m := SUBSP.search(line):
            frames[current] += int(m.group(1))
        elif m := PREDEC.search(line):
            frames[current] += int(m.group(1))
        if m := CALL.search(line):
            if m.group(1) != current:
                edges[current].add(m.group(1))
    return frames, edges


def worst(fn, frames, edges, asm_frames, asm_edges, stack, memo):
    if fn in memo:
        return memo[fn]
    if fn in stack:
        sys.exit("stack: recursion through " + " -> ".join(stack + [fn]))
    if fn == "__indirect_call":
        # The only indirect calls allowed: the startup code's static constructors.
        if not stack or stack[-1] != "reset_handler":
            sys.exit("stack: an indirect call in " + " -> ".join(stack) + ": no static bound")
        own, callees = 0, {f for f in frames if f.startswith("_GLOBAL__sub_I_")}
    elif fn in frames:
        # The compiler's edges, plus library calls it emitted late (soft-float
        # helpers like __aeabi_dadd), which only the disassembly shows.
        own, callees = frames[fn], edges.get(fn, set()) | asm_edges.get(fn, set())
    elif fn in asm_frames:  # library code: its frame and calls from the disassembly
        own, callees = asm_frames[fn], asm_edges.get(fn, set())
    else:
        own, callees = 0, set()  # not linked (inlined builtin, or removed by --gc-sections)
    best, path = 0, []
    for c in sorted(callees):
        d, p = worst(c, frames, edges, asm_frames, asm_edges, stack + [fn], memo)
        if d > best:
            best, path = d, p
    memo[fn] = (own + best, [(fn, own)] + path)
    return memo[fn]


def analyse(elf, ci_dirs, roots):
    """[(root, bytes or None, path text)] for each root regex."""
    frames, edges = read_call_graph(ci_dirs)
    if not frames:
        sys.exit(f"stack: no .ci files under {' '.join(ci_dirs)} (built with -fcallgraph-info=su?)")
    asm_frames, asm_edges = read_disassembly(elf)
    names = demangle(sorted(set(frames) | set(asm_frames)))
    results = []
    for root in roots:
        matches = sorted(t for t in frames if re.search(root, names.get(t, t)) or re.search(root, t))
        if not matches:
            results.append((root, None, "inlined into its caller"))
            continue
        depth, path = max((worst(t, frames, edges, asm_frames, asm_edges, [], {}) for t in matches),
                          key=lambda r: r[0])
        shown = " > ".join(f"{short(names.get(f, f))}:{b}" for f, b in path if b > 0)
        results.append((root, depth, shown))
    return results


def short(name):
    """A demangled name without its template arguments and parameters, for the path."""
    out, depth = "", 0
    for ch in name:
        depth += ch in "<("
        if depth == 0:
            out += ch
        depth -= ch in ">)"
    words = [w for w in out.split() if w not in ("const", "volatile", "noexcept", "&", "&&")]
    return words[-1] if words else name


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("elf")
    ap.add_argument("--ci", action="append", required=True)
    ap.add_argument("--root", action="append", required=True)
    ap.add_argument("--max", type=int, help="fail (exit 1) if a root's worst case exceeds this many bytes")
    args = ap.parse_args()
    over = False
    for root, depth, path in analyse(args.elf, args.ci, args.root):
        print(f"{root},{'inlined' if depth is None else depth},{path}")
        if args.max is not None and depth is not None and depth > args.max:
            print(f"stack: {root} needs {depth} B, over the budget of {args.max} B", file=sys.stderr)
            over = True
        # A budget checked on nothing is no check: e.g. the .ci files missing
        # (ccache restores the object, not -fcallgraph-info's output).
        if args.max is not None and depth is None:
            print(f"stack: no function matches {root} in the .ci files of {', '.join(args.ci)}: no bound to check"
                  " (rebuild without ccache's cached objects for them)", file=sys.stderr)
            over = True
    sys.exit(1 if over else 0)


if __name__ == "__main__":
    main()
