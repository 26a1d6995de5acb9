"""The configuration reference, generated from the schemas so that it cannot drift:

    python -m docsgen.config_reference docs/config-reference.md   # write the page
    python -m docsgen.config_reference --check docs/config-reference.md

Every leaf key of train.py's config (each agent's schema in its own table) and of evaluate.py's,
by its dotted name, with its type and default (the dataclass field), its bound (the checks the
class's ``validate`` makes on it, read from its source) and its doc (the field's docstring).
The registered names of the extension points come from their registries.
"""

from __future__ import annotations

import argparse
import ast
import dataclasses
import inspect
import sys
import textwrap
import typing
from pathlib import Path
from typing import Any

CHECKS = {  # pixelreach.checks function -> the bound it states, from its extra arguments
    "integer": lambda a: f"integer ≥ {a[0]}" + (f", ≤ {a[1]}" if len(a) > 1 else ""),
    "positive": lambda a: "> 0" + (f", ≤ {a[0]}" if a else ""),
    "within": lambda a: f"in [{a[0]}, {a[1]}]",
    "interval": lambda a: f"[lo, hi] within [{a[0]}, {a[1]}]",
    "vector": lambda a: f"{a[0]} numbers, each |x| ≤ {a[1]}",
    "choice": lambda a: f"one of {a[0]}",
    "finite": lambda a: "finite",
    "positive32": lambda a: "> 0, ≤ 3.4e38 (a float32)",
}


def field_docs(cls: type) -> dict[str, str]:
    """Each field's docstring (the string right after it in the class body), inherited too."""
    docs: dict[str, str] = {}
    for klass in reversed(cls.__mro__):
        try:
            tree = ast.parse(textwrap.dedent(inspect.getsource(klass)))
        except (OSError, TypeError):  # builtins, classes made at runtime
            continue
        body = tree.body[0].body if tree.body and isinstance(tree.body[0], ast.ClassDef) else []
        for node, after in zip(body, body[1:] + [None], strict=True):
            if isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
                text = ""
                if isinstance(after, ast.Expr) and isinstance(after.value, ast.Constant):
                    text = " ".join(str(after.value.value).split())
                elif node.lineno and (comment := _trailing_comment(klass, node)):
                    text = comment
                docs[node.target.id] = text
    return docs


def _trailing_comment(klass: type, node: ast.AnnAssign) -> str:
    lines = textwrap.dedent(inspect.getsource(klass)).splitlines()
    line = lines[node.lineno - 1]
    return line.split("#", 1)[1].strip() if "#" in line else ""


def field_bounds(cls: type) -> dict[str, str]:
    """The bounds that ``cls.validate`` (and its bases') check, per field, as text: each
    pixelreach.checks call on ``self.<field>``, and each call of a local ``require(name, ok,
    bound)`` (the camera's, which imports nothing of pixelreach)."""
    bounds: dict[str, list[str]] = {}
    for klass in reversed(cls.__mro__):
        method = klass.__dict__.get("validate")
        if method is None:
            continue
        scope = vars(sys.modules[klass.__module__])
        tree = ast.parse(textwrap.dedent(inspect.getsource(method)))
        loops = {}  # a call inside `for name in (...)` -> those names
        for node in ast.walk(tree):
            if isinstance(node, ast.For) and isinstance(node.iter, ast.Tuple):
                names = [e.value for e in node.iter.elts if isinstance(e, ast.Constant)]
                for inner in ast.walk(node):
                    loops[id(inner)] = names
        for node in ast.walk(tree):
            if not isinstance(node, ast.Call):
                continue
            for name, text in _bound_of(node, scope, loops.get(id(node), [])):
                if text and text not in bounds.setdefault(name, []):
                    bounds[name].append(text)
    return {name: "; ".join(texts) for name, texts in bounds.items()}


def _bound_of(node: ast.Call, scope: dict, loop: list[str]) -> list[tuple[str, str]]:
    func = node.func
    if isinstance(func, ast.Name) and func.id == "require" and len(node.args) == 3:
        first = node.args[0]
        names = [first.value] if isinstance(first, ast.Constant) else loop
        return [(name, _message(node.args[2], scope)) for name in names]
    if not (isinstance(func, ast.Attribute) and isinstance(func.value, ast.Name)):
        return []
    if func.value.id != "checks":
        return []
    field = _field_of(node)  # else getattr(self, name) in `for name in (...)`: each name
    names = [field] if field else loop
    extra = [_evaluated(a, scope) for a in node.args[2:]]
    if func.attr in CHECKS:
        return [(name, CHECKS[func.attr](extra)) for name in names]
    if func.attr == "require" and len(node.args) >= 4:
        return [(name, _message(node.args[3], scope)) for name in names]
    return []


def _evaluated(node: ast.expr, scope: dict) -> str:
    """A bound's value where the module can compute it (a constant, a registry's names), else
    its source text (a bound that depends on another field)."""
    try:
        value = eval(compile(ast.Expression(node), "<bound>", "eval"), dict(scope))  # noqa: S307
    except Exception:
        return ast.unparse(node)
    if isinstance(value, (tuple, list)):
        return ", ".join(map(str, value))
    return f"{value:g}" if isinstance(value, float) else str(value)


