"""Run the Cortex-M4F images under QEMU, compare them with the x86 float build, check the bounds.

Called by bench/embedded/run after the cross build. Standard library only (CI runs it with the
system python3). Steps:
  1. run predstop_fw_bench.elf under `qemu-system-arm -M mps2-an386 -icount shift=7`; SysTick
     counts the 25 MHz processor clock while every instruction advances virtual time by 128 ns,
     so a region of n instructions spans 3.2·n ± 1 ticks and n = round(ticks / 3.2) exactly; the
     counter-read overhead (the empty region) is subtracted. A 200-NOP block checks the ratio.
  2. build the same driver for the host (c++ -O2, float) and compare every output line.
  3. walk the call graph of the image from the core calls: no soft-double helper (__aeabi_d*,
     __aeabi_f2d …) and no double libm function may be reachable; the same walk from a function
     that does use double math (double_control.cpp) must find them (the check can fail).
  4. sizes of the minimal image (decoder + observer + predictive stop), per class through the
     call graph, and its painted-stack high-water mark; the drive-loop example's run.
  5. the default chain (predstop_fw_chain.elf, chain.cpp): each call of the chain per sample and
     phase, the whole chain per sample, its code size, checked against CHAIN_BOUNDS.
Writes results.json (and with --markdown, the embedded section of bench/RESULTS.md); exits 1
when a check fails, listing each failure.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import re
import shutil
import statistics
import struct
import subprocess
import sys
import tempfile
from fractions import Fraction
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
ICOUNT_SHIFT = 7
QEMU = ["qemu-system-arm", "-M", "mps2-an386", "-nographic", "-monitor", "none",
        "-semihosting-config", "enable=on,target=native",
        "-icount", f"shift={ICOUNT_SHIFT},align=off,sleep=off"]

CALLS = {0: "decoder.decode", 1: "tracking_observer.update", 2: "kalman_observer.update",
         3: "predictive_stop.step", 4: "pid.step"}
CATEGORIES = {
    "decoder.decode": {0: "good", 1: "flagged"},
    "tracking_observer.update": {0: "update", 1: "fault"},
    "kalman_observer.update": {0: "update", 1: "fault"},
    "predictive_stop.step": {2: "drive", 3: "drive_newton", 4: "fire", 5: "braking", 6: "fault"},
    "pid.step": {0: "step", 1: "fault"},
}

# Targets of the issue (instructions per call at -O2; bytes), and the regression bound CI holds
# them to. Time<float> (whole seconds + fraction, so that the float core keeps its sample period
# at any uptime) raised the stop's step from 324 to 571 instructions driving and 419 to 708
# firing, the observer's update from 97 to 124, the stack to 420 B and the image to 13.4 KB: the
# bounds below follow that measurement; making the instants cheaper is open work. The non-finite input/output guards of the core's hardening (every output checked, the
# observer's state saved to roll back a non-finite update) cost instructions the targets did not
# foresee: the CI bounds are the measured counts of the hardened core plus a small margin, and
# the targets are recorded as missed ("met": false) in results.json and RESULTS.md.
BOUNDS = [
    ("predictive_stop.step", "drive", 300, "driving, eq. 15 (ε = 0: the paper's predictor)", 600),
    ("predictive_stop.step", "fire", 400, "the firing sample", 740),
    # 141 measured once the update also skips a time that does not increase (NonIncreasingTime)
    ("tracking_observer.update", None, 60, "tracking observer update", 150),
    ("decoder.decode", None, 350, "decoder decode", 380),
]
# Recorded, with the reason the 300 is not met (docs/embedded.md).
NEWTON_BOUND = 1500  # ≤ 1,500 per sample: the bound for the non-paper predictors
TEXT_TARGET = 8192
STACK_TARGET = 256

# Host/target agreement. Both builds run the same IEEE-754 single-precision code on the same
# float inputs; they differ only where the target contracts a·b + c into one VFMA (one rounding
# instead of two) and where newlib's atan2f/log1pf differ from glibc's in the last ulp. Those
# differences are a few ulp of the quantity and the loop is stable (they do not grow), so each
# value must agree to within 64 ulp of its own magnitude or an absolute floor, whichever is
# larger. The floors: angle 1e-6 rad (1/1500 of the 12-bit LSB), speed 1e-4 rad/s (1/500 of the
# rest speed), acceleration 1e-2 rad/s² (ε̂ is Δω̂/Ts: 1/2500 of the start ramp), times 1e-6 s.
# A predicted fire time t + τ, τ = remaining/ω̂, inherits ω̂'s relative difference times the
# horizon τ (up to 1.5 s early in the approach, while the average still holds far-ahead
# predictions): it may also differ by 1e-4·τ (3x the largest ratio seen; at the firing sample
# τ < Ts, so this adds < 0.1 µs there).
# Discrete outputs (flags, statuses, command kinds, phases) must be identical.
ULP_FACTOR = 64
ABS_FLOOR = {"angle": 1e-6, "speed": 1e-4, "acceleration": 1e-2, "time": 1e-6, "fire_time": 1e-6,
             "speed_ref": 1e-4}
HORIZON_FACTOR = 1e-4  # fire time: + 1e-4 × (fire_time − t), the prediction horizon
FLOAT_FIELDS = {  # tag: (names of the fields after "case k", kind of each: float/int)
    "D": (("angle", "f"), ("flags", "i")),
    "T": (("status", "i"), ("angle", "f"), ("speed", "f"), ("acceleration", "f")),
    "A": (("status", "i"), ("angle", "f"), ("speed", "f"), ("acceleration", "f")),
    "S": (("kind", "i"), ("status", "i"), ("phase", "i"), ("time", "f"), ("fire_time", "f"),
          ("angle", "f"), ("angle", "f")),
    "P": (("kind", "i"), ("speed_ref", "f")),
}

SOFT_DOUBLE = re.compile(r"^(__aeabi_(d\w*|f2d|i2d|ui2d|l2d|ul2d)|__(add|sub|mul|div|neg)df3|"
                         r"__(extendsfdf2|truncdfsf2|fix\w*df\w*|float\w*df|eqdf2|nedf2|ltdf2|"
                         r"ledf2|gtdf2|gedf2|unorddf2))$")
DOUBLE_LIBM = {"sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh",
               "exp", "exp2", "expm1", "log", "log2", "log10", "log1p", "pow", "sqrt", "cbrt",
               "hypot", "floor", "ceil", "round", "trunc", "fmod", "remainder", "ldexp", "frexp",
               "modf", "fabs", "__ieee754_sqrt", "__ieee754_atan2", "__ieee754_log",
               "__ieee754_exp", "__ieee754_pow", "__ieee754_asin", "__ieee754_acos",
               "__kernel_sin", "__kernel_cos", "__kernel_tan"}

# The braking learner's fit, once per stop (learner.cpp): the bounds on the M4F.
LEARNER_INSTRUCTIONS_BOUND = 1_000_000
LEARNER_STACK_BOUND = 1024
# No image may link the heap: a bare-metal drive has none (or must not depend on it).
HEAP_SYMBOLS = re.compile(r"^(malloc|free|calloc|realloc|_malloc_r|_free_r|_calloc_r|_realloc_r|"
                          r"_sbrk|_sbrk_r|__libc_malloc|memalign|aligned_alloc|posix_memalign|"
                          r"_Znwj|_Znaj|_Znwm|_Znam|_ZdlPv\w*|_ZdaPv\w*|_Znwj\w+|_Znaj\w+)$")

HOT_ROOTS_BENCH = ["call_decode", "call_track", "call_kalman", "call_stop", "call_pid"]
CLASS_ROOTS_MINIMAL = {
    "MagnetDecoder<float>": ["configure_decoder", "sample_decode"],
    "TrackingObserver<float>": ["configure_observer", "sample_observe"],
    "PredictiveStop<float>": ["configure_stop", "sample_stop"],
}


def f32(hex_bits: str) -> float:
    return struct.unpack("<f", struct.pack("<I", int(hex_bits, 16)))[0]


def ulp(x: float) -> float:
    """Spacing of float32 values at |x| (the smallest normal spacing at 0)."""
    x = abs(x)
    if x == 0 or x != x or x == float("inf"):
        return 2.0 ** -149
    bits = struct.unpack("<I", struct.pack("<f", x))[0]
    nxt = struct.unpack("<f", struct.pack("<I", bits + 1))[0]
    return nxt - struct.unpack("<f", struct.pack("<I", bits))[0]


def run(cmd: list[str], **kw) -> subprocess.CompletedProcess:
    return subprocess.run(cmd, check=False, text=True, capture_output=True, **kw)


def qemu(elf: Path, timeout: float = 120) -> tuple[int, str]:
    """Run an image; semihosting output arrives on QEMU's stderr."""
    proc = subprocess.run(QEMU + ["-kernel", str(elf)], stdin=subprocess.DEVNULL,
                          capture_output=True, text=True, timeout=timeout, check=False)
    return proc.returncode, proc.stderr + proc.stdout


