"""Writes the reference of every scenario key (Markdown) from the scenario schema's source.

The schema is the serde types of ``crates/sim/src/scenario/config.rs`` (with ``[hls]`` and
``[safety]`` from ``orbhls-core``): each key, its type, its default (``#[serde(default)]``,
``impl Default``, the ``defaults`` functions) and its doc comment are read from there. With
``--check``, the key names and the enum values are also asked of the installed ``orbhls``
package: each table is given an unknown key and each enum an unknown value, and the names that
serde's error lists must be the ones read from the source, so that the page cannot drift from
what the scenario loader accepts.

    python scripts/scenario_keys.py OUT.md [--check]
"""

from __future__ import annotations

import argparse
import html
import re
import sys
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SOURCES = [
    "crates/sim/src/scenario/config.rs",
    "crates/core/src/hls/mod.rs",
    "crates/core/src/hls/compensation/mod.rs",
    "crates/core/src/safety/config.rs",
    "crates/sim/src/integrator/embedded.rs",
]
BASE_SCENARIO = ROOT / "assets" / "scenarios" / "scenario1_lwr4.toml"
# A valid entry of each array of tables, into which --check puts an unknown key or value.
PROBES = {"push": {"start": 0.5, "duration": 0.1}, "fault": {"kind": "nan_measurement", "t": 0.5}}


@dataclass
class Field:
    name: str
    ty: str
    doc: str
    serde: str


@dataclass
class Item:
    kind: str  # "struct" or "enum"
    name: str
    doc: str
    serde: str
    body: list[Field] = field(default_factory=list)
    default_variant: str | None = None


def snake(name: str) -> str:
    return re.sub(r"(?<!^)(?=[A-Z])", "_", name).lower()


def parse(text: str, items: dict[str, Item], consts: dict[str, str], fns: dict[str, str]):
    """Structs, enums, `impl Default` bodies, constants and `fn x() -> T { expr }`."""
    lines = text.splitlines()
    i, doc, attrs = 0, [], []
    while i < len(lines):
        s = lines[i].strip()
        if s.startswith("///"):
            doc.append(s[3:].strip())
        elif s.startswith("#["):
            attr = s
            while attr.count("[") > attr.count("]") or attr.count("(") > attr.count(")"):
                i += 1
                attr += " " + lines[i].strip()
            attrs.append(attr)
        elif m := re.match(r"pub (struct|enum) (\w+) \{", s):
            item = Item(m[1], m[2], " ".join(doc), " ".join(a for a in attrs if "serde" in a))
            i += 1
            fdoc, fattrs = [], []
            while lines[i].strip() != "}":
                t = lines[i].strip()
                if t.startswith("///"):
                    fdoc.append(t[3:].strip())
                elif t.startswith("#["):
                    fattrs.append(t)
                    if t == "#[default]":
                        item.default_variant = "pending"
                elif fm := re.match(r"pub (\w+): (.+),$", t):
                    item.body.append(Field(fm[1], fm[2], " ".join(fdoc), " ".join(fattrs)))
                    fdoc, fattrs = [], []
                elif vm := re.match(r"(\w+)(\((\w+)\))?,$", t):
                    item.body.append(Field(vm[1], vm[3] or "", " ".join(fdoc), " ".join(fattrs)))
                    if item.default_variant == "pending":
                        item.default_variant = vm[1]
                    fdoc, fattrs = [], []
                i += 1
            items[item.name] = item
            doc, attrs = [], []
        elif m := re.match(r"impl Default for (\w+) \{", s):
            body = []
            i += 1
            while not lines[i].startswith("}"):
                body.append(lines[i])
                i += 1
            text_body = " ".join(x.strip() for x in body)
            inner = re.search(r"-> Self \{\s*Self \{(.*)\}\s*\}$", text_body)
            if inner:
                for k, v in split_fields(inner[1]):
                    fns[f"{m[1]}::{k}"] = v
        elif m := re.match(r"pub const (\w+): \w+ = (.+);", s):
            consts[m[1]] = m[2]
        elif m := re.match(r"pub fn (\w+)\(\) -> [\w:]+ \{", s):
            fns[f"defaults::{m[1]}"] = lines[i + 1].strip()
            i += 1
        else:
            if s and not s.startswith("//"):
                doc, attrs = [], []
        i += 1


