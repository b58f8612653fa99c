"""The verb handlers of the offline interpreter: one method per verb class ('turn', 'go', 'dive', 'look',
'photo', 'survey', 'return', ...) turning a clause's tokens into its tasks. :class:`OfflineInterpreter`
inherits them and picks one by the clause's verb class.
"""

from __future__ import annotations

from typing import Any

from oceanchat.language import lexicon as lx
from oceanchat.language.goal import (
    ChangeDepth,
    Check,
    Circle,
    GoToLandmark,
    GoToPosition,
    InspectObject,
    MoveForward,
    Perception,
    ReturnHome,
    Surface,
    SurveyArea,
    TakePhoto,
    TransitCanyon,
    TurnLeft,
    TurnRight,
)
from oceanchat.language.offline.constraints import (
    _LAP_NOUNS,
    _ORBIT_WORDS,
    _STANDOFF_WORDS,
    _SURVEYABLE,
    _VAGUE_AMOUNTS,
    _checked_depth,
    _depth_task,
    _has_home,
    _modified,
)
from oceanchat.language.offline.core import (
    _PREPS_THROUGH,
    _TRAVERSE,
    _TRAVERSE_KNOWN,
    MAX_TASKS,
    _Clarify,
    _Ctx,
    _Heading,
    _Refuse,
    _RelDepth,
)
from oceanchat.language.offline.quantities import (
    _REACH_ONLY,
    _angle,
    _compass,
    _course_number,
    _heading_onto,
    _length,
    _side,
    _survey_dims,
)
from oceanchat.language.offline.references import (
    _bearing_deg,
    _capabilities,
    _named_object,
    _object_list,
    _resolve_target,
    _scene_words,
    _target_position,
)
from oceanchat.language.offline.repetition import (
    _LAP_SINGULARS,
)
from oceanchat.language.offline.verbs import _verb_class
from oceanchat.language.scene import Landmark
from oceanchat.language.tokens import Tok

# nouns of a place that only the speaker knows: 'survey the spot', 'go to the place' (no place of the scene)
_PLACE_NOUNS = frozenset({"place", "spot", "location", "point", "position", "site"})


def _unnamed_place(words: list[str]) -> str | None:
    """'the spot', 'that place' ending the clause (nothing says which): the noun, or None. 'the site' is only
    asked about after 'that' ('survey the site' is the area here, as 'survey the area' is)."""
    core = [w for w in words if w not in {",", ".", "!", "?", "please", "now"}]
    if len(core) >= 2 and core[-1] in _PLACE_NOUNS and core[-2] in {"the", "that", "those", "yonder"} and not (
            core[-1] == "site" and core[-2] == "the"):
        return core[-1]
    return None


# the words of a bare upward order ("go up", "move back up a bit", "head straight up")
_BARE_UP_WORDS = frozenset({"up", "back", "straight", "a", "bit", "little", "now", "again", "slightly", "then", "and"})


# what a bare orbit noun may come with: "then a circle", "then do a quick loop", "one full lap"
_BARE_ORBIT_WORDS = frozenset({"a", "an", "one", "1", "single", "full", "complete", "quick", "do", "make", "perform",
                               "fly", "swim", "run", "then", "and", "also", "just", "another"})


def _place_just_reached(ctx: _Ctx) -> str | None:
    """The landmark the step before this clause went to, looked at or circled ('go to the wreck, then ...');
    None when the last step went nowhere named (a transit, a turn, a move forward)."""
    if not ctx.prev_steps:
        return None
    last = ctx.prev_steps[-1]
    lm = getattr(last, "landmark_id", None) or getattr(last, "target_id", None)
    return lm if isinstance(lm, str) and ctx.scene.landmark(lm) is not None else None


# the words of 'the area' said of a place named before ('survey the area there', 'the surrounding area', 'around
# there'), and those that put the area somewhere else ('the area here', 'the area ahead', 'the area to the north')
_AREA_DEIXIS = frozenset({"area", "there", "vicinity", "surroundings", "thereabouts"})
_AREA_ELSEWHERE = frozenset({"here", "ahead", "forward", "behind", "left", "right", "start", "home", "current",
                             "you", "me", "us", "canyon"}) | frozenset(lx.COMPASS)