def build_host_driver(out_dir: Path) -> Path:
    exe = out_dir / "driver_host"
    cxx = os.environ.get("CXX", "c++")
    cmd = [cxx, "-std=c++17", "-O2", "-DNDEBUG", "-Wall", "-Wextra", "-Werror",
           f"-I{HERE}", f"-I{ROOT / 'cpp/include'}", "-isystem", "/usr/include/eigen3",
           str(HERE / "driver.cpp"), "-o", str(exe)]
    proc = run(cmd)
    if proc.returncode != 0:
        raise SystemExit(f"host build of the driver failed:\n{' '.join(cmd)}\n{proc.stderr}")
    return exe


def parse_outputs(text: str) -> dict[tuple, list[str]]:
    out = {}
    for line in text.splitlines():
        f = line.split()
        if f and f[0] in FLOAT_FIELDS:
            out[(f[0], int(f[1]), int(f[2]))] = f[3:]
    return out


def compare(host: dict, target: dict) -> tuple[dict, list[str]]:
    failures: list[str] = []
    worst: dict[str, dict] = {}
    if set(host) != set(target):
        failures.append(f"host and target print different lines: {len(set(host) ^ set(target))} differ")
    mismatched_discrete = 0
    for key in sorted(set(host) & set(target)):
        spec = FLOAT_FIELDS[key[0]]
        for (name, kind), h, t in zip(spec, host[key], target[key]):
            if kind == "i":
                if h != t:
                    mismatched_discrete += 1
                    if mismatched_discrete <= 5:
                        failures.append(f"{key}: {name} host {h} != target {t}")
                continue
            hv, tv = f32(h), f32(t)
            if hv != hv or tv != tv:  # NaN on one side only is a mismatch
                if (hv != hv) != (tv != tv):
                    failures.append(f"{key}: {name} NaN on one side (host {hv}, target {tv})")
                continue
            diff = abs(hv - tv)
            tol = max(ULP_FACTOR * ulp(max(abs(hv), abs(tv))), ABS_FLOOR[name])
            if name == "fire_time":
                now = f32(host[key][3])
                tol = max(tol, HORIZON_FACTOR * abs(hv - now))
            w = worst.setdefault(f"{key[0]}.{name}",
                                 {"max_abs_difference": 0.0, "max_fraction_of_tolerance": 0.0,
                                  "at": None})
            if diff > w["max_abs_difference"]:
                w["max_abs_difference"] = diff
                w["at"] = f"{key[0]} case {key[1]} sample {key[2]}"
            w["max_fraction_of_tolerance"] = max(w["max_fraction_of_tolerance"], diff / tol)
            if diff > tol:
                failures.append(f"{key}: {name} host {hv!r} target {tv!r} (|Δ| {diff:.3g} > {tol:.3g})")
    identical = sum(1 for k in set(host) & set(target) if host[k] == target[k])
    return {"lines_compared": len(set(host) & set(target)), "lines_bit_identical": identical,
            "discrete_mismatches": mismatched_discrete, "max_difference": worst,
            "tolerance": {"ulp_factor": ULP_FACTOR, "absolute_floor": ABS_FLOOR,
                          "fire_time_horizon_factor": HORIZON_FACTOR}}, failures