def split_fields(body: str) -> list[tuple[str, str]]:
    """`a: x, b: vec![1, 2], c: [0.0; 3],` into pairs, at the top nesting level."""
    out, depth, cur = [], 0, ""
    for ch in body:
        if ch in "([{":
            depth += 1
        elif ch in ")]}":
            depth -= 1
        if ch == "," and depth == 0:
            if cur.strip():
                k, v = cur.split(":", 1)
                out.append((k.strip(), v.strip()))
            cur = ""
        else:
            cur += ch
    if cur.strip():
        k, v = cur.split(":", 1)
        out.append((k.strip(), v.strip()))
    return out


class Schema:
    def __init__(self):
        self.items: dict[str, Item] = {}
        self.consts: dict[str, str] = {}
        self.fns: dict[str, str] = {}
        for src in SOURCES:
            parse((ROOT / src).read_text(), self.items, self.consts, self.fns)
        # The `[hls]` keys whose scenario default `known_delays` sets (`given("key")`).
        config = (ROOT / SOURCES[0]).read_text()
        known = config[config.index("pub fn known_delays") :]
        self.scenario_defaults = set(re.findall(r'given\("(\w+)"\)', known))
        if not self.scenario_defaults:
            raise SystemExit("known_delays: no `given(...)` keys found")

    def value(self, expr: str) -> str:
        """A Rust default expression as TOML."""
        expr = expr.strip()
        if expr.endswith(".into()"):
            expr = expr[: -len(".into()")]
        if m := re.fullmatch(r"vec!\[(.*)\]", expr):
            return "[" + ", ".join(self.value(x) for x in m[1].split(",")) + "]"
        if expr == "Vec::new()":
            return "[]"
        if m := re.fullmatch(r"\[(.+); (\d+)\]", expr):
            return "[" + ", ".join([self.value(m[1])] * int(m[2])) + "]"
        if m := re.fullmatch(r"\[(.*)\]", expr):
            return "[" + ", ".join(self.value(x) for x in m[1].split(",")) + "]"
        if m := re.fullmatch(r"(?:[\w:]*::)?(\w+)", expr):
            name = m[1]
            if name in self.consts:
                return self.value(self.consts[name])
            if "::" in expr and name[0].isupper():
                return f'"{snake(name)}"'
        if re.fullmatch(r"-?[\d.]+(e-?\d+)?", expr):
            return expr
        if re.fullmatch(r'"[^"]*"', expr):
            return expr
        raise ValueError(f"cannot render the default {expr!r}")

    def toml_type(self, ty: str) -> str:
        ty = ty.strip()
        if m := re.fullmatch(r"Option<(.+)>", ty):
            return self.toml_type(m[1])
        if m := re.fullmatch(r"Vec<(.+)>", ty):
            return f"array of {self.toml_type(m[1])}"
        if m := re.fullmatch(r"\[\[(\w+); (\d+)\]; (\d+)\]", ty):
            return f"{m[3]} x {m[2]} {self.toml_type(m[1])}"
        if m := re.fullmatch(r"\[(\w+); (\d+)\]", ty):
            return f"{m[2]} {self.toml_type(m[1])}s"
        if ty in ("f64", "f32"):
            return "float"
        if ty in ("usize", "u64", "u32", "i64"):
            return "integer"
        if ty == "String":
            return "string"
        if ty == "bool":
            return "bool"
        if ty in self.items and self.items[ty].kind == "enum":
            return "string"
        return ty

    def default(self, owner: Item, f: Field) -> str:
        """The default of a field, or `required`."""
        m = re.search(r'default = "([\w:]+)"', f.serde)
        if m:
            return self.value(self.fns[m[1]])
        field_default = re.search(r"serde\(([^)]*\b)?default\b(?! =)", f.serde)
        struct_default = re.search(r"\bdefault\b(?! =)", owner.serde)
        if not (field_default or struct_default):
            return "required"
        if f"{owner.name}::{f.name}" in self.fns and struct_default:
            return self.value(self.fns[f"{owner.name}::{f.name}"])
        ty = f.ty
        if ty.startswith("Option<"):
            return "none"
        if ty.startswith("Vec<"):
            return "[]"
        if ty in self.items and self.items[ty].kind == "enum":
            return f'"{snake(self.items[ty].default_variant)}"'
        if ty in self.items:
            return "(table)"
        if m := re.fullmatch(r"\[(\w+); (\d+)\]", ty):
            zero = "0" if m[1].startswith("u") else "0.0"
            return "[" + ", ".join([zero] * int(m[2])) + "]"
        if ty == "String":
            return '""'
        if ty in ("f64",):
            return "0.0"
        if ty in ("usize", "u64"):
            return "0"
        raise ValueError(f"no default for {owner.name}.{f.name}: {ty}")

    def key(self, f: Field) -> str:
        m = re.search(r'rename = "(\w+)"', f.serde)
        return m[1] if m else f.name


