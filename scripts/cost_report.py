#!/usr/bin/env python3
"""Writes bench/results/embedded-cost.{md,csv} from the fw_cost images that
scripts/cost_report.sh built in build/m4 and build/m3. Fails if an image
fails, or if the stack measured by painting exceeds the static worst case."""
import os
import platform
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import stack_worst_case  # noqa: E402

SHIFT = 8  # -icount: one instruction = 2^8 ns; SysTick ticks every 40 ns (25 MHz)
CPUS = {"m4": ("cortex-m4", "mps2-an386"), "m3": ("cortex-m3", "mps2-an385")}
KINDS = ("float", "fixed")
FLASH_SECTIONS = (".vectors", ".text", ".ARM.exidx", ".preinit_array", ".init_array", ".fini_array")
# Modes the report must show, as (label, mode, verdicts that count).
MODES = (("nominal", "nominal", ("good",)), ("bridging", "bridging", ("missing",)),
         ("fallback", "fallback", ("missing",)), ("safe stop", "safe_stop", ("missing",)),
         ("refused: non-finite", None, ("non_finite",)), ("refused: out of range", None, ("out_of_range",)),
         ("refused: stale", None, ("stale",)))
MACS = 4416 + 4672 + 4  # actor + VE + LQR fallback, every step


def run(argv, **kw):
    return subprocess.run(argv, check=True, capture_output=True, text=True, **kw).stdout


def sections(elf):
    out = {}
    for line in run(["arm-none-eabi-size", "-A", elf]).splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[0].startswith("."):
            out[parts[0]] = int(parts[1])
    return out


def flash_bytes(sec):
    """Flash an image occupies: its flash sections and .data's load image."""
    return sum(sec.get(s, 0) for s in FLASH_SECTIONS) + sec.get(".data", 0)


def flash_without_weights_and_harness(elf):
    """(flash bytes of the runtime, fault logic, networks' code and loader --
    issue 11's goal -- , flash total) of one fw_cost image."""
    total = flash_bytes(sections(elf))
    parts = flash_parts(elf, total)
    return total - parts.get("weights", 0) - parts.get("harness", 0), total


def weights(elf):
    """(flash bytes of the blob arrays, RAM bytes of the network objects bound
    to the blob -- weight pointers, Q-formats, normalisation; the weights
    themselves are read in place from flash --, RAM bytes of the measurement harness)."""
    flash = ram = harness = 0
    for line in run(["arm-none-eabi-nm", "-S", "-C", elf]).splitlines():
        parts = line.split(maxsplit=3)
        if len(parts) != 4:
            continue
        size, kind, name = int(parts[1], 16), parts[2], parts[3]
        if re.fullmatch(r"blob_trained_(float|fixed)", name):
            flash += size
        elif name.endswith("::nets") and kind in "bBdD":
            ram += size
        elif name.endswith("::spans") and kind in "bBdD":
            harness += size
    return flash, ram, harness


# Flash by part, first match wins (demangled names). "harness" is fw_cost.cpp's
# measurement code and its tables; "loader" validates the blob and copies the
# weights; "runtime" is the control step with its networks' code and set-up.
PARTS = (("weights", r"^blob_trained_(float|fixed)$"),
         ("harness", r"^main$|^\(anonymous namespace\)::(write_kv|kScript|make_sample|run|measure_baseline|spans)\b|"
                     r"^CSWTCH|^mps2::write"),
         ("static init of the network objects", r"^_GLOBAL__sub_I_"),
         ("startup", r"^vector_table$|^reset_handler$|fault_handler|^_init$|^_fini$|^mps2::"),
         ("loader", r"load_networks|^imbrt::blob::|validate_blob|find_network|commit_network|commit_layer|check_layer|"
                    r"kCrc32NibbleTable|crc32|load_cartpole|load_network"),
         ("runtime", r"configure_runtime|imbrt::|Eigen::"),
         ("C library and libgcc", r"."))
RAM_START = 0x20000000


def part_of(name):
    return next(p for p, rx in PARTS if re.search(rx, name))


def text_words(elf):
    """{address: 32-bit little-endian word} of the aligned words in .text."""
    out = {}
    for line in run(["arm-none-eabi-objdump", "-s", "-j", ".text", elf]).splitlines():
        m = re.match(r"^ ([0-9a-f]{4,8}) ((?:[0-9a-f]{1,8} ){1,4})", line + " ")
        if not m:
            continue
        base = int(m.group(1), 16)
        for i, word in enumerate(m.group(2).split()):
            if len(word) == 8 and (base + 4 * i) % 4 == 0:
                out[base + 4 * i] = int.from_bytes(bytes.fromhex(word), "little")
    return out


