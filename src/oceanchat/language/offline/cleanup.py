"""What is not the order, taken out before parsing: fillers and hedges, a story told before the order, the
speaker's self-corrections, radio procedure (call signs, prowords, thanks), list numbers and labels,
discourse markers; and the rewrites of compounds and conditions ('if you see X, ...') that follow.
"""

from __future__ import annotations

from collections.abc import Sequence
from itertools import pairwise

from oceanchat.language import lexicon as lx
from oceanchat.language.offline.core import _LIMIT_OPENERS, _PREPS_THROUGH, _PREPS_TO, _SEQ_WORDS, _UNIT_WORDS
from oceanchat.language.offline.references import _DESCRIPTION_GLUE
from oceanchat.language.offline.refusals import _FILLER_BY_FIRST
from oceanchat.language.offline.verbs import _verb_class
from oceanchat.language.tokens import Tok

# what may stand before a "quick one" that announces a request ("ok, quick one: ...", "yo, just a quick one, ...")
_QUICK_ONE_BEFORE = frozenset({"ok", "okay", "so", "right", "alright", "yo", "hey", "hi", "oi", "now", "well", "there"})


def _drop_quick_one(toks: list[Tok]) -> list[Tok]:
    """'yo, quick one, dive to 30', 'ok just a quick one: surface': "(just) (a) quick one" at the start of a
    sentence, before a stop, only announces a short request (it had been read as 'quick 1' and asked about).
    'then a quick one' (a short orbit, a short leg) is left alone: a step word stands before it."""
    i = 0
    while i + 1 < len(toks):
        if toks[i].text == "quick" and toks[i + 1].text in {"one", "1"} and (
                i + 2 == len(toks) or toks[i + 2].is_punct):
            k = i
            while k > 0 and toks[k - 1].text in {"a", "just"}:
                k -= 1
            j = k
            while j > 0 and (toks[j - 1].text in _QUICK_ONE_BEFORE or toks[j - 1].is_punct):
                j -= 1
            if j == 0 or toks[j - 1].text in {".", "!", "?", ";", ":"}:
                toks = toks[:k] + toks[i + 3:]
                i = k
                continue
        i += 1
    return toks


def _drop_fillers(toks: list[Tok]) -> list[Tok]:
    """Drop padding ("umm", "thanks a lot", "could you maybe ... for me") wherever it is."""
    toks = _drop_thanks(_drop_radio(toks))
    out: list[Tok] = []
    i = 0
    while i < len(toks):
        for phrase in _FILLER_BY_FIRST.get(toks[i].text, ()):
            n = len(phrase)
            if tuple(t.text for t in toks[i:i + n]) == phrase and all(t.num is None for t in toks[i:i + n]):
                i += n
                break
        else:
            t = toks[i]
            if t.num is None and t.text in lx.FILLER_WORDS:
                i += 1
                continue
            out.append(t)
            i += 1
    out = _drop_quick_one(out)
    # radio procedure at the end of a message: "..., over", "..., over and out", "..., out"
    while len(out) >= 2:
        tail = next((n for n in (3, 2, 1) if len(out) > n and tuple(t.text for t in out[-n:]) in _PROWORD_TAILS
                     and out[-n - 1].is_punct), 0)
        if tail:
            out = out[:-tail - 1]
        elif out[-1].is_punct and len(out) > 2 and out[-2].text in {"over", "out"} and out[-3].is_punct:
            out = out[:-3]
        else:
            break
    out = _drop_call_sign(out)
    while out and out[0].is_punct:  # "erm, right, ...": the comma the dropped "erm" leaves
        out = out[1:]
    # "right then, ...", "right, ...": an interjection, not a turn
    if len(out) >= 2 and out[0].text == "right" and out[1].text in {"then", "so", ",", "ok", "okay"}:
        out = out[2:] if len(out) > 2 and out[1].text in {"then", "so"} and out[2].is_punct else out[1:]
        if out and out[0].text in {"then", "so"}:
            out = out[1:]
    return _drop_discourse(_drop_label(out))


# a story told before the order ("the divers lost a camera near the rock yesterday, the boss is not happy, long
# story short, photograph the rock"): statements, said with a finite verb, that carry no number and no limit
_STATEMENT_VERBS = frozenset({"is", "are", "was", "were", "am", "be", "been", "has", "have", "had", "it's", "there's",
                              "that's", "he's", "she's", "would", "could", "can", "will", "got", "lost", "ran",
                              "went", "said", "says", "told", "think", "thinks", "thought", "want", "wants", "need", "needs", "love", "asked", "reckon", "hope", "seems", "looks"})
_STORY_BLOCKERS = frozenset({"avoid", "above", "below", "deeper", "shallower", "under", "limit", "limits", "depth", "speed", "slow", "slowly", "fast", "without", "usual",
                             "yourself"})
_STORY_REFS = frozenset({"it", "its", "them", "that", "there"})
_ORDER_LEAD = frozenset({"so", "and", "but", "then", "now", "just", "ok", "okay", "anyway", "anyways", "right",
                         "fine", "alright", "well", "first", "firstly"})
_STORY_PIVOTS = ((("long", "story", "short"), 3), (("to", "cut", "a", "long", "story", "short"), 6),
                 (("nothing", "fancy"), 2), (("fingers", "crossed"), 2), (("but", "fine"), 2))


def _order_start(seg: Sequence[Tok]) -> int | None:
    """Where the order in a segment starts: its first word a verb (after 'so', 'just', 'anyway' ...), or a verb
    after 'to' ('I need you to go ...', 'what we need is for the vehicle to go ...'); None in a statement."""
    words = [t.text for t in seg]
    k = 0
    while k < len(words) and words[k] in _ORDER_LEAD:
        k += 1
    if k < len(words) and words[k] in lx.VERBS and words[k] not in _STATEMENT_VERBS:
        return k
    if k + 1 < len(words) and words[k] in {"a", "an", "some"} and (words[k + 1] in lx.VERBS
                                                                    or words[k + 1] in lx.CAMERA_NOUNS):
        return k  # "first a survey of the pipeline, then photos of the wreck"
    for i in range(k + 1, len(words)):
        if words[i] not in lx.VERBS or words[i] in _STATEMENT_VERBS:
            continue
        if words[i - 1] in {"you", "we", "then", "and", "so"} or (
                words[i - 1] == "to" and i >= 2 and words[i - 2] not in lx.VERBS):
            return i  # "can you swing by ...", "I need you to go ...", "for the vehicle to go ..."
    return None


def _story_blocked(seg: Sequence[Tok]) -> bool:
    """A part of a story that must not be dropped: a quantity ('at 30 m', 'twice' stays, '3 times' not), a limit
    ('above', 'avoid', 'slowly'), or a negated order ('don't go below ...'; 'we don't have long' is a statement)."""
    if seg and seg[0].text in _CONDITION_OPENERS:
        return True  # "if the path ahead is free, move forward": a condition of the order
    for i, t in enumerate(seg):
        nxt = seg[i + 1].text if i + 1 < len(seg) else ""
        if t.is_num and (nxt in _UNIT_WORDS or nxt in {"times", "x", "laps", "percent"}):
            return True
        if t.text in _STORY_BLOCKERS:
            return True
        if t.text in {"clear", "away", "off"} and (nxt in {"of", "from"} or (i > 0 and seg[i - 1].text in _LIMIT_OPENERS)):
            return True  # "keep clear of the wreck", "stay off the reef"
        if t.text in lx.NEGATIONS and nxt in lx.VERBS and nxt not in _STATEMENT_VERBS:
            return True
        if t.text == "to" and nxt and nxt not in _TO_OBJECTS and not seg[i + 1].is_num:
            return True  # "gonna need ya to hit the canyon": a request said as a statement, never story
    return False


_CONDITION_OPENERS = frozenset({"if", "when", "whenever", "unless", "once", "while", "until", "till", "after",
                                "before", "in", "provided", "assuming", "should"})
_TO_OBJECTS = frozenset({"the", "a", "an", "this", "that", "these", "those", "my", "our", "your", "his", "her",
                         "their", "its", "me", "us", "him", "them", "it", "some", "be"})


