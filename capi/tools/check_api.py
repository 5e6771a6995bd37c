"""Drift checks between include/breccia/breccia.h and the bindings (ctests):

  --julia    every ccall in capi/julia/Breccia.jl/src/*.jl names a header
             function with its exact return and argument types, every header
             function is called, and every Julia mirror struct has the C
             struct's fields in order with matching types;
  --python   capi/python/breccia/_proto.py: the PROTOTYPES table and the
             ctypes structs against the header (without loading the library);
  --fortran  capi/fortran/breccia.f90: the generated interfaces are up to date;
  --ctest    capi/tests/test_capi_errors.c calls every function of the header.

Julia itself is not needed: its source is parsed here."""
import argparse
import glob
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import header_api as H  # noqa: E402

ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))

# ---- type correspondence ------------------------------------------------------
JL_SCALAR = {"int32_t": {"Int32", "Cint"}, "int64_t": {"Int64", "Clonglong"}, "uint64_t": {"UInt64", "Culonglong"},
             "double": {"Float64", "Cdouble"}, "brc_status": {"Cint", "Int32"}, "uint8_t": {"UInt8"},
             "char": {"UInt8", "Cchar"}}


def jl_struct_name(c):
    """brc_world_def -> BrcWorldDef, brc_build_info_t -> BrcBuildInfo"""
    c = re.sub(r"_t$", "", c)
    return "".join(part.capitalize() for part in c.split("_"))


def jl_allowed(ctype, fn, param=None):
    """The Julia spellings accepted for a C parameter or return type."""
    base = ctype.replace("const ", "").replace("*", "").strip()
    stars = ctype.count("*")
    if stars == 0:
        return JL_SCALAR[base]
    if base == "char":
        if ctype.startswith("const"):
            return {"Cstring", "Ptr{UInt8}", "Ptr{Cchar}"}
        return {"Ptr{UInt8}", "Ptr{Cchar}"}
    if base in H.OPAQUE:
        return {"Ptr{Cvoid}"} if stars == 1 else {"Ref{Ptr{Cvoid}}", "Ptr{Ptr{Cvoid}}"}
    if base.startswith("brc_"):
        j = jl_struct_name(base)
        if param is not None and H.is_struct_array(param, fn):
            return {f"Ptr{{{j}}}"}
        return {f"Ref{{{j}}}", f"Ptr{{{j}}}"}
    inner = JL_SCALAR[base]
    return {f"Ptr{{{t}}}" for t in inner} | {f"Ref{{{t}}}" for t in inner}


def split_top(s):
    """Splits at commas not inside (), {} or []."""
    out, depth, cur = [], 0, ""
    for ch in s:
        if ch in "({[":
            depth += 1
        elif ch in ")}]":
            depth -= 1
        if ch == "," and depth == 0:
            out.append(cur.strip())
            cur = ""
        else:
            cur += ch
    if cur.strip():
        out.append(cur.strip())
    return out


def balanced(text, start):
    """The text inside the parentheses opening at text[start]."""
    depth = 0
    for k in range(start, len(text)):
        if text[k] == "(":
            depth += 1
        elif text[k] == ")":
            depth -= 1
            if depth == 0:
                return text[start + 1:k]
    raise ValueError("unbalanced parentheses")


def strip_julia_comments(text):
    text = re.sub(r"#=.*?=#", "", text, flags=re.S)
    text = re.sub(r'"""(.*?)"""', lambda m: '"' * 6, text, flags=re.S)  # docstrings
    return "\n".join(re.sub(r"#.*$", "", line) for line in text.splitlines())


