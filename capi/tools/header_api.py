"""Reads include/breccia/breccia.h: every function prototype, struct and enum
constant, for the binding generators and drift checks in this folder. The
header is written so that this small parser suffices: one declaration per
`BRC_API ...;`, structs as `typedef struct name { ... } name;`."""
import re
from dataclasses import dataclass, field


@dataclass
class Param:
    ctype: str  # normalised: "const double*", "int32_t", "brc_world**", ...
    name: str

    @property
    def base(self):
        return self.ctype.replace("const ", "").replace("*", "").strip()

    @property
    def stars(self):
        return self.ctype.count("*")

    @property
    def is_const(self):
        return self.ctype.startswith("const ")


@dataclass
class Function:
    name: str
    ret: str
    params: list = field(default_factory=list)
    doc: str = ""


@dataclass
class StructField:
    ctype: str
    name: str
    array: int = 0  # element count of a fixed array (char name[64]), else 0


@dataclass
class Struct:
    name: str
    fields: list = field(default_factory=list)


OPAQUE = {"brc_world", "brc_scenario"}


def _strip_comments(text):
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    return re.sub(r"//[^\n]*", " ", text)


def _norm_type(t):
    t = re.sub(r"\s+", " ", t.strip())
    t = re.sub(r"\s*\*\s*", "*", t)
    return t


def _split_decl(decl):
    """'const double* xy' -> ('const double*', 'xy')"""
    decl = _norm_type(decl)
    m = re.match(r"^(.*?)([A-Za-z_][A-Za-z0-9_]*)$", decl)
    if not m:
        raise ValueError(f"cannot parse declaration {decl!r}")
    return _norm_type(m.group(1)), m.group(2)


def parse(path):
    raw = open(path, encoding="utf-8").read()
    # Doc comments: the /// lines right above each prototype.
    docs = {}
    for m in re.finditer(r"((?:[ \t]*///[^\n]*\n)+)\s*BRC_API[^;]*?\b(brc_[a-z0-9_]+)\s*\(", raw):
        docs[m.group(2)] = " ".join(l.strip()[3:].strip() for l in m.group(1).strip().splitlines())
    text = _strip_comments(raw)
    functions = []
    for m in re.finditer(r"BRC_API\s+([^;]*?)\b(brc_[a-z0-9_]+)\s*\(([^)]*)\)\s*;", text, flags=re.S):
        ret = _norm_type(m.group(1))
        params = []
        args = m.group(3).strip()
        if args and args != "void":
            for a in args.split(","):
                params.append(Param(*_split_decl(a)))
        functions.append(Function(m.group(2), ret, params, docs.get(m.group(2), "")))
    structs = {}
    for m in re.finditer(r"typedef\s+struct\s+(\w+)\s*\{(.*?)\}\s*(\w+)\s*;", text, flags=re.S):
        s = Struct(m.group(1))
        for decl in m.group(2).split(";"):
            decl = decl.strip()
            if not decl:
                continue
            # "int32_t a, b, c" and "char name[64]"
            first, *rest = [d.strip() for d in decl.split(",")]
            ctype, name = _split_decl(re.sub(r"\[\d+\]", "", first))
            for part in [first] + rest:
                nm = re.sub(r"\[\d+\]", "", part.split()[-1] if part is not first else name)
                arr = re.search(r"\[(\d+)\]", part)
                s.fields.append(StructField(ctype, nm, int(arr.group(1)) if arr else 0))
        structs[s.name] = s
    constants = {}
    for m in re.finditer(r"\b(BRC_[A-Z0-9_]+)\s*=\s*(-?\d+)", text):
        constants[m.group(1)] = int(m.group(2))
    for m in re.finditer(r"#define\s+(BRC_[A-Z0-9_]+)\s+(-?\d+)", text):
        constants[m.group(1)] = int(m.group(2))
    return functions, structs, constants


def is_scalar_out(p):
    """A pointer parameter that is one output value (not an array)."""
    return p.stars == 1 and not p.is_const and (
        p.name.startswith("out_") or
        (p.name in ("count", "length", "size", "fragment_count") and p.base in ("int32_t", "int64_t")))


def is_struct_array(p, fn):
    """A pointer to structs that is an array (the function takes a capacity)."""
    return p.base.startswith("brc_") and p.base not in OPAQUE and p.stars == 1 and any(
        q.name == "capacity" for q in fn.params)


if __name__ == "__main__":
    import sys
    fs, ss, cs = parse(sys.argv[1] if len(sys.argv) > 1 else "include/breccia/breccia.h")
    for f in fs:
        print(f.ret, f.name, [(p.ctype, p.name) for p in f.params])
    for s in ss.values():
        print(s.name, [(x.ctype, x.name, x.array) for x in s.fields])
    print(cs)