def _drop_backstory(toks: list[Tok], scene_words: frozenset[str] = frozenset()) -> list[Tok]:
    """The story before the order goes: the segments (between punctuation, or up to 'long story short', 'but
    fine', 'nothing fancy') before the first one that gives an order, when they are statements (a finite verb:
    'the boss is not happy', 'we rebooted twice') with no number, no limit ('stay above ...', 'avoid ...') and
    nothing the order refers back to ('it', 'again'). What is left is the order, read as usual."""
    segs: list[list[Tok]] = []
    cur: list[Tok] = []
    for t in toks:
        if t.is_punct:
            if cur:
                segs.append(cur)
            segs.append([t])
            cur = []
        else:
            cur.append(t)
    if cur:
        segs.append(cur)
    dropped = 0
    statement = False
    for seg in segs:
        if seg[0].is_punct:
            dropped += 1
            continue
        words = [t.text for t in seg]
        start = _order_start(seg)
        pivot = next((i + n for i in range(len(words)) for p, n in _STORY_PIVOTS if tuple(words[i:i + n]) == p), None)
        if pivot is not None and (start is None or start >= pivot):
            if _story_blocked(seg[:pivot]):
                return toks
            statement = True
            rest = seg[pivot:]
            start_rest = _order_start(rest)
            if start_rest is None:
                dropped += len(seg)
                continue
            dropped += pivot + start_rest
            break
        if start is not None:
            if start > 1 and words[start - 1] in {"to", "so"} and any(w in _STATEMENT_VERBS for w in words[:start]) \
                    and not _story_blocked(seg[:start]) and not any(w in lx.VERBS for w in words[:start - 1]):
                dropped += start  # "what we need today is for the vehicle to | go to the buoy"
                statement = True
            break
        if _story_blocked(seg):
            return toks
        statement = statement or any(w in _STATEMENT_VERBS or (len(w) > 4 and w.endswith("ed")) for w in words)
        dropped += len(seg)
    else:
        return toks
    if not statement or dropped == 0:
        return toks
    out = toks[dropped:]
    while out and out[0].is_punct:
        out = out[1:]
    # the order refers back into the story ('the wreck looks odd, inspect it'): keep the story for it
    told = {t.text for t in toks[:dropped]} & scene_words
    for t in out:
        if t.text in scene_words and t.text not in _DESCRIPTION_GLUE:
            break
        if told and t.text in _STORY_REFS and not (t.text == "there" and any(u.text in scene_words for u in out)):
            return toks
    return out if out else toks


_CORRECTION = "scratchthat"  # the tokenizer's mark of a self-correction ("no wait", "I mean", "make that")
_NP_STOP = frozenset(lx.VERBS) | _PREPS_TO | _PREPS_THROUGH | _SEQ_WORDS | {"of", "from", "with", "around", "round"}


_COUNT_WORDS = frozenset({"once", "twice", "thrice"})
_TIMES_WORDS = frozenset({"times", "time", "x"})


def _is_count(ts: Sequence[Tok]) -> bool:
    """'twice', '3 times': a count, all of the span."""
    return (len(ts) == 1 and ts[0].text in _COUNT_WORDS) or (
        len(ts) == 2 and ts[0].is_num and ts[1].text in _TIMES_WORDS)


def _count_span(ts: Sequence[Tok]) -> tuple[int, int] | None:
    """Where the last count ('twice', '2 times') of ``ts`` is, or None."""
    for i in range(len(ts) - 1, -1, -1):
        if ts[i].text in _COUNT_WORDS:
            return i, i + 1
        if ts[i].is_num and i + 1 < len(ts) and ts[i + 1].text in _TIMES_WORDS:
            return i, i + 2
    return None


def _apply_corrections(toks: list[Tok]) -> list[Tok]:
    """The speaker correcting themselves ('go to the wreck, no wait, the rock'; 'turn left 40, make that 60';
    'survey reef 2 - no, reef 1 - and surface'): what follows the mark replaces what was just said. A whole
    order replaces the order before it; a number the last number; a noun phrase the last noun phrase; a whole
    order ending 'first' goes before the order said ('surface -- no wait, photograph the buoy first')."""
    while True:
        m = next((i for i, t in enumerate(toks) if t.text == _CORRECTION), None)
        if m is None:
            return toks
        pre = toks[:m]
        while pre and pre[-1].is_punct:
            pre = pre[:-1]
        post = toks[m + 1:]
        while post and (post[0].is_punct or post[0].text == _CORRECTION):
            post = post[1:]
        if not pre:  # "I mean, just go home": nothing said yet to correct
            toks = post
            continue
        n = next((i for i, t in enumerate(post) if t.is_punct or t.text in _SEQ_WORDS or t.text == _CORRECTION),
                 len(post))
        repl, rest = post[:n], post[n:]
        # the clause the correction is about: back to the last break
        b = max((i + 1 for i, t in enumerate(pre) if t.is_punct or t.text in {"then", "and", "after", "before"}),
                default=0)
        clause = pre[b:]
        nums = [i for i, t in enumerate(clause) if t.is_num]
        if not repl:
            toks = pre + rest
        elif len(repl) > 1 and repl[-1].text == "first" and clause and _verb_class([t.text for t in repl]) is not None:
            # "head home... no wait, photograph the wreck first": an order put before the one said, not instead of it
            toks = pre[:b] + repl[:-1] + [Tok(","), Tok("then")] + clause + rest
        elif _verb_class([t.text for t in repl]) is not None or not clause:
            toks = pre[:b] + repl + rest  # a whole new order: the one before it is taken back
        elif _is_count(repl) and _count_span(clause) is not None:
            # "circle the buoy twice, sorry, three times", "repeat 2 times, no wait, 3 times": the count said last
            c0, c1 = _count_span(clause) or (0, 0)
            toks = pre[:b] + clause[:c0] + repl + clause[c1:] + rest
        elif repl[0].is_num and nums and all(t.is_num or t.text in _UNIT_WORDS for t in repl):
            k = nums[-1]
            unit = 1 if k + 1 < len(clause) and clause[k + 1].text in _UNIT_WORDS and len(repl) > 1 else 0
            new = clause[:k] + repl + clause[k + 1 + unit:]
            toks = pre[:b] + new + rest
        else:
            j = len(clause)
            while j > 0 and not clause[j - 1].is_punct and clause[j - 1].text not in _NP_STOP:
                j -= 1
            toks = pre[:b] + clause[:max(j, 1)] + repl + rest


def _drop_call_sign(toks: list[Tok]) -> list[Tok]:
    """A radio call that opens the message: 'Vehicle, this is ops.', 'AUV 2, this is control, ...' (who is
    called and who calls, up to the first stop after 'this is'), not an order."""
    k = next((i for i in range(1, min(len(toks) - 2, 5)) if toks[i - 1].text == "," and toks[i].text == "this"
              and toks[i + 1].text == "is"), 0)
    if not k or any(t.is_punct for t in toks[:k - 1]):
        return toks
    end = next((j for j in range(k + 2, min(len(toks), k + 6)) if toks[j].is_punct), 0)
    if not end or end + 1 >= len(toks) or any(t.text in lx.VERBS for t in toks[k + 2:end]):
        return toks
    return toks[end + 1:]


# radio procedure: the station called (the vehicle, by a name it answers to) and the caller ("ops", "surface
# control"), and the procedure words that only manage the exchange ("roger your last", "how copy", "say again")
_RADIO_CALLEES = frozenset({"oceanchat", "auv", "vehicle", "rov", "sub", "drone", "robot", "ecomapper"})
_RADIO_CALLERS = frozenset({"ops", "operations", "control", "surface", "base", "topside", "bridge", "ship",
                            "mothership", "hq", "command", "station", "tender", "support", "dispatch", "boat", "mission",
                            "the", "dive", "deck", "pilot"})
_CALL_GREETINGS = frozenset({"hey", "hi", "hello", "hiya", "howdy", "heya", "hullo", "hallo", "yo", "oi", "ahoy",
                             "morning", "afternoon", "evening", "good", "ok", "okay", "alright", "so", "well"})