def _field_of(call: ast.Call) -> str | None:
    """The field a checks call is about: its ``self.<field>`` value argument."""
    if len(call.args) > 1:
        value = call.args[1]
        if isinstance(value, ast.Attribute) and isinstance(value.value, ast.Name):
            return value.attr
        if isinstance(value, ast.Call) and value.args:  # list(self.x), getattr(self, "x")
            inner = value.args[-1] if isinstance(value.args[-1], ast.Constant) else value.args[0]
            if isinstance(inner, ast.Attribute):
                return inner.attr
            if isinstance(inner, ast.Constant) and isinstance(inner.value, str):
                return inner.value
    return None


def _message(node: ast.expr, scope: dict) -> str:
    if isinstance(node, ast.Constant):
        return str(node.value)
    if isinstance(node, ast.JoinedStr):  # an f-string: placeholders computed where they can be
        parts = []
        for v in node.values:
            if isinstance(v, ast.Constant):
                parts.append(str(v.value))
            else:
                text = _evaluated(v.value, scope)
                parts.append(text if text != ast.unparse(v.value) else "{" + text + "}")
        return "".join(parts)
    return ast.unparse(node)


def type_name(tp: Any) -> str:
    if isinstance(tp, str):
        return tp
    if getattr(tp, "__origin__", None) is not None or isinstance(tp, type(int | None)):
        return str(tp).replace("typing.", "").replace("NoneType", "None")
    return getattr(tp, "__name__", str(tp))


def rows(cls: type, prefix: str, instance: Any = None) -> list[tuple[str, str, str, str, str]]:
    """(key, type, default, bound, doc) for every leaf field of dataclass ``cls``."""
    docs, bounds = field_docs(cls), field_bounds(cls)
    hints = typing.get_type_hints(cls)
    out = []
    for f in dataclasses.fields(cls):
        if instance is not None:
            default = getattr(instance, f.name)
        elif f.default is not dataclasses.MISSING:
            default = f.default
        elif f.default_factory is not dataclasses.MISSING:
            default = f.default_factory()
        else:
            default = "required"
        if dataclasses.is_dataclass(default) and not isinstance(default, type):
            out += rows(type(default), f"{prefix}{f.name}.", default)
            continue
        tp = hints.get(f.name, f.type)
        nested = [a for a in typing.get_args(tp) if dataclasses.is_dataclass(a)]
        if nested and default is None:  # an optional sub-config (camera2): its keys when set
            out.append((f"{prefix}{f.name}", type_name(tp), "null", "", docs.get(f.name, "")))
            out += rows(nested[0], f"{prefix}{f.name}.")
            continue
        shown = "null" if default is None else repr(default)
        out.append((f"{prefix}{f.name}", type_name(tp), shown, bounds.get(f.name, ""),
                    docs.get(f.name, "")))  # fmt: skip
    return out


def table(entries) -> str:
    def cell(text: str) -> str:
        return str(text).replace("|", "\\|").replace("\n", " ")

    lines = ["| key | type | default | bound | doc |", "|---|---|---|---|---|"]
    lines += [f"| `{k}` | {cell(t)} | `{cell(d)}` | {cell(b)} | {cell(doc)} |"
              for k, t, d, b, doc in entries]  # fmt: skip
    return "\n".join(lines)


def render() -> str:
    from pixelreach.agent import AGENTS
    from pixelreach.env.registry import CONTROLS, REWARDS, ROBOTS, TASKS
    from pixelreach.training import agents
    from pixelreach.training.config import Config
    from pixelreach.training.evaluate import EvalConfig

    top = [r for r in rows(Config, "") if not r[0].startswith("agent")]
    parts = [
        "# Configuration reference",
        "",
        "Generated by `python -m docsgen.config_reference docs/config-reference.md` "
        "from the dataclass schemas (their fields, defaults and docstrings) and their "
        "`validate` methods (the bounds); `make docs` regenerates it and a test fails when it "
        "is stale. Any key is an override: `python train.py env.max_steps=50 agent.n_step=3`.",
        "",
        "## Names of the extension points",
        "",
        "| key | registered names |",
        "|---|---|",
        f"| `agent=` | {', '.join(agents.kinds())} |",
        f"| `env.task` | {', '.join(TASKS)} |",
        f"| `env.control` | {', '.join(CONTROLS)} |",
        f"| `env.reward` | {', '.join(REWARDS)} |",
        f"| `env.robot` | {', '.join(ROBOTS)} |",
        "",
        "## train.py: the run, the env and training",
        "",
        table(top),
    ]
    for kind in agents.kinds():
        cls = AGENTS[kind]
        parts += [
            "",
            f"## train.py: `agent={kind}` ({cls.__name__})",
            "",
            table(rows(agents.config_class(kind), "agent.")),
        ]
    parts += ["", "## evaluate.py", "", table(rows(EvalConfig, ""))]
    return "\n".join(parts) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m docsgen.config_reference")
    parser.add_argument("page", type=Path, help="the Markdown page to write (or check)")
    parser.add_argument("--check", action="store_true", help="fail if the page is stale")
    args = parser.parse_args(argv)
    text = render()
    if args.check:
        if not args.page.is_file() or args.page.read_text() != text:
            fix = f"python -m docsgen.config_reference {args.page}"
            print(f"{args.page} is stale: {fix} writes it", file=sys.stderr)
            return 1
        return 0
    args.page.write_text(text)
    print(f"wrote {args.page}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