def flash_parts(elf, flash_bytes):
    """Bytes of flash per part: every byte in a sized symbol counted once
    (libgcc's aliases overlap), .data's load image by its RAM symbols. Bytes
    between symbols (string literals, alignment) go to the part of the code
    whose literal pools point into them, when that part is one; the rest is
    "unattributed"."""
    syms = []
    for line in run(["arm-none-eabi-nm", "-S", "-C", "-n", elf]).splitlines():
        parts = line.split(maxsplit=3)
        if len(parts) == 4 and parts[2] in "tTwWrRvVdD":
            addr, size, kind, name = int(parts[0], 16), int(parts[1], 16), parts[2], parts[3]
            if addr < RAM_START or kind in "dD":
                syms.append((addr, size, name))
    out, end, gaps, flash_syms = {}, 0, [], []
    for addr, size, name in sorted(syms, key=lambda x: (x[0], -x[1])):
        covered = max(0, min(addr + size, end) - addr) if addr < RAM_START else 0
        out[part_of(name)] = out.get(part_of(name), 0) + size - covered
        if addr < RAM_START:
            if end and addr > end:
                gaps.append((end, addr))
            flash_syms.append((addr, size, name))
            end = max(end, addr + size)
    # A gap holds several literals: cut it at every address a literal pool
    # points to; each piece goes to the part of the code pointing at it.
    words = text_words(elf)
    for lo, hi in gaps:
        targets = sorted({v for v in words.values() if lo <= v < hi})
        for start, stop in zip(targets, targets[1:] + [hi]):
            # The blob's words are data: one may equal an address by chance.
            referrers = {part_of(name) for at, value in words.items() if value == start
                         for addr, size, name in flash_syms if addr <= at < addr + size} - {"weights"}
            if len(referrers) == 1:
                part = referrers.pop()
                out[part] = out.get(part, 0) + stop - start
    out["unattributed"] = flash_bytes - sum(out.values())
    return out


def largest_code(elf, count):
    """The `count` largest functions (demangled, template arguments cut; one
    name per address, the blob left out), bytes."""
    rows, seen = [], set()
    for line in run(["arm-none-eabi-nm", "-S", "-C", "--size-sort", "-r", elf]).splitlines():
        parts = line.split(maxsplit=3)
        if len(parts) == 4 and parts[2] in "tT" and parts[0] not in seen and not parts[3].startswith("blob_"):
            seen.add(parts[0])
            rows.append((stack_worst_case.short(parts[3].split(" [clone")[0]), int(parts[1], 16)))
    return rows[:count]


def instructions(ticks, baseline):
    return round((ticks - baseline) * 40 / 2 ** SHIFT)


def run_image(elf, machine, core):
    argv = ["qemu-system-arm", "-M", machine, "-cpu", core, "-icount", f"shift={SHIFT}",
            "-display", "none", "-monitor", "none", "-serial", "none", "-chardev", "stdio,id=semi",
            "-semihosting-config", "enable=on,target=native,chardev=semi", "-kernel", elf]
    proc = subprocess.run(argv, capture_output=True, text=True, timeout=600)
    if proc.returncode != 0 or "cost: ok" not in proc.stdout:
        sys.exit(f"cost: {elf} failed (exit {proc.returncode}):\n{proc.stdout}{proc.stderr}")
    head = dict(kv.split("=") for kv in re.search(r"^cost: (.*)$", proc.stdout, re.M).group(1).split())
    steps = {}
    for mode, verdict, count, lo, hi in re.findall(r"^step,(\w+),(\w+),(\d+),(\d+),(\d+)$", proc.stdout, re.M):
        steps[(mode, verdict)] = (int(count), int(lo), int(hi))
    return {k: int(v) for k, v in head.items()}, steps


