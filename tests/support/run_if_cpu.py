"""Runs a test program only on a processor with the SIMD features its compiler flags ask for.

Usage: run_if_cpu.py FLAGS PROGRAM [ARGS...], FLAGS as -mavx2,-mfma. Exit status 77 (meson's
"skipped") when /proc/cpuinfo lacks one: such a program cannot even start there, as its static
initialisers already use the instructions.
"""
import os
import sys

flags, program = sys.argv[1], sys.argv[2:]
with open("/proc/cpuinfo") as f:
    have = next((line.split(":", 1)[1].split() for line in f if line.startswith("flags")), [])
wanted = [w[2:] for w in flags.split(",") if w.startswith("-m")]
missing = [w for w in wanted if w not in have]
if missing:
    print("skipped: this processor lacks " + ", ".join(missing))
    sys.exit(77)
os.execv(program[0], program)
