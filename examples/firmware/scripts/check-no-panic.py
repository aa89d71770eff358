#!/usr/bin/env python3
"""No panic path reaches the control tick: a call-graph check on the linked firmware ELF.

Usage: check-no-panic.py ELF [ROOT ...]   (default root: SysTick)

Why this proves it for every input, finite or not: a panic in Rust is a call. Whatever
the input values (NaN, +-inf, huge, subnormal), the CPU can only execute instructions
of functions that are reachable in the static call graph from the handler; if the
panic handler (`rust_begin_unwind`, which every `core::panicking::*` path ends in) is
not among them, no input can make the tick panic. The check is on the final,
LTO-optimised machine code, so it sees exactly what ships, including code from
poise, poise-saddle, poise-zmp, poise-ik, nalgebra, libm and compiler-builtins.

The graph is built from `llvm-objdump -d`: every direct branch (`bl`, `blx #imm`,
`b`/`b.w`/`bcc.w` whose target lies in another function, i.e. a tail call) is an edge.
An indirect branch (`blx rN`, `bx rN` other than `bx lr`, a load into pc) could go
anywhere, so one in a reachable function fails the check unless its function is listed
in ALLOWED_INDIRECT with a reason. `udf` (a trap: HardFault, not a panic) in
reachable code is reported too and also fails the check.

It also prints the worst-case stack depth from each root: the largest sum of frame
sizes along any call path (the graph must be acyclic). A function's frame is the sum
of every push/stmdb, vpush and `sub sp, #imm` in it — an upper bound (a shrink-wrapped
function that pushes on two paths is counted twice).

Exit status: 0 proven, 1 a panic/indirect/trap path is reachable, 2 usage/tool error.
"""

import os
import re
import subprocess
import sys

PANIC_SINKS = ("rust_begin_unwind",)
# Functions whose indirect branch is known and harmless: (name fragment, reason).
ALLOWED_INDIRECT = ()

HEADER = re.compile(r"^([0-9a-f]+) <(.+)>:$")
INSN = re.compile(r"^\s*([0-9a-f]+):\s+(\S+)\s*(.*)$")
TARGET = re.compile(r"0x([0-9a-f]+)\s+<")
REGS = re.compile(r"\{([^}]*)\}")


def tools_dir():
    sysroot = subprocess.run(["rustc", "--print", "sysroot"], capture_output=True,
                             text=True, check=True).stdout.strip()
    host = re.search(r"host: (\S+)", subprocess.run(
        ["rustc", "-vV"], capture_output=True, text=True, check=True).stdout).group(1)
    return os.path.join(sysroot, "lib", "rustlib", host, "bin")


def objdump(elf):
    exe = os.path.join(tools_dir(), "llvm-objdump")
    if not os.path.exists(exe):
        exe = "llvm-objdump"
    return subprocess.run([exe, "-d", "-C", "--no-show-raw-insn", elf],
                          capture_output=True, text=True, check=True).stdout


def symbol_sizes(elf):
    """Start address -> size of every function symbol: bytes past a function's size are
    alignment padding that objdump still decodes (and could misread as a branch)."""
    exe = os.path.join(tools_dir(), "llvm-nm")
    if not os.path.exists(exe):
        exe = "llvm-nm"
    out = subprocess.run([exe, "-S", "--defined-only", elf], capture_output=True,
                         text=True, check=True).stdout
    sizes = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) >= 4 and parts[2] in ("t", "T"):
            sizes[int(parts[0], 16) & ~1] = int(parts[1], 16)
    return sizes


def count_regs(operands):
    m = REGS.search(operands)
    if not m:
        return 0
    n = 0
    for part in m.group(1).split(","):
        part = part.strip()
        if "-" in part:
            a, b = part.split("-")
            n += int(b.strip()[1:]) - int(a.strip()[1:]) + 1
        elif part:
            n += 1
    return n


def frame_bytes(mnemonic, operands):
    """Stack bytes a prologue instruction reserves (0 if it is not one)."""
    if mnemonic in ("push", "push.w") or (mnemonic.startswith("stmdb") and operands.startswith("sp!")):
        return 4 * count_regs(operands)
    if mnemonic.startswith("vpush") or (mnemonic.startswith("vstmdb") and operands.startswith("sp!")):
        regs = count_regs(operands)
        return (8 if "d" in REGS.search(operands).group(1) else 4) * regs
    if mnemonic in ("sub", "sub.w", "subw") and operands.startswith("sp, sp, #"):
        return int(operands.split("#")[1].split()[0], 0)
    if mnemonic in ("sub", "sub.w") and re.match(r"sp, #", operands):
        return int(operands.split("#")[1].split()[0], 0)
    return None if mnemonic in ("sub", "sub.w") and operands.startswith("sp, sp, r") else 0


def parse(text, sizes=None):
    funcs = {}  # start -> dict(name, insns)
    cur = None
    for line in text.splitlines():
        h = HEADER.match(line)
        if h:
            cur = {"name": h.group(2), "start": int(h.group(1), 16), "insns": []}
            funcs[cur["start"]] = cur
            continue
        m = INSN.match(line)
        if m and cur is not None:
            addr = int(m.group(1), 16)
            size = (sizes or {}).get(cur["start"])
            if size is None or addr < cur["start"] + size:
                cur["insns"].append((addr, m.group(2), m.group(3)))
    # Drop local labels that objdump prints as headers inside a function ($t/$d
    # mapping symbols do not appear with -d; __stext-style aliases might).
    starts = sorted(funcs)
    return funcs, starts