def check_julia(functions, structs):
    errors = []
    srcs = sorted(glob.glob(os.path.join(ROOT, "capi", "julia", "Breccia.jl", "src", "*.jl")))
    if not srcs:
        return ["no Julia sources found"]
    text = "\n".join(strip_julia_comments(open(p, encoding="utf-8").read()) for p in srcs)
    by_name = {f.name: f for f in functions}
    called = set()
    ncalls = 0
    for m in re.finditer(r"\bccall\s*\(", text):
        inside = balanced(text, m.end() - 1)
        parts = split_top(inside)
        ncalls += 1
        if len(parts) < 3:
            errors.append(f"ccall with fewer than 3 parts: ccall({inside[:80]}...)")
            continue
        target, ret, argtypes = parts[0], parts[1], parts[2]
        tm = re.match(r"^\(\s*:(\w+)\s*,", target)
        if not tm:
            errors.append(f"ccall target must be (:name, lib): {target}")
            continue
        name = tm.group(1)
        fn = by_name.get(name)
        if fn is None:
            errors.append(f"ccall of {name}, which is not in the header")
            continue
        called.add(name)
        if ret.replace(" ", "") not in {t.replace(" ", "") for t in jl_allowed(fn.ret, fn)}:
            errors.append(f"{name}: returns {ret}, the header says {fn.ret} (allowed: {sorted(jl_allowed(fn.ret, fn))})")
        if not (argtypes.startswith("(") and argtypes.endswith(")")):
            errors.append(f"{name}: argument types must be a tuple literal, got {argtypes}")
            continue
        jts = split_top(argtypes[1:-1])
        if len(jts) != len(fn.params):
            errors.append(f"{name}: {len(jts)} argument types, the header has {len(fn.params)}")
        else:
            for jt, p in zip(jts, fn.params):
                ok = {t.replace(" ", "") for t in jl_allowed(p.ctype, fn, p)}
                if jt.replace(" ", "") not in ok:
                    errors.append(f"{name}: argument {p.name} is {jt}, the header says {p.ctype} "
                                  f"(allowed: {sorted(ok)})")
        nvals = len(parts) - 3
        if nvals != len(fn.params):
            errors.append(f"{name}: passes {nvals} values for {len(fn.params)} parameters")
    for f in functions:
        if f.name not in called:
            errors.append(f"{f.name} is in the header but never called from Julia")
    # mirror structs
    jstructs = {}
    for m in re.finditer(r"^\s*(?:mutable\s+)?struct\s+(\w+)\s*\n(.*?)^\s*end\b", text, flags=re.S | re.M):
        fields = []
        for line in m.group(2).splitlines():
            fm = re.match(r"^\s*(\w+)\s*::\s*(.+?)\s*$", line)
            if fm:
                fields.append((fm.group(1), fm.group(2).replace(" ", "")))
        jstructs[m.group(1)] = fields
    jl_field = {"int32_t": "Int32", "int64_t": "Int64", "uint64_t": "UInt64", "double": "Float64"}
    for s in structs.values():
        j = jl_struct_name(s.name)
        if j not in jstructs:
            errors.append(f"struct {s.name}: no Julia struct {j}")
            continue
        want = []
        for f in s.fields:
            if f.array:
                want.append((f.name, f"NTuple{{{f.array},UInt8}}"))
            elif f.ctype.startswith("brc_"):
                want.append((f.name, jl_struct_name(f.ctype)))
            else:
                want.append((f.name, jl_field[f.ctype]))
        if jstructs[j] != want:
            errors.append(f"struct {j} has fields {jstructs[j]}, the header's {s.name} needs {want}")
    if not errors:
        print(f"Julia: {ncalls} ccalls and {len(structs)} structs match the header's {len(functions)} functions")
    return errors


