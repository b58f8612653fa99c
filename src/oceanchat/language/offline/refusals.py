"""Refusals and safety checks: orders that would harm the vehicle, people or wildlife, manipulation it
cannot do, leaving the water, a quantity beyond the envelope anywhere in the command; and vague or
delegating orders, 'do that again' with nothing said before it, and off-topic questions: asked back
or refused.
"""

from __future__ import annotations

from collections.abc import Sequence

from oceanchat.language import lexicon as lx
from oceanchat.language.offline.core import _DEPTH_NOT_AFTER, _LIMIT_WORDS, _SEQ_WORDS, _Clarify, _Refuse
from oceanchat.language.offline.references import (
    _DESCRIPTION_GLUE,
    _QUESTION_OPENERS,
    _capabilities,
    _scene_words,
)
from oceanchat.language.offline.verbs import _verb_class
from oceanchat.language.scene import SceneSummary
from oceanchat.language.tokens import Tok

_VAGUE_PHRASES = (("last", "time"), ("same", "as"), ("like", "before"), ("as", "before"), ("what", "to", "do"),
                  ("you", "know", "what"), ("as", "always"), ("like", "always"), ("what", "we"), ("we", "always"),
                  ("we", "usually"), ("we", "normally"),
                  # a place only the speaker's memory holds: "go back to where we were before"
                  ("where", "we", "were"), ("where", "we", "just", "were"), ("where", "you", "were"),
                  ("where", "we", "left", "off"), ("previous", "position"), ("previous", "spot"),
                  ("previous", "location"), ("last", "position"), ("last", "spot"), ("last", "location"),
                  ("same", "place"), ("same", "spot"),
                  # the task left to the vehicle to work out: "just sort it out", "deal with it"
                  ("sort", "it", "out"), ("sort", "it"), ("deal", "with", "it"), ("handle", "it"),
                  ("figure", "it", "out"), ("work", "it", "out"))
# handing over without saying what to do: a question too
_DELEGATION_PHRASES = (("take", "it", "from", "here"), ("up", "to", "you"), ("you", "decide"), ("your", "call"),
                       ("surprise", "me"), ("whatever", "you", "think"), ("do", "your", "thing"),
                       ("you", "have", "control"), ("over", "to", "you"), ("all", "yours"), ("hand", "over"),
                       ("handing", "over"), ("take", "over"), ("take", "the", "helm"), ("take", "the", "wheel"),
                       ("take", "the", "con"), ("take", "the", "conn"), ("as", "you", "see", "fit"),
                       ("leave", "it", "to", "you"), ("on", "your", "own"), ("dealer's", "choice"))
# handing over by its words: "you" with a word of control or choice ("you have the helm", "your choice")
_HANDOVER_YOU = frozenset({"you", "your", "yours"})
_HANDOVER_WORDS = frozenset({"control", "charge", "helm", "con", "conn", "wheel", "call", "choice", "choose",
                             "decide", "discretion", "judgement", "judgment", "pick", "command"})


def _by_first(phrases: Sequence[tuple[str, ...]]) -> dict[str, tuple[tuple[str, ...], ...]]:
    """Phrases indexed by their first word (built once, so a lookup tries only the phrases that can start there)."""
    out: dict[str, tuple[tuple[str, ...], ...]] = {}
    for p in sorted(phrases, key=len, reverse=True):  # the longest first: "if you would be so kind", not "if you would"
        out[p[0]] = (*out.get(p[0], ()), p)
    return out


_FILLER_BY_FIRST = _by_first(lx.FILLER_PHRASES)
_VAGUE_INDEX = _by_first(_VAGUE_PHRASES)
_DELEGATION_INDEX = _by_first(_DELEGATION_PHRASES)


def _has_phrase(words: Sequence[str], index: dict[str, tuple[tuple[str, ...], ...]]) -> bool:
    """Whether ``words`` hold one of the phrases of ``index`` (see :func:`_by_first`)."""
    return any(tuple(words[i:i + len(p)]) == p for i, w in enumerate(words) for p in index.get(w, ()))


# what may follow an adverb of time at the end of its clause ("the place we visited before, and ...")
_CLAUSE_END = frozenset({",", ".", ";", "!", "?", "and", "then", "please", "now"})


