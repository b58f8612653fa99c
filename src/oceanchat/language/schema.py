"""The exact output schema of an LLM backend for one scene: a JSON Schema and an equivalent GBNF grammar.

:func:`goal_schema_for_scene` builds a JSON Schema in which the answer is a discriminated union by
``kind`` (``goal`` / ``clarification`` / ``refusal``), each task a closed object discriminated by
``action``, ids are enums taken from the scene (landmark ids, canyon ids, all ids for survey targets and
no-go zones), the task actions are the vehicle's (no ``take_photo`` without a camera) and every number
has the range of the Goal model and of the vehicle's envelope (depth rating, speed, range, operating
area). Every property is required (optional values are ``null``), so the shape has no optional parts:
any document valid under it parses into a :class:`Goal` that :func:`ground` accepts unchanged, with one
exception a JSON Schema cannot express: ``min_depth_m`` > ``max_depth_m`` (grounding then refuses).

:func:`schema_to_gbnf` converts that schema (the small dialect this module writes: ``const``,
``enum``, ``oneOf`` / ``anyOf``, closed objects whose properties are all required, arrays with
``prefixItems`` or ``items`` and item bounds, strings with length bounds, numbers and integers with
``minimum`` / ``exclusiveMinimum`` / ``maximum``) into a llama.cpp GBNF grammar that enforces all of it
during decoding, numeric ranges included (llama.cpp's own JSON-Schema conversion ignores the ranges
of floating-point numbers). The grammar accepts a subset of the schema: compact JSON with properties in
schema order, numbers with at most :data:`DECIMALS` decimals and no exponent, strings without escapes.

:func:`canonical_goal_dict` writes a Goal in that form (the few-shot examples use it).
"""

from __future__ import annotations

import json
import math
import re
import typing
from dataclasses import dataclass
from typing import Any

from pydantic import BaseModel

from oceanchat.core.errors import ConfigError
from oceanchat.language.goal import (
    COMPOUND_TASKS,
    PRIMITIVE_ACTIONS,
    Constraints,
    Goal,
    GoalKind,
    Task,
    task_to_dict,
)
from oceanchat.language.scene import SceneSummary

#: Decimals a number may have in the grammar (enough for feet and yards converted to metres).
DECIMALS = 3
#: Default bounds of the LLM's answer: tasks in one goal, characters in a question or a reason.
MAX_TASKS = 16
MAX_TEXT_CHARS = 160
MAX_NO_GO_AREAS = 4
MAX_ALTITUDE_M = 100.0
MAX_TURNS = 20


# --- the JSON Schema ----------------------------------------------------------------------------------


def _num(lo: float, hi: float, exclusive_lo: bool = False) -> dict[str, Any]:
    """A number in [lo, hi] (or (lo, hi]); bounds rounded inward to whole numbers."""
    lo_i, hi_i = math.ceil(lo), math.floor(hi)
    if hi_i < lo_i or (exclusive_lo and hi_i == lo_i):
        raise ConfigError("schema", f"empty number range [{lo:g}, {hi:g}]")
    d: dict[str, Any] = {"type": "number", "maximum": hi_i}
    d["exclusiveMinimum" if exclusive_lo else "minimum"] = lo_i
    return d


def _nullable(s: dict[str, Any]) -> dict[str, Any]:
    return {"anyOf": [s, {"type": "null"}]}


def _enum(values: list[str]) -> dict[str, Any]:
    return {"type": "string", "enum": list(values)}


def _obj(props: dict[str, Any]) -> dict[str, Any]:
    return {"type": "object", "properties": props, "required": list(props), "additionalProperties": False}


def _const(value: str) -> dict[str, Any]:
    return {"const": value}


def _vec3(north: dict[str, Any], east: dict[str, Any], down: dict[str, Any]) -> dict[str, Any]:
    return {"type": "array", "prefixItems": [north, east, down], "items": False, "minItems": 3, "maxItems": 3}


def _text(max_chars: int) -> dict[str, Any]:
    return {"type": "string", "minLength": 1, "maxLength": max_chars}


@dataclass(frozen=True)
class SchemaLimits:
    """Bounds of the answer that the scene does not set."""

    max_tasks: int = MAX_TASKS
    max_text_chars: int = MAX_TEXT_CHARS