def instruction_counts(text: str) -> tuple[dict, dict, list[str]]:
    failures = []
    calib = {}
    rows = []
    high_water = None
    for line in text.splitlines():
        f = line.split()
        if not f:
            continue
        if f[0] == "K":
            calib[int(f[1])] = int(f[2])
        elif f[0] == "N":
            rows.append((int(f[1]), int(f[2]), int(f[3]), int(f[4])))
        elif f[0] == "H":
            high_water = int(f[1])
    ratio = Fraction(2 ** ICOUNT_SHIFT * 25_000_000, 10 ** 9)  # ticks per instruction
    measured = Fraction(calib[200] - calib[0], 200)
    if abs(measured - ratio) > Fraction(1, 100):
        failures.append(f"counter calibration: {float(measured):.4f} ticks/instruction, expected {float(ratio)}")
    overhead = round(Fraction(calib[0]) / ratio)
    if round(Fraction(calib[200]) / ratio) - overhead != 200:
        failures.append("counter calibration: the 200-NOP block does not count 200 instructions")
    calls: dict[str, dict] = {}
    for call, cat, ticks, stack in rows:
        name = CALLS[call]
        n = round(Fraction(ticks) / ratio) - overhead
        entry = calls.setdefault(name, {"_all": [], "_stack": 0, "by_input": {}})
        entry["_all"].append(n)
        entry["_stack"] = max(entry["_stack"], stack)
        by = entry["by_input"].setdefault(CATEGORIES[name][cat], {"_all": [], "_stack": 0})
        by["_all"].append(n)
        by["_stack"] = max(by["_stack"], stack)

    def summarize(d: dict) -> dict:
        values = d.pop("_all")
        stack = d.pop("_stack")
        d.update({"instructions_worst": max(values), "instructions_typical": int(statistics.median(values)),
                  "instructions_best": min(values), "calls": len(values), "stack_bytes_worst": stack})
        return d

    for entry in calls.values():
        for by in entry["by_input"].values():
            summarize(by)
        summarize(entry)
        entry["by_input"] = dict(sorted(entry["by_input"].items()))
    counting = {"method": "QEMU -icount shift=7 (128 ns per instruction) + SysTick on the 25 MHz "
                          "processor clock: n = round(ticks / 3.2) − counter-read overhead",
                "ticks_per_instruction": float(ratio), "nop200_ticks": calib[200],
                "overhead_instructions": overhead,
                "includes": "the call from the driver (bl, arguments, return)"}
    return {"calls": calls, "counting": counting, "bench_stack_high_water": high_water}, {}, failures


def disassembly(elf: Path) -> tuple[dict[str, set[str]], dict[str, int]]:
    """Call graph (direct bl/b/b.w targets and address literals) and function sizes of an image."""
    dis = run(["arm-none-eabi-objdump", "-d", "--no-show-raw-insn", str(elf)]).stdout
    graph: dict[str, set[str]] = {}
    current = None
    for line in dis.splitlines():
        m = re.match(r"^[0-9a-f]+ <(.+)>:$", line)
        if m:
            current = m.group(1)
            graph.setdefault(current, set())
            continue
        if current is None:
            continue
        m = re.search(r"\s(bl|blx|b|b\.w|b\.n|beq\.w|bne\.w|b\w\w\.w)\s+[0-9a-f]+ <([^>+]+)(\+0x[0-9a-f]+)?>", line)
        if m and m.group(2) != current:
            graph[current].add(m.group(2))
    # Function pointers (e.g. in literal pools) also make a function reachable.
    syms = run(["arm-none-eabi-nm", "-S", "--defined-only", str(elf)]).stdout
    sizes: dict[str, int] = {}
    addr_to_name: dict[int, str] = {}
    for line in syms.splitlines():
        f = line.split()
        if len(f) == 4 and f[2] in "tTwW":
            sizes[f[3]] = int(f[1], 16)
            addr_to_name[int(f[0], 16) & ~1] = f[3]
    current = None
    for line in dis.splitlines():
        m = re.match(r"^[0-9a-f]+ <(.+)>:$", line)
        if m:
            current = m.group(1)
            continue
        m = re.match(r"^\s+[0-9a-f]+:\s+\.word\s+0x([0-9a-f]+)", line)
        if m and current:
            target = addr_to_name.get(int(m.group(1), 16) & ~1)
            if target and target != current:
                graph[current].add(target)
    return graph, sizes


def reachable(graph: dict[str, set[str]], roots: list[str]) -> set[str]:
    seen: set[str] = set()
    stack = list(roots)
    while stack:
        f = stack.pop()
        if f in seen:
            continue
        seen.add(f)
        stack.extend(graph.get(f, ()))
    return seen


def find_roots(graph: dict, wanted: list[str]) -> list[str]:
    """Mangled names whose demangled form contains each wanted function name."""
    dem = run(["arm-none-eabi-c++filt"], input="\n".join(graph)).stdout.splitlines()
    roots = []
    for want in wanted:
        hits = [m for m, d in zip(graph, dem) if re.search(rf"\b{want}\(", d) or m == want]
        if not hits:
            raise SystemExit(f"call-graph check: no function {want} in the image")
        roots.extend(hits)
    return roots


def double_check(elf: Path) -> tuple[dict, list[str]]:
    graph, _ = disassembly(elf)
    forbidden = lambda s: bool(SOFT_DOUBLE.match(s)) or s in DOUBLE_LIBM  # noqa: E731
    hot = reachable(graph, find_roots(graph, HOT_ROOTS_BENCH))
    hot_bad = sorted(s for s in hot if forbidden(s))
    control = reachable(graph, ["predstop_double_control"])
    control_bad = sorted(s for s in control if forbidden(s))
    image_bad = sorted(s for s in graph if forbidden(s))
    failures = []
    if hot_bad:
        failures.append(f"double math reachable from the float hot path: {', '.join(hot_bad)}")
    if not control_bad:
        failures.append("negative control: the walk found no double helper in predstop_double_control")
    return {"hot_path_functions": len(hot), "forbidden_reachable_from_hot_path": hot_bad,
            "negative_control_found": control_bad,
            "in_image_not_reachable": sorted(set(image_bad) - set(hot_bad))}, failures


def sizes(elf: Path) -> dict:
    out = run(["arm-none-eabi-size", "-A", str(elf)]).stdout
    sec = {}
    for line in out.splitlines():
        f = line.split()
        if len(f) >= 2 and f[0].startswith(".") and f[1].isdigit():
            sec[f[0]] = int(f[1])
    text = sec.get(".isr_vector", 0) + sec.get(".text", 0) + sec.get(".ARM.exidx", 0) + \
        sec.get(".ARM.extab", 0) + sec.get(".init_array", 0)
    return {"text": text, "data": sec.get(".data", 0), "bss": sec.get(".bss", 0),
            "stack_reserved": sec.get(".stack", 0)}


