#!/usr/bin/python3
"""Every code snippet in README.md and docs/*.md is compiled or run
(registered by tests/cli.cmake as the ctest docs_snippets):

- ```c: compiled as C99 against include/ and libbreccia, and run;
- ```fortran: the body of a program, compiled with the breccia module and run;
- ```python: run against the build's library;
- ```julia: run when julia is installed (it is not a Debian dependency);
- every `breccia COMMAND --option` line (fenced or indented): the command
  exists and `breccia help COMMAND` lists each option.

    check_docs.py --source SRC --breccia EXE --lib LIBBRECCIA --work DIR [--cc CC] [--fc FC]
"""
import argparse
import glob
import os
import re
import shutil
import subprocess
import sys

failures = []


def check(cond, what):
    print(("ok:   " if cond else "FAIL: ") + what)
    if not cond:
        failures.append(what)
    return cond


def run(cmd, **kw):
    r = subprocess.run(cmd, capture_output=True, text=True, errors="replace", timeout=300, **kw)
    if r.returncode != 0:
        print("$ " + " ".join(cmd) + "\n" + r.stdout[-2000:] + r.stderr[-2000:])
    return r


def blocks(text):
    """(language, code, line) of each fenced block."""
    out, lang, buf, start = [], None, [], 0
    for n, line in enumerate(text.splitlines(), 1):
        m = re.match(r"^\s*```(\w*)\s*$", line)
        if m and lang is None:
            lang, buf, start = m.group(1), [], n
        elif m:
            out.append((lang, "\n".join(buf) + "\n", start))
            lang = None
        elif lang is not None:
            buf.append(line)
    return out


def main():
    p = argparse.ArgumentParser()
    for k in ("source", "breccia", "lib", "work"):
        p.add_argument("--" + k, required=True)
    p.add_argument("--cc", default="cc")
    p.add_argument("--fc", default="")
    a = p.parse_args()
    for k in ("source", "breccia", "lib", "work"):
        setattr(a, k, os.path.abspath(getattr(a, k)))
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    inc = os.path.join(a.source, "include")
    libdir = os.path.dirname(a.lib)
    env = dict(os.environ, LD_LIBRARY_PATH=libdir, BRECCIA_LIBRARY=a.lib,
               PYTHONPATH=os.path.join(a.source, "capi", "python"), PYTHONDONTWRITEBYTECODE="1")
    files = [os.path.join(a.source, "README.md")] + sorted(glob.glob(os.path.join(a.source, "docs", "*.md")))
    helps = {}
    n = 0
    for path in files:
        text = open(path).read()
        rel = os.path.relpath(path, a.source)
        for lang, code, line in blocks(text):
            n += 1
            where = f"{rel}:{line} ({lang or 'shell'})"
            d = os.path.join(a.work, f"s{n}")
            os.makedirs(d)
            if lang == "c":
                open(os.path.join(d, "s.c"), "w").write(code)
                r = run([a.cc, "-std=c99", "-Wall", "-Werror", "-I" + inc, "s.c", "-L" + libdir, "-lbreccia",
                         "-lm", "-o", "s"], cwd=d)
                check(r.returncode == 0 and run(["./s"], cwd=d, env=env).returncode == 0, f"{where} compiles and runs")
            elif lang == "fortran":
                if not a.fc:
                    print(f"skip: {where} (no Fortran compiler)")
                    continue
                open(os.path.join(d, "s.f90"), "w").write("program doc_snippet\n" + code + "end program doc_snippet\n")
                mod = os.path.join(a.source, "capi", "fortran", "breccia.f90")
                r = run([a.fc, "-J", d, mod, "s.f90", "-L" + libdir, "-lbreccia", "-o", "s"], cwd=d)
                check(r.returncode == 0 and run(["./s"], cwd=d, env=env).returncode == 0, f"{where} compiles and runs")
            elif lang == "python":
                open(os.path.join(d, "s.py"), "w").write(code)
                check(run([sys.executable, "s.py"], cwd=d, env=env).returncode == 0, f"{where} runs")
            elif lang == "julia":
                jl = shutil.which("julia")
                if not jl:
                    print(f"skip: {where} (julia is not installed; bindings_api_julia checks its ccalls)")
                    continue
                open(os.path.join(d, "s.jl"), "w").write(code)
                jenv = dict(env, JULIA_LOAD_PATH=os.path.join(a.source, "capi", "julia") + ":")
                check(run([jl, "s.jl"], cwd=d, env=jenv).returncode == 0, f"{where} runs")
        # Command lines, in fenced blocks or indented 4 spaces (not prose): the
        # command and its options exist.
        fenced = False
        for ln, line in enumerate(text.splitlines(), 1):
            if re.match(r"^\s*```", line):
                fenced = not fenced
                continue
            m = re.match(r"^\s*(?:\$ )?(?:build/bin/)?breccia ([a-z0-9]+)(.*)$", line)
            if not m or not (fenced or line.startswith("    ")):
                continue
            sub, rest = m.group(1), m.group(2).split("#")[0]
            if sub not in helps:
                r = run([a.breccia, "help", sub])
                helps[sub] = r.stdout if r.returncode == 0 else None
            if not check(helps[sub] is not None, f"{rel}:{ln}: `breccia {sub}` is a command"):
                continue
            opts = re.findall(r"(?<![\w-])(--[a-z0-9-]+|-[a-z])\b", rest)
            bad = [o for o in opts if not re.search(r"(^|[\s,])" + re.escape(o) + r"\b", helps[sub], re.M)]
            check(not bad, f"{rel}:{ln}: `breccia {sub}` has the options {opts} (unknown {bad})")
    print(f"{n} fenced blocks")
    print(f"{len(failures)} failure(s)" if failures else "all checks passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