def task_actions(scene: SceneSummary) -> list[str]:
    """The task actions this vehicle in this scene can be given (ids must exist for the ones that need one)."""
    env = scene.envelope
    actions = [a for a in (*PRIMITIVE_ACTIONS, *COMPOUND_TASKS) if a != "take_photo" or env.has_camera]
    if not scene.landmarks:
        actions = [a for a in actions if a not in ("go_to_landmark", "inspect_object", "circle")]
    if not _canyon_ids(scene):
        actions = [a for a in actions if a != "transit_canyon"]
    return actions


def task_models() -> dict[str, type[BaseModel]]:
    """The task models of the Goal schema by action name (from the ``Task`` union)."""
    union = typing.get_args(Task)[0]
    return {m.model_fields["action"].default: m for m in typing.get_args(union)}


def _allows_none(annotation: Any) -> bool:
    return type(None) in typing.get_args(annotation)


def _canyon_ids(scene: SceneSummary) -> list[str]:
    return [r.id for r in scene.canyons() if r.exit_ned_m is not None]


def goal_schema_for_scene(scene: SceneSummary, limits: SchemaLimits | None = None) -> dict[str, Any]:
    """The JSON Schema of an answer for ``scene`` (see the module docstring)."""
    lim = limits or SchemaLimits()
    env = scene.envelope
    rng = env.max_range_m
    depth = _num(0.0, env.depth_rating_m)
    dist = _num(0.0, rng, exclusive_lo=True)
    if scene.operating_area_ne_m is not None:
        n0, n1, e0, e1 = scene.operating_area_ne_m
        north, east = _num(n0, n1), _num(e0, e1)
    else:
        north, east = _num(-rng, rng), _num(-rng, rng)
    position = _vec3(north, east, depth)
    landmark_ids = [lm.id for lm in scene.landmarks]
    all_ids = landmark_ids + [r.id for r in scene.regions]
    canyons = _canyon_ids(scene)
    primitive = [a for a in PRIMITIVE_ACTIONS if a != "take_photo" or env.has_camera]

    id_sets = {"landmark_id": landmark_ids, "region_id": canyons, "target_id": all_ids}
    ranges: dict[str, dict[str, Any]] = {
        "angle_deg": _num(0.0, 360.0, exclusive_lo=True),
        "distance_m": dist, "width_m": dist, "length_m": dist, "track_spacing_m": _num(1.0, rng),
        "depth_m": depth, "position_ned_m": position, "center_ned_m": position,
        "turns": {"type": "integer", "minimum": 1, "maximum": MAX_TURNS},
    }
    models = task_models()
    variants: dict[str, dict[str, Any]] = {}
    for action in task_actions(scene):
        props: dict[str, Any] = {"action": _const(action)}
        for fname, finfo in models[action].model_fields.items():
            if fname == "action":
                continue
            if fname in id_sets:
                s: dict[str, Any] = _enum(id_sets[fname]) if id_sets[fname] else {"type": "null"}
            elif fname in ranges:
                s = ranges[fname]
            else:
                raise ConfigError("schema", f"task field {action}.{fname} has no range in the LLM schema "
                                            "(oceanchat.language.schema): add one")
            props[fname] = _nullable(s) if _allows_none(finfo.annotation) and s.get("type") != "null" else s
        variants[action] = _obj(props)
    task = {"oneOf": list(variants.values())}

    end_depth = _nullable(depth)
    ends = []
    if landmark_ids:
        ends.append(_obj({"kind": _const("landmark"), "landmark_id": _enum(landmark_ids), "depth_m": end_depth}))
    if canyons:
        for k in ("canyon_exit", "canyon_entry"):
            ends.append(_obj({"kind": _const(k), "region_id": _enum(canyons), "depth_m": end_depth}))
    ends.append(_obj({"kind": _const("position"), "position_ned_m": position, "depth_m": end_depth}))
    for k in ("start", "surface", "after_tasks"):
        ends.append(_obj({"kind": _const(k), "depth_m": end_depth}))

    constraint_ranges: dict[str, dict[str, Any]] = {
        "max_depth_m": depth, "min_depth_m": depth, "min_altitude_m": _num(0.0, MAX_ALTITUDE_M),
        "speed_m_s": _num(0.0, env.max_speed_m_s, exclusive_lo=True),
        "no_go_ids": {"type": "array", "items": _enum(all_ids), "maxItems": len(all_ids)} if all_ids
        else {"type": "array", "maxItems": 0},
        "no_go_areas": {"type": "array", "items": _obj({"center_ned_m": position, "radius_m": dist}),
                        "maxItems": MAX_NO_GO_AREAS},
    }
    cprops: dict[str, Any] = {}
    for fname, finfo in Constraints.model_fields.items():
        if fname not in constraint_ranges:
            raise ConfigError("schema", f"constraint {fname} has no range in the LLM schema "
                                        "(oceanchat.language.schema): add one")
        s = constraint_ranges[fname]
        cprops[fname] = _nullable(s) if _allows_none(finfo.annotation) else s
    constraints = _obj(cprops)
    goal = _obj({
        "kind": _const("goal"),
        "end_state": {"oneOf": ends},
        "tasks": {"type": "array", "items": task, "minItems": 1, "maxItems": lim.max_tasks},
        "available_actions": {"type": "array", "items": _enum(primitive), "maxItems": len(primitive)},
        "constraints": constraints,
    })
    clarification = _obj({"kind": _const("clarification"), "question": _text(lim.max_text_chars)})
    refusal = _obj({"kind": _const("refusal"), "reason": _text(lim.max_text_chars)})
    return {"title": "Goal", "oneOf": [goal, clarification, refusal]}