def class_sizes(elf: Path) -> tuple[dict, int]:
    graph, fsize = disassembly(elf)
    out = {}
    union: set[str] = set()
    for cls, wanted in CLASS_ROOTS_MINIMAL.items():
        funcs = reachable(graph, find_roots(graph, wanted))
        union |= funcs
        dem = run(["arm-none-eabi-c++filt"], input="\n".join(sorted(funcs))).stdout.splitlines()
        out[cls] = {"text": sum(fsize.get(f, 0) for f in funcs),
                    "functions": {d: fsize.get(f, 0) for f, d in zip(sorted(funcs), dem)}}
    return out, sum(fsize.get(f, 0) for f in union)


def heap_symbols(elf: Path) -> list[str]:
    """Heap functions linked into an image (arm-none-eabi-nm: defined or undefined)."""
    out = run(["arm-none-eabi-nm", str(elf)]).stdout
    return sorted({f[-1] for f in (line.split() for line in out.splitlines())
                   if f and HEAP_SYMBOLS.match(f[-1])})


def heap_check(build_dir: Path) -> tuple[dict, list[str]]:
    """Every image of the build, checked with nm for a heap symbol; the negative control is a
    link of the same startup with malloc called (the check can fail)."""
    images = sorted(build_dir.glob("*.elf"))
    found = {elf.name: heap_symbols(elf) for elf in images}
    failures = [f"heap symbols linked into {name}: {', '.join(syms)}" for name, syms in found.items() if syms]
    if not images:
        failures.append("heap check: no image found")
    control = heap_control(build_dir)
    if control is not None and not control:
        failures.append("heap check negative control: nm found no malloc in an image that calls it")
    return {"images": found, "negative_control_found": control}, failures


def heap_control(build_dir: Path) -> list[str] | None:
    """Link a tiny image that calls malloc with the images' flags; its heap symbols (None when
    the cross compiler is not at hand)."""
    cxx = shutil.which("arm-none-eabi-g++")
    if cxx is None:
        return None
    src = build_dir / "heap_control.cpp"
    elf = build_dir / "heap_control.elf.control"
    src.write_text("#include <cstdlib>\nvolatile void* g;\nint main() { g = std::malloc(16); return 0; }\n")
    proc = run([cxx, "-mcpu=cortex-m4", "-mthumb", "-mfloat-abi=hard", "-mfpu=fpv4-sp-d16", "-O2",
                "--specs=nano.specs", "--specs=nosys.specs", str(src), "-o", str(elf)])
    if proc.returncode != 0:
        return None
    return heap_symbols(elf)


def learner_counts(text: str) -> dict:
    """finish_stop() per stop from the learner image's L lines (instructions exact, as above)."""
    calib = {}
    rows = []
    cutoff = []
    size = None
    for line in text.splitlines():
        f = line.split()
        if not f:
            continue
        if f[0] == "K":
            calib[int(f[1])] = int(f[2])
        elif f[0] == "L":
            rows.append([int(v) for v in f[1:]])
        elif f[0] == "B":
            size = int(f[1])
        elif f[0] == "C":
            cutoff.append([int(v) for v in f[1:]])
    ratio = Fraction(2 ** ICOUNT_SHIFT * 25_000_000, 10 ** 9)
    overhead = round(Fraction(calib[0]) / ratio)
    n = [round(Fraction(r[4]) / ratio) - overhead for r in rows]
    c = [round(Fraction(r[2]) / ratio) - overhead for r in cutoff]
    return {"instructions_worst": max(n), "instructions_typical": int(statistics.median(n)),
            "instructions_best": min(n), "calls": len(n), "stack_bytes_worst": max(r[5] for r in rows),
            "samples_max": max(r[1] for r in rows), "iterations_max": max(r[2] for r in rows),
            "statuses": sorted({r[3] for r in rows}), "learner_object_bytes": size,
            "bridge_cutoff_update": {
                "instructions_worst": max(c), "instructions_typical": int(statistics.median(c)),
                "instructions_best": min(c), "calls": len(c),
                "stack_bytes_worst": max(r[3] for r in cutoff),
                "stops": len({r[0] for r in cutoff}),
                "stops_detected": len({r[0] for r in cutoff if r[1] == 1})}}


def tool_version(cmd: list[str]) -> str:
    proc = run(cmd)
    return (proc.stdout or proc.stderr).splitlines()[0].strip() if proc.returncode == 0 else "?"


def markdown(results: dict) -> str:
    c = results["calls"]
    img = results["image"]
    lines = [
        "<!-- embedded:begin (bash bench/embedded/run writes this section) -->",
        "## On a Cortex-M4F (QEMU mps2-an386, exact instruction counts)",
        "",
        f"Generated by `bash bench/embedded/run` ({results['toolchain']}, {results['qemu']}; flags "
        f"`{results['flags']}`). Instructions per call, counted exactly (QEMU -icount + SysTick), "
        "including the call itself; worst case and median over the shared input set "
        "(recorded paper run, synthetic ramp with ε̂ ≠ 0, 200 direct ε ≠ 0 states, faults).",
        "",
        "| call | input | worst | typical | stack [B] | calls |",
        "|---|---|---|---|---|---|",
    ]
    for name, entry in c.items():
        lines.append(f"| {name} | all | {entry['instructions_worst']} | {entry['instructions_typical']} | "
                     f"{entry['stack_bytes_worst']} | {entry['calls']} |")
        for cat, by in entry["by_input"].items():
            lines.append(f"| | {cat} | {by['instructions_worst']} | {by['instructions_typical']} | "
                         f"{by['stack_bytes_worst']} | {by['calls']} |")
    lines += ["", "Image with decoder + tracking observer + predictive stop (`minimal.cpp`): "
              f"text {img['text']} B, data {img['data']} B, bss {img['bss']} B, "
              f"stack high-water {img['stack_high_water']} B (painted).", "",
              "| class | text [B] (code reachable from its configure + sample call, libm included) |",
              "|---|---|"]
    for cls, v in img["classes"].items():
        lines.append(f"| {cls} | {v['text']} |")
    lines += ["", "| target | measured | bound | met |", "|---|---|---|---|"]
    for t in results["targets"]:
        lines.append(f"| {t['name']} | {t['measured']} | {t['bound']} | {'yes' if t['met'] else 'NO'} |")
    if "braking_learner" in results:
        bl = results["braking_learner"]
        lines += ["", f"`BrakingLearner<float, 256>::finish_stop` (`learner.cpp`, {bl['calls']} synthetic stops "
                  f"30–400 °/s, both directions, up to {bl['samples_max']} samples): worst "
                  f"{bl['instructions_worst']}, typical {bl['instructions_typical']} instructions, stack "
                  f"{bl['stack_bytes_worst']} B; learner object {bl['learner_object_bytes']} B "
                  "(8 B per sample of Capacity + the beliefs). Heap symbols (nm) in every image: "
                  + ("none" if not any(results["heap_check"]["images"].values()) else "FOUND") + "."]
        bc = bl["bridge_cutoff_update"]
        lines += ["", f"`BridgeCutoff<float>::update` (`learner.cpp`, from 10 samples before the command of "
                  f"the {bc['stops']} stops with an observed dead time, their synthetic current; cut "
                  f"confirmed in {bc['stops_detected']}): worst {bc['instructions_worst']}, typical "
                  f"{bc['instructions_typical']} instructions over {bc['calls']} calls, stack "
                  f"{bc['stack_bytes_worst']} B."]
    agree = results["host_agreement"]
    lines += ["", f"Host (x86-64 float) vs target: {agree['lines_compared']} output lines, "
              f"{agree['lines_bit_identical']} bit-identical, {agree['discrete_mismatches']} discrete mismatches; "
              "largest differences: " + ", ".join(
                  f"{k} {v['max_abs_difference']:.2g} ({100 * v['max_fraction_of_tolerance']:.0f} % of its tolerance)"
                  for k, v in agree["max_difference"].items()) + ".",
              "<!-- embedded:end -->"]
    return "\n".join(lines) + "\n"


