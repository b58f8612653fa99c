"""The offline interpreter itself: :class:`OfflineInterpreter` runs the pipeline (clean-up, checks,
clause splitting, one clause at a time through its verb's handler) and builds the :class:`Goal`.
"""

from __future__ import annotations

import functools
from typing import Any

from pydantic import ValidationError

from oceanchat.language import lexicon as lx
from oceanchat.language.goal import (
    ChangeDepth,
    Circle,
    Constraints,
    Goal,
)
from oceanchat.language.offline.assembly import _resolve_relative, build_goal
from oceanchat.language.offline.cleanup import (
    _apply_corrections,
    _clock_headings,
    _compounds,
    _conditions,
    _depth_bands,
    _drop_backstory,
    _drop_fillers,
    _drop_header,
    _drop_list_numbers,
    _drop_reasons,
    _drop_signoff,
    _drop_skipped,
    _list_words,
    _one_as_noun,
    _perception_questions,
    _sound_alikes,
)
from oceanchat.language.offline.constraints import (
    _MANNER_WORDS,
    _ORBIT_WORDS,
    _check_all_used,
    _check_foreign_units,
    _check_unknown_units,
    _depth_task,
    _extract_depth_phrase,
    _has_home,
    _hold_depth,
    _off_limits,
    _only_a_speed,
)
from oceanchat.language.offline.core import (
    _ABBREV,
    _BARE_OK,
    _CLAUSE_OPENERS,
    _LIMIT_NOUN_WORDS,
    _LIMIT_OPENERS,
    _PAD_WORDS,
    _SEQ_WORDS,
    _UNIT_WORDS,
    MAX_TASKS,
    _Clarify,
    _Ctx,
    _Refuse,
)
from oceanchat.language.offline.handlers import _VerbHandlers
from oceanchat.language.offline.quantities import (
    _course_number,
    _length,
    _side,
)
from oceanchat.language.offline.references import (
    _DESCRIPTION_GLUE,
    _capabilities,
    _distribute,
    _next_acts_on_it,
    _next_acts_there,
    _noun_phrase_only,
    _object_list,
    _other_target,
    _quantified,
    _resolve_target,
    _scene_nouns,
    _scene_words,
)
from oceanchat.language.offline.refusals import (
    _DESTROY_VERBS,
    _asks_to_repeat,
    _check_clock_time,
    _check_contingency,
    _check_envelope_anywhere,
    _check_manipulation,
    _check_out_of_water,
    _check_unsafe,
    _is_offtopic_request,
    _is_offtopic_subject,
    _is_question,
    _is_vague,
    _offtopic_reason,
    _vague_question,
)
from oceanchat.language.offline.repetition import (
    _DEPTH_CAPABLE,
    _attach_depth,
    _collapse_repeats,
    _extract_repetition,
    _goes_round_object,
    _repeat_blocks,
)
from oceanchat.language.offline.splitting import _DOWN_WORDS, _VERTICAL_WORDS, _has_length, _split_sequence
from oceanchat.language.offline.verbs import _verb_class
from oceanchat.language.scene import SceneSummary
from oceanchat.language.tokens import Speller, Tok, base_vocabulary, tokenize

_MAX_TURNS = int(next(m.le for m in Circle.model_fields["turns"].metadata if hasattr(m, "le")))


_RELATIVE_DEPTH_WORDS = frozenset({"deeper", "shallower", "higher", "lower"})


_PICK_WORDS = (lx.LEFT_WORDS | lx.RIGHT_WORDS | frozenset(lx.ORDINALS) | frozenset(lx.SPATIAL_ADJECTIVES)
               | frozenset(lx.DISTANCE_ADJECTIVES))


def _bare_pick(toks: list[Tok], scene_words: frozenset[str]) -> str | None:
    """'go to the left one', 'head to the second one' in a command that names no object: a pick among
    candidates that were never given (the answer to a question, said without it), so a question; it had been
    'go left 1' (a turn to port and a 1 m leg). Where a noun is said ('the reef, the left one') the resolver
    picks."""
    if any(t.text in lx.OBJECT_NOUNS or (t.text in scene_words and t.text not in _DESCRIPTION_GLUE) for t in toks):
        return None
    for i, t in enumerate(toks):
        if not (t.is_num and t.num == 1.0) or i < 2 or toks[i - 1].text not in _PICK_WORDS \
                or toks[i - 2].text not in {"the", "that"}:
            continue
        nxt = toks[i + 1].text if i + 1 < len(toks) else ""
        if nxt in _UNIT_WORDS or nxt in {"times", "time", "x"}:
            continue
        return f"{toks[i - 2].text} {toks[i - 1].text} one"
    return None