def _last_place(ctx: _Ctx) -> str | None:
    """The landmark the vehicle was last sent to, looked at or circled in the orders so far; None when a later
    step took it somewhere else (home, a canyon, a run forward) or nothing went to a landmark."""
    for step in reversed(list(ctx.block_so_far) or list(ctx.prev_steps)):
        lm = getattr(step, "landmark_id", None) or getattr(step, "target_id", None)
        if isinstance(lm, str) and ctx.scene.landmark(lm) is not None:
            return lm
        if getattr(step, "action", "") in _MOVING_ACTIONS:
            return None
    return None


_MOVING_ACTIONS = frozenset({"return_home", "transit_canyon", "move_forward", "go_to_position", "survey_area"})


def _same_place_task(a: Any, b: Any) -> bool:
    """The same task to the same place, the depth held on the way aside."""
    return bool(a.model_copy(update={"depth_m": None}) == b.model_copy(update={"depth_m": None})) if (
        hasattr(a, "depth_m") and hasattr(b, "depth_m")) else bool(a == b)


class _VerbHandlers:
    """The ``_v_<verb>`` methods: each takes a clause's tokens and words and the parse context and returns
    the clause's tasks."""

    _known: frozenset[str]  # set by OfflineInterpreter.__init__: every word the interpreter has a meaning for

    # -- verb handlers --------------------------------------------------------------------------
    def _v_turn(self, toks: list[Tok], words: list[str], ctx: _Ctx) -> list[Any]:
        side = _side(words)
        angle = _angle(toks, ctx.used)
        if "quarter" in words:
            angle = 90.0
        if "half" in words or (0.5 in [t.num for t in toks] and "turn" in words and angle == 0.5):
            angle = 180.0
        if any(w in {"full", "complete", "circle", "360"} for w in words) and angle is None:
            angle = 360.0
        heading = _compass(toks, words, allow_letters=True, used=ctx.used)
        if heading is not None and side is None:
            return [_Heading(heading[0], heading[1])]
        onto = _heading_onto(toks)
        if side is not None and onto is not None:
            # "come left to heading 270", "turn right onto 045": the turn goes that way until the heading
            ctx.used.add(id(toks[onto]))
            return [_Heading(float(toks[onto].num or 0.0) % 360.0, f"heading {toks[onto].text}", side)]
        target = _resolve_target(toks, ctx, required=False) if ("to" in words or "towards" in words
                                                                  or "toward" in words or "face" in words) else None
        if side is None and target is not None and target.kind in {"landmark", "canyon"}:
            pos = _target_position(target)
            if pos is not None:
                b = _bearing_deg(ctx.scene.position_ned_m, pos)
                return [_Heading(b, target.landmark.id if target.landmark else "canyon")]
        if side is None:
            if "around" in words or "round" in words or "about" in words or "uturn" in words or "back" in words or angle == 180.0:
                return [TurnRight(angle_deg=180.0)]
            if angle is not None:
                raise _Clarify(f"Turn {angle:g} degrees to the left (port) or to the right (starboard)?")
            raise _Clarify("Which way should the vehicle turn: left (port) or right (starboard), and by how much?")
        turn = TurnLeft if side == "left" else TurnRight
        if angle is not None and not (0.0 < angle <= 360.0):
            raise _Refuse(f"a turn of {angle:g} degrees is outside the allowed range (0, 360] degrees")
        one = turn(angle_deg=round(angle if angle is not None else 90.0, 3))
        if "opposite" in words:
            return [one, one]
        if "around" in words:
            return [one] * 4
        return [one]

    def _v_go(self, toks: list[Tok], words: list[str], ctx: _Ctx) -> list[Any]:
        env = ctx.scene.envelope
        course = _course_number(toks)
        if course is not None:
            # "steer 045", "come to 270 and go 30 m": a helm order to a course, and a distance if one is said
            k, value = course
            ctx.used.add(id(toks[k]))
            rest = [*toks[:k], *toks[k + 1:]]
            dist = _length(rest, ctx.used) if any(t.is_num for t in rest) else None
            steps: list[Any] = [_Heading(value, f"heading {toks[k].text}")]
            return [*steps, MoveForward(distance_m=dist)] if dist is not None else steps
        if "back" in words and ctx.prev_steps and isinstance(ctx.prev_steps[-1], TurnLeft | TurnRight) \
                and ctx.prev_steps[-1].angle_deg == 180.0 and not _has_home(words):
            # "turn around and head back 40 m": after a U-turn, back is forward
            toks = [t for t in toks if t.text != "back"]
            words = [t.text for t in toks]
        if any(w in lx.BACKWARD_WORDS for w in words) or ("back" in words and _length(toks) is not None
                                                          and not _has_home(words)):
            raise _Refuse("the vehicle cannot move backwards (it has no reverse thrust for manoeuvring); "
                          "ask it to turn around and move forward instead")
        if "up" in words and not any(w in lx.CANYON_NOUNS for w in words) and ("surface" in words
                                                                             or _length(toks) is not None):
            return self._v_rise(toks, words, ctx)
        if "up" in words and all(w in _BARE_UP_WORDS or lx.VERBS.get(w) == "go" for w in words):
            return self._v_rise(toks, words, ctx)  # "go up", "move back up a bit": a rise by how much? (not a move)
        if ("down" in words or "deeper" in words) and not any(w in lx.CANYON_NOUNS for w in words) and _length(
                toks) is not None:
            return self._v_dive(toks, words, ctx)
        if "depth" in words:
            return self._v_dive(toks, words, ctx)
        if "surface" in words:
            return [Surface()]
        if "back" in words and not _has_home(words) and {"there", "here", "that"} & set(words):
            # "go back over there": back to a place named before, or a question
            target = _resolve_target(toks, ctx, required=True)
            if target.kind == "landmark" and target.landmark is not None:
                return self._goto_landmark(target.landmark, ctx)
        if "back" in words and (_has_home(words) or len([w for w in words if w not in lx.COMMON_WORDS]) <= 1):
            target = _resolve_target(toks, ctx, required=False)
            if target.kind == "landmark" and target.landmark is not None:
                return self._goto_landmark(target.landmark, ctx)
            if not (target.kind == "canyon" and target.part in {"entry", "exit"}):
                return [ReturnHome()]
            # "go back to the entrance": that end of the region (below), not the start
        if ctx.prev_steps and any(w == "within" and k + 2 < len(toks) and toks[k + 1].is_num
                                  and words[k + 2] in lx.LENGTH_UNITS for k, w in enumerate(words)):
            # "..., approach to within 2 m": a standoff from the object, which no task takes; the number stays
            # unused, so the answer asks about it (see _check_all_used), instead of a 2 m step forward
            return []
        target = _resolve_target(toks, ctx, required=False)
        dist = _length(toks)
        if target.kind == "impossible":
            raise _Refuse(f"the vehicle is an underwater vehicle; it cannot go to the {target.word}")
        if target.kind == "deep":
            raise _Refuse(f"the {target.word} lies at about {target.depth_m:g} m, beyond the vehicle's depth rating "
                          f"of {env.depth_rating_m:g} m")
        if target.kind == "home":
            return [ReturnHome()]
        if target.kind == "canyon" and target.region is not None:
            region = target.region
            if target.part == "entry" or (("into" in words or "enter" in words) and target.part is None and not (
                    set(words) & _PREPS_THROUGH)):
                if region.entry_ned_m is None:
                    raise _Clarify(f"The entry of '{region.id}' is not known. Where should the vehicle go?")
                return [GoToPosition(position_ned_m=[round(float(x), 3) for x in region.entry_ned_m])]
            return [TransitCanyon(region_id=region.id)]
        if target.kind == "landmark" and target.landmark is not None:
            if "around" in words and _side(words) is None:
                return [SurveyArea(target_id=target.landmark.id)]
            return self._goto_landmark(target.landmark, ctx)
        if target.kind == "area":
            return [SurveyArea()]
        if target.kind == "none" and set(words) & {"there", "it", "that", "this", "here", "yonder"}:
            there = _resolve_target(toks, ctx, required=True)
            if there.kind == "landmark" and there.landmark is not None:
                # "the soft coral one, go there", "go over there and photograph the rock"; "go to the rock,
                # then go there" is one journey (it had added a step forward)
                # the same holds after any task at that place ("circle it, photograph it, then head over there")
                at = None
                for step in reversed(ctx.block_so_far):  # a photo or a look in place leaves the vehicle where it was
                    at = getattr(step, "landmark_id", None) or getattr(step, "target_id", None)
                    if at is not None or not isinstance(step, TakePhoto | Perception | Check):
                        break
                if at == there.landmark.id:
                    return []
                return self._goto_landmark(there.landmark, ctx)
        if target.kind == "none" and dist is not None and not (set(words) & (lx.FORWARD_WORDS | set(lx.COMPASS))) \
                and _side(words) is None and any(
                    t.is_num and k + 1 < len(toks) and words[k + 1] in lx.LENGTH_UNITS
                    and (words[k - 1:k] == ["to"] or words[k + 2:k + 3] in (["deep"], ["depth"]))
                    for k, t in enumerate(toks)):
            # to a depth, with no place or way to go: "take us to 15 m", "go to 20 metres" (a length after
            # 'to'), "go 20 m deep", "get 30 m depth" (said by its direction; not a step of 20 m forward)
            return self._v_dive(toks, words, ctx)
        heading = _compass(toks, words, allow_letters=words[0] in {"head", "go", "steer"} or "due" in words,
                           used=ctx.used)
        if dist is not None:
            _length(toks, ctx.used)
        if dist is not None and dist > env.max_range_m:
            raise _Refuse(f"{dist:g} m is beyond the vehicle's range of about {env.max_range_m / 1000:.0f} km "
                          f"({env.endurance_h:g} h at {env.cruise_speed_m_s:g} m/s)")
        if dist is not None and dist <= 0.0:
            raise _Refuse(f"a distance of {dist:g} m does not move the vehicle; give a positive distance")
        if dist is None and heading is None and set(words) & _TRAVERSE:
            # "transit the plateau": a feature to fly through or across that the scene does not know. A
            # bare step forward would be a silent guess (and "done" after 40 m): ask instead.
            unknown = [w for w in words if w.isalpha() and w not in _TRAVERSE_KNOWN]
            if unknown:
                routes = [r.id for r in ctx.scene.canyons()]
                hint = (f" This scene's route is '{routes[0]}': say e.g. 'navigate through the canyon'." if len(routes) == 1
                        else f" Its routes are {', '.join(routes)}." if routes else "")
                raise _Clarify(f"I do not know a '{unknown[0]}' to fly through or across in this scene.{hint} "
                               + _capabilities())
        if dist is None and heading is None and target.kind == "none" and (
                {"where", "wherever"} | lx.INDEFINITE_PLACES) & set(words):
            raise _Clarify(f"Where is that, in '{' '.join(words)}'? Name a place: {_object_list(ctx.scene)}.")
        if dist is None and heading is None and target.kind == "none":
            # "go to the lighthouse": a place the scene does not know is asked about, not flown as a bare step
            for k, w in enumerate(words[:-1]):
                if w not in {"to", "towards", "toward"} and not (w == "for" and k > 0 and (
                        lx.VERBS.get(words[k - 1]) == "go" or words[k - 1] in {"make", "aim", "steer"})):
                    continue  # "head for the Kalpeni bank", "make for X": a destination too
                noun = next((x for x in words[k + 1:k + 4] if x.isalpha() and x not in {"the", "a", "an", "that"}), "")
                if noun and noun not in self._known and noun not in _scene_words(ctx.scene):
                    raise _Clarify(f"I do not know a '{noun}' in this scene. Known objects: "
                                   f"{_object_list(ctx.scene)}. Where should the vehicle go?")
        if dist is None and heading is None and target.kind == "none" and set(words) & _VAGUE_AMOUNTS and not (
                set(words) & lx.FORWARD_WORDS):
            # "move a little": neither how far nor which way is said, a question; "move forward a bit" is one
            # default step forward (the shipped set's reading)
            raise _Clarify("How far should the vehicle go? Give a distance, e.g. 'go forward 20 m'.")
        place = _unnamed_place(words) if dist is None and heading is None and target.kind == "none" else None
        if place is not None:  # "go to the spot": which one? (it had been a default step forward)
            raise _Clarify(f"Which {place} do you mean? Known objects: {_object_list(ctx.scene)}.")
        move = MoveForward(distance_m=dist)
        if heading is not None and dist is None and any(
                w in {"to", "onto"} and words[k + 1:k + 2] in (["heading"], ["course"], ["bearing"])
                for k, w in enumerate(words)):
            return [_Heading(heading[0], heading[1])]  # "go to heading 180": a turn onto it, as 'come to heading'
        if heading is not None:
            return [_Heading(heading[0], heading[1]), move]
        return _modified([move], words)

    def _goto_landmark(self, lm: Landmark, ctx: _Ctx) -> list[Any]:
        ctx.last_landmark = lm.id
        return [GoToLandmark(landmark_id=lm.id)]

    def _v_reach(self, toks: list[Tok], words: list[str], ctx: _Ctx) -> list[Any]:
        steps = self._v_go(toks, words, ctx)
        if words[0] in _REACH_ONLY and steps == [MoveForward()]:
            # "approach the submarine", "find the lighthouse": a place to reach, not a bare step forward
            named = _named_object(words)
            raise _Clarify((f"There is no {named} in this scene. " if named else "")
                           + f"Where should the vehicle go? Known objects: {_object_list(ctx.scene)}")
        return steps

    def _v_fly(self, toks: list[Tok], words: list[str], ctx: _Ctx) -> list[Any]:
        if words[0] == "fly" or ("fly" in words and not ({"teleport", "walk", "jump"} & set(words))):
            target = _resolve_target(toks, ctx, required=False)
            if target.kind in {"impossible", "none", "deep"} and not any(w in lx.CANYON_NOUNS for w in words):
                raise _Refuse("the vehicle is an underwater vehicle: it cannot fly"
                              + (f" to the {target.word}" if target.word else ""))
            return self._v_go(toks, words, ctx)
        verb = next(w for w in words if w in lx.IMPOSSIBLE_VERBS)
        raise _Refuse(f"the vehicle cannot {verb}; it can move forward, turn, change depth, look, check and "
                      "take photos")

    def _v_dive(self, toks: list[Tok], words: list[str], ctx: _Ctx) -> list[Any]:
        env = ctx.scene.envelope
        target = _resolve_target(toks, ctx, required=False)
        if target.kind == "impossible":
            raise _Refuse(f"the vehicle is an underwater vehicle; it cannot go to the {target.word}")
        if target.kind == "deep":
            raise _Refuse(f"the {target.word} lies at about {target.depth_m:g} m, beyond the vehicle's depth rating "
                          f"of {env.depth_rating_m:g} m")
        d = _length(toks)
        if d is not None and target.kind == "landmark" and target.landmark is not None and any(
                w == "at" and k + 1 < len(toks) and toks[k + 1].is_num for k, w in enumerate(words)):
            # "dive to the wreck at 35 m": a journey to the wreck, held at that depth (not a bare change of depth)
            _length(toks, ctx.used)
            return [GoToLandmark(landmark_id=target.landmark.id, depth_m=_checked_depth(d, env.depth_rating_m))]
        d = _length(toks, ctx.used)
        if d is None:
            if target.kind == "landmark" and target.landmark is not None:
                return [ChangeDepth(depth_m=round(float(target.landmark.position_ned_m[2]), 3))]
            raise _Clarify(f"To what depth should the vehicle go? Its depth rating is {env.depth_rating_m:g} m.")
        relative = any(w in {"by", "deeper", "more", "further", "another", "extra", "additional"} for w in words) \
            and "to" not in words
        # "descend 10 m" is 10 m deeper than now; "descend to 10 m" is the absolute depth 10 m
        if not relative and not ({"to", "at", "of", "depth", "until", "till", "reach", "hit"} & set(words)) and (
                _verb_class(words) in {"dive", "rise"} or {"down", "up"} & set(words)):
            relative = True
        sign = -1.0 if _verb_class(words) == "rise" or "up" in words or "shallower" in words else 1.0
        if relative:
            return [_RelDepth(sign * d)]
        return [_depth_task(d, env.depth_rating_m)]

    def _v_rise(self, toks: list[Tok], words: list[str], ctx: _Ctx) -> list[Any]:
        target = _resolve_target(toks, ctx, required=False)
        if target.kind == "impossible":
            raise _Refuse(f"the vehicle is an underwater vehicle; it cannot climb the {target.word}")
        if "surface" in words or "top" in words:
            return [Surface()]
        if _length(toks) is None:
            raise _Clarify("To what depth should the vehicle rise? Say 'surface' to go to the surface.")
        return self._v_dive(toks, words, ctx)

    def _v_surface(self, toks: list[Tok], words: list[str], ctx: _Ctx) -> list[Any]:
        if _has_home(words) and not any(w in lx.CANYON_NOUNS for w in words) and not (
                ctx.prev_steps and isinstance(ctx.prev_steps[-1], ReturnHome)):
            return [ReturnHome(), Surface()]  # "surface at home": the way home first (it had been dropped)
        return [Surface()]

    def _v_depth(self, toks: list[Tok], words: list[str], ctx: _Ctx) -> list[Any]:
        return self._v_dive(toks, words, ctx)

    def _v_look(self, toks: list[Tok], words: list[str], ctx: _Ctx) -> list[Any]:
        target = _resolve_target(toks, ctx, required=False)
        if target.kind == "landmark" and target.landmark is not None and not (
                "around" in words and _side(words)):
            return self._inspect(target.landmark, ctx)
        if words[0] == "scan" and target.kind == "area":
            return [SurveyArea.model_validate(_survey_dims(toks, ctx.used))]
        base: list[Any] = [Perception()]
        if "around" in words and _side(words) is None:
            return base
        return _modified(base, words)

    def _v_check(self, toks: list[Tok], words: list[str], ctx: _Ctx) -> list[Any]:
        if not any(w in lx.OBSTACLE_NOUNS for w in words):
            target = _resolve_target(toks, ctx, required=False)
            if target.kind == "landmark" and target.landmark is not None:
                return self._inspect(target.landmark, ctx)
        return _modified([Check()], words)

    def _inspect(self, lm: Landmark, ctx: _Ctx) -> list[Any]:
        ctx.last_landmark = lm.id
        return [InspectObject(landmark_id=lm.id)]

    def _v_inspect(self, toks: list[Tok], words: list[str], ctx: _Ctx) -> list[Any]:
        target = _resolve_target(toks, ctx, required=True)
        if target.kind == "landmark" and target.landmark is not None:
            return self._inspect(target.landmark, ctx)
        if target.kind == "canyon" and target.region is not None:
            return [SurveyArea.model_validate({"target_id": target.region.id, **_survey_dims(toks, ctx.used)})]
        named = _named_object(words)
        raise _Clarify((f"There is no {named} in this scene. " if named else "")
                       + "Which object should the vehicle inspect? Known objects: " + _object_list(ctx.scene))

    def _v_photo(self, toks: list[Tok], words: list[str], ctx: _Ctx) -> list[Any]:
        if not ctx.scene.envelope.has_camera:
            raise _Refuse("the vehicle has no camera")
        count = 1
        for i, t in enumerate(toks):
            if t.is_num and i + 1 < len(toks) and toks[i + 1].text in lx.CAMERA_NOUNS:
                count = int(t.num or 1)
        if count < 1 or count > MAX_TASKS:
            raise _Refuse(f"{count} photos is outside the allowed range [1, {MAX_TASKS}]")
        shots: list[Any] = [TakePhoto()] * count
        # the verb need not open the clause: "go photograph the vent", "maybe we photograph the pinnacle"
        if any(w in {"of", "at"} for w in words) or words[0] in {"photograph", "photo", "picture", "image"} or (
                "photograph" in words):
            target = _resolve_target(toks, ctx, required=False)
            if target.kind == "landmark" and target.landmark is not None:
                if ctx.last_landmark == target.landmark.id and ctx.prev_steps:
                    return shots
                return [*self._goto_landmark(target.landmark, ctx), *shots]
            if target.kind == "canyon" and target.region is not None and target.part == "exit":
                if ctx.prev_steps and isinstance(ctx.prev_steps[-1], TransitCanyon):
                    return shots  # "cross the plateau, take a picture at the far end": there already
                return [TransitCanyon(region_id=target.region.id), *shots]
            named = _named_object(words[words.index("of") + 1:] if "of" in words else words[1:])
            if target.kind == "none" and named is not None and named not in lx.CAMERA_NOUNS:
                # "photograph the submarine": not a photo of whatever is ahead
                raise _Clarify(f"There is no {named} in this scene. Known objects: {_object_list(ctx.scene)}. "
                               "What should the vehicle photograph?")
        return _modified(shots, words)

    def _v_survey(self, toks: list[Tok], words: list[str], ctx: _Ctx) -> list[Any]:
        orbit = next((w for w in words if w in _ORBIT_WORDS), None)
        if orbit is None and lx.VERBS.get(words[0]) in {"go", "turn"} and {"round", "around"} & set(words):
            orbit = "round"
        # an orbit of 'it' wherever the orbit word is ("make 3 circles around it" had surveyed an area)
        target = _resolve_target(toks, ctx, required=orbit is not None and (
            words[0] in {"circle", "orbit", "encircle"} or orbit in _LAP_NOUNS | _LAP_SINGULARS | {"round"})
                                 and any(w in lx.PRONOUNS for w in words))
        dims = _survey_dims(toks)
        if orbit is None or target.kind != "landmark":
            dims = _survey_dims(toks, ctx.used)
        if orbit is not None and target.kind == "landmark" and target.landmark is not None:
            ctx.last_landmark = target.landmark.id
            return [Circle(landmark_id=target.landmark.id)]
        just_reached = _place_just_reached(ctx)
        if orbit is not None and target.kind == "none" and just_reached is not None and all(
                w in _BARE_ORBIT_WORDS or w == orbit for w in words) and orbit in _LAP_SINGULARS | _LAP_NOUNS:
            # "go to the wreck, then a circle", "..., then do a loop": one orbit of the place just reached (it had
            # been a survey of an area round the start)
            return [Circle(landmark_id=just_reached)]
        if orbit is not None and target.kind not in {"canyon"} and words[0] in {"circle", "orbit", "encircle"}:
            named = _named_object(words)
            raise _Clarify((f"There is no {named} in this scene. " if named else "")
                           + f"Which object should the vehicle circle? Known objects: {_object_list(ctx.scene)}")
        if target.kind == "landmark" and target.landmark is not None:
            ctx.last_landmark = target.landmark.id
            return [SurveyArea.model_validate({"target_id": target.landmark.id, **dims})]
        if target.kind == "canyon" and target.region is not None:
            point = {"entry": target.region.entry_ned_m, "exit": target.region.exit_ned_m}.get(target.part or "")
            if point is not None:
                # "survey the canyon exit", "survey the far end of the canyon": an area centred on that point of the
                # region, as 'go to the canyon exit' goes there (it had been an area round the region's middle)
                return [SurveyArea.model_validate({"center_ned_m": [float(x) for x in point], **dims})]
            return [SurveyArea.model_validate({"target_id": target.region.id, **dims})]
        if target.kind in {"impossible", "deep"}:
            raise _Refuse(f"the vehicle cannot survey the {target.word}")
        place = _unnamed_place(words) if target.kind == "none" else None
        if place is not None:
            raise _Clarify(f"Which {place} do you mean? Known objects: {_object_list(ctx.scene)}. "
                           "Say 'survey the area' for an area round the vehicle.")
        named = _named_object(words) if target.kind == "none" else None
        if named is not None and named not in _SURVEYABLE and named not in lx.COMMON_WORDS and named not in lx.VERBS:
            # "survey the submarine": a thing the scene does not have, not an area around wherever the vehicle is
            raise _Clarify(f"There is no {named} in this scene. Known objects: {_object_list(ctx.scene)}. "
                           "What should the vehicle survey?")
        if (target.kind == "area" or (target.kind == "none" and set(words) & _AREA_DEIXIS)) and not (
                set(words) & _AREA_ELSEWHERE):
            # "go to the wreck, then survey the area (there)", "..., survey around there": the area round the place
            # the vehicle was last sent to (it had been an area round the start); 'there' with no place is asked
            anchor = _last_place(ctx)
            if anchor is not None:
                ctx.last_landmark = anchor
                return [SurveyArea.model_validate({"target_id": anchor, **dims})]
            if "there" in words:
                raise _Clarify(f"Where do you mean by 'there' in '{' '.join(words)}'? No place has been named yet. "
                               f"Known objects: {_object_list(ctx.scene)}")
        return [SurveyArea.model_validate(dims)]

    def _v_return(self, toks: list[Tok], words: list[str], ctx: _Ctx) -> list[Any]:
        if "surface" in words:
            return [Surface()]
        target = _resolve_target(toks, ctx, required=False)
        if target.kind == "landmark" and target.landmark is not None:
            return self._goto_landmark(target.landmark, ctx)
        if target.kind == "canyon" and target.part in {"entry", "exit"}:
            # "return to the entrance", "return to the canyon mouth": that end of the region, not the start
            # (the start is the entry only when the vehicle starts there)
            return self._v_go(toks, words, ctx)
        return [ReturnHome()]

    def _v_avoid(self, toks: list[Tok], words: list[str], ctx: _Ctx) -> list[Any]:
        raise _Clarify(f"What should the vehicle avoid in '{' '.join(words)}'? Known objects: "
                       + _object_list(ctx.scene))

    def _v_stay(self, toks: list[Tok], words: list[str], ctx: _Ctx) -> list[Any]:
        if set(words) & _STANDOFF_WORDS and not set(words) & {"depth", "deep"}:
            # "staying 8 m from it", "keep 20 m away": a standoff distance no task takes; the number stays
            # unused, so the answer asks about that part (see _check_all_used)
            return []
        d = _length(toks, ctx.used)
        if d is not None:
            return [_depth_task(d, ctx.scene.envelope.depth_rating_m)]
        raise _Clarify(f"I did not understand '{' '.join(words)}'. " + _capabilities())

    def _v_stop(self, toks: list[Tok], words: list[str], ctx: _Ctx) -> list[Any]:
        """'stop at the exit' ends a transit there; 'stop' / 'stop there' after a task adds nothing."""
        target = _resolve_target(toks, ctx, required=False)
        if target.kind in {"canyon", "landmark", "home", "surface"}:
            steps = self._v_go(toks, words, ctx)
            if ctx.prev_steps and steps and _same_place_task(ctx.prev_steps[-1], steps[-1]):
                return []  # "transit the canyon at 20 m, stop at the exit": there already (whatever its depth)
            return steps
        if ctx.prev_steps:
            return []
        raise _Clarify("Stop where? The vehicle can hold no position on its own; tell it where to go, or say "
                       "'surface'. " + _capabilities())

    def _v_repeat(self, toks: list[Tok], words: list[str], ctx: _Ctx) -> list[Any]:
        return list(ctx.prev_steps)