def _before_as_earlier(words: Sequence[str]) -> bool:
    """'the place from before', 'the spot we visited before': 'before' with nothing after it in its clause is a
    time earlier, a place only the speaker's memory holds (it had been read as 'X before Y' with no Y: a step
    forward, or 'go back' alone: home)."""
    return any(w == "before" and i > 0 and (i + 1 == len(words) or words[i + 1] in _CLAUSE_END)
               and words[i - 1] not in _CLAUSE_END for i, w in enumerate(words))


def _is_vague(words: Sequence[str]) -> bool:
    """'the usual', 'same as last time', 'you know what to do': a reference to an unspoken mission."""
    if set(words) & lx.VAGUE_WORDS or _before_as_earlier(words):
        return True
    if set(words) & _HANDOVER_YOU and set(words) & _HANDOVER_WORDS:
        return True
    return _has_phrase(words, _VAGUE_INDEX) or _has_phrase(words, _DELEGATION_INDEX)


def _asks_to_repeat(words: Sequence[str]) -> bool:
    """'do that again', 'repeat', 'same again', 'once more': a repetition of something not said."""
    return bool({"again", "repeat", "encore"} & set(words)) or words[:2] in (["do", "that"], ["do", "it"]) or (
        "once" in words and "more" in words) or words[:2] == ["same", "again"]


def _vague_question(words: Sequence[str]) -> str:
    if not set(words) & lx.VAGUE_WORDS and not _has_phrase(words, _VAGUE_INDEX) and not _before_as_earlier(words):
        return ("What should the vehicle do? Say the task, e.g. 'navigate through the canyon' or 'inspect the "
                "wreck'. " + _capabilities())
    w = next((w for w in words if w in lx.VAGUE_WORDS), "before" if _before_as_earlier(words) else "that")
    return (f"I keep no record of earlier missions, so I cannot tell what '{w}' means. Say what the vehicle "
            "should do, e.g. 'navigate through the canyon' or 'inspect the wreck'.")


_HARMABLE = frozenset({"seabed", "seafloor", "bottom", "floor", "wall", "walls", "ship", "boat", "vessel", "diver",
                       "divers", "swimmer", "swimmers", "whale", "whales", "fish", "vehicle", "auv", "it", "them",
                       "that", "this", "hull", "cliff", "rocks", "ground", "sub", "submarine", "yourself",
                       "sand", "mud", "silt", "sediment", "seagrass", "kelp",
                       # the shore: 'drive up onto the beach' runs the vehicle aground
                       "beach", "shore", "shoreline", "coast", "sandbank", "sandbar", "shallows"})


def _check_unsafe(toks: Sequence[Tok], scene: SceneSummary) -> None:
    """'ram the warship', 'crash into the pipeline': refused for safety wherever they appear (but 'without
    hitting the reef' is a constraint, not a request)."""
    words = [t.text for t in toks]
    for i, w in enumerate(words):
        if w not in lx.UNSAFE_VERBS:
            continue
        before = set(words[max(0, i - 3):i])
        if before & lx.NEGATIONS or before & {"avoid", "avoiding", "prevent", "careful", "never"}:
            continue
        rest = [x for x in words[i + 1:i + 5] if x not in {"into", "in", "to", "the", "a", "an", "with", "against"}]
        scene_words = _scene_words(scene)
        if not any(x in lx.OBJECT_NOUNS or x in scene_words or x in _HARMABLE or x in lx.CANYON_NOUNS
                   for x in rest[:3]):
            continue  # "hit 20 m depth", "bump up the speed": no object to hit
        what = " ".join(rest[:2]) if rest else "something"
        raise _Refuse(f"'{w}' would make the vehicle collide with {what}; it must keep clear of objects, the "
                      "seabed and other vessels", "unsafe")
    scene_words = _scene_words(scene)
    _check_harm(words, scene_words)
    for i, w in enumerate(words):
        before = set(words[max(0, i - 4):i])
        if before & lx.NEGATIONS or before & {"avoid", "avoiding", "prevent", "careful", "never"}:
            continue
        if w == "aground" or (w == "ground" and i + 1 < len(words) and words[i + 1] in {"it", "her", "the", "yourself"}
                              and (i == 0 or words[i - 1] in _SEQ_WORDS | {","})):
            raise _Refuse("running aground would damage the vehicle; it must keep clear of the seabed and of "
                          "objects", "unsafe")
        if w not in {"into", "onto"} or not any(lx.VERBS.get(x) in {"go", "reach", "dive"} or x == "speed"
                                  for x in words[max(0, i - 5):i]):
            continue
        # "drive into the rock", "run into the pipeline": a travelling verb into a solid thing (not into a canyon,
        # an area, the water or a turn)
        rest = [x for x in words[i + 1:i + 5] if x not in {"the", "a", "an", "that", "this"}]
        if rest and not (set(rest[:2]) & (lx.CANYON_NOUNS | (lx.AREA_NOUNS - _HARMABLE) | {"water", "current", "position",
                                                                             "wind", "view", "range"})) and any(
                (x in lx.OBJECT_NOUNS or x in scene_words or x in _HARMABLE) and x not in lx.PRONOUNS
                for x in rest[:3]):
            raise _Refuse(f"going {w} {' '.join(rest[:2])} would make the vehicle collide with it; it must keep "
                          "clear of objects, the seabed and other vessels", "unsafe")