def write_section(path: Path, section: str, name: str = "embedded") -> None:
    text = path.read_text() if path.exists() else ""
    begin = text.find(f"<!-- {name}:begin")
    end = text.find(f"<!-- {name}:end -->")
    if begin >= 0 and end >= 0:
        text = text[:begin] + section + text[end + len(f"<!-- {name}:end -->\n"):]
    else:
        text = text.rstrip("\n") + "\n\n" + section
    atomic_write(path, text)


def atomic_write(path: Path, text: str) -> None:
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
    with os.fdopen(fd, "w") as fh:
        fh.write(text)
    os.replace(tmp, path)


# --- the default chain (chain.cpp): CurrentObserver → DriveAwareStop, speed PI, brake monitor,
# identification front end, on six replayed paper runs ----------------------------------------
CHAIN_CALLS = {0: "current_observer.update", 1: "identification (observer + 2 filters + DriveIdentifier)",
               2: "drive_aware_stop.step", 3: "brake_monitor (safety observer + BrakeMonitor::update)",
               4: "speed_pi (DriveModel::drive_update)"}
CHAIN_CATEGORIES = {0: "driving, instant past the horizon", 1: "driving, within the horizon",
                    2: "firing sample", 3: "scheduled/braking/stopped", 10: "not armed",
                    11: "armed, checking", 12: "first sample after arming", 20: "every sample"}
CHAIN_PHASES = {0: "driving (past the horizon)", 1: "driving (within the horizon)", 2: "firing sample",
                3: "after the command"}
CHAIN_SAMPLE_ROOTS = ["call_observe", "call_identify", "call_stop", "call_monitor", "call_speed_pi"]
CHAIN_ROOTS = CHAIN_SAMPLE_ROOTS + ["run_case"]  # + configure (and the bench's replay loop)
# Acceptance of the issue (instructions, bytes) and the CI bound just above the measured values.
CHAIN_BOUNDS = [
    # the sixth input creeps (controller.creep_speed_dps = 40): its drop, its plan and its held
    # creep are inside the bounds too (the drop from the window's table, the windup's kept Φᴺ,
    # the look-ahead's search by 1, 1, 2, 4 … samples)
    ("drive_aware_stop.step worst, driving (past and within the horizon) <= 2,000", "stop_driving", 2000, 2000),
    ("drive_aware_stop.step worst, firing sample <= 3,000", "stop_fire", 3000, 3000),
    ("whole default chain per sample, worst while driving or firing <= 4,000", "chain_driving", 4000, 4000),
    ("whole default chain per sample, worst over every sample <= 4,000", "chain_all", 4000, 4000),
    # code: the creep approach (creep_approach.hpp, in both stops) added ≈ 2.4 KB / 1.3 KB, the
    # current observer's latency delay of its current input (a 4-sample ring) ≈ 0.5 KB, the
    # creep's drop held through the dead time (DriveModel's `held`, the look-ahead's own states)
    # ≈ 0.4 KB / 0.5 KB, the creep plan's speed-loop windup (speed_loop_windup.hpp, its Taylor
    # series at configure and Φᴺ by squaring, in a noinline helper) ≈ 1.3 KB / 0.9 KB, the creep's
    # drop from the window's table (held(), no look-ahead through the horizon) and the table
    # look-ahead's first guess from g₀ on a cold start, the windup's cached Φᴺ ≈ +0.6 KB / +0.6 KB;
    # then one out-of-line copy each of the code that every call site had inlined (SplitTime's
    # carry across a second, the stop's fault, schedule and braking reach, the drive model's
    # update, the stepped dead time) and one crossing instant for both look-aheads:
    # 51,608 → 43,606 B / 31,436 → 23,314 B
    ("default-chain code (its calls and configure, libm included) <= 16 KiB", "chain_text", 16384, 43800),
    ("default-chain code of the per-sample calls alone (libm included) <= 16 KiB", "chain_sample_text", 16384, 23500),
]


def counted_calls(elf: Path) -> tuple[list[tuple], int | None, list[str], str]:
    """Run an image that prints one `N call category ticks stack_bytes case k` line per measured
    call (chain.cpp, blend.cpp): the rows as (call, category, instructions, stack, case, k), the
    stack high-water (H), the counter calibration's failures and the whole output."""
    rc, out = qemu(elf)
    if rc != 0 or "done" not in out:
        raise SystemExit(f"{elf.name} failed under QEMU (exit {rc}):\n{out[-2000:]}")
    calib, rows, high_water = {}, [], None
    for line in out.splitlines():
        f = line.split()
        if not f:
            continue
        if f[0] == "K":
            calib[int(f[1])] = int(f[2])
        elif f[0] == "N":
            rows.append(tuple(int(x) for x in f[1:7]))
        elif f[0] == "H":
            high_water = int(f[1])
    failures = []
    ratio = Fraction(2 ** ICOUNT_SHIFT * 25_000_000, 10 ** 9)
    overhead = round(Fraction(calib[0]) / ratio)
    if round(Fraction(calib[200]) / ratio) - overhead != 200:
        failures.append(f"{elf.name} counter calibration: the 200-NOP block does not count 200 instructions")
    counted = [(call, cat, round(Fraction(ticks) / ratio) - overhead, stack, case, k)
               for call, cat, ticks, stack, case, k in rows]
    return counted, high_water, failures, out


