"""Generates the ISO_C_BINDING part of capi/fortran/breccia.f90 from the
header: the constants, one bind(c) derived type per struct and one interface
per function, between the "GENERATED" marker lines. Run after changing the
header:  python3 capi/tools/gen_fortran.py include/breccia/breccia.h capi/fortran/breccia.f90
With --check it only reports whether the file is up to date (a ctest)."""
import sys

import header_api as H

BEGIN = "  ! ---- BEGIN GENERATED (capi/tools/gen_fortran.py) ----"
END = "  ! ---- END GENERATED ----"

SCALAR = {"int32_t": "integer(c_int32_t)", "int64_t": "integer(c_int64_t)", "uint64_t": "integer(c_int64_t)",
          "double": "real(c_double)", "brc_status": "integer(c_int)", "uint8_t": "integer(c_int8_t)"}
# Fortran is case-insensitive: constants that clash with a function get a new name.
RENAME = {"BRC_ABI_VERSION": "BRECCIA_ABI_VERSION"}


def wrap(line, indent):
    """Free-form lines stay under 100 columns, continued with &."""
    out, cur = [], line
    while len(cur) > 100:
        cut = cur.rfind(", ", 0, 96)
        if cut < 0:
            break
        out.append(cur[:cut + 1] + " &")
        cur = " " * (indent + 4) + cur[cut + 2:]
    out.append(cur)
    return out


def param_decl(p, fn):
    base = p.base
    if base in H.OPAQUE:
        return "type(c_ptr), value" if p.stars == 1 else "type(c_ptr), intent(out)"
    if p.stars == 0:
        return SCALAR[base] + ", value"
    if base == "char" and p.is_const:
        return "character(kind=c_char), intent(in)", "(*)"
    if H.is_struct_array(p, fn):
        return "type(c_ptr), value"
    if base.startswith("brc_"):
        return f"type({base}), intent({'in' if p.is_const else 'out'})"
    if H.is_scalar_out(p):
        return SCALAR[base] + ", intent(out)"
    return "type(c_ptr), value"  # an array or buffer, may be C_NULL_PTR


def ret_decl(t):
    if t == "const char*":
        return "type(c_ptr)"
    return SCALAR[t]


def generate(header):
    functions, structs, constants = H.parse(header)
    L = []
    L.append("  ! Constants of breccia.h (BRC_ABI_VERSION is BRECCIA_ABI_VERSION here: Fortran")
    L.append("  ! names are case-insensitive and brc_abi_version is a function).")
    for k, v in constants.items():
        L.append(f"  integer(c_int), parameter, public :: {RENAME.get(k, k)} = {v}")
    L.append("")
    for s in structs.values():
        L.append(f"  type, bind(c), public :: {s.name}")
        for f in s.fields:
            if f.array:
                L.append(f"    character(kind=c_char) :: {f.name}({f.array})")
            elif f.ctype.startswith("brc_"):
                L.append(f"    type({f.ctype}) :: {f.name}")
            else:
                L.append(f"    {SCALAR[f.ctype]} :: {f.name}")
        L.append(f"  end type {s.name}")
        L.append("")
    L.append("  ! One interface per C function, named as in C: the whole API, callable as is.")
    L.append("  interface")
    for fn in functions:
        names = ", ".join(p.name for p in fn.params)
        L += wrap(f"    function {fn.name}({names}) bind(c, name=\"{fn.name}\") result(r)", 4)
        L.append("      import")
        L.append("      implicit none")
        for p in fn.params:
            d = param_decl(p, fn)
            dims = ""
            if isinstance(d, tuple):
                d, dims = d
            L.append(f"      {d} :: {p.name}{dims}")
        L.append(f"      {ret_decl(fn.ret)} :: r")
        L.append(f"    end function {fn.name}")
    L.append("  end interface")
    L.append("  public :: " + ", ".join(f.name for f in functions[:1]))
    for k in range(1, len(functions), 3):
        L.append("  public :: " + ", ".join(f.name for f in functions[k:k + 3]))
    return "\n".join([BEGIN] + L + [END])


def splice(text, block):
    a = text.index(BEGIN)
    b = text.index(END) + len(END)
    return text[:a] + block + text[b:]


if __name__ == "__main__":
    check = "--check" in sys.argv
    args = [a for a in sys.argv[1:] if a != "--check"]
    header, target = args
    text = open(target, encoding="utf-8").read()
    new = splice(text, generate(header))
    if check:
        if new != text:
            print(f"{target} is out of date with {header}: run capi/tools/gen_fortran.py", file=sys.stderr)
            sys.exit(1)
        print(f"{target}: the generated interfaces match {header}")
    elif new != text:
        open(target, "w", encoding="utf-8").write(new)
        print(f"updated {target}")