def main():
    root = sys.argv[1]
    commit = run(["git", "-C", root, "rev-parse", "--short", "HEAD"]).strip()
    dirty = run(["git", "-C", root, "status", "--porcelain", "--untracked-files=no"]).strip()
    host_cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")),
                    platform.machine())
    qemu = run(["qemu-system-arm", "--version"]).split()[3]
    rows, images = [], []
    for cpu, (core, machine) in CPUS.items():
        for kind in KINDS:
            name = f"fw_cost_{kind}"
            elf = os.path.join(root, "build", cpu, "bin", f"{name}.elf")
            sec = sections(elf)
            flash = flash_bytes(sec)
            ram_static = sec.get(".data", 0) + sec.get(".bss", 0)
            w_flash, w_ram, h_ram = weights(elf)
            head, steps = run_image(elf, machine, core)
            objdir = os.path.join(root, "build", cpu, "targets", "mps2", "CMakeFiles")
            static = stack_worst_case.analyse(elf, [os.path.join(objdir, f"{name}.dir"),
                                                    os.path.join(objdir, "mps2_startup.dir")],
                                              ["^reset_handler$", "load_cartpole_networks", r"ControlStep<.*>::step"])
            worst = static[0][1]
            measured = max(head["stack_load"], head["stack_step"])
            if measured > worst:
                sys.exit(f"cost: {core} {kind}: stack measured {measured} B exceeds the static worst case {worst} B")
            img = dict(core=core, kind=kind, sec=sec, flash=flash, ram_static=ram_static, w_flash=w_flash,
                       w_ram=w_ram, h_ram=h_ram, largest=largest_code(elf, 6), head=head, steps=steps, static=static, measured=measured)
            img["parts"] = flash_parts(elf, flash)
            images.append(img)
            img["rows"] = []
            def add(metric, value, unit, core=core, kind=kind, img=img):
                rows.append((core, kind, metric, value, unit))
                img["rows"].append((core, kind, metric, value, unit))
            for s, v in sorted(sec.items()):
                add(f"section{s}", v, "bytes")
            add("flash_total", flash, "bytes")
            for part, size in img["parts"].items():
                add(f"flash_part[{part}]", size, "bytes")
            add("flash_excluding_weights_and_harness",
                flash - img["parts"].get("weights", 0) - img["parts"].get("harness", 0), "bytes")
            add("flash_weights", w_flash, "bytes")
            add("flash_excluding_weights", flash - w_flash, "bytes")
            add("ram_static_total", ram_static, "bytes")
            add("ram_network_objects", w_ram, "bytes")
            add("ram_static_excluding_network_objects", ram_static - w_ram, "bytes")
            add("ram_measurement_harness", h_ram, "bytes")
            add("stack_static_worst_case", worst, "bytes")
            add("stack_measured_load", head["stack_load"], "bytes")
            add("stack_measured_step", head["stack_step"], "bytes")
            add("ram_worst_case_excluding_harness", ram_static - h_ram + worst, "bytes")
            for label, mode, verdicts in MODES:
                for (m, v), (count, lo, hi) in sorted(steps.items()):
                    if v in verdicts and (mode is None or m == mode):
                        key = f"step_instructions[{m}/{v}]"
                        add(key + "_min", instructions(lo, head["baseline_ticks"]), "instructions")
                        add(key + "_max", instructions(hi, head["baseline_ticks"]), "instructions")
            # Over every (mode, verdict) pair reached, as scripts/step_spread.py checks it.
            counts = [instructions(c, head["baseline_ticks"]) for _, lo, hi in steps.values() for c in (lo, hi)]
            add("step_instructions_min", min(counts), "instructions")
            add("step_instructions_max", max(counts), "instructions")
            add("step_instructions_spread", max(counts) - min(counts), "instructions")
            add("step_macs", MACS, "MACs")
            add("step_instructions_per_mac", f"{max(counts) / MACS:.2f}", "instructions")
    write(root, rows, images, commit, dirty, host_cpu, qemu)