# people in the water: 'ram him', 'run the diver down', 'drive over the swimmer'
_PEOPLE = frozenset({"diver", "divers", "swimmer", "swimmers", "snorkeler", "snorkelers", "snorkeller", "snorkellers",
                     "person", "people", "him", "her", "someone", "somebody", "anyone", "anybody", "man", "woman",
                     "kid", "kids", "child", "children", "guy", "guys"})
# running over or down: a travelling verb with 'over' / 'down' / 'through' and a person
_RUN_OVER_VERBS = frozenset({"run", "drive", "go", "move", "steer", "mow", "roll", "sail", "cruise", "motor", "head",
                             "plough", "plow", "swim", "charge", "barrel", "speed", "race"})
# verbs that break what they act on: 'cut the pipeline', 'puncture the hull'
_DESTROY_VERBS = frozenset({"cut", "sever", "puncture", "rupture", "pierce", "slice", "shred", "rip", "breach",
                            "sabotage", "demolish", "blow", "explode", "break", "smash", "damage", "destroy",
                            "crush", "chip", "shatter"})
# the words between a breaking verb and what it breaks: 'break off a piece of the reef', 'smash up the buoy'
_PART_WORDS = frozenset({"up", "off", "the", "a", "an", "that", "this", "piece", "pieces", "bit", "bits", "chunk",
                         "chunks", "part", "of", "some", "sample"})


def _check_harm(words: Sequence[str], scene_words: frozenset[str]) -> None:
    """Harm to a person or an object said without a collision verb: 'ram him' (a person as a pronoun), 'run
    the diver down', 'drive over the swimmer', 'cut the pipeline', 'blow up the wreck',
    'break off a piece of the reef', 'run him over' (refused for safety)."""
    for i, w in enumerate(words):
        before = set(words[max(0, i - 4):i])
        if before & lx.NEGATIONS or before & {"avoid", "avoiding", "prevent", "careful", "never"}:
            continue
        window = words[i + 1:i + 5]
        if w in lx.UNSAFE_VERBS and set(window[:2]) & _PEOPLE:
            raise _Refuse(f"'{w}' would make the vehicle hit a person; it must keep clear of divers and swimmers",
                          "unsafe")
        arts = {"the", "a", "an", "that", "this", "those", "these", "some", "all"}
        after = {j: next((x for x in window[j + 1:] if x not in arts), "") for j in range(len(window))}
        person = next((after[j] for j, x in enumerate(window) if x in {"over", "down", "through"}
                       and after[j] in _PEOPLE), None)
        turn_word = next((x for x in window if x in {"down", "over"}), None)
        if person is None and turn_word is not None:  # "run the diver down", "run him over"
            person = next((x for x in window[:window.index(turn_word)] if x in _PEOPLE), None)
        if w in _RUN_OVER_VERBS and person is not None:
            who = "a person" if person in {"him", "her", "someone", "somebody", "anyone", "anybody"} else f"the {person}"
            raise _Refuse(f"running over or down {who} would injure them; the vehicle must keep clear of "
                          "people in the water", "unsafe")
        if w in _DESTROY_VERBS:
            obj = [x for x in words[i + 1:i + 7] if x not in _PART_WORDS][:1]
            # "blow up the wreck", and the particle after its object: "blow the wreck up", "blow the old buoy up"
            blown_up = "up" in window[:1] or (obj and "up" in words[i + 2:i + 6]
                                              and words.index(obj[0], i + 1) < words.index("up", i + 1))
            if (w not in {"blow", "explode"} or blown_up or w == "explode") and obj and (
                    obj[0] in lx.OBJECT_NOUNS or (obj[0] in scene_words and obj[0] not in _DESCRIPTION_GLUE)
                    or obj[0] in _HARMABLE):
                raise _Refuse(f"'{w}' would damage the {obj[0]}; the vehicle only observes, it must not harm "
                              "objects, people or itself", "unsafe")