def check_python(functions, structs):
    import ctypes as C
    sys.path.insert(0, os.path.join(ROOT, "capi", "python", "breccia"))
    import _proto as P  # no library is loaded by this module
    errors = []
    scalar = {"int32_t": C.c_int32, "int64_t": C.c_int64, "uint64_t": C.c_uint64, "double": C.c_double,
              "brc_status": C.c_int, "uint8_t": C.c_uint8}
    cls_of = P.STRUCTS

    def expected(ctype, fn, param=None):
        base = ctype.replace("const ", "").replace("*", "").strip()
        stars = ctype.count("*")
        if stars == 0:
            return scalar[base]
        if base == "char":
            return C.c_char_p
        if base in H.OPAQUE:
            return C.c_void_p if stars == 1 else C.POINTER(C.c_void_p)
        if base.startswith("brc_"):
            return C.POINTER(cls_of[base])
        return C.POINTER(scalar[base])

    names = [f.name for f in functions]
    if list(P.PROTOTYPES) != names:
        missing = set(names) - set(P.PROTOTYPES)
        extra = set(P.PROTOTYPES) - set(names)
        errors.append(f"PROTOTYPES differ from the header: missing {sorted(missing)}, extra {sorted(extra)}"
                      + ("" if missing or extra else " (order differs)"))
    for f in functions:
        if f.name not in P.PROTOTYPES:
            continue
        res, args = P.PROTOTYPES[f.name]
        if res is not expected(f.ret, f):
            errors.append(f"{f.name}: restype {res}, the header says {f.ret}")
        if len(args) != len(f.params):
            errors.append(f"{f.name}: {len(args)} argtypes, the header has {len(f.params)}")
            continue
        for a, p in zip(args, f.params):
            if a is not expected(p.ctype, f, p):
                errors.append(f"{f.name}: argument {p.name} is {a}, the header says {p.ctype}")
    for s in structs.values():
        cls = cls_of.get(s.name)
        if cls is None:
            errors.append(f"struct {s.name} has no ctypes mirror")
            continue
        want = []
        for fld in s.fields:
            if fld.array:
                want.append((fld.name, C.c_char * fld.array))
            elif fld.ctype.startswith("brc_"):
                want.append((fld.name, cls_of[fld.ctype]))
            else:
                want.append((fld.name, scalar[fld.ctype]))
        got = [(n.rstrip("_"), t) for n, t in cls._fields_]
        same = len(got) == len(want) and all(
            gn == wn and (gt is wt or (hasattr(gt, "_length_") and hasattr(wt, "_length_")
                                       and gt._length_ == wt._length_ and gt._type_ is wt._type_))
            for (gn, gt), (wn, wt) in zip(got, want))
        if not same:
            errors.append(f"ctypes {cls.__name__} fields {got} != header {s.name} {want}")
    if P.ABI_VERSION != H.parse(ARGS.header)[2]["BRC_ABI_VERSION"]:
        errors.append("_proto.ABI_VERSION differs from BRC_ABI_VERSION")
    if not errors:
        print(f"Python: {len(P.PROTOTYPES)} prototypes and {len(cls_of)} structs match the header")
    return errors


def check_fortran():
    import gen_fortran
    target = os.path.join(ROOT, "capi", "fortran", "breccia.f90")
    text = open(target, encoding="utf-8").read()
    if gen_fortran.splice(text, gen_fortran.generate(ARGS.header)) != text:
        return [f"{target} is out of date: run python3 capi/tools/gen_fortran.py {ARGS.header} {target}"]
    print("Fortran: the generated interfaces match the header")
    return []


def check_ctest(functions):
    src = os.path.join(ROOT, "capi", "tests", "test_capi_errors.c")
    text = open(src, encoding="utf-8").read()
    missing = [f.name for f in functions if not re.search(r"\b" + f.name + r"\s*\(", text)]
    if missing:
        return [f"{src} never calls: {', '.join(missing)}"]
    print(f"C test: calls all {len(functions)} functions")
    return []


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--header", default=os.path.join(ROOT, "include", "breccia", "breccia.h"))
    for k in ("julia", "python", "fortran", "ctest"):
        ap.add_argument("--" + k, action="store_true")
    ARGS = ap.parse_args()
    fns, sts, _ = H.parse(ARGS.header)
    errs = []
    if ARGS.julia:
        errs += check_julia(fns, sts)
    if ARGS.python:
        errs += check_python(fns, sts)
    if ARGS.fortran:
        errs += check_fortran()
    if ARGS.ctest:
        errs += check_ctest(fns)
    for e in errs:
        print("error:", e, file=sys.stderr)
    sys.exit(1 if errs else 0)