_RADIO_PROWORDS = frozenset({("roger", "your", "last"), ("roger", "that"), ("roger",), ("copy", "that"), ("copy",),
                             ("wilco",), ("affirmative",), ("say", "again"), ("i", "say", "again"), ("how", "copy"),
                             ("how", "do", "you", "copy"), ("do", "you", "copy"), ("break", "break"), ("break",),
                             ("negative",), ("over",), ("out",), ("over", "and", "out"), ("over", "out"),
                             ("roger", "wilco"), ("copy", "all"), ("standby",), ("stand", "by"),
                             # what is left when the filler words 'roger' / 'copy' have gone
                             ("your", "last"), ("how",), ("all",)})


def _radio_call_len(words: Sequence[str]) -> int:
    """How many words at the start of a segment are a radio call: 'oceanchat', 'oceanchat this is ops',
    'ops to oceanchat', 'oceanchat ops' (a segment of call names only); 0 when none."""
    if not words:
        return 0
    g = 0  # a greeting before the name ("hey oceanchat, ...", "yo there auv"): part of the call
    while g < min(len(words) - 1, 3) and (words[g] in _CALL_GREETINGS or (g and words[g] == "there")):
        g += 1
    if g and words[g] in _RADIO_CALLEES:
        return g + _radio_call_len(words[g:])
    if words[0] in _RADIO_CALLEES:
        n = 1
        if words[1:3] == ["this", "is"] or words[1:2] == ["from"]:
            k = 3 if words[1] == "this" else 2
            m = k
            while m < len(words) and m - k < 3 and words[m] in _RADIO_CALLERS:
                m += 1
            return m if m > k else 0
        if all(w in _RADIO_CALLERS for w in words[1:]) and len(words) <= 4:
            return len(words)
        return n
    k = 0
    while k < len(words) and k < 3 and words[k] in _RADIO_CALLERS and words[k] != "the":
        k += 1
    if k and words[k:k + 1] == ["to"] and k + 1 < len(words) and words[k + 1] in _RADIO_CALLEES:
        return k + 2
    return 0


def _drop_radio(toks: list[Tok]) -> list[Tok]:
    """Radio procedure around the orders: 'OceanChat, this is ops, proceed to ...', 'Control to OceanChat,
    descend ...', 'break break, OceanChat, surface', '..., how copy, over', 'roger your last, now ...'. A call
    (the vehicle's name, with its caller) at the start of a segment, and a segment that is only procedure words
    (or the caller's name right after a call), go; the orders between them stay."""
    if not any(t.text in _RADIO_CALLEES or t.text in {"roger", "wilco", "over", "copy", "break", "negative"}
               for t in toks):
        return toks
    segs: list[tuple[list[Tok], list[Tok]]] = []  # (words, the punctuation after them)
    cur: list[Tok] = []
    for t in toks:
        if t.is_punct:
            if segs and not cur:
                segs[-1][1].append(t)
            else:
                segs.append((cur, [t]))
                cur = []
        else:
            cur.append(t)
    if cur:
        segs.append((cur, []))
    out: list[Tok] = []
    after_call = False
    for k, (seg, punct) in enumerate(segs):
        words = [t.text if t.num is None else "#" for t in seg]
        n = _radio_call_len(words)
        rest = seg[n:]
        rest_words = words[n:]
        caller_only = 0 < len(words) <= 4 and all(w in _RADIO_CALLERS | {"this", "is"} for w in words) and (
            words[:2] == ["this", "is"] or len(words) <= 2) and not (
            k + 1 == len(segs) and len(words) == 1 and words[0] in lx.VERBS)  # "oceanchat, surface": the order
        if (n and rest_words[:1] == ["this"]) or (not n and after_call and caller_only):
            rest, rest_words = [], []  # "oceanchat, ops." / "oceanchat, this is surface control,"
            n = max(n, 1)
        while True:
            p = next((len(q) for q in sorted(_RADIO_PROWORDS, key=len, reverse=True)
                      if tuple(rest_words[:len(q)]) == q and (len(q) == len(rest_words) or rest_words[len(q)] == "now"
                                                              or q[0] in {"roger", "wilco", "copy"})), 0)
            if not p or (rest_words[:1] == ["negative"] and k + 1 == len(segs)):
                break
            rest, rest_words = rest[p:], rest_words[p:]
            n = max(n, 1)
        after_call = bool(n) and not rest
        if n and not rest:
            continue
        out.extend(rest)
        out.extend(punct)
    return out if any(not t.is_punct for t in out) else toks


_STEP_WORDS = frozenset({"step", "item", "no", "number", "task"})


def _list_marker(toks: Sequence[Tok], i: int, want: float) -> int:
    """How many tokens at ``i`` make the item marker ``want`` of a numbered list ('1.', '2:', 'step 3:', '#4'
    and '5)' (the tokenizer keeps only the number of the last two)); 0: none. The number must come after a
    stop, the start or 'step', and before a word (or '.' / ':' and a word) that is not a unit or a count."""
    k = i + 1 if toks[i].text in _STEP_WORDS else i
    if k >= len(toks) or not toks[k].is_num or toks[k].num != want:
        return 0
    stepped = k > i
    before = toks[i - 1] if i > 0 else None
    stopped = k + 1 < len(toks) and toks[k + 1].text in {".", ":"}
    if not stepped and not stopped and before is not None and not before.is_punct and not (
            k + 1 < len(toks) and toks[k + 1].text in lx.VERBS and lx.VERBS[toks[k + 1].text] != "filler"):
        return 0  # '#2 photograph the pinnacle' after 'at 1 knot': a marker only before an order's verb
    j = k + 1
    if j < len(toks) and toks[j].text in {".", ":"}:
        j += 1
    if j >= len(toks) or toks[j].is_num or toks[j].is_punct or toks[j].text in _UNIT_WORDS or toks[j].text in {
            "times", "x", "time", "of", "and", "or", "then"}:
        return 0
    return j - i


def _drop_list_numbers(toks: list[Tok]) -> list[Tok]:
    """A numbered list ('1. dive to 25 m 2. transit the canyon 3. surface', '1) dive ... 2) ...', 'step 1: ...
    step 2: ...', '#1 ... #2 ...'): the item markers 1, 2, 3 ..., in turn, are breaks between orders (the '1.'
    had been a 1 m step forward, '3) photograph it' three photos). Only a run from 1 (or from 2 when a heading
    took 'step 1:'), of two markers or more unless the first is '1.' / '1:' opening the command: 'go to reef 1.
    then ...' keeps its reef."""
    start = next((i for i in range(len(toks)) if _list_marker(toks, i, 1.0)), None)
    want = 1.0
    if start is None:
        start = next((i for i in range(len(toks)) if toks[i].text in _STEP_WORDS and _list_marker(toks, i, 2.0)),
                     None)
        want = 2.0
        if start is None:
            return toks
    marks: list[tuple[int, int]] = []
    i = start
    while i < len(toks):
        n = _list_marker(toks, i, want)
        if n:
            marks.append((i, n))
            want += 1.0
            i += n
            continue
        i += 1
    opened = start == 0 and len(toks) > 1 and toks[1].text in {".", ":"}
    if len(marks) < 2 and not (opened and marks):
        return toks
    out: list[Tok] = []
    drop = dict(marks)
    i = 0
    while i < len(toks):
        if i in drop:
            if out and not out[-1].is_punct:
                out.append(Tok(";"))
            i += drop[i]
            continue
        out.append(toks[i])
        i += 1
    return out


_ONE_DETERMINERS = frozenset({"the", "that", "this"})
_ONE_NOT_ADJECTIVES = frozenset({"other", "same", "next", "only", "very", "last"}) | _UNIT_WORDS
# the picks by a relation to the scene ('the eastern one', 'the deeper one', 'the far one')
_RELATION_PICKS = frozenset(lx.SPATIAL_ADJECTIVES) | frozenset(lx.DISTANCE_ADJECTIVES)