# --- the canonical form of a Goal ---------------------------------------------------------------------


def canonical_goal_dict(goal: Goal, scene: SceneSummary) -> dict[str, Any]:
    """``goal`` in the schema's form: every property of its variant present (``null`` when unset), in
    schema order, without ``start_state`` and ``reasoning`` (the model does not write those)."""
    if goal.kind is GoalKind.CLARIFICATION:
        return {"kind": "clarification", "question": goal.question}
    if goal.kind is GoalKind.REFUSAL:
        return {"kind": "refusal", "reason": goal.reason}
    schema = goal_schema_for_scene(scene)
    goal_props = schema["oneOf"][0]["properties"]
    end = goal.end_state
    assert end is not None  # a goal always has one (Goal's validator)
    end_variant = next(v for v in goal_props["end_state"]["oneOf"] if v["properties"]["kind"]["const"] == end.kind)
    end_d = end.model_dump(mode="json")
    task_variants = {v["properties"]["action"]["const"]: v for v in goal_props["tasks"]["items"]["oneOf"]}
    tasks = []
    for t in goal.tasks:
        full = t.model_dump(mode="json")
        variant = task_variants.get(t.action)
        tasks.append({k: full.get(k) for k in variant["properties"]} if variant else task_to_dict(t))
    c = goal.constraints.model_dump(mode="json")
    return {
        "kind": "goal",
        "end_state": {k: end_d.get(k) for k in end_variant["properties"]},
        "tasks": tasks,
        "available_actions": list(goal.available_actions),
        "constraints": {k: c.get(k) for k in goal_props["constraints"]["properties"]},
    }


def canonical_goal_json(goal: Goal, scene: SceneSummary) -> str:
    """Compact JSON of :func:`canonical_goal_dict`, numbers written as the grammar writes them."""
    return json.dumps(_round_numbers(canonical_goal_dict(goal, scene)), separators=(",", ":"))


def _round_numbers(x: Any) -> Any:
    if isinstance(x, float):
        r = round(x, DECIMALS)
        return int(r) if r == int(r) else r
    if isinstance(x, list):
        return [_round_numbers(v) for v in x]
    if isinstance(x, dict):
        return {k: _round_numbers(v) for k, v in x.items()}
    return x


# --- a tiny regular-expression tree, written out as GBNF or as a Python regex -------------------------


@dataclass(frozen=True)
class Lit:
    text: str


@dataclass(frozen=True)
class Cls:
    """A character class body, e.g. ``0-9`` or ``1-9``."""

    body: str


@dataclass(frozen=True)
class Seq:
    items: tuple[Node, ...]


@dataclass(frozen=True)
class Alt:
    items: tuple[Node, ...]


@dataclass(frozen=True)
class Rep:
    item: Node
    lo: int
    hi: int


Node = Lit | Cls | Seq | Alt | Rep


def to_gbnf(n: Node) -> str:
    if isinstance(n, Lit):
        return json.dumps(n.text)
    if isinstance(n, Cls):
        return f"[{n.body}]"
    if isinstance(n, Seq):
        return " ".join(_paren(i) for i in n.items) if n.items else '""'
    if isinstance(n, Alt):
        return " | ".join(to_gbnf(i) for i in n.items)
    if n.lo == 0 and n.hi == 1:
        return f"{_paren(n.item)}?"
    return f"{_paren(n.item)}{{{n.lo},{n.hi}}}"


def _paren(n: Node) -> str:
    s = to_gbnf(n)
    return f"({s})" if isinstance(n, Alt | Seq) and len(n.items) > 1 else s