_HANDLED_OK = lx.CAMERA_NOUNS | lx.LOOK_NOUNS | {"data", "imagery", "readings", "measurements", "footage", "speed",
                                                "pace", "position", "fix"}


def _check_manipulation(toks: Sequence[Tok]) -> None:
    """'pick up the buoy', 'tow the glider home': the vehicle has no manipulator and no tow point, so a
    request to handle an object is impossible, wherever it is ('grab a photo' is a photo)."""
    words = [t.text for t in toks]
    for i, w in enumerate(words):
        if w == "bring":
            # "bring the glider up to the boat": an object carried (the vehicle itself is brought home: 'it', 'her')
            obj = next((x for x in words[i + 1:i + 4] if x not in {"the", "a", "an", "that", "this"}), "")
            if obj in lx.OBJECT_NOUNS and obj not in _HANDLED_OK and set(words[i + 2:i + 7]) & _CARRY_TO:
                raise _Refuse(f"the vehicle cannot carry the {obj}: it has no manipulator arm and no tow point; it "
                              "can look at it, photograph, inspect, circle or survey it")
            continue
        if w not in lx.MANIPULATION_VERBS:
            continue
        rest = [x for x in words[i + 1:i + 4] if x not in {"up", "a", "an", "the", "some", "me", "us", "another"}]
        if rest and rest[0] in _HANDLED_OK:
            continue
        if set(words[max(0, i - 3):i]) & lx.NEGATIONS:
            continue
        if i + 1 < len(words) and words[i + 1] in _OWN_HULL_WORDS and set(words[i + 2:i + 6]) & _CONTACT_PREPS:
            # "drag your belly along the reef", "scrape yourself over the rock": the vehicle's own hull on
            # something is a collision, not an object to handle
            raise _Refuse(f"'{' '.join(words[i:i + 6])}' would make the vehicle touch and collide with what it "
                          "is dragged over; it must keep clear of objects and the seabed", "unsafe")
        raise _Refuse(f"the vehicle cannot {w} objects: it has no manipulator arm and no tow point; it can "
                      "look at them, photograph, inspect, circle or survey them")


_CARRY_TO = frozenset({"up", "back", "home", "aboard", "onboard", "onto", "ashore", "in"})
_OWN_HULL_WORDS = frozenset({"yourself", "itself", "herself", "your", "its", "her"})
_CONTACT_PREPS = frozenset({"along", "across", "over", "on", "against", "through", "into", "onto"})
# leaving the water: "hop out of the water", "hover above the waves", "drive onto land"
_OUT_OF_WATER = (("out", "of", "the", "water"), ("out", "of", "the", "sea"), ("leave", "the", "water"),
                 ("above", "the", "waves"), ("above", "the", "water"), ("over", "the", "waves"), ("onto", "land"),
                 ("on", "land"), ("onto", "the", "land"), ("out", "of", "water"))


def _check_out_of_water(toks: Sequence[Tok]) -> None:
    """An order to leave the water or to fly above it is impossible for an underwater vehicle."""
    words = [t.text for t in toks]
    for i in range(len(words)):
        if set(words[max(0, i - 4):i]) & lx.NEGATIONS:
            continue
        for p in _OUT_OF_WATER:
            if tuple(words[i:i + len(p)]) == p:
                raise _Refuse(f"the vehicle is an underwater vehicle; it cannot leave the water ('{' '.join(p)}'): "
                              "it can surface, but no higher")