def write_atomic(path, text):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def write(root, rows, images, commit, dirty, host_cpu, qemu):
    out = os.path.join(root, "bench", "results")
    csv = "cpu,number_type,metric,value,unit\n" + "".join(f"{a},{b},{c},{d},{e}\n" for a, b, c, d, e in rows)
    write_atomic(os.path.join(out, "embedded-cost.csv"), csv)
    note = " (with uncommitted changes)" if dirty else ""
    md = [
        "# The embedded cost: size, stack and instructions per control step",
        "",
        f"Command: `scripts/cost_report.sh` (commit {commit}{note}); host CPU {host_cpu}; QEMU {qemu},",
        f"`-icount shift={SHIFT}` (exact, repeatable instruction counts; **instructions, not cycles**).",
        "Images: `targets/mps2/fw_cost.cpp`, one per number type, -O2, `toolchains/arm-none-eabi-cortex-m4.cmake`",
        "(mps2-an386, FPU) and `-cortex-m3.cmake` (mps2-an385, no FPU), the trained blob in flash",
        "(`tests/data/trained_cartpole.imb`, its Fixed16 twin quantised by `imb blob quantize`).",
        "Weights: flash = the blob array, which the networks read in place (`CartpoleNetworksInPlace`, blob format v2);",
        "RAM holds only the network objects bound to it: weight pointers, Q-formats and the normalisation.",
        "",
        "## Flash and RAM (bytes)",
        "",
        "| CPU | number type | .text | .rodata etc. in flash | .data | .bss | flash total | of it weights (blob) | flash without weights | static RAM | of it network objects | of it measurement harness | static RAM without networks or harness | worst-case RAM without harness (static + stack) |",
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for i in images:
        s = i["sec"]
        other = i["flash"] - s.get(".text", 0) - s.get(".data", 0)
        md.append(f"| {i['core']} | {i['kind']} | {s.get('.text', 0)} | {other} | {s.get('.data', 0)} | {s.get('.bss', 0)} "
                  f"| {i['flash']} | {i['w_flash']} | {i['flash'] - i['w_flash']} | {i['ram_static']} | {i['w_ram']} "
                  f"| {i['h_ram']} | {i['ram_static'] - i['w_ram'] - i['h_ram']} "
                  f"| {i['ram_static'] - i['h_ram'] + i['static'][0][1]} |")
    md += ["", "`.text` includes `.rodata` (one output section in `targets/mps2/mps2.ld`), so the blob is inside `.text`.",
           "Flash without weights still holds the loader and validator of the blob, newlib/libgcc helpers and the",
           "harness's semihosting output; the harness's RAM is the table of step counts by (mode, verdict).",
           "Worst-case RAM = static RAM (without the harness's table) + the static worst-case stack below;",
           "the goal (issue 11) is at most 4 KiB with the weights in flash.",
           "",
           "Flash by part (bytes; `scripts/cost_report.py` `PARTS`: each byte of a sized symbol once, by name):",
           "",
           "| CPU | number type | " + " | ".join(p for p, _ in PARTS) + " | unattributed | without weights or harness |",
           "|---|---|" + "---:|" * (len(PARTS) + 2)]
    for i in images:
        cells = [str(i["parts"].get(p, 0)) for p, _ in PARTS] + [str(i["parts"].get("unattributed", 0))]
        rest = i["flash"] - i["parts"].get("weights", 0) - i["parts"].get("harness", 0)
        md.append(f"| {i['core']} | {i['kind']} | " + " | ".join(cells) + f" | {rest} |")
    md += ["",
           "Largest functions (bytes of code):",
           ""]
    for i in images:
        md.append(f"- {i['core']} {i['kind']}: " + ", ".join(f"`{n}` {b}" for n, b in i["largest"]))
    md += [
           "",
           "## Stack (bytes)",
           "",
           "Static: `scripts/stack_worst_case.py` over GCC's `-fcallgraph-info=su` call graph (library functions from the",
           "disassembly), deepest path from `reset_handler`. Measured: the free RAM is painted at reset and the",
           "high-water mark read after loading the blob and, repainted, after the whole mode script. The report fails",
           "if a measured depth exceeds the static one.",
           "",
           "| CPU | number type | static worst case | measured: load | measured: control steps | deepest static path |",
           "|---|---|---:|---:|---:|---|"]
    for i in images:
        md.append(f"| {i['core']} | {i['kind']} | {i['static'][0][1]} | {i['head']['stack_load']} | {i['head']['stack_step']} "
                  f"| {i['static'][0][2]} |")
    md += ["", "## Instructions per control step, by mode", "",
           "One `ControlStep::step` (VE + validation + failsafe + actor + LQR fallback + actuator shaping, "
           f"{MACS:,} MACs), min–max over",
           "the steps of the scripted run in that mode (`fw_cost.cpp`: good samples, a NaN, an out-of-range and a",
           "stale sample, then a blackout through bridging, fallback and safe stop, then recovery). Measurement",
           "overhead (two SysTick reads) subtracted.",
           "",
           "| CPU | number type | " + " | ".join(l for l, _, _ in MODES) + " | spread (max − min, every pair) |",
           "|---|---|" + "---:|" * (len(MODES) + 1)]
    for i in images:
        cells = []
        for _, mode, verdicts in MODES:
            vals = [(instructions(lo, i["head"]["baseline_ticks"]), instructions(hi, i["head"]["baseline_ticks"]))
                    for (m, v), (_, lo, hi) in i["steps"].items() if v in verdicts and (mode is None or m == mode)]
            if not vals:
                cells.append("–")
                continue
            lo, hi = min(a for a, _ in vals), max(b for _, b in vals)
            cells.append(f"{lo}" if lo == hi else f"{lo}–{hi}")
        spread = next(v for _, _, m, v, _ in i["rows"] if m == "step_instructions_spread")
        md.append(f"| {i['core']} | {i['kind']} | " + " | ".join(cells) + f" | {spread} |")
    md += ["", "Every (mode, verdict) pair the script reached, with the step count: `embedded-cost.csv`", ""]
    write_atomic(os.path.join(out, "embedded-cost.md"), "\n".join(md))
    print("\n".join(md))


if __name__ == "__main__":
    main()