def _one_as_noun(toks: list[Tok]) -> list[Tok]:
    """'then the small one', 'the reef -- the big one --': after a determiner and an adjective the word 'one' (a
    number by now) stands for the object noun said last ('the small reef'); it had been the number 1 ('what
    should small mean here?'). Left as it was: 'the left one', 'the second one' (picks the resolver reads),
    'the soft coral one' (a noun before it), and any 1 before a unit or a count."""
    picks = lx.LEFT_WORDS | lx.RIGHT_WORDS | set(lx.ORDINALS) | set(lx.SPATIAL_ADJECTIVES) | set(
        lx.DISTANCE_ADJECTIVES) | _ONE_NOT_ADJECTIVES
    out = list(toks)
    for i, t in enumerate(toks):
        if not (t.is_num and t.num == 1.0 and t.text in {"1", "one"}) or i < 2:
            continue
        nxt = toks[i + 1].text if i + 1 < len(toks) else ""
        if nxt in _UNIT_WORDS or nxt in {"times", "x", "time"} or nxt in lx.OBJECT_NOUNS:
            continue
        if i >= 3 and toks[i - 1].text in _RELATION_PICKS and toks[i - 2].text in _ONE_DETERMINERS and (
                toks[i - 3].text in _SEQ_WORDS or toks[i - 3].text in lx.VERBS):
            # "inspect the northern reef, then the eastern one": after 'then' (or a verb) a relation with 'one' is
            # the next object of that kind ('the eastern reef'), not a pick among the reefs just named (it had
            # been glued onto the clause before as an apposition, and dropped)
            noun = next((x.text for x in reversed(toks[:i - 3]) if x.num is None and x.text in lx.OBJECT_NOUNS), None)
            if noun is not None:
                out[i] = Tok(noun)
            continue
        k = i - 1
        while k >= 0 and i - k <= 2 and toks[k].num is None and toks[k].text.isalpha() and toks[k].text not in \
                _ONE_DETERMINERS and toks[k].text not in lx.VERBS and toks[k].text not in lx.OBJECT_NOUNS \
                and toks[k].text not in picks and toks[k].text not in _SEQ_WORDS:
            k -= 1
        if k < 0 or k == i - 1 or toks[k].text not in _ONE_DETERMINERS:
            continue
        noun = next((x.text for x in reversed(toks[:k]) if x.num is None and x.text in lx.OBJECT_NOUNS), None)
        if noun is not None:
            out[i] = Tok(noun)
    # 'one survey over the pipeline': 'one' before an action's noun is its article (it had been a 1 m survey)
    return [t for i, t in enumerate(out) if not (
        t.is_num and t.num == 1.0 and i + 1 < len(out) and out[i + 1].text in _ACTION_NOUNS
        and (i == 0 or (out[i - 1].num is None and out[i - 1].text not in lx.OBJECT_NOUNS)))]


_ACTION_NOUNS = frozenset({"survey", "inspection", "circle", "lap", "orbit", "loop", "pass", "sweep", "transect",
                           "transit", "look"})


_PERCEPTION_OPENERS = frozenset({"what", "what's", "whats", "tell", "describe", "show"})
_PERCEPTION_WORDS = frozenset({"see", "around", "surroundings", "nearby", "sense", "detect", "visible", "ahead",
                               "spot", "notice", "view", "front", "below", "beneath", "underneath"})
# a request's opening before the question: "can you tell me what's in front of you?", "could you please describe ..."
_REQUEST_PREFIX = frozenset({"can", "could", "would", "will", "you", "u", "please", "pls", "plz", "just"})
_CLAUSE_STOPS = frozenset({",", ";", ".", "?", "!", ":"})


def _perception_questions(toks: list[Tok]) -> list[Tok]:
    """'what do you see right now?', 'tell me what's around you', 'describe your surroundings': a question about
    what the vehicle senses is a look (the perception action); 'right now' had been a right turn; 'can you tell me
    what's in front of you?' too (it had been refused as off-topic). Only a clause
    that names no object, place or quantity ('what do you see at the wreck' is left as it is)."""
    out: list[Tok] = []
    i = 0
    while i < len(toks):
        at_start = i == 0 or toks[i - 1].text in _CLAUSE_STOPS or toks[i - 1].text in _SEQ_WORDS
        prefix = len(out)
        if not at_start and toks[i].text in _PERCEPTION_OPENERS:
            k = len(out)
            while k > 0 and out[k - 1].text in _REQUEST_PREFIX:
                k -= 1
            if k < len(out) and (k == 0 or out[k - 1].text in _CLAUSE_STOPS or out[k - 1].text in _SEQ_WORDS):
                prefix, at_start = k, True  # "can you tell me what's ahead?": the request's opening goes with it
        if at_start and toks[i].text in _PERCEPTION_OPENERS:
            j = i
            while j < len(toks) and toks[j].text not in _CLAUSE_STOPS and toks[j].text not in _SEQ_WORDS - {"now"}:
                j += 1
            span = toks[i:j]
            words = {t.text for t in span}
            if words & _PERCEPTION_WORDS and not any(
                    t.is_num or t.text in lx.OBJECT_NOUNS or t.text in lx.CANYON_NOUNS or t.text in lx.HOME_WORDS
                    or t.text in lx.CAMERA_NOUNS for t in span) and not (words & {"left", "port", "starboard"}):
                del out[prefix:]
                out.append(Tok("look"))
                i = j
                continue
        out.append(toks[i])
        i += 1
    return out


# the heading of a mission written as a list ("plan: survey the north reef, ...", "here's the plan: ...",
# "mission 2: ..."): everything before the colon, when it only names the list
_LABEL_NOUNS = frozenset({"plan", "mission", "orders", "order", "task", "tasks", "tasking", "objective", "objectives",
                          "instructions", "instruction", "program", "programme", "itinerary", "route", "schedule",
                          "sequence", "agenda", "brief", "briefing", "pattern", "drill",
                          # a field log's heading: "log: descend to 20 m. ...", "note: ..."
                          "log", "logbook", "entry", "note", "notes", "memo", "dive",
                          # a checklist's heading: "todo: ...", "steps: ...", "arvo job: ..." (afternoon)
                          "todo", "checklist", "list", "steps", "step", "job", "jobs", "arvo", "afternoon",
                          "card", "sheet", "runsheet", "runcard",
                          "morning", "evening", "tonight"})
_LABEL_WORDS = _LABEL_NOUNS | frozenset({"the", "here", "is", "our", "your", "my", "new", "next", "today", "todays",
                                         "today's", "ok", "okay", "so", "right", "alright", "mission's", "this",
                                         "for", "dive", "run", "of", "a", "as", "follows", "like", "it", "goes",
                                         # the shape a pattern is named by ("box pattern: ...")
                                         "box", "square", "search", "zigzag", "triangle", "triangular", "star"})


def _drop_label(toks: list[Tok]) -> list[Tok]:
    colon = next((i for i, t in enumerate(toks) if t.text == ":"), 0)
    if colon and colon + 1 < len(toks) and any(t.text in _LABEL_NOUNS for t in toks[:colon]) and all(
            t.text in _LABEL_WORDS or (t.is_num and t.num is not None and t.num < 100) for t in toks[:colon]):
        return toks[colon + 1:]
    return toks


# words that only get the listener's attention or urge them on, at the start of a clause and before a comma:
# "listen, I need you to ...", "go on then, head home", "come on, ..."; "look" only before a clause about
# the speaker ("look, we need ..."), since "look, then turn left" is a look
_DISCOURSE = (("listen",), ("wait",), ("hold", "on"), ("hang", "on"), ("go", "on", "then"), ("go", "on"), ("come", "on"), ("come", "on", "then"),
              ("carry", "on", "then"), ("carry", "on"), ("off", "you", "go"), ("here", "we", "go"), ("let's", "go"), ("lets", "go"))
_LOOK_SPEAKER = frozenset({"i", "we", "you", "just", "can", "could", "would", "the", "so", "ok", "okay", "right"})
# the phrases by their first word, the longest first
_DISCOURSE_BY_FIRST: dict[str, tuple[tuple[str, ...], ...]] = {
    w: tuple(sorted((p for p in _DISCOURSE if p[0] == w), key=len, reverse=True)) for w in {p[0] for p in _DISCOURSE}}