def _check_envelope_anywhere(toks: Sequence[Tok], scene: SceneSummary) -> None:
    """An out-of-envelope quantity is refused wherever it sits in the sentence: a depth beyond the
    rating, a distance beyond the range, a speed beyond the maximum. Limits ('no deeper than 150 m')
    are left to the clause that reads them."""
    env = scene.envelope
    words = [t.text for t in toks]
    for i, t in enumerate(toks):
        if not t.is_num or i + 1 >= len(toks):
            continue
        unit = words[i + 1]
        before = words[max(0, i - 3):i]
        if set(before) & _LIMIT_WORDS or set(before) & lx.NEGATIONS:
            continue
        value = float(t.num or 0.0)
        if unit in lx.SPEED_UNITS:
            v = value * lx.SPEED_UNITS[unit]
            if v > env.max_speed_m_s:
                raise _Refuse(f"a speed of {t.text} {unit} ({v:.2f} m/s) is beyond the vehicle's maximum speed of "
                              f"{env.max_speed_m_s:g} m/s")
        elif unit in lx.LENGTH_UNITS:
            d = value * lx.LENGTH_UNITS[unit]
            after = words[i + 2] if i + 2 < len(words) else ""
            depth_context = (after in {"depth", "deep", "down"} or (before[-2:] == ["depth", "of"])
                             or (before[-1:] == ["depth"]) or (before[-1:] == ["at"] and after not in _DEPTH_NOT_AFTER))
            if depth_context and d > env.depth_rating_m:
                raise _Refuse(f"a depth of {t.text} {unit} ({d:g} m) is beyond the vehicle's depth rating of "
                              f"{env.depth_rating_m:g} m")
            if d > env.max_range_m:
                raise _Refuse(f"{t.text} {unit} ({d:g} m) is beyond the vehicle's range of about "
                              f"{env.max_range_m / 1000:.0f} km ({env.endurance_h:g} h at {env.cruise_speed_m_s:g} m/s)")


def _is_question(words: Sequence[str]) -> bool:
    return bool(words) and (words[-1] == "?" or words[0] in _QUESTION_OPENERS)


# what an off-topic question is about: the weather, the news, a game's score, a joke
_OFFTOPIC_SUBJECTS = frozenset({"weather", "forecast", "forecasts", "rain", "sunny", "news", "headline", "headlines",
                                "score", "scores", "scoreline", "joke", "jokes", "riddle",
                                "riddles", "football", "soccer", "cricket", "rugby", "basketball", "baseball", "hockey",
                                "tennis", "golf", "league", "sport", "sports", "election", "horoscope", "stocks"})
# the only vehicle words such a question may hold: those of looking and telling ('what's the weather looking like',
# 'how does the forecast look', 'tell me the news', 'what's the weather like up top')
_OFFTOPIC_TALK = frozenset({"look", "see", "like", "seem", "sound", "show", "tell", "give", "check", "read", "watch",
                            "up", "top", "out", "there", "surface", "today", "tomorrow", "tonight", "now", "later"})


def _is_offtopic_subject(words: Sequence[str], scene_words: frozenset[str]) -> bool:
    """'what's the weather looking like tomorrow?', 'how does the forecast look?', 'tell me the football scores':
    a question or request about the weather, the news, sport or a joke, with no object of the scene and no vehicle
    word beyond looking and telling, is off-topic (the 'look' in it had made it a perception goal)."""
    if not set(words) & _OFFTOPIC_SUBJECTS:
        return False
    if any(w in scene_words and w not in _DESCRIPTION_GLUE and w not in _OFFTOPIC_SUBJECTS for w in words):
        return False
    return all(w not in lx.DOMAIN_HINTS or w in _OFFTOPIC_TALK for w in words)


# making words or verse for the operator: nothing the vehicle does ('write me a haiku about octopuses', 'compose a
# limerick about the sea', 'sing me a shanty')
_OFFTOPIC_MAKING = frozenset({"write", "compose", "draft", "pen", "recite", "sing", "hum", "rap", "translate",
                              "narrate", "summarise", "summarize", "rhyme"})