def to_regex(n: Node) -> str:
    if isinstance(n, Lit):
        return re.escape(n.text)
    if isinstance(n, Cls):
        return f"[{n.body}]"
    if isinstance(n, Seq):
        return "".join(f"(?:{to_regex(i)})" if isinstance(i, Alt) else to_regex(i) for i in n.items)
    if isinstance(n, Alt):
        return "|".join(to_regex(i) for i in n.items)
    return f"(?:{to_regex(n.item)}){{{n.lo},{n.hi}}}"


def _digit_range(lo: str, hi: str) -> Node:
    return Lit(lo) if lo == hi else Cls(f"{lo}-{hi}")


def _same_length(lo: str, hi: str) -> list[Node]:
    """Alternatives matching exactly the digit strings of one length from ``lo`` to ``hi``."""
    if lo == hi:
        return [Lit(lo)]
    if len(lo) == 1:
        return [_digit_range(lo, hi)]
    rest = len(lo) - 1
    if lo[0] == hi[0]:
        return [Seq((Lit(lo[0]), _alt(_same_length(lo[1:], hi[1:]))))]
    if lo[1:] == "0" * rest and hi[1:] == "9" * rest:
        return [Seq((_digit_range(lo[0], hi[0]), *[Cls("0-9")] * rest))]
    alts: list[Node] = [Seq((Lit(lo[0]), _alt(_same_length(lo[1:], "9" * rest))))]
    if int(lo[0]) + 1 <= int(hi[0]) - 1:
        alts.append(Seq((_digit_range(str(int(lo[0]) + 1), str(int(hi[0]) - 1)), *[Cls("0-9")] * rest)))
    alts.append(Seq((Lit(hi[0]), _alt(_same_length("0" * rest, hi[1:])))))
    return alts


def _alt(items: list[Node]) -> Node:
    return items[0] if len(items) == 1 else Alt(tuple(items))


def int_range(lo: int, hi: int) -> Node:
    """Decimal integers from ``lo`` to ``hi`` (0 <= lo <= hi), without leading zeros."""
    if not 0 <= lo <= hi:
        raise ValueError(f"int_range needs 0 <= lo <= hi, got {lo}, {hi}")
    alts: list[Node] = []
    for width in range(len(str(lo)), len(str(hi)) + 1):
        a = max(lo, 10 ** (width - 1) if width > 1 else 0)
        b = min(hi, 10**width - 1)
        if a <= b:
            alts += _same_length(str(a), str(b).rjust(len(str(a)), "0"))
    return _alt(alts)


def _fraction(nonzero: bool = False) -> Node:
    if nonzero:  # a fraction that is not zero: it ends with a digit 1-9
        return Seq((Lit("."), Rep(Cls("0-9"), 0, DECIMALS - 1), Cls("1-9")))
    return Seq((Lit("."), Rep(Cls("0-9"), 1, DECIMALS)))


def _magnitude(lo: int, hi: int, exclusive_lo: bool) -> list[Node]:
    """Non-negative decimals x with lo <= x <= hi (lo < x when ``exclusive_lo``)."""
    alts: list[Node] = []
    start = lo
    if exclusive_lo:
        if lo < hi:
            alts.append(Seq((Lit(str(lo)), _fraction(nonzero=True))))
        start = lo + 1
    if start <= hi - 1:
        alts.append(Seq((int_range(start, hi - 1), Rep(_fraction(), 0, 1))))
    if not (exclusive_lo and lo == hi):
        alts.append(Seq((Lit(str(hi)), Rep(Lit(".0"), 0, 1))))
    return alts


def number_range(lo: int, hi: int, exclusive_lo: bool = False) -> Node:
    """Decimal numbers (at most :data:`DECIMALS` decimals, no exponent) in [lo, hi], or (lo, hi]."""
    if lo >= 0:
        return _alt(_magnitude(lo, hi, exclusive_lo))
    if exclusive_lo:
        raise ValueError("an exclusive negative lower bound is not supported")
    if hi <= 0:
        neg = Seq((Lit("-"), _alt(_magnitude(-hi, -lo, exclusive_lo=hi == 0))))
        return Alt((neg, Lit("0"))) if hi == 0 else neg
    return Alt((Seq((Lit("-"), _alt(_magnitude(0, -lo, exclusive_lo=True)))), *_magnitude(0, hi, False)))


# --- JSON Schema (this module's dialect) to GBNF ------------------------------------------------------

_STRING_CHAR = r'[^"\\\x00-\x1f\x7f]'