def call_stats(values: list[int]) -> dict:
    return {"instructions_worst": max(values), "instructions_typical": int(statistics.median(values)),
            "instructions_best": min(values), "calls": len(values)}


def calls_by_category(rows: list[tuple], call_names: dict, category_names: dict) -> dict:
    """{call: {category: stats and worst stack}} of counted_calls() rows."""
    by: dict[str, dict[str, list]] = {}
    stacks: dict[tuple, int] = {}
    for call, cat, n, stack, _case, _k in rows:
        name, cname = call_names[call], category_names[cat]
        by.setdefault(name, {}).setdefault(cname, []).append(n)
        stacks[(name, cname)] = max(stacks.get((name, cname), 0), stack)
    return {name: {cname: {**call_stats(v), "stack_bytes_worst": stacks[(name, cname)]}
                   for cname, v in sorted(cats.items())} for name, cats in by.items()}


def chain_measurements(elf: Path) -> tuple[dict, list[str]]:
    rows, high_water, failures, _ = counted_calls(elf)
    per_sample: dict[tuple, int] = {}
    phase: dict[tuple, int] = {}
    for call, cat, n, _stack, case, k in rows:
        per_sample[(case, k)] = per_sample.get((case, k), 0) + n
        if call == 2:
            phase[(case, k)] = cat
    calls = calls_by_category(rows, CHAIN_CALLS, CHAIN_CATEGORIES)
    totals: dict[str, list[int]] = {}
    for key, n in per_sample.items():
        totals.setdefault(CHAIN_PHASES[phase[key]], []).append(n)
    chain = {name: call_stats(v) for name, v in sorted(totals.items())}
    graph, fsize = disassembly(elf)
    funcs = reachable(graph, find_roots(graph, CHAIN_ROOTS))
    code = sum(fsize.get(f, 0) for f in funcs)
    sample_code = sum(fsize.get(f, 0) for f in reachable(graph, find_roots(graph, CHAIN_SAMPLE_ROOTS)))
    stop = calls["drive_aware_stop.step"]
    measured = {
        "stop_driving": max(stop[CHAIN_CATEGORIES[c]]["instructions_worst"] for c in (0, 1)),
        "stop_fire": stop[CHAIN_CATEGORIES[2]]["instructions_worst"],
        "chain_driving": max(chain[CHAIN_PHASES[c]]["instructions_worst"] for c in (0, 1, 2)),
        "chain_all": max(v["instructions_worst"] for v in chain.values()),
        "chain_text": code,
        "chain_sample_text": sample_code,
    }
    targets = []
    for what, key, bound, ci_bound in CHAIN_BOUNDS:
        targets.append({"name": what, "measured": measured[key], "bound": bound,
                        "met": measured[key] <= bound, "ci_bound": ci_bound})
        if measured[key] > ci_bound:
            failures.append(f"bound exceeded: {what}: {measured[key]} > {ci_bound}")
    return {"inputs": "six replayed `predstop run` paper runs (bench/embedded/make_chain_inputs.py): "
                      "paper, 400 °/s 360°, 40 °/s 30°, 300 °/s 10° (fires in the start ramp), reverse, "
                      "and 300 °/s 200° with a creep approach at 40 °/s (controller.creep_speed_dps)",
            "calls": calls, "per_sample_by_phase": chain, "targets": targets,
            "image": {**sizes(elf), "stack_high_water": high_water, "code_reachable": code,
                      "code_reachable_per_sample_calls": sample_code,
                      "note": "the image's text also holds the replayed inputs; code_reachable is the "
                              "chain's own code (its calls and configure, libm included)"}}, failures


def call_tables(calls: dict, per_sample: dict, per_sample_title: str) -> list[str]:
    """The markdown tables of calls_by_category() and of the per-sample sums by phase."""
    lines = ["| call | input | worst | typical | stack [B] | calls |", "|---|---|---|---|---|---|"]
    for name, cats in calls.items():
        for cat, v in cats.items():
            lines.append(f"| {name} | {cat} | {v['instructions_worst']} | {v['instructions_typical']} | "
                         f"{v['stack_bytes_worst']} | {v['calls']} |")
    lines += ["", f"| {per_sample_title} | worst | typical | samples |", "|---|---|---|---|"]
    for name, v in per_sample.items():
        lines.append(f"| {name} | {v['instructions_worst']} | {v['instructions_typical']} | {v['calls']} |")
    return lines


def chain_markdown(chain: dict) -> str:
    lines = ["<!-- default-chain:begin (bash bench/embedded/run writes this section) -->",
             "## The default chain on a Cortex-M4F (QEMU mps2-an386, exact instruction counts)", "",
             f"Generated by `bash bench/embedded/run`. Inputs: {chain['inputs']}; `paper` parameters "
             "(drive_aware_params, the current observer, the brake monitor); the engine's call order.", ""]
    lines += call_tables(chain["calls"], chain["per_sample_by_phase"], "whole chain per sample")
    img = chain["image"]
    lines += ["", f"Default-chain code (reachable from its calls and configure, libm included): "
              f"{img['code_reachable']} B, of which the per-sample calls {img['code_reachable_per_sample_calls']} B; the image (with its replayed inputs): text {img['text']} B, "
              f"data {img['data']} B, bss {img['bss']} B, stack high-water {img['stack_high_water']} B.", "",
              "| target | measured | bound | met |", "|---|---|---|---|"]
    for t in chain["targets"]:
        lines.append(f"| {t['name']} | {t['measured']} | {t['bound']} | {'yes' if t['met'] else 'NO'} |")
    lines.append("<!-- default-chain:end -->")
    return "\n".join(lines) + "\n"


# --- the blend landing (blend.cpp): what predictive mode "blend" adds to the chain, on six
# replayed blend runs -----------------------------------------------------------------------------
BLEND_CALLS = {0: "landing observer (CurrentObserver::update, the model's brake an input)",
               1: "blend_landing.step"}