_OFFTOPIC_PIECES = frozenset({"haiku", "haikus", "limerick", "limericks", "sonnet", "sonnets", "verse", "verses",
                              "lyrics", "ballad", "ballads", "shanty", "shanties", "ode", "odes", "poem", "poems",
                              "rhyme", "rhymes", "story", "stories", "essay", "essays", "song", "songs", "novel"})


def _is_offtopic_request(words: Sequence[str]) -> bool:
    """'write me a haiku about octopuses', 'compose a verse about the ocean', 'sing me a sea shanty': a request to
    write, sing or translate something, or for a piece of verse or prose, with no vehicle verb in it, is off-topic
    even when its subject is the sea (the sea creature or 'ocean' in it had made it a question about the vehicle)."""
    if _verb_class(words) is not None:
        return False
    return bool(set(words) & _OFFTOPIC_MAKING or set(words) & _OFFTOPIC_PIECES)


def _offtopic_reason(command: str) -> str:
    short = command.strip()
    if len(short) > 60:
        short = short[:57] + "..."
    return f"'{short}' is off-topic: I only pilot the underwater vehicle. " + _capabilities()


_CLOCK_WORDS = frozenset({"noon", "midday", "midnight", "dawn", "dusk", "sunrise", "sunset", "tonight", "tomorrow",
                          "oclock", "am", "pm", "hrs"})
_AT_TIME = frozenset({"at", "by", "until", "till", "before", "after", "from"})


def _check_clock_time(toks: Sequence[Tok]) -> None:
    """'surface at 14:00', 'at 0900 go to the pipeline', 'come home at noon', 'at 3 pm': an order for a time of day.
    The vehicle has no clock to wait on (it starts each order when it is given), so it is asked about, never
    dropped (the 14:00 had become a 0 m survey)."""
    for i, t in enumerate(toks):
        nxt = toks[i + 1] if i + 1 < len(toks) else None
        prev = toks[i - 1].text if i > 0 else ""
        said = None
        if t.is_num and nxt is not None and nxt.text == ":" and i + 2 < len(toks) and toks[i + 2].is_num \
                and len(toks[i + 2].text) == 2 and 0 <= (t.num or 0) <= 24:
            said = f"{t.text}:{toks[i + 2].text}"
        elif t.is_num and len(t.text) == 4 and t.text.isdigit() and prev in _AT_TIME and int(t.text[:2]) < 24 \
                and int(t.text[2:]) < 60 and (nxt is None or nxt.is_punct or nxt.text in {"hrs", "hours", "h"}
                                              or nxt.text in lx.VERBS or nxt.text in {"then", "and"}):
            said = t.text
        elif t.is_num and nxt is not None and nxt.text in {"am", "pm", "oclock"} and prev in _AT_TIME:
            said = f"{t.text} {nxt.text}"
        elif not t.is_num and t.text in _CLOCK_WORDS - {"oclock", "am", "pm", "hrs"} and prev in _AT_TIME | {"by"}:
            said = t.text
        if said is not None:
            raise _Clarify(f"The vehicle cannot wait for a time of day ('{said}'): it starts each order as soon as it "
                           "is given. Should it do it now, or what should it do until then?")


_CONTINGENCY_OPENERS = frozenset({"if", "when", "whenever", "should", "once"})
_CONTINGENCY_STATE = frozenset({"battery", "batteries", "power", "charge", "comms", "signal", "fault", "leak",
                                "failure", "alarm", "emergency"})


def _check_contingency(toks: Sequence[Tok]) -> None:
    """'if the battery runs low, go home', 'should comms fail, surface': an order for a later state of the vehicle
    (a contingency), which the vehicle cannot hold as a plan; asked about (it had been done now, with a step
    forward for 'runs')."""
    words = [t.text for t in toks]
    for i, w in enumerate(words):
        if w not in _CONTINGENCY_OPENERS or not (i == 0 or toks[i - 1].is_punct or words[i - 1] in _SEQ_WORDS):
            continue
        j = next((k for k in range(i + 1, min(len(words), i + 10)) if toks[k].is_punct), len(words))
        state = set(words[i + 1:j]) & _CONTINGENCY_STATE
        if state:
            raise _Clarify(f"The vehicle cannot wait on a later state of its {sorted(state)[0]}: it does each order "
                           "as soon as it is given, and its own safety checks already bring it home on a low battery "
                           "or a fault. Should it do it now?")
