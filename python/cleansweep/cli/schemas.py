"""`cleansweep schemas`: the registry, every schema and coordination operator (also docs/schemas.md)."""

from __future__ import annotations

import argparse
import json
import sys

NAME = "schemas"


def add_parser(sub) -> None:
    s = sub.add_parser(
        "schemas",
        help="list every schema and coordination operator",
        description="List the registry: every perceptual and motor schema with its parameters, and every coordination operator.",
    )
    s.add_argument("--json", action="store_true", help="as JSON")
    s.add_argument("--markdown", action="store_true", help="as the reference page docs/schemas.md")
    s.set_defaults(func=main)


def main(a: argparse.Namespace) -> int:
    from cleansweep.registry import operators, schemas

    if a.json:
        print(json.dumps({"schemas": schemas(), "operators": operators()}, indent=2))
    elif a.markdown:
        sys.stdout.write(schemas_markdown())
    else:
        sys.stdout.write(schemas_text())
    return 0


def _param_line(p: dict) -> str:
    kind = p["kind"]
    if isinstance(kind, dict):
        choices = kind["choice"]
        value = f"{choices[int(p['default'])]}  (one of {', '.join(choices)})"
    elif kind == "bool":
        value = "true" if p["default"] else "false"
    else:
        unit = f" {p['unit']}" if p["unit"] else ""
        value = f"{p['default']:g}{unit}  [{p['min']:g}, {p['max']:g}]" + ("  whole" if kind == "int" else "")
    return f"      {p['name']:<15} = {value:<34} {p['doc']}"


def schemas_text() -> str:
    """The registry as plain text (what `cleansweep schemas` prints)."""
    from cleansweep.registry import operators, schemas

    out = []
    for cls in ("perceptual", "motor"):
        out.append(f"{cls.upper()} SCHEMAS")
        for s in schemas():
            if s["class"] != cls:
                continue
            if s["output"]:
                io = f"percept: {s['output']}"
            elif s["inputs"]:
                io = "embeds: " + ", ".join((i["percept"] or "any perceptual schema") + ("" if i["required"] else " (optional)") for i in s["inputs"])
            else:
                io = "embeds no perceptual schema"
            out.append(f"  {s['name']}  (paper: {s['paper_name']}; {io})")
            out.append(f"      {s['doc']}")
            out.extend(_param_line(p) for p in s["params"])
            out.append(f"      source: {s['source']}")
            out.append("")
    out.append("COORDINATION OPERATORS")
    for o in operators():
        out.append(f"  @{o['name']}  ({o['class']})")
        out.append(f"      {o['doc']}")
        out.append(f"      source: {o['source']}")
    return "\n".join(out) + "\n"


def schemas_markdown() -> str:
    """The registry as the reference page docs/schemas.md (`cleansweep schemas --markdown`)."""
    from cleansweep.registry import operators, schemas

    out = [
        "# Schema and operator reference",
        "",
        "Generated from the engine's registry by `cleansweep schemas --markdown > docs/schemas.md`; a test checks that",
        "this page matches the registry. Parameter names are what the builder (and the behavior language) accept.",
        "",
    ]
    for cls in ("perceptual", "motor"):
        out += [f"## {cls.capitalize()} schemas", ""]
        for s in schemas():
            if s["class"] != cls:
                continue
            out += [f"### `{s['name']}` ({s['paper_name']})", "", s["doc"], ""]
            if s["output"]:
                out.append(f"Percept: **{s['output']}**.")
            elif s["inputs"]:
                out.append(
                    "Embeds: "
                    + ", ".join(f"**{i['percept'] or 'any perceptual schema'}**" + ("" if i["required"] else " (optional)") for i in s["inputs"])
                    + "."
                )
            else:
                out.append("Embeds no perceptual schema.")
            out.append("")
            if s["params"]:
                out += ["| parameter | default | range | unit | meaning |", "|---|---|---|---|---|"]
                for p in s["params"]:
                    kind = p["kind"]
                    if isinstance(kind, dict):
                        default, rng = kind["choice"][int(p["default"])], " / ".join(kind["choice"])
                    elif kind == "bool":
                        default, rng = ("true" if p["default"] else "false"), "true / false"
                    else:
                        default, rng = f"{p['default']:g}", f"{p['min']:g} to {p['max']:g}" + (", whole" if kind == "int" else "")
                    out.append(f"| `{p['name']}` | {default} | {rng} | {p['unit']} | {p['doc']} |")
                out.append("")
            out += [f"Source: {s['source']}.", ""]
    out += ["## Coordination operators", "", "| operator | class | what it does | source |", "|---|---|---|---|"]
    for o in operators():
        out.append(f"| `@{o['name']}` | {o['class']} | {o['doc']} | {o['source']} |")
    return "\n".join(out) + "\n"