def md(text: str) -> str:
    """A doc comment in a table cell: intra-doc links as code, pipes escaped."""
    text = re.sub(r"\[`([^`]+)`\]\([^)]*\)", r"`\1`", text)
    text = re.sub(r"\[([^\]]+)\]\((?:crate|orbhls_core|super)::[^)]*\)", r"\1", text)
    text = re.sub(r"\[`([^`]+)`\]", r"`\1`", text)
    # A pipe ends a table cell; in a code span it is written as HTML, where an entity works.
    text = re.sub(
        r"`([^`]*\|[^`]*)`",
        lambda m: "<code>" + html.escape(m[1]).replace("|", "&#124;") + "</code>",
        text,
    )
    return text.replace("|", "\\|")


@dataclass
class Table:
    path: str  # "facility.errors", "" for the top level; "push" for [[push]]
    item: Item
    doc: str
    array: bool = False
    tag: str | None = None  # the variant of a tagged enum


def tables(schema: Schema) -> list[Table]:
    out: list[Table] = []

    def walk(path: str, item: Item, doc: str, array: bool = False, tag: str | None = None):
        out.append(Table(path, item, doc, array, tag))
        for f in item.body:
            ty = f.ty
            inner = re.fullmatch(r"Vec<(\w+)>", ty)
            sub = inner[1] if inner else ty
            if sub not in schema.items:
                continue
            child = schema.items[sub]
            key = schema.key(f)
            p = f"{path}.{key}" if path else key
            if child.kind == "struct":
                walk(p, child, f.doc, array=bool(inner))
            elif 'tag = "' in child.serde:
                for v in child.body:
                    walk(
                        p,
                        schema.items[v.ty],
                        f'{f.doc} `kind = "{snake(v.name)}"`: {v.doc}',
                        tag=snake(v.name),
                    )

    walk("", schema.items["ScenarioConfig"], schema.items["ScenarioConfig"].doc)
    return out


def enum_of(schema: Schema, ty: str) -> Item | None:
    ty = re.sub(r"^(Option|Vec)<(.+)>$", r"\2", ty)
    item = schema.items.get(ty)
    return item if item and item.kind == "enum" and 'tag = "' not in item.serde else None