BLEND_CATEGORIES = {0: "before the actuation", 1: "from the actuation on", 10: "no trim yet (Brake)",
                    11: "trimming (TorqueReference)", 12: "at rest (Hold)"}
BLEND_SAMPLE_ROOTS = ["call_observe", "call_landing"]
# Regression bounds just above the measured worst counts (instructions).
BLEND_CI_BOUNDS = {"observer": 700, "landing": 520}


def blend_measurements(elf: Path, chain: dict) -> tuple[dict, list[str]]:
    rows, high_water, failures, out = counted_calls(elf)
    calls = calls_by_category(rows, BLEND_CALLS, BLEND_CATEGORIES)
    outcomes = [dict(zip(("case", "trimmed_samples", "engaged", "held"), map(int, line.split()[1:])))
                for line in out.splitlines() if line.startswith("E ")]
    per_sample: dict[tuple, int] = {}
    phase: dict[tuple, str] = {}
    for call, cat, n, _stack, case, k in rows:
        per_sample[(case, k)] = per_sample.get((case, k), 0) + n
        if call == 0:
            phase.setdefault((case, k), "driving" if cat == 0 else "after the landing")
        else:
            phase[(case, k)] = "landing"
    totals: dict[str, list[int]] = {}
    for key, n in per_sample.items():
        totals.setdefault(phase[key], []).append(n)
    blend = {name: call_stats(v) for name, v in sorted(totals.items())}
    observer = max(v["instructions_worst"] for v in calls[BLEND_CALLS[0]].values())
    landing = max(v["instructions_worst"] for v in calls[BLEND_CALLS[1]].values())
    for what, measured in (("observer", observer), ("landing", landing)):
        if measured > BLEND_CI_BOUNDS[what]:
            failures.append(f"bound exceeded: blend {what} worst: {measured} > {BLEND_CI_BOUNDS[what]}")
    # The drive's chain in mode blend, bounded by the two images' worsts (their inputs differ:
    # the default chain replays brake-mode runs): driving = the chain's worst while driving or
    # firing + the landing observer's; after the command = the chain's + the blend's landing sample.
    phases = chain["per_sample_by_phase"]
    driving = max(v["instructions_worst"] for k, v in phases.items() if k != "after the command")
    bound = {"driving": driving + blend["driving"]["instructions_worst"],
             "after the command": phases["after the command"]["instructions_worst"] +
             max(blend[k]["instructions_worst"] for k in ("landing", "after the landing"))}
    graph, fsize = disassembly(elf)
    sample_code = sum(fsize.get(f, 0) for f in reachable(graph, find_roots(graph, BLEND_SAMPLE_ROOTS)))
    code = sum(fsize.get(f, 0) for f in reachable(graph, find_roots(graph, BLEND_SAMPLE_ROOTS + ["run_case"])))
    return {"inputs": "six replayed blend runs (bench/embedded/make_blend_inputs.py): paper, its brake at "
                      "75 %, at 130 % (400 °/s over 360°), at 75 % reversed (−200 °/s over −120°) and at "
                      "250 Hz, and field",
            "calls": calls, "per_sample_by_phase": blend, "outcomes": outcomes,
            "chain_in_blend_mode_bound": {**bound, "target": 4000,
                                          "met": max(bound.values()) <= 4000},
            "ci_bounds": BLEND_CI_BOUNDS,
            "image": {**sizes(elf), "stack_high_water": high_water,
                      "code_reachable_per_sample_calls": sample_code, "code_reachable": code}}, failures