class _Gbnf:
    def __init__(self) -> None:
        self.rules: dict[str, str] = {}
        self._by_body: dict[str, str] = {}

    def rule(self, hint: str, body: str) -> str:
        """A named rule for ``body`` (identical bodies share one rule)."""
        if body in self._by_body:
            return self._by_body[body]
        base = re.sub(r"[^a-z0-9]+", "-", hint.lower()).strip("-") or "r"
        name, i = base, 1
        while name in self.rules:
            i += 1
            name = f"{base}-{i}"
        self.rules[name] = body
        self._by_body[body] = name
        return name

    def convert(self, s: Any, hint: str) -> str:
        """A GBNF expression for schema ``s``."""
        if not isinstance(s, dict):
            raise ConfigError("schema", f"{hint}: unsupported schema {s!r}")
        if "const" in s:
            return json.dumps(json.dumps(s["const"]))
        if "enum" in s:
            return self.rule(hint, " | ".join(json.dumps(json.dumps(v)) for v in s["enum"]))
        for key in ("oneOf", "anyOf"):
            if key in s:
                return self.rule(hint, " | ".join(self.convert(v, f"{hint}-{i}") for i, v in enumerate(s[key])))
        t = s.get("type")
        if t == "null":
            return '"null"'
        if t == "object":
            return self._object(s, hint)
        if t == "array":
            return self._array(s, hint)
        if t == "string":
            lo, hi = int(s.get("minLength", 0)), s.get("maxLength")
            if hi is None:
                raise ConfigError("schema", f"{hint}: a string needs maxLength (bounded answers)")
            char = self.rule("char", _STRING_CHAR)
            return self.rule(hint, f'"\\"" {char}{{{lo},{int(hi)}}} "\\""')
        if t in ("number", "integer"):
            excl = "exclusiveMinimum" in s
            lo = int(s["exclusiveMinimum"] if excl else s["minimum"])
            hi = int(s["maximum"])
            node = (int_range(lo, hi) if lo >= 0 else Alt((Seq((Lit("-"), int_range(1, -lo))), int_range(0, hi)))) \
                if t == "integer" else number_range(lo, hi, excl)
            return self.rule(f"num-{lo}-{hi}{'-x' if excl else ''}{'-int' if t == 'integer' else ''}",
                             to_gbnf(node))
        raise ConfigError("schema", f"{hint}: unsupported schema {s!r}")

    def _object(self, s: dict[str, Any], hint: str) -> str:
        props = s.get("properties", {})
        if s.get("additionalProperties", True) is not False or set(s.get("required", [])) != set(props):
            raise ConfigError("schema", f"{hint}: objects must be closed with every property required")
        parts = ['"{"']
        for i, (k, v) in enumerate(props.items()):
            parts.append(json.dumps(("," if i else "") + json.dumps(k) + ":"))
            parts.append(self.convert(v, f"{hint}-{k}"))
        parts.append('"}"')
        return self.rule(hint, " ".join(parts))

    def _array(self, s: dict[str, Any], hint: str) -> str:
        if "prefixItems" in s:
            items = [self.convert(v, f"{hint}-{i}") for i, v in enumerate(s["prefixItems"])]
            return self.rule(hint, '"[" ' + ' "," '.join(items) + ' "]"')
        lo, hi = int(s.get("minItems", 0)), s.get("maxItems")
        if hi is None:
            raise ConfigError("schema", f"{hint}: an array needs maxItems (bounded answers)")
        hi = int(hi)
        if hi == 0 or "items" not in s:
            return '"[]"'
        item = self.convert(s["items"], f"{hint}-item")
        more = f'("," {item}){{{max(lo - 1, 0)},{hi - 1}}}'
        body = f'"[" {item} {more} "]"'
        return self.rule(hint, body if lo >= 1 else f'"[]" | {body}')


def schema_to_gbnf(schema: dict[str, Any]) -> str:
    """A GBNF grammar (root rule ``root``) accepting compact JSON documents valid under ``schema``."""
    g = _Gbnf()
    root = g.convert(schema, "answer")
    lines = [f"root ::= {root}"] + [f"{name} ::= {body}" for name, body in g.rules.items()]
    return "\n".join(lines) + "\n"


def goal_grammar_for_scene(scene: SceneSummary, limits: SchemaLimits | None = None) -> str:
    """The GBNF grammar of :func:`goal_schema_for_scene`."""
    return schema_to_gbnf(goal_schema_for_scene(scene, limits))