def _relative_depth_only(toks: list[Tok]) -> bool:
    """'ten metres deeper', '5 m shallower' on their own (no 'than', no 'max'): a change of depth by that much,
    not a limit (it had been a silent minimum depth)."""
    words = [t.text for t in toks if not t.is_punct]
    return bool(set(words) & _RELATIVE_DEPTH_WORDS) and all(
        t.is_num or t.text in _UNIT_WORDS or t.text in _RELATIVE_DEPTH_WORDS or t.text in {
            "a", "further", "more", "another", "some", "go", "about", "roughly"} for t in toks if not t.is_punct)


def _check_orbit_turns(tasks: list[Any]) -> None:
    """'circle the buoy 100 times': more orbits of one object in a row than a circle task may hold is refused
    (it had been cut to the limit without a word)."""
    runs: list[tuple[Any, int]] = []
    prev: Any = None
    for t in tasks:
        key = (t.landmark_id, t.depth_m) if isinstance(t, Circle) else None
        if key is not None and key == prev:
            runs[-1] = (key, runs[-1][1] + t.turns)
        elif key is not None:
            runs.append((key, t.turns))
        prev = key
    for (lm, _depth), turns in runs:
        if turns > _MAX_TURNS:
            raise _Refuse(f"{turns} orbits of {lm} is more than the {_MAX_TURNS} one circle task may hold; "
                          "give fewer turns")


# a motion said only with its speed after a task ("..., moving at 1 knot"): lemmas, as the tokenizer gives them
# what 'going' as a journey goes on with ("going forward 50 m", "going to the buoy", "going back home")
_GOING_ON = frozenset({"to", "towards", "toward", "through", "across", "along", "back", "home", "round", "around",
                       "over", "past", "left", "right", "north", "south", "east", "west"})
_MOTION_VERBS = frozenset({"move", "travel", "go", "run", "proceed", "swim", "cruise", "transit", "going", "moving",
                           "travelling", "traveling", "running", "proceeding", "swimming"})
_HOLD_VERBS = frozenset({"hold", "stay", "remain", "maintain", "keep"})
_HOLD_TAILS = frozenset({("",), ("there",), ("it",), ("it", "there"), ("depth",), ("that", "depth"), ("this", "depth"),
                         ("the", "depth"), ("at", "that", "depth"), ("at", "this", "depth"), ("at", "the", "depth"),
                         ("that", "depth", "there"), ("it", "at", "that", "depth"), ("steady",), ("it", "steady"),
                         ("there", "steady"), ("at", "that", "level"), ("that", "level")})


def _bare_depth_hold(toks: list[Tok]) -> bool:
    """'and hold', 'and hold there', 'then hold that depth', 'stay at that depth': a hold with no duration,
    place or number of its own (only a hold of the depth just gone to)."""
    words = [t.text for t in toks if not t.is_punct]
    while words and (words[0] in {"and", "then", "just"} or words[0] in lx.SEQUENCE_FILLERS):
        words = words[1:]
    while words and words[-1] == "please":
        words = words[:-1]
    if not words or words[0] not in _HOLD_VERBS or any(t.is_num for t in toks):
        return False
    tail = tuple(words[1:]) or ("",)
    return tail in _HOLD_TAILS


def _name_the_other(toks: list[Tok], ctx: _Ctx) -> list[Tok]:
    """'then the other reef', 'then the other one': the landmark left of its kind once the others have been
    named, written as its id (so that the clause reads as one naming it: 'then reef_1'); a question when that is
    not exactly one."""
    k = next((i for i, t in enumerate(toks) if t.text == "other" and i > 0 and toks[i - 1].text in {"the", "that"}),
             None)
    if k is None:
        return toks
    lm = _other_target(toks, ctx)
    if lm is None:
        return toks
    end = k + 2 if k + 1 < len(toks) and not toks[k + 1].is_punct and toks[k + 1].text not in _SEQ_WORDS else k + 1
    return [*toks[:k - 1], Tok(lm.id), *toks[end:]]