def _drop_discourse(toks: list[Tok]) -> list[Tok]:
    out: list[Tok] = []
    i = 0
    while i < len(toks):
        if (not out or out[-1].is_punct) and toks[i].num is None:
            n = next((len(p) for p in _DISCOURSE_BY_FIRST.get(toks[i].text, ())
                      if tuple(t.text for t in toks[i:i + len(p)]) == p), 0)
            if not n and toks[i].text == "look" and i + 2 < len(toks) and toks[i + 1].text == "," \
                    and toks[i + 2].text in _LOOK_SPEAKER:
                n = 1
            # only before a comma and more words: a bare "go on" or "listen" stays an order
            if n and i + n + 1 < len(toks) and toks[i + n].text in {",", ";", "!", "."} \
                    and not toks[i + n + 1].is_punct and toks[i + n + 1].text not in _SEQ_WORDS:
                i += n + 1
                continue
        out.append(toks[i])
        i += 1
    return out


_THANKS_STOP = lx.DOMAIN_HINTS | lx.HOME_WORDS | frozenset(lx.VERBS) | frozenset(lx.OBJECT_NOUNS) | _SEQ_WORDS
# "thanks a million", "cheers a thousand times": the count thanks are said with (it had been a distance or a repeat)
_THANKS_COUNTS = frozenset({1000.0, 1e6, 1e9})
_PROWORD_TAILS = frozenset({("over",), ("out",), ("over", "and", "out"), ("over", "out")})


def _drop_thanks(toks: list[Tok]) -> list[Tok]:
    """'thanks heaps', 'cheers for that', 'thank you so very much': thanks and the words after them up to
    the next punctuation, as long as none of them is about the vehicle (a number, a mission word)."""
    out: list[Tok] = []
    i = 0
    while i < len(toks):
        t = toks[i]
        if t.num is None and t.text in lx.GRATITUDE_WORDS:
            # "many thanks", "a big thank you", "much appreciated": the words in front that strengthen them
            while out and out[-1].num is None and out[-1].text in lx.GRATITUDE_INTENSIFIERS:
                out.pop()
            if out and out[-1].text in {"a", "an"} and (len(out) == 1 or out[-2].is_punct):
                out.pop()
            j = i + 1
            while j < len(toks) and not toks[j].is_punct:
                if tuple(x.text for x in toks[j:j + 2]) == ("in", "advance"):
                    j += 2  # "thanks in advance": not a step forward
                elif toks[j].num in _THANKS_COUNTS and j == i + 1 and (
                        j + 1 == len(toks) or toks[j + 1].is_punct or toks[j + 1].text in {"times", "over"}):
                    j += 2 if j + 1 < len(toks) and toks[j + 1].text in {"times", "over"} else 1  # "thanks a million"
                elif toks[j].num is None and toks[j].text not in _THANKS_STOP:
                    j += 1
                else:
                    break
            i = j
            continue
        out.append(t)
        i += 1
    return out


# "the navy ship", "a naval vessel": one thing, the warship (its kind names it in the scene)
_COMPOUNDS = {("navy", "ship"): "warship", ("naval", "ship"): "warship", ("navy", "vessel"): "warship",
              ("naval", "vessel"): "warship", ("military", "ship"): "warship", ("military", "vessel"): "warship",
              ("war", "ship"): "warship", ("battle", "ship"): "warship", ("navy", "boat"): "warship"}


def _compounds(toks: list[Tok]) -> list[Tok]:
    out: list[Tok] = []
    i = 0
    while i < len(toks):
        pair = (toks[i].text, toks[i + 1].text) if i + 1 < len(toks) else None
        if pair in _COMPOUNDS:
            out.append(Tok(_COMPOUNDS[pair]))
            i += 2
            continue
        out.append(toks[i])
        i += 1
    return out


_SEE_VERBS = frozenset({"see", "spot", "find", "sight", "reach", "pass", "notice", "meet", "get"})
_CLEAR_WORDS = frozenset({"clear", "free", "open", "safe"})
_WAY_NOUNS = frozenset({"way", "path", "route", "passage", "coast"})


def _conditions(toks: list[Tok]) -> list[Tok]:
    """'if you see the wreck, photograph it': the order about the wreck ('the wreck, photograph it'); 'if the
    way (ahead) is clear, go forward 40 m': a check of the way, then the order. The vehicle cannot wait on a
    sighting: the thing is charted, so the order is done there."""
    words = [t.text for t in toks]
    out: list[Tok] = []
    i = 0
    while i < len(toks):
        at_start = i == 0 or toks[i - 1].is_punct or words[i - 1] in _SEQ_WORDS
        n = _arrival_len(words, i)
        if n:
            i += n  # "take a picture once you're there", "when you arrive, ...": where the order before led
            continue
        if at_start and words[i] in {"if", "when", "once"} and i + 2 < len(words) and words[i + 1] in {
                "you", "we", "u"} and words[i + 2] in _SEE_VERBS:
            out.append(Tok(","))
            i += 3
            continue
        if at_start and words[i] == "if":
            j = i + 1
            while j < len(words) and j - i < 6 and words[j] not in {"is", "clear", "free"}:
                j += 1
            if j < len(words) and set(words[i + 1:j]) & _WAY_NOUNS:
                k = j + 1 if words[j] == "is" else j
                if k < len(words) and words[k] in _CLEAR_WORDS:
                    out.extend([Tok("check"), Tok(",")])
                    i = k + 1
                    continue
        m = _condition_len(toks, i) if at_start else 0
        if m:
            i += m  # "if the visibility is good, ...", "should conditions allow, ...": the order, carried out
            continue
        out.append(toks[i])
        i += 1
    return out


_CONDITION_NOUNS = frozenset(lx.OBJECT_NOUNS) | lx.CANYON_NOUNS | lx.HOME_WORDS | lx.CAMERA_NOUNS | lx.SURFACE_NOUNS
_ALLOW_WORDS = frozenset({"allow", "allows", "permit", "permits", "permitting", "allowing"})
# a condition on the vehicle's own state is a contingency for later ('if the battery gets low, come home'), not met now
_CONTINGENCY_WORDS = frozenset({"battery", "batteries", "power", "charge", "comms", "signal", "contact", "fault",
                                "leak", "lose", "lost", "fail", "fails", "failure", "low", "alarm", "emergency"})


def _condition_len(toks: Sequence[Tok], i: int) -> int:
    """The length of a condition opening a clause that the vehicle cannot judge and that names nothing of the
    order ('if the visibility is good,', 'if the current isn't too strong,', 'if all is well,', 'should conditions
    allow,', 'weather permitting,'), its comma included; 0 when there is none. Such a condition is the operator's
    to judge: the order after it is carried out (as 'if possible, ...' is). A condition with a number, an object,
    a place or a limit in it stays (it may be an order or a limit of its own), and so does one on the vehicle's own
    state ('if the battery gets low, ...': a contingency, not met now)."""
    words = [t.text for t in toks]
    j = next((k for k in range(i + 1, min(len(toks), i + 10)) if toks[k].is_punct), None)
    if j is None or words[j] != "," or j == i + 1 or j + 1 >= len(toks):
        return 0
    span = toks[i:j]
    if any(t.is_num or t.text in _CONDITION_NOUNS or t.text in _LIMIT_OPENERS or t.text in _CONTINGENCY_WORDS
           for t in span):
        return 0
    first = words[i]
    if first == "if" or (first in {"should", "provided", "assuming"} and set(words[i + 1:j]) & _ALLOW_WORDS) or (
            words[j - 1] in _ALLOW_WORDS and j - i <= 3):
        return j + 1 - i
    return 0


_ARRIVAL_OPENERS = frozenset({"once", "when", "on", "upon", "as", "soon"})
_ARRIVAL_WORDS = frozenset({"you", "we", "u", "it", "are", "is", "get", "got", "arrive", "arrived", "reach", "reached",
                            "be", "there", "arrival", "soon", "as", "at", "the", "spot", "site", "destination",
                            "have", "you've"})
_ARRIVAL_MARKS = frozenset({"there", "arrive", "arrived", "arrival", "destination"})