def owner(starts, addr):
    lo, hi = 0, len(starts) - 1
    best = None
    while lo <= hi:
        mid = (lo + hi) // 2
        if starts[mid] <= addr:
            best = starts[mid]
            lo = mid + 1
        else:
            hi = mid - 1
    return best


def build(funcs, starts):
    graph, indirect, traps, frames, dynamic = {}, {}, {}, {}, set()
    for start, f in funcs.items():
        edges, ind, trap, frame = set(), [], [], 0
        for addr, mn, ops in f["insns"]:
            base = mn.split(".")[0]
            if mn == ".word" or mn == ".short" or mn == ".byte":
                continue
            fb = frame_bytes(mn, ops)
            if fb is None:
                dynamic.add(start)
            else:
                frame += fb
            if base == "udf":
                trap.append(addr)
            t = TARGET.search(ops)
            is_branch = base in ("bl", "blx", "b", "cbz", "cbnz") or re.match(r"^b(eq|ne|cs|hs|cc|lo|mi|pl|vs|vc|hi|ls|ge|lt|gt|le|al)$", base)
            if is_branch and t:
                target = owner(starts, int(t.group(1), 16))
                if target is not None and (target != start or base in ("bl", "blx")):
                    edges.add(target)
            elif base == "blx" or (base == "bx" and ops.strip() != "lr"):
                ind.append((addr, mn, ops))
            elif re.match(r"^(ldr|mov|add|pop|ldm)", base) and re.match(r"^pc\b", ops):
                ind.append((addr, mn, ops))
        edges.discard(start)
        graph[start], indirect[start], traps[start], frames[start] = edges, ind, trap, frame
    return graph, indirect, traps, frames, dynamic


def reach(graph, roots):
    seen, stack = set(), list(roots)
    while stack:
        n = stack.pop()
        if n in seen:
            continue
        seen.add(n)
        stack.extend(graph.get(n, ()))
    return seen


def path_to(graph, root, goal):
    prev, stack = {root: None}, [root]
    while stack:
        n = stack.pop(0)
        if n == goal:
            out = []
            while n is not None:
                out.append(n)
                n = prev[n]
            return out[::-1]
        for m in graph.get(n, ()):
            if m not in prev:
                prev[m] = n
                stack.append(m)
    return []


def worst_stack(graph, frames, root):
    memo, onstack = {}, set()

    def depth(n):
        if n in memo:
            return memo[n]
        if n in onstack:
            raise RecursionError(n)
        onstack.add(n)
        d = frames.get(n, 0) + max((depth(m) for m in graph.get(n, ())), default=0)
        onstack.discard(n)
        memo[n] = d
        return d

    return depth(root)


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    elf = sys.argv[1]
    root_names = sys.argv[2:] or ["SysTick"]
    funcs, starts = parse(objdump(elf), symbol_sizes(elf))
    by_name = {f["name"]: s for s, f in funcs.items()}
    graph, indirect, traps, frames, dynamic = build(funcs, starts)
    sinks = {s for s, f in funcs.items() if any(k in f["name"] for k in PANIC_SINKS)}
    if not sinks:
        print("error: no panic handler (rust_begin_unwind) in the ELF; wrong file?")
        return 2
    panicky = {s for s in funcs if reach(graph, [s]) & sinks}
    print(f"{len(funcs)} functions; {len(panicky)} can reach the panic handler")
    ok = True
    for rn in root_names:
        root = by_name.get(rn)
        if root is None:
            print(f"error: root {rn} not found")
            return 2
        live = reach(graph, [root])
        bad = live & sinks
        ind = [(s, i) for s in live for i in indirect[s]
               if not any(a in funcs[s]["name"] for a, _ in ALLOWED_INDIRECT)]
        trp = [(s, a) for s in live for a in traps[s]]
        dyn = [s for s in live if s in dynamic]
        print(f"\nroot {rn}: {len(live)} reachable functions, "
              f"{sum(len(funcs[s]['insns']) for s in live)} instructions")
        for s in sorted(live, key=lambda s: funcs[s]["name"]):
            print(f"    {funcs[s]['name']}  (frame {frames[s]} B)")
        if bad:
            ok = False
            for b in bad:
                print("  PANIC PATH: " + " -> ".join(funcs[n]["name"] for n in path_to(graph, root, b)))
        for s, (addr, mn, ops) in ind:
            ok = False
            print(f"  INDIRECT BRANCH in {funcs[s]['name']} at {addr:#x}: {mn} {ops}")
        for s, a in trp:
            ok = False
            print(f"  TRAP (udf) in {funcs[s]['name']} at {a:#x}")
        try:
            if dyn:
                print("  stack: unknown (dynamic sp adjustment in "
                      + ", ".join(funcs[s]["name"] for s in dyn) + ")")
            else:
                print(f"  worst-case stack depth from {rn}: {worst_stack(graph, frames, root)} bytes"
                      " (+32 B hardware exception frame, +72 B with lazy FPU state)")
        except RecursionError as e:
            print(f"  stack: recursion through {funcs[e.args[0]]['name']}")
        if not bad:
            print(f"  OK: the panic handler is not reachable from {rn}")
    if not ok:
        print("\nFAILED")
        return 1
    print("\nproven: no panic path (and no indirect branch or trap) is reachable from "
          + ", ".join(root_names))
    return 0


if __name__ == "__main__":
    sys.exit(main())