class OfflineInterpreter(_VerbHandlers):
    """Deterministic natural-language -> :class:`Goal` parser (no network). Thread-safe: all state of
    one call lives in a per-call context; the speller built here is read-only."""

    name = "offline"

    def __init__(self) -> None:
        vocab = base_vocabulary()
        # the abbreviations are kept as written (then expanded): 'foto' had become the unit 'foot'
        self._speller = Speller(vocab, keep=lx.COMMON_WORDS | lx.ENGLISH_WORDS | frozenset(_ABBREV) | _DESTROY_VERBS
                                | frozenset(lx.FOREIGN_UNITS),
                                short_targets=lx.SHORT_ORDER_WORDS, sound_targets=lx.OBJECT_NOUNS)
        # every word the interpreter has a meaning for: a word outside it (and the scene) names an unknown thing
        self._known = self._speller.vocabulary | lx.COMMON_WORDS | lx.DOMAIN_HINTS | frozenset(_ABBREV)
        self._scene_spellers: dict[frozenset[str], Speller] = {}

    @staticmethod
    @functools.cache
    def shared() -> OfflineInterpreter:
        """One interpreter per process, built on first use: building one indexes the whole vocabulary for
        the speller (about 20 ms), ten times what a parse takes, and a parse changes nothing in it."""
        return OfflineInterpreter()

    # -- public -------------------------------------------------------------------------------------
    def parse(self, command: str, scene: SceneSummary) -> Goal:
        """Interpret ``command`` in ``scene``. Input checks are the caller's job (see ``interpret``)."""
        scene_words = _scene_words(scene)
        toks = tokenize(command, self._speller, protected=scene_words, first=self._scene_speller(scene_words))
        toks = _clock_headings(_sound_alikes([Tok(_ABBREV.get(t.text, t.text), t.num) if t.num is None else t for t in toks]))
        command_words = tuple(t.text for t in toks)
        toks = _drop_skipped(_list_words(_drop_reasons(_conditions(_depth_bands(_compounds(_apply_corrections(_drop_backstory(_one_as_noun(_perception_questions(_drop_fillers(
            _drop_signoff(_drop_header(_drop_list_numbers(toks), scene_words))))), scene_words))))))))
        ctx = _Ctx(scene=scene, keep=self._known, scene_words=scene_words, command_words=command_words)
        words = [t.text for t in toks]
        try:
            _check_unsafe(toks, scene)
            _check_manipulation(toks)
            _check_out_of_water(toks)
            _check_clock_time(toks)
            _check_contingency(toks)
            quantity = any(t.is_num and i + 1 < len(toks) and toks[i + 1].text in _UNIT_WORDS - set(lx.TIME_UNITS)
                           for i, t in enumerate(toks)) or _course_number(toks) is not None  # "keep at 20 m"
            if not quantity and (_is_offtopic_subject(words, scene_words) or _is_offtopic_request(words)):
                raise _Refuse(_offtopic_reason(command), "out of domain")
            if not quantity and _is_question(words) and _verb_class(words) != "turn" and not any(
                    w in lx.DOMAIN_HINTS or (w in scene_words and w not in _DESCRIPTION_GLUE) for w in words) and any(
                    w.isalpha() and w not in self._known for w in words):
                # "did India win the test match yesterday?", "who won the cricket": a question about something
                # else, off-topic (a question about earlier missions is asked back)
                raise _Refuse(_offtopic_reason(command), "out of domain")
            if not quantity and not any(w in lx.DOMAIN_HINTS or w in scene_words for w in words) \
                    and _verb_class(words) != "turn":  # "do a 180"
                if _is_vague(words):
                    raise _Clarify(_vague_question(words))
                if _asks_to_repeat(words):
                    raise _Clarify("There is nothing to repeat yet: this is the first order. What should the "
                                   "vehicle do? " + _capabilities())
                deixis = set(words) & {"there", "yonder", "thither"}
                if deixis and _verb_class(words) in ("go", None):
                    # "take me there", "take us there": a journey to a place not named, a question; and a
                    # bare pointing ("over there", "somewhere over there?") is a place not named either
                    raise _Clarify(f"Where do you mean by '{sorted(deixis)[0]}'? Known objects: "
                                   f"{_object_list(scene)}")
                raise _Refuse(_offtopic_reason(command), "out of domain")
            _check_envelope_anywhere(toks, scene)
            if _is_vague(words):
                raise _Clarify(_vague_question(words))
            pick = _bare_pick(toks, scene_words)
            if pick is not None:
                raise _Clarify(f"Which object do you mean by '{pick}'? Nothing has been named for it to pick from. "
                               f"Known objects: {_object_list(scene)}")
            steps: list[Any] = []
            nouns = _scene_nouns(scene)
            for reps, block in _repeat_blocks(toks):
                block_steps: list[Any] = []
                clauses = _distribute(_split_sequence(block, nouns), ctx)
                for k_clause, clause in enumerate(clauses):
                    if not clause:
                        continue
                    ctx.next_words = [t.text for t in clauses[k_clause + 1]] if k_clause + 1 < len(clauses) else []
                    done_so_far = block_steps or steps
                    if done_so_far and isinstance(done_so_far[-1], ChangeDepth) and _bare_depth_hold(clause):
                        # "dive to 20 m and hold (there / that depth)": the vehicle holds a depth it has gone
                        # to anyway, so padding ("hold there for 10 minutes" has a duration, and is asked about)
                        continue
                    held = _hold_depth(clause, ctx) if any(isinstance(t, _DEPTH_CAPABLE) for t in block_steps) else None
                    if held is not None:
                        # "survey the wreck, maintaining 20 m": the depth to hold during the task before it
                        block_steps = _attach_depth(block_steps, held, from_end=True)
                        continue
                    ctx.block_so_far = block_steps
                    block_steps.extend(self._clause(clause, ctx))
                    if len(steps) + len(block_steps) * reps > MAX_TASKS:
                        raise _Refuse(f"the command expands to more than {MAX_TASKS} tasks; split it into shorter "
                                      "missions")
                steps.extend(block_steps * reps)
            if ctx.pending_depth_m is not None:
                steps = _attach_depth(steps, ctx.pending_depth_m, from_end=True)
                ctx.pending_depth_m = None
            if not steps:
                raise _Clarify("What should the vehicle do? I understood only constraints, not an action. "
                               + _capabilities())
            if ctx.topic is not None and not any(ctx.topic in (getattr(t, "landmark_id", None),
                                                               getattr(t, "target_id", None)) for t in steps):
                raise _Clarify(f"What should the vehicle do at the {ctx.topic}? " + _capabilities())
            _check_foreign_units(toks)  # after the tasks: a depth beyond the rating in them is refused first
            _check_unknown_units(toks, ctx)
            _check_all_used(toks, ctx)
            tasks = _collapse_repeats(_resolve_relative(steps, scene))
            _check_orbit_turns(tasks)
            if not tasks:
                raise _Clarify("I could not turn that into any vehicle action. " + _capabilities())
        except _Refuse as r:
            return Goal.refusal(f"{r.kind}: {r.reason}",
                                reasoning="offline interpreter: " + "; ".join(ctx.notes) if ctx.notes else None)
        except _Clarify as c:
            return Goal.clarification(c.question)
        except ValidationError as e:
            return Goal.clarification(_invalid_task_question(e))
        try:
            constraints = Constraints(no_go_ids=sorted(set(ctx.no_go)), **ctx.constraints)
            return build_goal(tasks, scene, constraints, reasoning="; ".join(ctx.notes) or None)
        except ValidationError as e:
            return Goal.clarification(_invalid_task_question(e))

    def _scene_speller(self, scene_words: frozenset[str]) -> Speller:
        """The scene's own words ('glider', 'warship'), tried before the base vocabulary on a word neither
        knows, so that 'the glidr' is the glider and not 'glide'."""
        key = frozenset(scene_words)
        speller = self._scene_spellers.get(key)
        if speller is None:
            nouns = scene_words & frozenset(lx.OBJECT_NOUNS)
            speller = Speller(scene_words, short_targets=nouns, sound_targets=nouns)
            if len(self._scene_spellers) < 64:
                self._scene_spellers[key] = speller
        return speller

    # -- clauses ------------------------------------------------------------------------------------
    def _clause(self, toks: list[Tok], ctx: _Ctx) -> list[Any]:
        """One clause: its depth phrase ("at 35 m", "at a depth of 25 m") is taken out first and attached
        to the clause's travelling task; a clause that is only a depth phrase waits for the next task."""
        depth, toks = _extract_depth_phrase(toks, ctx)
        if depth is not None and all(t.text in _PAD_WORDS or t.is_punct for t in toks):
            ctx.pending_depth_m = depth
            return []
        steps = self._clause_body(toks, ctx)
        bare = list(steps)
        if ctx.pending_depth_m is not None and steps:
            steps = _attach_depth(steps, ctx.pending_depth_m)
            ctx.pending_depth_m = None
        if depth is not None:
            steps = _attach_depth(steps, depth)
        n_prev = len(ctx.prev_steps)
        if steps != bare and n_prev and len(steps) == len(bare) and bare[:n_prev] == ctx.prev_steps:
            # "circle the buoy at 8 m, four times": what a later 'N times' repeats is the task with its depth
            ctx.prev_steps = list(steps[:n_prev])
        return steps

    def _clause_body(self, toks: list[Tok], ctx: _Ctx) -> list[Any]:
        words = [t.text for t in toks]
        text = " ".join(words)
        # strip leading fillers and politeness
        while words and (words[0] in lx.SEQUENCE_FILLERS or words[0] in _CLAUSE_OPENERS):
            toks, words = toks[1:], words[1:]
        if not words or all(w in _CLAUSE_OPENERS or w in _PAD_WORDS or w in {"if", "possible", "perhaps", "maybe"}
                            for w in words):
            return []
        reps, toks = _extract_repetition(toks)
        toks = _name_the_other(toks, ctx)
        words = [t.text for t in toks]
        opener = words[:2] in (["start", "with"], ["begin", "with"], ["first", "with"])
        if ((opener and _verb_class(words[2:]) is None) or (
                len(words) >= 2 and words[-1] == "first" and _verb_class(words[:-1]) is None)) and not (
                _next_acts_there(ctx) and not (set(ctx.next_words) & {"it", "there", "them", "that", "this"})):
            # ("pinnacle first, get a photo": the next order has no object of its own, so a visit there first)
            # "start with the glider: inspect it", "wreck first: circle it once": the object the next orders are
            # about, not an order itself
            topic = _resolve_target(toks[2:] if opener else toks[:-1], ctx, required=True)
            if topic.kind == "landmark" and topic.landmark is not None:
                ctx.last_landmark = ctx.topic = topic.landmark.id
                ctx.prev_verb = None
                return []
        fenced = _off_limits(words)
        if fenced is not None:
            # "the warship is off limits", "reef-east is a no-go zone": the object named is to be avoided
            toks = [Tok("avoid"), *toks[:fenced]]
            words = [t.text for t in toks]
        if not words:
            if ctx.prev_steps:
                return list(ctx.prev_steps) * (reps - 1) if reps > 1 else list(ctx.prev_steps)
            raise _Clarify(f"What should be repeated in '{text}'?")
        if words[0] in ("repeat", "again") or words[:2] in (["do", "it"], ["do", "that"], ["do", "this"]):
            if not ctx.prev_steps:
                raise _Clarify("There is nothing to repeat yet. What should the vehicle do?")
            count = reps if words[0] == "repeat" and reps > 1 else max(reps, 1)
            if words[0] == "repeat" and reps > 1:
                # "ahead 10 m, snap a photo, repeat three times": everything said so far, three times in all
                done = list(ctx.block_so_far) or list(ctx.prev_steps)
                return done * (count - 1)
            return list(ctx.prev_steps) * count
        self._speed(toks, ctx)
        if _only_a_speed(toks):
            # "..., 1.5 kn", "..., speed 1 m/s", "at 2 knots": the speed of the mission (see _speed), not a step
            return []
        if len(words) > 1 and words[0] in _MOTION_VERBS and _only_a_speed(toks[1:]) and (
                ctx.prev_steps or ctx.block_so_far):
            # "inspect the wreck, moving at 1 knot", "..., travelling at 2 knots": the speed of the task before,
            # not a step forward of its own
            return []
        if all(w in _MANNER_WORDS for w in words) and set(words) & (lx.SLOW_WORDS | {"easy"}):
            # ", nice and slow,", "easy does it": a manner of the task, read as its speed
            if "speed_m_s" not in ctx.constraints:
                self._speed([Tok("slowly")], ctx)
            return []
        held = _hold_depth(toks, ctx)
        if held is not None:  # "keep at 20 m" on its own: go to that depth and hold it
            ctx.prev_verb = "dive"
            return [_depth_task(held, ctx.scene.envelope.depth_rating_m)] * reps
        negated = any(w in lx.NEGATIONS for w in words) or (words[0] in {"avoid", "stay", "keep", "remain"} and (
            "away" in words or "clear" in words or "out" in words))
        if len(words) > 1 and words[0] == "going" and (words[1] in lx.FORWARD_WORDS or words[1] in _GOING_ON):
            # "take photos while going forward 50 m", "..., going to the wreck": the gerund of 'go' (kept as
            # written, since 'going' is an ordinary word), a journey (it had been asked about)
            toks = [Tok("go"), *toks[1:]]
            words = ["go", *words[1:]]
        verb = _verb_class(words)
        limit_clause = words[0] in {"keep", "stay", "remain", "hold", "maintain"} and bool(
            set(words) & {"above", "below", "under", "deeper", "shallower", "beneath", "over", "between", "off", "clear",
                          "least", "most", "altitude", "minimum", "maximum", "max", "min"})
        # a verb-less limit: "max depth 45 m", "minimum altitude 5 m", "depth limit 40 m", "under 2 knots"
        limit_phrase = verb in {None, "depth"} and bool(set(words) & _LIMIT_NOUN_WORDS) and any(
            t.is_num for t in toks) and not _relative_depth_only(toks)
        # "avoid the rock and the wreck": a bare object right after an avoided one is avoided too
        avoid_more = verb is None and ctx.prev_verb == "avoid" and any(
            w in lx.OBJECT_NOUNS or w in ctx.scene.ids() for w in words)
        group = _quantified(toks, ctx)
        if group is not None and (negated or verb in {"avoid", "stay"}):
            ctx.no_go.extend(lm.id for lm in group[2])  # "avoid both reefs", "stay clear of all the rocks"
            ctx.prev_verb = "avoid"
            return []
        if negated or verb in {"avoid", "stay"} or limit_clause or limit_phrase or avoid_more:
            n_go = len(ctx.no_go)
            handled = self._constraint_clause([Tok("avoid"), *toks] if avoid_more else toks, ctx,
                                              negated or avoid_more)
            if handled is not None:
                ctx.prev_verb = "avoid" if len(ctx.no_go) > n_go else None
                return handled
        if verb is None and any(w in lx.CAMERA_NOUNS for w in words) and not any(w in _UNIT_WORDS for w in words):
            verb = "photo"  # "a survey of the wreck, then photos of the reef": photos (it had been a second survey)
        if verb is None and ctx.prev_verb in {"go", "reach", "inspect", "survey", "photo"} and any(
                w in lx.OBJECT_NOUNS or w in ctx.scene.ids() for w in words) and not any(
                w in _UNIT_WORDS for w in words) and not _side(words) and not _next_acts_there(ctx) and not (
                _next_acts_on_it(ctx) and _noun_phrase_only(toks, ctx)):
            # ("then the pinnacle, survey that too": the next order acts on it, so this is the journey there)
            verb = ctx.prev_verb  # "survey reef one, then reef two", "..., then the east reef": the same action
            inherited = True
            if verb == "photo":  # "photograph the warship, then the glider": a photo of the glider
                toks = [Tok("photograph"), *toks]
                words = ["photograph", *words]
            elif verb == "survey" and any(isinstance(s, Circle) for s in ctx.prev_steps):
                # "circle reef 1 three times, then reef 2 once": an orbit again (it had been a survey of reef 2)
                toks = [Tok("circle"), *toks]
                words = ["circle", *words]
        else:
            inherited = False
        bare = verb is None and _noun_phrase_only(toks, ctx)
        if bare:
            steps_np = self._bare_noun_phrase(toks, ctx)
            if steps_np is not None:
                return steps_np
        if verb is None:
            if _side(words) or any(w in lx.COMPASS and w not in lx.AMBIGUOUS_COMPASS for w in words) or any(
                    t.is_num for t in toks):
                odd = [t.text for t in toks if not t.is_num and not t.is_punct and t.text not in _BARE_OK]
                if odd:
                    # "from 12 m away" on its own: a quantity with no task to use it
                    raise _Clarify(f"I did not understand the part '{text}' (what should '{odd[0]}' mean here?). "
                                   + _capabilities())
                if _side(words) and not any(t.is_num and i + 1 < len(toks) and toks[i + 1].text in lx.LENGTH_UNITS
                                            for i, t in enumerate(toks)):
                    verb = "turn"  # "left 90" in a run-on: a turn, whatever came before
                elif any(w in lx.FORWARD_WORDS for w in words) and not _side(words):
                    verb = "go"  # "fwd 5 m" after a turn
                elif _has_length(toks) and set(words) & _VERTICAL_WORDS:
                    # "turn right 25, then down 3 m": a change of depth (it had been read as more of the turn)
                    verb = "rise" if set(words) & _VERTICAL_WORDS - _DOWN_WORDS - {"deeper", "lower"} else "dive"
                elif _has_length(toks) and ctx.prev_verb == "turn" and not _side(words):
                    verb = "go"  # "steady on 270, then 40 m": a length after a turn is the run on the new course
                else:
                    verb = ctx.prev_verb or ("turn" if _side(words) else "go")
            elif any(w in lx.CANYON_NOUNS for w in words):
                verb = "go"
            elif _has_home(words) and (words[0] in {"back", "home", "to", "straight"} or "back" in words):
                verb = "return"  # "..., then back to base"
            elif any(w in lx.OFFTOPIC_WORDS for w in words):
                raise _Refuse(f"'{text}' is off-topic: I only pilot the underwater vehicle. " + _capabilities(),
                              "out of domain")
            elif ctx.prev_verb in {"go", "reach", "inspect", "survey", "photo"} and any(
                    w in lx.OBJECT_NOUNS or w in ctx.scene.ids() for w in words):
                verb = ctx.prev_verb
            elif ctx.prev_verb in {"surface", "dive", "rise", "turn", "check", "look", "stop"} and any(
                    w in lx.OBJECT_NOUNS or w in ctx.scene.ids() for w in words):
                # "go to the wreck, surface, then the rock": after an order with no place, a bare landmark is a
                # visit (it had been asked about: 'I did not understand the rock')
                verb = "go"
            elif any(w in lx.CAMERA_NOUNS for w in words):
                verb = "photo"
            else:
                if any(w in lx.DOMAIN_HINTS for w in words):
                    raise _Clarify(f"I did not understand '{text}'. " + _capabilities())
                # part of a command about the vehicle, but not understood: ask, do not refuse
                raise _Clarify(f"I did not understand the part '{text}'. " + _capabilities())
        if verb in {"go", "turn"} and {"round", "around"} & set(words) and (
                reps > 1 or set(words) & _ORBIT_WORDS - {"round"} or (verb == "go" and _goes_round_object(words, ctx))
        ) and _side(words) is None and (
                verb == "go" or any(w in lx.OBJECT_NOUNS or w in ctx.scene.ids() for w in words)):
            # "go round the rock twice", "swing round the buoy 3 times": an orbit, counted (not U-turns)
            verb = "survey"
        handler = getattr(self, f"_v_{verb}")
        steps: list[Any]
        if group is not None:
            # "survey both reefs", "inspect all the wrecks": the action once per landmark, in the scene's order
            k, end, cands = group
            steps = []
            for lm in cands:
                one = [*toks[:k], Tok(lm.id), *toks[end + 1:]]
                steps.extend(handler(one, [t.text for t in one], ctx))
        else:
            steps = handler(toks, words, ctx)
        if inherited and len(words) == 3 and words[0] in {"the", "that", "this"} and words[1] in _PICK_WORDS:
            before = {getattr(s, "landmark_id", None) or getattr(s, "target_id", None) for s in ctx.prev_steps}
            now = {getattr(s, "landmark_id", None) or getattr(s, "target_id", None) for s in steps} - {None}
            if now and now <= before:
                # "go to the wreck, then the northern one" with one wreck: the same object again is not what a
                # second, described one says (it had been dropped as a repeat)
                raise _Clarify(f"Which {words[2]} do you mean by '{text}'? It names the same one as before "
                               f"({', '.join(sorted(str(x) for x in now))}). Known objects: {_object_list(ctx.scene)}")
        ctx.prev_verb = verb
        ctx.prev_steps = list(steps)
        out = list(steps) * reps
        if reps > 1:
            ctx.notes.append(f"'{text}': repeated {reps} times")
        return out

    def _bare_noun_phrase(self, toks: list[Tok], ctx: _Ctx) -> list[Any] | None:
        """A clause that only names a landmark. Before an order about 'it' ("the navy ship, circle it") it is
        that order's topic; before an order with no object ("then the glider, take a picture") or as an item of
        a list with no verb yet ("first the buoy, then the rock, ..."), a visit there."""
        target = _resolve_target(toks, ctx, required=False)
        if target.kind != "landmark" or target.landmark is None:
            return None
        lm = target.landmark
        if ctx.prev_verb is not None and _next_acts_on_it(ctx):
            # "survey the wreck, then the pinnacle, survey that too": a place in the sequence of orders that the
            # next order acts on is the journey there (it had been surveyed twice, then not gone to)
            steps = self._goto_landmark(lm, ctx)
            ctx.prev_verb = "go"
            ctx.prev_steps = list(steps)
            return steps
        if set(ctx.next_words) & {"it", "there", "them", "that", "this"}:
            ctx.last_landmark = ctx.topic = lm.id
            ctx.prev_verb = None
            ctx.prev_steps = []
            return []
        if ctx.prev_verb is None or _next_acts_there(ctx):
            steps = self._goto_landmark(lm, ctx)
            ctx.prev_verb = "go"
            ctx.prev_steps = list(steps)
            return steps
        return None

    # -- speed and constraints ------------------------------------------------------------------
    def _speed(self, toks: list[Tok], ctx: _Ctx) -> None:
        env = ctx.scene.envelope
        words = [t.text for t in toks]
        speed: float | None = None
        for i, t in enumerate(toks):
            if t.is_num and i + 1 < len(toks) and toks[i + 1].text in lx.SPEED_UNITS:
                speed = float(t.num or 0.0) * lx.SPEED_UNITS[toks[i + 1].text]
                ctx.used.add(id(t))
        if speed is None and "speed_m_s" in ctx.constraints and all(w in _MANNER_WORDS for w in words):
            return  # "0.5 m/s max, nice and slow": the said speed stands
        if speed is None:
            if any(w in lx.SLOW_WORDS for w in words):
                speed = round(0.5 * env.cruise_speed_m_s, 3)
                ctx.notes.append(f"'slowly' taken as {speed:g} m/s")
            elif ("speed" in words and any(w in lx.FAST_WORDS for w in words)) or "quickly" in words:
                speed = env.max_speed_m_s
            elif "cruise" in words and "speed" in words:
                speed = env.cruise_speed_m_s
        if speed is not None:
            if speed <= 0.0 or speed > env.max_speed_m_s:
                raise _Refuse(f"a speed of {speed:.2f} m/s is outside the vehicle's envelope "
                              f"(0, {env.max_speed_m_s:g}] m/s")
            ctx.constraints["speed_m_s"] = round(speed, 3)

    def _constraint_clause(self, toks: list[Tok], ctx: _Ctx, negated: bool) -> list[Any] | None:
        words = [t.text for t in toks]
        env = ctx.scene.envelope
        nums = [i for i, t in enumerate(toks) if t.is_num]
        if nums and all(i + 1 < len(toks) and toks[i + 1].text in lx.SPEED_UNITS for i in nums) and (_verb_class(
                words) in {None, "stay"} or words[0] in _LIMIT_OPENERS):  # "keeping under 1 knot": no step forward
            return []  # "under 2 knots", "keeping to 1 m/s": the speed is already a constraint (see _speed)
        qty = _length(toks)
        if any(w in {"seabed", "seafloor", "bottom", "floor", "altitude", "ground"} for w in words) and qty:
            _length(toks, ctx.used)
            ctx.constraints["min_altitude_m"] = qty
            return []
        deeper_than = ("deeper" in words or "below" in words or "beyond" in words or "past" in words
                       or bool({"exceed", "exceeding", "exceeds", "limit", "ceiling", "more", "greater"} & set(words))
                       or "max" in words or "maximum" in words or "most" in words)
        shallower_than = "shallower" in words or "above" in words or (negated and bool({"less", "fewer"} & set(words)))
        if qty is not None and ("depth" in words or deeper_than or shallower_than):
            _length(toks, ctx.used)
            if (negated and deeper_than and not {"less", "fewer"} & set(words)) or (
                    not negated and shallower_than) or bool(
                    {"max", "maximum", "limit", "ceiling", "most"} & set(words)):
                ctx.constraints["max_depth_m"] = min(qty, env.depth_rating_m)
                if qty > env.depth_rating_m:
                    ctx.notes.append(f"depth limit {qty:g} m capped at the {env.depth_rating_m:g} m rating")
            else:
                if qty > env.depth_rating_m:
                    raise _Refuse(f"staying below {qty:g} m is outside the depth rating of {env.depth_rating_m:g} m")
                ctx.constraints["min_depth_m"] = qty
            return []
        if negated or words[0] in {"avoid", "stay", "keep", "remain"}:
            target = _resolve_target(toks, ctx, required=False, avoiding=True)
            if target.kind == "landmark" and target.landmark is not None:
                ctx.no_go.append(target.landmark.id)
                return []
            if target.kind == "canyon" and target.region is not None:
                ctx.no_go.append(target.region.id)
                return []
            if any(w in lx.OBSTACLE_NOUNS for w in words):
                ctx.notes.append("obstacle avoidance is always on (check action)")
                return []
            if negated:
                ctx.notes.append(f"ignored negated clause '{' '.join(words)}'")
                return []
        return None


def _invalid_task_question(err: ValidationError) -> str:
    """A question for a command whose numbers make no valid task ('survey a 0 by 0 m box'): which value
    broke which rule, and what to say instead (never the validator's traceback)."""
    parts = []
    for e in err.errors()[:3]:
        field = ".".join(str(x) for x in e.get("loc", ()) if not isinstance(x, int)) or "a value"
        value = e.get("input")
        shown = f" ({value:g})" if isinstance(value, int | float) and not isinstance(value, bool) else ""
        parts.append(f"{field}{shown}: {str(e.get('msg', 'not allowed')).lower()}")
    return ("I could not make a valid task from that: " + "; ".join(parts)
            + ". Please say it again with values in range (e.g. a survey of 50 by 50 m).")