def _arrival_len(words: Sequence[str], i: int) -> int:
    """How many words at ``i`` say 'once you're there', 'when you arrive', 'on arrival', 'as soon as you get
    there' (with a stop, a sequence word or the end after them); 0: none. The order they are in is done where
    the order before it went, so they say nothing more (the photo had gone before the journey)."""
    if words[i] not in _ARRIVAL_OPENERS:
        return 0
    j = i + 1
    while j < len(words) and j - i < 7 and words[j] in _ARRIVAL_WORDS:
        j += 1
    span = set(words[i + 1:j])
    if not span & _ARRIVAL_MARKS or (words[i] == "as" and words[i + 1:i + 3] != ["soon", "as"]):
        return 0
    if j < len(words) and words[j] not in _SEQ_WORDS and words[j] not in {",", ";", ".", ":", "!", "?"}:
        return 0
    return j - i


# --- message framing: a header before the order ("Shift notes - outstanding:", "Mike wrote: >", "re: >",
# "Handover list:", "[ops-chat] ana:") and a sign-off after it ("-- approved, execute", "// ok by me",
# "-- that's from the captain", "Do it.") -----------------------------------------------------------
# words that say who wrote or passed on the order: with one of them the header may hold a verb ("Mike wrote:",
# "Day shift, take over:", "Passing over to Sam. Sam:")
_ATTRIBUTION_WORDS = frozenset({"wrote", "write", "writes", "said", "say", "says", "asked", "asks", "posted", "post",
                                "typed", "messaged", "quote", "quoted", "quoting", "forwarding", "forwarded", "re",
                                "fw", "fwd", "handover", "shift", "crew", "incoming", "outgoing", "relief",
                                "takeover", "watchkeeper", "reply", "replied", "chat"})
_HANDOVER_PAIRS = frozenset({("take", "over"), ("pass", "over"), ("hand", "over"), ("passing", "over"),
                             ("handing", "over"), ("to", "do")})
# words that make a header part of the order: a limit, a depth or speed, a quantity ('depth: 20 m')
_HEADER_BLOCKERS = _STORY_BLOCKERS | lx.NEGATIONS | frozenset({"heading", "course", "bearing", "altitude", "max",
                                                                "min", "maximum", "minimum", "turns", "times",
                                                                "again", "repeat", "each", "every"}) | frozenset(lx.REPEAT_WORDS)


def _header_len(toks: Sequence[Tok], scene_words: frozenset[str]) -> int:
    """How many tokens open the message as its framing: the words up to a colon (a dash or a quote's '>' is
    read as one) that name no object, hold no quantity or limit, and give no order (unless they say who
    wrote or handed over the order: 'Mike wrote:', 'Day shift, take over:'); 0: none."""
    colon = next((i for i, t in enumerate(toks[:14]) if t.text == ":"), -1)
    first_stop = next((i for i, t in enumerate(toks[:14]) if t.is_punct and t.text != "'"), -1)
    labelled = 0 < first_stop <= 4 and any(t.text in _LABEL_NOUNS for t in toks[:first_stop]) and not any(
        t.text in _STATEMENT_VERBS for t in toks[:first_stop]) and not (
        # "dive to 30, scratch that, 25 m": an order with its target, not a heading ('Tasks for this dive;')
        toks[0].text in lx.VERBS and any(t.text in _PREPS_TO or t.is_num for t in toks[1:first_stop]))
    if labelled and (colon < 0 or first_stop < colon):
        colon = first_stop  # "mission alpha; dive to 20 m; ...", "Tasks for this dive; ...": a list's heading
    if colon < 0:
        # "Today's tasks * inspect the pipeline * ...": a heading with no stop (the bullet is not a token)
        k = 0
        while k < len(toks) and toks[k].num is None and toks[k].text in _LABEL_WORDS:
            k += 1
        if 0 < k < len(toks) and any(t.text in _LABEL_NOUNS - {"dive", "run"} for t in toks[:k]) and (
                toks[k].text in lx.VERBS) and not any(t.text in lx.VERBS for t in toks[:k]):
            return k
        return 0
    if colon <= 0 or colon + 1 >= len(toks) or all(t.is_punct for t in toks[colon + 1:]):
        return 0
    head = toks[:colon]
    words = [t.text for t in head if not t.is_punct]
    if not words:
        return colon + 1
    if all(t.is_num or t.is_punct for t in head):
        return 0  # "1: dive to 25 m 2: ...": a list's item number (see _drop_list_numbers)
    pairs = set(pairwise(words))
    framed = bool(set(words) & (_ATTRIBUTION_WORDS | _RADIO_CALLERS) or pairs & _HANDOVER_PAIRS)
    if labelled and all(w in _LABEL_WORDS or w not in lx.VERBS for w in words):
        framed = True
    for i, t in enumerate(head):
        nxt = head[i + 1].text if i + 1 < len(head) else ""
        if t.is_num and (nxt in _UNIT_WORDS or nxt in {"times", "x"}):
            return 0
        if t.num is None and (t.text in _HEADER_BLOCKERS or (t.text in lx.OBJECT_NOUNS and not framed)
                              or t.text in lx.CANYON_NOUNS or t.text in lx.HOME_WORDS
                              or (t.text in scene_words and t.text not in _DESCRIPTION_GLUE)):
            return 0
        if not framed and t.text in lx.VERBS and lx.VERBS[t.text] not in {"filler"} and t.text not in _STATEMENT_VERBS:
            return 0
    return colon + 1


def _drop_header(toks: list[Tok], scene_words: frozenset[str] = frozenset()) -> list[Tok]:
    for _ in range(3):
        n = _header_len(toks, scene_words)
        if not n:
            break
        toks = toks[n:]
    return toks


# a sign-off after the order, approving or attributing it
# tails glued to the order with no stop between (a '//' leaves none): only these
_GLUED_TAIL_LIST = (("ok", "by", "me"), ("okay", "by", "me"), ("fine", "by", "me"), ("good", "by", "me"),
                    ("from", "me"))
_GLUED_TAILS = frozenset(_GLUED_TAIL_LIST)
_SIGNOFF_TAILS = (*_GLUED_TAIL_LIST, ("approved",), ("execute",), ("go", "ahead"), ("do", "it"), ("do", "that"),
                  ("do", "that", "one"), ("do", "this", "one"), ("nothing", "else"), ("that's", "all"),
                  ("that", "is", "all"), ("that's", "it"), ("agreed",), ("confirmed",), ("approve",),
                  ("execute", "it"), ("go", "for", "it"))


def _drop_signoff(toks: list[Tok]) -> list[Tok]:
    out = list(toks)
    while True:
        end = len(out)
        while end and out[end - 1].is_punct:
            end -= 1
        if end == 0:
            return toks
        words = [t.text for t in out[:end]]
        cut = None
        for tail in _SIGNOFF_TAILS:
            n = len(tail)
            if end > n and tuple(words[-n:]) == tail and all(t.num is None for t in out[end - n:end]):
                k = end - n
                if k >= 1 and out[k - 1].num == 1.0 and tail == ("from", "me"):
                    k -= 1  # "+1 from me"
                if out[k - 1].is_punct or tail in _GLUED_TAILS:
                    cut = k
                    break
        if cut is None:
            # "-- that's from the captain", ". this is from the PI": who the order comes from
            j = next((i for i in range(end - 1, 0, -1) if out[i - 1].is_punct), None)
            if j is not None and words[j:j + 2] in (["that's", "from"], ["this", "is"], ["from", "the"]) and (
                    words[j:j + 2] != ["this", "is"] or "from" in words[j + 2:j + 3]):
                cut = j
        if cut is None:
            return out
        rest = out[:cut]
        while rest and rest[-1].is_punct:
            rest = rest[:-1]
        if sum(1 for t in rest if not t.is_punct) < 2 or not any(t.text in lx.VERBS or t.text in lx.OBJECT_NOUNS
                                                                 for t in rest):
            return out
        out = rest


# --- what speech-to-text and text-message shorthand make of an order --------------------------------

_SURFACE_HALVES = frozenset({"sir", "sur", "sure", "ser", "serf", "surf"})
_DETERMINERS = frozenset({"the", "a", "an", "this", "that", "these", "those", "both", "each", "every", "my", "our",
                          "your", "other"})
_SOUND_ALIKE_SEES = frozenset({"you", "i", "we", "u", "can", "to"})
_SHORT_SIDES = {"l": "left", "r": "right"}