def render(schema: Schema) -> str:
    out = [
        "# Scenario keys",
        "",
        "Every key of a scenario file (`assets/scenarios/*.toml`), generated by "
        "`scripts/scenario_keys.py` from the scenario schema's source, "
        "`crates/sim/src/scenario/config.rs` (with `[hls]` from `orbhls_core::hls::HlsConfig` "
        "and `[safety]` from `orbhls_core::safety::SafetyConfig`), and checked against the "
        "keys the installed `orbhls` accepts. Unknown keys are errors naming the key and the "
        "file; values are range-checked when the scenario is loaded. Paths are relative to the "
        "scenario file. `required` keys have no default; `none` means the key is absent unless "
        "given. The same keys are those of `orbhls.Scenario.from_dict` and of a campaign's "
        "dotted keys (`facility.errors.mass`).",
        "",
    ]
    for t in tables(schema):
        if t.path == "":
            title = "Top level"
        elif t.array:
            title = f"`[[{t.path}]]`"
        elif t.tag:
            title = f'`[{t.path}]` with `kind = "{t.tag}"`'
        else:
            title = f"`[{t.path}]`"
        out += [f"## {title}", "", md(t.doc), ""]
        out += ["| key | type | default | meaning |", "|---|---|---|---|"]
        if t.tag:
            out.append(f'| `kind` | string | required | `"{t.tag}"` |')
        for f in t.item.body:
            ty = schema.toml_type(f.ty)
            sub = re.sub(r"^Vec<(\w+)>$", r"\1", f.ty)
            if sub in schema.items and schema.items[sub].kind == "struct":
                continue
            if sub in schema.items and 'tag = "' in schema.items[sub].serde:
                continue
            doc = md(f.doc)
            enum = enum_of(schema, f.ty)
            if enum:
                values = "; ".join(
                    f'`"{snake(v.name)}"`: {md(v.doc).rstrip(".")}' for v in enum.body
                )
                doc = f"{doc} One of: {values}"
            default = f"`{schema.default(t.item, f)}`"
            if t.path == "hls" and f.name in schema.scenario_defaults:
                default = f"{default}; in a scenario, see above"
            out.append(f"| `{schema.key(f)}` | {ty} | {default} | {doc} |")
        out.append("")
    return "\n".join(out)


def check(schema: Schema) -> int:
    """Asks the installed orbhls for each table's keys and each enum's values."""
    import orbhls

    base_dir = BASE_SCENARIO.parent
    checked = 0

    def refused(config: dict) -> str:
        try:
            orbhls.Scenario.from_dict(config, base_dir=base_dir)
        except orbhls.OrbhlsError as e:
            return str(e)
        raise SystemExit(f"an unknown key or value was accepted: {config}")

    def names(msg: str) -> set[str]:
        m = re.search(r"expected (?:one of )?(.*?)(?: in `|$| at line)", msg)
        if not m:
            raise SystemExit(f"cannot read the expected names in: {msg}")
        return set(re.findall(r"`(\w+)`", m[1]))

    def where(config: dict, path: str, array: bool, tag: str | None) -> dict:
        node = config
        parts = path.split(".") if path else []
        for n, p in enumerate(parts):
            last = n == len(parts) - 1
            if last and array:
                node[p] = [dict(PROBES[p])]
                return node[p][0]
            node = node.setdefault(p, {})
        if tag:
            node.clear()
            node["kind"] = tag
        return node

    for t in tables(schema):
        config = tomllib.loads(BASE_SCENARIO.read_text())
        node = where(config, t.path, t.array, t.tag)
        node["zz_unknown"] = 1
        expected = {schema.key(f) for f in t.item.body}
        got = names(refused(config))
        if got != expected:
            raise SystemExit(
                f"[{t.path or 'top'}]: the source lists {sorted(expected)}, orbhls accepts {sorted(got)}"
            )
        checked += 1
        for f in t.item.body:
            enum = enum_of(schema, f.ty)
            if not enum:
                continue
            config = tomllib.loads(BASE_SCENARIO.read_text())
            node = where(config, t.path, t.array, t.tag)
            node[schema.key(f)] = ["zz_unknown"] if f.ty.startswith("Vec<") else "zz_unknown"
            want = {snake(v.name) for v in enum.body}
            have = names(refused(config))
            if have != want:
                raise SystemExit(
                    f"{t.path}.{f.name}: the source lists {sorted(want)}, orbhls accepts {sorted(have)}"
                )
            checked += 1
    return checked


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", type=Path)
    ap.add_argument("--check", action="store_true", help="compare with the installed orbhls")
    args = ap.parse_args()
    schema = Schema()
    text = render(schema)
    if args.check:
        n = check(schema)
        print(f"scenario keys: {n} tables and enums agree with the installed orbhls")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(text + "\n")
    print(f"scenario keys: wrote {args.out} ({text.count(chr(10) + '| `')} keys)")


if __name__ == "__main__":
    sys.exit(main())