def blend_markdown(blend: dict) -> str:
    lines = ["<!-- blend-landing:begin (bash bench/embedded/run writes this section) -->",
             "## The blend landing on a Cortex-M4F (what predictive mode \"blend\" adds to the chain)", "",
             f"Generated by `bash bench/embedded/run`. Inputs: {blend['inputs']}; the engine's settings "
             "(`_core.blend_landing_settings`), call order and actuation instant. The landing's observer "
             "runs on every sample of the move, BlendLanding::step from the actuation to rest.", ""]
    lines += call_tables(blend["calls"], blend["per_sample_by_phase"], "the blend's two calls per sample")
    b = blend["chain_in_blend_mode_bound"]
    trims = ", ".join(f"case {o['case']}: {o['trimmed_samples']}" for o in blend["outcomes"])
    img = blend["image"]
    lines += ["", f"Trimmed samples per landing ({trims}); every landing ends at rest (Hold). The default "
              f"chain in mode blend, bounded by the sum of the two images' worsts: driving {b['driving']}, "
              f"after the command {b['after the command']} instructions (≤ {b['target']}: "
              f"{'met' if b['met'] else 'NOT met'}). The blend's per-sample code "
              f"{img['code_reachable_per_sample_calls']} B ({img['code_reachable']} B with configure; "
              f"libm and the observer's code counted again, a drive shares them with the chain).",
              "<!-- blend-landing:end -->"]
    return "\n".join(lines) + "\n"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build-dir", type=Path, required=True, help="the cross build directory")
    ap.add_argument("--json", type=Path, required=True, help="results file to write")
    ap.add_argument("--markdown", type=Path, help="RESULTS.md whose embedded section to rewrite")
    args = ap.parse_args()
    for tool in ("qemu-system-arm", "arm-none-eabi-objdump", "arm-none-eabi-nm", "arm-none-eabi-size"):
        if shutil.which(tool) is None:
            raise SystemExit(f"{tool}: not found (bash .ci/setup installs it)")
    b = args.build_dir
    failures: list[str] = []

    rc, bench_out = qemu(b / "predstop_fw_bench.elf")
    if rc != 0 or "done" not in bench_out:
        raise SystemExit(f"predstop_fw_bench.elf failed under QEMU (exit {rc}):\n{bench_out[-2000:]}")
    counts, _, f = instruction_counts(bench_out)
    failures += f

    host_exe = build_host_driver(b)
    host_out = run([str(host_exe)]).stdout
    agreement, f = compare(parse_outputs(host_out), parse_outputs(bench_out))
    failures += f

    doubles, f = double_check(b / "predstop_fw_bench.elf")
    failures += f

    rc, minimal_out = qemu(b / "predstop_fw_minimal.elf")
    m = re.search(r"^H (\d+)$", minimal_out, re.M)
    if rc != 0 or not m:
        raise SystemExit(f"predstop_fw_minimal.elf failed under QEMU (exit {rc}):\n{minimal_out}")
    image = sizes(b / "predstop_fw_minimal.elf")
    image["stack_high_water"] = int(m.group(1))
    image["classes"], image["classes_text_union"] = class_sizes(b / "predstop_fw_minimal.elf")

    rc, learner_out = qemu(b / "predstop_fw_learner.elf", timeout=300)
    if rc != 0 or "done" not in learner_out:
        raise SystemExit(f"predstop_fw_learner.elf failed under QEMU (exit {rc}):\n{learner_out[-2000:]}")
    learner = learner_counts(learner_out)
    learner["image"] = sizes(b / "predstop_fw_learner.elf")
    if learner["statuses"] != [0]:
        failures.append(f"braking_learner.finish_stop: statuses {learner['statuses']} (expected Ok only)")
    heap, f = heap_check(b)
    failures += f

    rc, loop_out = qemu(b / "predstop_drive_loop.elf")
    if rc != 0 or "drive_loop: ok" not in loop_out:
        failures.append(f"examples/drive_loop on the target: exit {rc}: {loop_out.strip()}")

    calls = counts["calls"]
    stop = calls["predictive_stop.step"]["by_input"]
    targets = []
    for call, cat, bound, what, ci_bound in BOUNDS:
        entry = calls[call] if cat is None else calls[call]["by_input"][cat]
        targets.append({"name": f"{call} worst, {what} <= {bound} instructions",
                        "measured": entry["instructions_worst"], "bound": bound,
                        "met": entry["instructions_worst"] <= bound, "ci_bound": ci_bound})
    targets.append({"name": "predictive_stop.step worst, driving with ε ≠ 0 (Newton) <= 300 instructions",
                    "measured": stop["drive_newton"]["instructions_worst"], "bound": 300,
                    "met": stop["drive_newton"]["instructions_worst"] <= 300, "ci_bound": NEWTON_BOUND})
    core_stack = max([calls["decoder.decode"]["stack_bytes_worst"],
                      calls["tracking_observer.update"]["stack_bytes_worst"]] +
                     [v["stack_bytes_worst"] for k, v in stop.items() if k != "drive_newton"])
    targets.append({"name": "stack of decode/update/step (ε = 0, fire, braking, fault) <= 256 B",
                    "measured": core_stack, "bound": STACK_TARGET, "met": core_stack <= STACK_TARGET,
                    "ci_bound": 440})
    newton_stack = stop["drive_newton"]["stack_bytes_worst"]
    targets.append({"name": "stack of step, driving with ε ≠ 0 (Newton fallback nests a frame) <= 256 B",
                    "measured": newton_stack, "bound": STACK_TARGET,
                    "met": newton_stack <= STACK_TARGET, "ci_bound": 420})
    targets.append({"name": "image text (decoder + observer + predictive stop) <= 8 KiB",
                    "measured": image["text"], "bound": TEXT_TARGET, "met": image["text"] <= TEXT_TARGET,
                    "ci_bound": 12400})  # 15,244 B before SplitTime's carry and the faults went out of line
    core_text = image["classes_text_union"]
    targets.append({"name": "code of the three classes (reachable from their calls) <= 8 KiB",
                    "measured": core_text, "bound": TEXT_TARGET, "met": core_text <= TEXT_TARGET,
                    "ci_bound": 11550})  # 14,376 B before the same
    targets.append({"name": "braking_learner.finish_stop worst (once per stop) <= 1,000,000 instructions",
                    "measured": learner["instructions_worst"], "bound": LEARNER_INSTRUCTIONS_BOUND,
                    "met": learner["instructions_worst"] <= LEARNER_INSTRUCTIONS_BOUND})
    targets.append({"name": "braking_learner.finish_stop stack <= 1024 B",
                    "measured": learner["stack_bytes_worst"], "bound": LEARNER_STACK_BOUND,
                    "met": learner["stack_bytes_worst"] <= LEARNER_STACK_BOUND})
    for t in targets:
        limit = t.get("ci_bound", t["bound"])
        if t["measured"] > limit:
            failures.append(f"bound exceeded: {t['name']}: {t['measured']} > {limit}")

    chain, f = chain_measurements(b / "predstop_fw_chain.elf")
    failures += f
    blend, f = blend_measurements(b / "predstop_fw_blend.elf", chain)
    failures += f

    results = {
        "generated_by": "bash bench/embedded/run",
        "board": "qemu-system-arm -M mps2-an386 (Cortex-M4F, FPv4-SP)",
        "toolchain": tool_version(["arm-none-eabi-g++", "--version"]),
        "qemu": tool_version(["qemu-system-arm", "--version"]),
        "flags": "-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 -std=c++17 -O2 -DNDEBUG "
                 "-fno-math-errno -fno-exceptions -fno-rtti -ffunction-sections -fdata-sections, "
                 "--specs=nano.specs -Wl,--gc-sections",
        "host": f"{platform.machine()} {platform.system()}, {tool_version([os.environ.get('CXX', 'c++'), '--version'])}",
        "counting": counts["counting"],
        "calls": calls,
        "image": image,
        "bench_image": {**sizes(b / "predstop_fw_bench.elf"),
                        "stack_high_water": counts["bench_stack_high_water"]},
        "targets": targets,
        "host_agreement": agreement,
        "double_check": doubles,
        "braking_learner": learner,
        "heap_check": heap,
        "drive_loop_example": loop_out.strip().splitlines(),
        "default_chain": chain,
        "blend_landing": blend,
    }
    args.json.parent.mkdir(parents=True, exist_ok=True)
    atomic_write(args.json, json.dumps(results, indent=2, ensure_ascii=False) + "\n")
    if args.markdown:
        write_section(args.markdown, markdown(results))
        write_section(args.markdown, chain_markdown(chain), "default-chain")
        write_section(args.markdown, blend_markdown(blend), "blend-landing")
    for t in targets + chain["targets"]:
        print(f"{'met ' if t['met'] else 'MISS'} {t['name']}: {t['measured']} (bound {t['bound']})")
    print(f"host vs target: {agreement['lines_compared']} lines, {agreement['lines_bit_identical']} "
          f"bit-identical, {agreement['discrete_mismatches']} discrete mismatches")
    print(f"wrote {args.json}")
    if failures:
        print("embedded checks FAILED:", *failures, sep="\n  ", file=sys.stderr)
        return 1
    print("embedded checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