def _clause_start(toks: Sequence[Tok], i: int) -> bool:
    return i == 0 or toks[i - 1].is_punct or toks[i - 1].text in _SEQ_WORDS


_TRIP_NOUNS = frozenset({"trip", "ride", "voyage", "passage", "leg"})


def _sound_alikes(toks: list[Tok]) -> list[Tok]:
    """A voice transcript's sound-alikes and a text message's shorthand, back to the words meant: 'sir face' is
    'surface'; 'for times' / 'to times' are 4 and 2 times; 'too' or a bare '2' before a number is 'to' ('dive too
    twenty meters', 'dive 2 20m': absolute depths); 'reef too' (or 'reef to' ending the sentence) with no article, ending its clause, is reef 2; 'turn write' is 'turn right'; 'you sea' is 'you see'; 'goto' is 'go to'; a written order's 'thereof' is 'of it' and 'inspect same' is 'inspect it'; 'ocean chat' is the call sign; 'l 45' / 'r 90' opening a
    clause are turns."""
    out: list[Tok] = []
    n = len(toks)
    skip = False
    for i, t in enumerate(toks):
        if skip:
            skip = False
            continue
        w = t.text
        nxt = toks[i + 1] if i + 1 < n else None
        prev = out[-1] if out else None
        if t.num is None:
            if w == "carry" and nxt is not None and nxt.text == "out" and i + 2 < n and toks[i + 2].text in {
                    "a", "an", "the", "some", "another"}:
                out.append(Tok("conduct"))  # "carry out an inspection": the order named by its noun, no carrying
                skip = True
                continue
            if w in _TRIP_NOUNS and nxt is not None and nxt.text in {"home", "back"}:
                # "finish off with a trip home", "then the trip back": the journey home (it had been asked about)
                out.append(Tok("journey"))
                continue
            if w in _TRIP_NOUNS and prev is not None and prev.text == "return" and (nxt is None or nxt.is_punct or (
                    nxt.text in _SEQ_WORDS | {"to", "please", "now"})):
                continue  # "then the return trip": the return
            if w == "face" and prev is not None and prev.num is None and prev.text in _SURFACE_HALVES:
                out[-1] = Tok("surface")
                continue
            if nxt is not None and nxt.text in {"times", "laps", "orbits", "circles", "loops"}:
                if w == "for":
                    out.append(Tok("4", 4.0))
                    continue
                if w in {"to", "too"}:
                    out.append(Tok("2", 2.0))
                    continue
            if w == "too" and nxt is not None and nxt.is_num:
                out.append(Tok("to"))
                continue
            if (w == "too" or (w == "to" and (nxt is None or nxt.is_punct))) and prev is not None and \
                    prev.text in lx.OBJECT_NOUNS and (nxt is None or nxt.is_punct or nxt.text in _SEQ_WORDS) and (
                    len(out) < 2 or out[-2].text not in _DETERMINERS):
                out.append(Tok("2", 2.0))
                continue
            if w == "write" and prev is not None and lx.VERBS.get(prev.text) == "turn":
                out.append(Tok("right"))
                continue
            if w == "sea" and prev is not None and prev.text in _SOUND_ALIKE_SEES:
                out.append(Tok("see"))
                continue
            if w == "chat" and prev is not None and prev.text == "ocean":
                out[-1] = Tok("oceanchat")
                continue
            if w == "thereof":  # a written order's "conduct an inspection thereof": of it
                out.extend([Tok("of"), Tok("it")])
                continue
            if w == "same" and prev is not None and prev.text in lx.VERBS and (nxt is None or nxt.is_punct
                                                                                or nxt.text in _SEQ_WORDS):
                out.append(Tok("it"))  # "inspect same", "photograph same": it
                continue
            if w == "goto":
                out.extend([Tok("go"), Tok("to")])
                continue
            if w in _SHORT_SIDES and nxt is not None and nxt.is_num and _clause_start(toks, i):
                out.append(Tok(_SHORT_SIDES[w]))
                continue
        elif t.num == 2.0 and t.text == "2" and prev is not None and prev.text in lx.VERBS and \
                nxt is not None and nxt.is_num:
            out.append(Tok("to"))
            continue
        out.append(t)
    return out


_CLOCK_LEADS = frozenset({"to", "towards", "toward", "onto", "on", "for"})
_CLOCK_OWNERS = frozenset({"your", "the", "my", "our"})
_TIME_PREPS = frozenset({"at", "by", "until", "till", "before", "after", "from", "around", "about"})
_COME_ROUND = frozenset({"round", "around", "about"})


def _clock_headings(toks: list[Tok]) -> list[Tok]:
    """'turn to your 3 o'clock', 'swing to your ten o'clock', 'head to your 12 o'clock for 30 m': a heading said as
    a clock position (12 dead ahead, 3 to starboard, 9 to port, 30 degrees an hour) is a turn by that much ('right 90
    degrees', 'left 60 degrees'), 12 is straight on, 6 is turning round; 'at 3 o'clock' stays a clock time. 'come
    round / about to port' is a turn to port (not a turn and a step, nor a turn per 'about')."""
    out: list[Tok] = []
    i = 0
    n = len(toks)
    while i < n:
        t = toks[i]
        if t.num is not None and 1 <= t.num <= 12 and t.num == int(t.num) and i + 1 < n and toks[i + 1].text == "oclock":
            j = len(out)
            owner = j > 0 and out[j - 1].text in _CLOCK_OWNERS
            if owner:
                j -= 1
            lead = j > 0 and out[j - 1].text in _CLOCK_LEADS
            if lead:
                j -= 1
            timed = j > 0 and out[j - 1].text in _TIME_PREPS and not owner
            if (owner or lead) and not timed:
                del out[j:]
                hour = int(t.num)
                if hour == 12:
                    out.append(Tok("forward"))
                elif hour == 6:
                    out.append(Tok("around"))
                else:
                    side, deg = ("right", hour * 30) if hour < 6 else ("left", (12 - hour) * 30)
                    out.extend([Tok(side), Tok(str(deg), float(deg)), Tok("degrees")])
                i += 2
                continue
        if t.text == "come" and i + 2 < n and toks[i + 1].text in _COME_ROUND:
            k = i + 2
            if toks[k].text == "to":
                k += 1
            if k < n and (toks[k].text in lx.LEFT_WORDS | lx.RIGHT_WORDS or toks[k].text in _CLOCK_OWNERS):
                out.append(Tok("turn"))
                i = k if toks[k].text not in _CLOCK_OWNERS else i + 2
                continue
        out.append(t)
        i += 1
    return out


_REASON_CONJUNCTIONS = frozenset({"because", "since", "cos", "coz", "cuz", "'cause", "cause", "seeing"})
_REASON_SUBJECTS = frozenset({"we", "they", "i", "he", "she", "the", "our", "their", "it's", "there's", "that's"})
_REASON_VERBS = frozenset({"is", "are", "was", "were", "need", "needs", "want", "wants", "lost", "think", "thinks",
                           "reckon", "has", "have", "had", "got", "looks", "seems"})
_REASON_STOPS = frozenset({";", ".", "!", "?"}) | {"then", "afterwards", "next", "finally", "lastly"}


def _drop_reasons(toks: list[Tok]) -> list[Tok]:
    """A reason said after the order is not an order: '..., since the support boat wants to recover you', '..., we
    need it for the insurance claim', '..., the swell is bad near the surface' (a 'because' / 'since' clause, or
    after a comma a statement whose subject is not a thing of the scene) is dropped up to the next sentence or
    'then', unless it holds a number or a limit (it had been a return home, a surfacing, or a question back). An
    order that follows it ('we need you to ...', 'we want the wreck surveyed') is not a reason."""
    words = [t.text for t in toks]
    out: list[Tok] = []
    i = 0
    n = len(toks)
    while i < n:
        start = None
        if words[i] in _REASON_CONJUNCTIONS and i > 0 and (words[i] != "seeing" or words[i + 1:i + 2] == ["as"]):
            start = i
        elif words[i] == "," and i + 2 < n and words[i + 1] in _REASON_SUBJECTS:
            k = i + 2
            if words[i + 1] in {"the", "our", "their"}:
                while k < n and not toks[k].is_num and words[k] not in _REASON_VERBS and k - i < 5:
                    if words[k] in lx.OBJECT_NOUNS or words[k] in lx.CANYON_NOUNS:
                        k = n  # "the wreck is off limits": about a thing of the scene, not a reason
                        break
                    k += 1
            if k < n and words[k] in _REASON_VERBS and not (k + 1 < n and words[k + 1] in {"to", "you", "u"}):
                start = i + 1
        if start is not None and out:
            j = start
            while j < n and words[j] not in _REASON_STOPS:
                j += 1
            span = toks[start:j]
            if not any(t.is_num or t.text in _STORY_BLOCKERS or t.text in lx.NEGATIONS for t in span):
                if words[i] == ",":
                    out.append(toks[i])
                i = j
                continue
        out.append(toks[i])
        i += 1
    return out


_ORDER_TAILS = (("in", "that", "order"), ("in", "this", "order"), ("in", "the", "order", "given"),
                ("in", "the", "order", "listed"), ("in", "order"), ("in", "sequence"))
_SENTENCE_STOPS = frozenset({";", ".", "!", "?", ":"}) | {"then"}


def _repetition_before(toks: Sequence[Tok], i: int) -> int:
    """How many tokens before ``i`` say a repetition ('twice', 'once', '3 times'); 0 if none."""
    if i >= 1 and toks[i - 1].text in lx.REPEAT_WORDS:
        return 1
    if i >= 2 and toks[i - 1].text in {"times", "x"} and toks[i - 2].is_num:
        return 2
    return 0


def _list_words(toks: list[Tok]) -> list[Tok]:
    """The words of a list: 'plus' and a mid-sentence 'as well as' / 'along with' join items as 'and' does ('survey
    the small reef plus circle the pinnacle' had lost the survey; 'inspect the pipeline as well as the wreck' the
    pipeline); ', in that order' adds nothing (the order said is kept); 'A and B, twice each' is 'A twice and B
    twice'; 'of the two reefs' counts the things named (no size)."""
    out: list[Tok] = []
    i = 0
    n = len(toks)
    while i < n:
        t = toks[i]
        w = t.text
        prev_num = bool(out) and out[-1].is_num
        if t.is_num and len(out) >= 2 and out[-1].text == "the" and out[-2].text == "of" and i + 1 < n and (
                toks[i + 1].text in lx.OBJECT_NOUNS and toks[i + 1].text.endswith("s")) and (t.num or 0) >= 2 and (
                len(out) < 3 or out[-3].text not in {"each", "all", "every", "both", "any", "none", "one"}):
            i += 1  # "the deeper of the two reefs": a count of the things named, not a size (it had been a 2 m box)
            continue
        if w == "plus" and out and not prev_num and not (i + 1 < n and toks[i + 1].is_num):
            # after a comma it is left as it is (', plus the small one' is read as a list item already; ', and the
            # small one' would say which one)
            out.append(Tok("and") if not out[-1].is_punct else t)
            i += 1
            continue
        if out and not out[-1].is_punct and tuple(x.text for x in toks[i:i + 3]) == ("as", "well", "as"):
            out.append(Tok("and"))
            i += 3
            continue
        if out and not out[-1].is_punct and tuple(x.text for x in toks[i:i + 2]) == ("along", "with"):
            out.append(Tok("and"))
            i += 2
            continue
        tail = next((len(p) for p in _ORDER_TAILS if tuple(x.text for x in toks[i:i + len(p)]) == p and (
            i + len(p) == n or toks[i + len(p)].is_punct)), 0)
        if tail and out:
            i += tail
            continue
        if w == "each" and out:
            r = _repetition_before(out, len(out))
            if r:
                rep = out[-r:]
                del out[-r:]
                if out and out[-1].text == ",":
                    out.pop()
                s0 = max((k + 1 for k, x in enumerate(out) if x.text in _SENTENCE_STOPS), default=0)
                seg = out[s0:]
                new: list[Tok] = []
                for k, x in enumerate(seg):
                    if k > 0 and x.text in {"and", ","}:
                        new.extend(rep)
                    new.append(x)
                new.extend(rep)
                out[s0:] = new
                i += 1
                continue
        out.append(t)
        i += 1
    return out


_SKIP_VERBS = frozenset({"skip", "forget", "omit", "scrap", "ditch", "drop", "cancel"})


def _drop_skipped(toks: list[Tok]) -> list[Tok]:
    """'skip the photo, just go home', 'forget the survey and come home': a clause that only takes back a task named
    by its noun is no order (the photo had been taken); the order after it stays. A skip with nothing after it is
    left as it is (asked about)."""
    out: list[Tok] = []
    i = 0
    n = len(toks)
    while i < n:
        if toks[i].text in _SKIP_VERBS and _clause_start(toks, i):
            j = i + 1
            if j < n and toks[j].text == "about":
                j += 1
            k = j
            while k < n and not toks[k].is_punct and toks[k].text not in _SEQ_WORDS and k - j < 4:
                k += 1
            named = {t.text for t in toks[j:k]}
            if named & (lx.CAMERA_NOUNS | {"survey", "inspection", "circle", "orbit", "photo", "photos", "picture",
                                           "pictures", "canyon", "transit"}) and not any(t.is_num for t in toks[j:k]) \
                    and k < n and any(t.text in lx.VERBS for t in toks[k:]):
                i = k + 1 if toks[k].is_punct else k
                continue
        out.append(toks[i])
        i += 1
    return out


_BAND_OPENERS = frozenset({"stay", "keep", "remain", "hold", "maintain", "staying", "keeping", "remaining"})
_BAND_TAILS = frozenset({"deep", "depth", "depths", "down"})


def _depth_bands(toks: list[Tok]) -> list[Tok]:
    """'staying between 10 and 40 m deep', 'keep between 10 m and 40 m depth': a band of depths, said as its two
    limits ('keep below 10 m and above 40 m', the shallower first) so that the 'and' inside it does not split it
    into a limit and a dive to 40 m."""
    out = list(toks)
    i = 0
    while i < len(out):
        if out[i].text != "between" or i + 4 >= len(out) or not out[i + 1].is_num:
            i += 1
            continue
        j = i + 2
        unit_a = out[j].text if out[j].text in lx.LENGTH_UNITS else None
        if unit_a is not None:
            j += 1
        if not (j + 2 < len(out) and out[j].text in {"and", "to"} and out[j + 1].is_num
                and out[j + 2].text in lx.LENGTH_UNITS):
            i += 1
            continue
        unit_b = out[j + 2].text
        end = j + 3
        if end < len(out) and out[end].text in {"of"} and end + 1 < len(out) and out[end + 1].text in _BAND_TAILS:
            end += 2
        elif end < len(out) and out[end].text in _BAND_TAILS:
            end += 1
        a = float(out[i + 1].num or 0.0) * lx.LENGTH_UNITS[unit_a or unit_b]
        b = float(out[j + 1].num or 0.0) * lx.LENGTH_UNITS[unit_b]
        start = i
        if start > 0 and out[start - 1].text in _BAND_OPENERS:
            start -= 1
            if start > 0 and out[start - 1].text in {"while", "and", "but"}:
                start -= 1
        elif not (start > 0 and out[start - 1].text in {"depth", "depths"}) and not _band_is_depth(out, end):
            i += 1
            continue  # "survey between the rock and the wreck", "a 10 to 40 m box": not a band of depths
        lo, hi = (a, b) if a <= b else (b, a)
        band = [Tok("keep"), Tok("below"), Tok(f"{lo:g}", lo), Tok("m"), Tok("and"), Tok("above"), Tok(f"{hi:g}", hi),
                Tok("m")]
        if start > 0 and not out[start - 1].is_punct:
            band = [Tok(","), *band]
        out[start:end] = band
        i = start + len(band)
    return out


def _band_is_depth(toks: list[Tok], end: int) -> bool:
    """The band said ended in 'deep' / 'depth' ('between 10 and 40 m deep')."""
    return end > 0 and toks[end - 1].text in _BAND_TAILS
