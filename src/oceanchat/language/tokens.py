"""Tokenizer of the offline interpreter: normalisation, spelling correction, number words.

``tokenize("Turn left twenty-five degrees, then go 1,200 ft")`` gives word tokens and number tokens
(``Tok(text='25', num=25.0)``); units stay separate words (``ft``), ``°`` becomes ``degrees``,
``m/s`` becomes ``mps`` and ``km/h`` ``kmh``.
"""

from __future__ import annotations

import math
import re
import sys
import unicodedata
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

from oceanchat.language import lexicon as lx


@dataclass(frozen=True)
class Tok:
    """One token: a word (``num`` None), a number (``num`` set) or punctuation (``,`` ``.`` ``;``)."""

    text: str
    num: float | None = None

    @property
    def is_num(self) -> bool:
        return self.num is not None

    @property
    def is_punct(self) -> bool:
        return self.text in {",", ";", ".", "!", "?", ":"}


_EXP = r"(?:e[+-]?\d+)?"  # scientific notation: "1e3 m" is 1000 m, "2.5e-1" is 0.25
_TOKEN_RE = re.compile(
    rf"\d+/\d+(?![\d.])|(?<![a-z0-9])-\d+(?:\.\d+)?{_EXP}|\d{{1,3}}(?:,\d{{3}})+(?:\.\d+)?{_EXP}|\d+(?:\.\d+)?{_EXP}"
    rf"|\.\d+{_EXP}"
    r"|[a-z][a-z0-9_']*|[,;.!?:]"
)
_SUBS: tuple[tuple[re.Pattern[str], Any], ...] = (
    (re.compile(r"[\u2018\u2019\u02bc`]"), "'"),
    (re.compile(r"[\u201c\u201d]"), '"'),
    (re.compile(r"[°º˚]"), " degrees "),
    (re.compile(r"\bm\s*/\s*s\b|\bm\s*s\s*-\s*1\b|\bmeters? per second\b|\bmetres? per second\b"), " mps "),
    (re.compile(r"\bkm\s*/\s*h\b|\bkilomet(?:er|re)s? per hour\b"), " kmh "),
    (re.compile(r"\bnautical miles?\b|\bnm\b"), " nmi "),
    # centimetres per second ("at 75 cm/s"): a speed, not a length and a stray 's'
    (re.compile(r"\bcm\s*/\s*s(?:ec)?\b|\bcentimet(?:er|re)s? per second\b"), " cmps "),
    # "@ 20m" is "at 20 m"
    (re.compile(r"@"), " at "),
    # "at 50%": a percentage, which no task takes (the '%' had been dropped and the number lost silently)
    (re.compile(r"%"), " percent "),
    # a box said with a times sign ("a 100 x 100 m survey", "100 m x 60 m"): its two sides, as 'by' (the 'x'
    # had been read as a repetition: a hundred surveys); only between two numbers, the second with a length
    (re.compile(r"(?<![a-z0-9.])(\d+(?:\.\d+)?)(\s*(?:m|metres?|meters?|ft|feet|yds?|yards?))?\s*[x\u00d7*]\s*"
                r"(?=\d+(?:\.\d+)?\s*(?:m|metres?|meters?|ft|feet|yds?|yards?)\b)"), r"\1\2 by "),
    (re.compile(r"\bu[\s-]?turn\b"), " uturn "),
    # Australian and British turn slang: "chuck a left", "chuck a U-ey", "hook right", "do a U-ey"
    (re.compile(r"\bu[\s-]?(?:ey|ee|ie)\b|\byou[\s-]?ey\b"), " uturn "),
    (re.compile(r"\b(?:chuck|hook|throw|pull)\s+(?:a\s+)?(left|right|louie|uturn)\b"),
     lambda m: "turn " + {"louie": "left"}.get(m.group(1), m.group(1))),
    # "steady on 270": come to that course and hold it
    (re.compile(r"\bsteady\s+(?:on|up\s+on)\s+(?=\d)"), "come to heading "),
    # "top speed 1 m/s": the most it may go, as 'max speed'
    (re.compile(r"\btop\s+speed\b(?=\s*(?:of\s+)?\d)"), "max speed"),
    # "a quarter nautical mile", "half nmi": a fraction of one unit, as 'a quarter of a nautical mile'
    (re.compile(r"\b(quarter|half|third)\s+(?=nmi\b|miles?\b|km\b|kilomet)"), r"\1 of a "),
    # "where the canyon starts" / "where it ends": its entrance and its exit
    (re.compile(r"\bwhere\s+(the\s+[a-z]+)\s+(?:starts|begins|opens)\b"), r"\1 entrance"),
    (re.compile(r"\bwhere\s+(the\s+[a-z]+)\s+(?:ends|finishes|comes\s+out)\b"), r"\1 exit"),
    # "whatever is deepest", "whichever reef is furthest away": a superlative reference, as 'the deepest one'
    (re.compile(r"\b(?:whatever|whichever)(?:'s|\s+is)\s+([a-z]+est)\b"), r"the \1 object"),
    (re.compile(r"\b(?:whatever|whichever)\s+([a-z]+)\s+is\s+([a-z]+est)(?:\s+away)?\b"), r"the \1 \2 away"),
    # a checklist on one line: bullets, arrows and slashes between its items are breaks between orders
    # ("• survey reef 1 • surface", "wreck -> photo -> home", "depth 25 m / survey the wreck / home")
    (re.compile(r"\s*(?:[\u2022\u00b7\u25aa\u25cf\u2023\u2043\u25e6]|(?<![a-z0-9])\*(?![a-z0-9])|-+>|=+>|[\u2192\u27a1\u21d2])\s*"),
     " ; "),
    (re.compile(r"(?<=[a-z0-9])\s+/\s+(?=[a-z])"), " ; "),
    # a lettered list ("a) descend to 40 m b) inspect the wreck"): only with its 'a)' and 'b)'
    (re.compile(r"(?:^|(?<=[\s:;,]))\(?[a-h]\)\s+(?=.*(?:^|[\s:;,])\(?b\)\s)|(?:^|(?<=[\s:;,]))\(?[b-h]\)\s+"),
     " ; "),
    # a list numbered in brackets ("(1) rock (2) circle it twice"): its '(n)', when a '(1)' opens it
    (re.compile(r"\((\d{1,2})\)\s*(?=.*\(\d{1,2}\))|(?<=\S)\s*\((?:[2-9]|1\d)\)\s*"), " ; "),
    # a route taken with a verb of going fast: "hit the canyon", "shoot the gap", "run the gorge", "thread the
    # channel" are a transit (not a collision, nor a photo)
    (re.compile(r"\b(?:hit|hitting|shoot|shooting|run|running|thread|threading|blast|zip)\s+(?:through\s+|down\s+)?"
                r"(?=(?:the|that|this)\s+(?:[a-z]+\s+)?(?:canyon|gorge|trench|ravine|gap|gully|channel|passage|strait|"
                r"narrows|chute|defile|corridor|cleft)s?\b)"), "transit "),
    # "..., and only then come home", "surface, but only after you have circled the buoy": the order's sequence
    (re.compile(r"\b(?:and\s+)?only\s+then\b"), " then "),
    (re.compile(r"(?:\s*,)?\s*\b(?:but\s+)?only\s+(?=after\b|once\b|when\b)"), " "),
    # "don't come home until you've surveyed the wreck": the second order first, then the first
    (re.compile(r"(?:^|(?<=[,.;!:]))\s*(?:do\s+not|don'?t)\s+([^,.;!:]+?)\s+(?:until|till|before)\s+"
                r"(?:you(?:'ve|\s+have)\s+|you\s+|after\s+you(?:'ve|\s+have)?\s+)?([^,.;!:]+)"),
     r" \2 , then \1 "),
    # "don't forget to take a picture when you get to the rock": a reminder is an order, at that place
    (re.compile(r"\b(?:do\s+not|don'?t)\s+forget\s+to\b|\bremember\s+to\b|\bmake\s+sure\s+(?:you|to)\b"), " "),
    (re.compile(r"(?:^|(?<=[,.;!:]))\s*([^,.;!:]+?)\s+(?:when|once|as\s+soon\s+as)\s+you(?:'ve|\s+have|'re|\s+are)?\s+"
                r"(?:get\s+to|got\s+to|reach|reached|arrive\s+at|arrived\s+at)\s+([^,.;!:]+)"), r" go to \2 , then \1 "),
    # "keep it at 2 knots", "hold her to three knots": the speed ('it' is the vehicle, not a place to go)
    (re.compile(r"\b(keep|hold|maintain|take)\s+(?:it|her|things|us)\s+(?=(?:(?:at|to|under|below|around|about|"
                r"to\s+about)\s+)?(?:[\d.]+|[a-z]+)(?:\s+and\s+a\s+half)?\s*(?:knots?|kts?|kn|mps)\b)"), r"\1 speed "),
    # slang for a look: "have a butcher's at", "take a squiz at", "have a gander", "a dekko", "a shufti"
    (re.compile(r"\b(?:butcher'?s(?:\s+hook)?|squiz|gander|dekko|shufti|geez|squint|look[\s-]+see|captain\s+cook)\b"),
     "look"),
    # "bugger off home", "shoot through home", "nick off home", "clear off home": go home
    (re.compile(r"\b(?:bugger|shoot|nick|clear|piss|head|push|bog)\s+(?:off|through)\s+(?=home\b|back\b)"), "go "),
    (re.compile(r"\bscoot(?:s|ing)?\b"), "move"),
    # the vehicle as the object of 'send': "send it to the wreck", "send her through the canyon", "send the auv home"
    (re.compile(r"\bsend\s+(?:it|her|him|the\s+(?:vehicle|auv|sub|robot|drone))\s+(?=(?:to|over|back|down|up|through|"
                r"home|into|across|along|towards?)\b)"), "go "),
    # a slow move said by its manner: "creep forward 25 m", "inch ahead 5 m", "ease forwards", "nose ahead 10 m"
    # ("10 inches forward" is a length: 'inch' is a verb only as 'inch' or 'inching', and not after a number)
    (re.compile(r"(?<!\d)(?<!\d\s)\b(?:(?:creep|edge|crawl|ease|nose|sneak|tiptoe|mosey)(?:s|es|ed|ing)?|inch(?:ing)?)"
                r"\s+(?=(?:forwards?|ahead|onwards?|fwd)\b)"), "move "),
    # "crack on and survey the wreck", "there's a good lad", "ta": urging and thanks, not orders
    (re.compile(r"\bcrack\s+on\s+(?:and|with)\b|\bcrack\s+on\s*,"), " "),
    (re.compile(r",?\s*there'?s\s+a\s+good\s+(?:lad|girl|boy|chap|fellow|sport|mate)\b"), " "),
    (re.compile(r"\ball\s+the\s+way\s+(?=home\b|back\b)"), ""),
    # a camera, a house: the emoji for a photo and for home
    (re.compile(r"[\U0001F4F8\U0001F4F7]"), " photograph "),
    (re.compile(r"[\U0001F3E0\U0001F3E1]"), " home "),
    (re.compile(r"\babort(?:\s+the\s+mission)?\s*(?:,|and\b)\s*(?=\w)"), " "),
    # a parenthetical remark is set off like a clause between commas ("survey reef 1 (at 20 m) then ..."); only a
    # pair: the ')' of a numbered list ('1) go to reef 1 2) ...') stays
    (re.compile(r"\s*[(\[]([^()\[\]]*)[)\]]\s*"), r" , \1 , "),
    # "carry on for 40 m" is to go on (not to carry an object); "carry on, ..." / "carry on then" stay discourse
    (re.compile(r"\bcarry(?:ing)?\s+on\b(?!\s*(?:then\b|,|$))"), "continue"),
    (re.compile(r"\bcables?(?:'s)?\s+lengths?\b"), "cables"),
    # one cable as a length ("advance one cable", "go forward a cable", "half a cable ahead"): the nautical unit,
    # not a subsea cable to go to (a bare 'the cable' stays an object)
    (re.compile(r"\b(forwards?|ahead|advance[sd]?|fwd|onwards?|astern|further|another|more|go|move|run)\s+"
                r"(\d+(?:\.\d+)?|one|a|an|half\s+a)\s+cable\b"), r"\1 \2 cables"),
    (re.compile(r"\b(\d+(?:\.\d+)?|one|a|an|half\s+a)\s+cable\s+(?=(?:forwards?|ahead|onwards?|astern|fwd)\b)"),
     r"\1 cables "),
    # helm orders: "come about", "reverse course" are U-turns (not a move astern)
    (re.compile(r"\b(?:come|go|put)\s+about\b|\breverse\s+(?:course|direction)\b"), " turn around "),
    # "min depth 15 m", "min. altitude": the limit, not minutes
    (re.compile(r"\bmin\b\.?(?=\s*(?:depth|altitude|alt|speed|height|clearance)\b)"), "minimum"),
    (re.compile(r"&"), " and "),
    (re.compile(r"\bw\s*/\s*o\b"), " without "),  # "w/o going below 30 m"
    # ways to say keep away from: "steering clear of the wreck", "give the rock a wide berth"
    (re.compile(r"\bsteer(?:ing)?\s+clear\b"), "keep clear"),
    (re.compile(r"\bgiv(?:e|ing)\s+((?:the\s+|a\s+)?[a-z0-9_-]+(?:\s+[a-z0-9_-]+)?)\s+a\s+(?:wide|good|big)\s+berth\b"),
     r"avoid \1"),
    (re.compile(r"\b(i|we|you|they)'d\b"), r"\1 would"),
    (re.compile(r"\b(i|we|you|they)'ll\b"), r"\1 will"),
    (re.compile(r"\b(we|you|they)'re\b"), r"\1 are"),
    (re.compile(r"\b(i|we|you|they)'ve\b"), r"\1 have"),
    (re.compile(r"\bi'm\b"), "i am"),
    (re.compile(r"\bgo ahead and\b|\bplease\b|\bkindly\b"), " "),
    # Indian English "do one thing: ...", British "be a love and ...", an operator naming themselves
    # ("(operator here) ..."), "here's the go:": padding round the order
    (re.compile(r"\bdo\s+one\s+thing\b\s*[,:;]?|\bbe\s+a\s+(?:love|darling|sport|star|gem)\s+and\b"), " "),
    (re.compile(r"^[\s(\[,]*(?:this\s+is\s+)?(?:the\s+)?(?:operator|ops|control|base|pilot|topside)\s+here\b[\s)\]]*,?"),
     " "),
    (re.compile(r"\bhere'?s\s+the\s+(?:go|deal|drill|story|score|idea)\b"), "here is the plan"),
    (re.compile(r"\bfor\s+this\s+one\b"), " "),
    # "pop up (at home)", "pop back up": to the surface ('pop up to 5 m' stays a rise to 5 m)
    (re.compile(r"\bpop\s+(?:back\s+)?up\b(?!\s+(?:to|by)\s+(?:\d|a\b|an\b))"), "surface"),
    # said from topside, "come (back) up" and "bring her up" with nothing after them are to the surface too ('come
    # up 4 m', 'come up to 10 m' stay rises; a bare 'rise' is still asked about)
    (re.compile(r"\b(?:come|bring\s+(?:her|it|him|us|the\s+(?:vehicle|auv|sub|robot)))\s+(?:back\s+)?up"
                r"(?:\s+(?:top|topside|on\s+top))?\b"
                r"(?=\s*(?:$|[,.;!?]|and\b|then\b|now\b|please\b|again\b|at\s+(?:the|home)\b))"), "surface"),
    # a blow said as a noun: "give the glider a little shove", "give the rock a nudge"
    (re.compile(r"\bgiv(?:e|ing)\s+((?:the\s+|a\s+|that\s+)?[a-z0-9_-]+(?:\s+\d+)?)\s+an?\s+(?:(?:little|gentle|good|"
                r"quick|wee|light|tiny|small|bit\s+of\s+a)\s+)?(shove|nudge|bump|knock|tap|whack|poke|prod|push|smack|"
                r"thump|bash|kick)\b"), lambda m: {"push": "shove", "tap": "knock", "kick": "bash"}.get(
                    m.group(2), m.group(2)) + " " + m.group(1)),
    (re.compile(r"\bright[\s-]+o\b|\bokey[\s-]+dokey\b|\bokie[\s-]+dokie\b"), " righto "),
    # sailors' contractions and hyphenated compass points: "sou'west", "north-east", "north-north-east"
    (re.compile(r"\bnor'?\s*(?=east|west)"), "north"),
    (re.compile(r"\bsou'?\s*(?=east|west)"), "south"),
    (re.compile(r"\b(north|south|east|west)[\s-]+(north|south)[\s-]+(east|west)\b"),
     lambda m: m.group(1)[0] + m.group(2)[0] + m.group(3)[0]),
    (re.compile(r"\b(north|south)[\s-]+(east|west)(?=\b|ward)"), r"\1\2"),
    # a dash between two parts of a sentence ("do this 3 times - turn left 30, ..."): a break like a colon
    (re.compile(r"\s+[-\u2013\u2014]+\s+|[\u2013\u2014]+"), " : "),
    # the speaker correcting themselves: "go to the wreck, no wait, the rock", "turn left 40, actually make that
    # 60", "survey reef 1 - sorry, I mean reef 2", "survey reef 2 - no, reef 1 -": one marker the interpreter
    # reads as 'replace what was just said with what follows' (before the fillers 'actually' and 'i mean' go)
    (re.compile(r"(?:[,;:]\s*)?\b(?:(?:no|oh|ah|er|um|hang\s+on)[\s,]+wait|wait[\s,]+no|no[\s,]+sorry|sorry[\s,]+no"
                r"|(?:scratch|strike|cancel|forget)\s+that|correction|(?:sorry[\s,]+)?i\s+meant?|or\s+rather"
                r"|(?:actually[\s,]+)?make\s+(?:that|it)(?=,?\s+(?:\d|the\b|a\b|reef|\w+\s+\d))"
                r")\b\s*,?"), " , scratchthat , "),
    (re.compile(r":\s*no\s*,"), " , scratchthat , "),
    # an apology mid-sentence before a number or a count: "circle it twice, sorry, three times", "go forward 20 m,
    # oops, 30 m", "go to the wreck, sorry, the rock": the speaker correcting what was just said ("sorry, could
    # you ..." at the start stays politeness)
    (re.compile(r",\s*(?:sorry|oops|whoops|my\s+bad)\s*,?\s*(?=(?:\d|(?:one|two|three|four|five|six|seven|eight|nine|"
                r"ten|eleven|twelve|fifteen|twenty|thirty|forty|fifty|sixty|seventy|eighty|ninety|hundred|once|twice|"
                r"thrice|the)\b))"), " , scratchthat , "),
    (re.compile(r"(?<=[a-z])-(?=[a-z])"), " "),  # twenty-five, left-hand
    (re.compile(r"(?<=\d)(?=[a-z])(?!e[+-]?\d)"), " "),  # 20m, 90deg (but not the exponent of 1e3)
)


def normalize(text: str) -> str:
    """Unicode NFKC, lower case, unit and punctuation rewrites (see module docstring)."""
    s = unicodedata.normalize("NFKC", text).lower()
    for pattern, repl in _SUBS:
        s = pattern.sub(repl, s)
    return s


def _osa_distance(a: str, b: str, limit: int) -> int:
    """Optimal-string-alignment edit distance (insert, delete, substitute, transpose), early exit."""
    if abs(len(a) - len(b)) > limit:
        return limit + 1
    prev2: list[int] = []
    prev = list(range(len(b) + 1))
    for i in range(1, len(a) + 1):
        cur = [i] + [0] * len(b)
        for j in range(1, len(b) + 1):
            cost = 0 if a[i - 1] == b[j - 1] else 1
            cur[j] = min(prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + cost)
            if i > 1 and j > 1 and a[i - 1] == b[j - 2] and a[i - 2] == b[j - 1]:
                cur[j] = min(cur[j], prev2[j - 2] + 1)
        if min(cur) > limit:
            return limit + 1
        prev2, prev = prev, cur
    return prev[-1]


_QWERTY = ("qwertyuiop", "asdfghjkl", "zxcvbnm")
_KEY_POS = {c: (r, i) for r, row in enumerate(_QWERTY) for i, c in enumerate(row)}
_VOWELS = frozenset("aeiouy")
_SOUND_ALIKE = frozenset({frozenset("cs"), frozenset("ck"), frozenset("sz"), frozenset("fv"), frozenset("gj")})


def _near_keys(a: str, b: str) -> bool:
    pa, pb = _KEY_POS.get(a), _KEY_POS.get(b)
    return pa is not None and pb is not None and abs(pa[0] - pb[0]) <= 1 and abs(pa[1] - pb[1]) <= 1


def _plausible_typo(word: str, cand: str) -> bool:
    """A one-letter substitution is a typo only between neighbouring keys, two vowels or two letters
    that sound alike ('turm' -> 'turn', 'survay' -> 'survey', 'traverce' -> 'traverse'); otherwise the
    word is more likely a real word we do not know ('book' is not 'look', 'stop' is not 'shop')."""
    if len(word) != len(cand):
        return True
    diff = [i for i, (x, y) in enumerate(zip(word, cand, strict=True)) if x != y]
    if len(diff) != 1:
        return True  # a transposition (or identical)
    a, b = word[diff[0]], cand[diff[0]]
    return _near_keys(a, b) or (a in _VOWELS and b in _VOWELS) or frozenset((a, b)) in _SOUND_ALIKE


_SOUND_RULES = (("ph", "f"), ("ck", "k"), ("qu", "kw"), ("q", "k"), ("x", "ks"))


def _sound_skeleton(word: str) -> str:
    """The consonants of ``word`` as they sound ('photograph' -> 'ftgrf', 'buoy' and 'boey' -> 'by'): two words
    with the same skeleton differ only in their vowels or in how a sound is spelt."""
    w = word
    for a, b in _SOUND_RULES:
        w = w.replace(a, b)
    out: list[str] = []
    for i, ch in enumerate(w):
        if ch in "aeiou" or (ch == "y" and 0 < i < len(w) - 1):
            continue
        if out and out[-1] == ch:
            continue
        out.append(ch)
    return "".join(out)


class Speller:
    """Corrects a misspelt word to the closest vocabulary word (edit distance 1, or 2 for words of 7+
    letters). A symmetric-delete index (as in SymSpell) finds distance-1 candidates quickly."""

    def __init__(self, vocabulary: Iterable[str], keep: Iterable[str] = (), short_targets: Iterable[str] = (),
                 sound_targets: Iterable[str] = ()) -> None:
        # short_targets: four-letter words a three-letter word may be with one letter lost ('rok' -> 'rock'); for
        # a small vocabulary such as a scene's own object nouns, never for the whole English one
        self.short_targets: frozenset[str] = frozenset(w for w in short_targets if len(w) == 4)
        self.vocabulary: frozenset[str] = frozenset(w for w in vocabulary if len(w) >= 3 and w.isalpha())
        self.keep: frozenset[str] = frozenset(keep) | self.vocabulary
        index: dict[str, set[str]] = {}
        for w in self.vocabulary:
            for d in self._deletes(w):
                index.setdefault(d, set()).add(w)
        self._index = {k: tuple(sorted(v)) for k, v in index.items()}
        # spelt as it sounds ('boey' -> 'buoy', 'fotograph' -> 'photograph'): two letters off, but the same
        # consonants; only into the given nouns or into words of six or more letters ('gate' is not 'get')
        targets = frozenset(sound_targets)
        sounds: dict[str, set[str]] = {}
        for w in self.vocabulary:
            if w in targets or len(w) >= 6:
                sounds.setdefault(_sound_skeleton(w), set()).add(w)
        self._sounds = {k: tuple(sorted(v)) for k, v in sounds.items()}
        self._by_length: dict[int, tuple[str, ...]] = {}
        for w in sorted(self.vocabulary):
            self._by_length.setdefault(len(w), ())
            self._by_length[len(w)] += (w,)

    @staticmethod
    def _deletes(w: str) -> set[str]:
        return {w} | {w[:i] + w[i + 1:] for i in range(len(w))}

    def correct(self, word: str) -> str:
        if self.short_targets and len(word) == 3 and word.isalpha() and word not in self.keep:
            cands = [c for c in self._index.get(word, ()) if c in self.short_targets and c[0] == word[0]]
            return cands[0] if len(cands) == 1 else word
        if word in self.keep or len(word) < 4 or not word.isalpha():
            return word
        best: tuple[int, str] | None = None
        ranked: tuple[int, int, int, str] | None = None
        for d in self._deletes(word):
            for cand in self._index.get(d, ()):
                if not _plausible_typo(word, cand) or (cand[0] != word[0] and len(cand) != len(word)):
                    continue  # a letter added or lost in front is not a typo ('team' is not 'steam')
                dist = _osa_distance(word, cand, 1)
                key = (dist, int(cand[0] != word[0]), abs(len(cand) - len(word)), cand)
                if dist <= 1 and (ranked is None or key < ranked):
                    ranked = key
        if ranked is not None:
            best = (ranked[0], ranked[3])
        if best is None and len(word) >= 7:
            for n in range(len(word) - 2, len(word) + 3):
                for cand in self._by_length.get(n, ()):
                    if cand[0] != word[0]:
                        continue
                    dist = _osa_distance(word, cand, 2)
                    if dist <= 2 and (best is None or (dist, cand) < best):
                        best = (dist, cand)
        if best is None:
            sk = _sound_skeleton(word)
            first = _sound_skeleton(word[:2])[:1] or word[0]
            cands = [c for c in self._sounds.get(sk, ()) if abs(len(c) - len(word)) <= 1
                     and (_sound_skeleton(c[:2])[:1] or c[0]) == first]
            if len(sk) >= 2 and len(cands) == 1:
                best = (2, cands[0])
        return best[1] if best else word


def _lemma_ing(word: str, known: frozenset[str]) -> str:
    """'looking' -> 'look', 'diving' -> 'dive', 'swimming' -> 'swim' (only into known verbs)."""
    stem = word[:-3]
    for cand in (stem, stem + "e", stem[:-1] if len(stem) > 2 and stem[-1] == stem[-2] else ""):
        if cand and cand in lx.VERBS:
            return cand
    return word


def _ing_of_known(word: str, known: frozenset[str]) -> bool:
    """Whether ``word`` is the -ing form of a known word of 4+ letters ('helping': help, 'fixing' is not: 'fix'
    has 3, but 'sorting': sort)."""
    stem = word[:-3]
    return any(len(c) >= 4 and c in known for c in (stem, stem + "e", stem[:-1] if len(stem) > 2 and stem[-1] == stem[-2] else ""))


def base_vocabulary() -> set[str]:
    """Every word the interpreter knows (mission vocabulary, units, numbers)."""
    words: set[str] = set()
    for table in (lx.SMALL_NUMBERS, lx.TENS, lx.SCALES, lx.SPECIAL_NUMBERS, lx.REPEAT_WORDS, lx.ORDINALS,
                  lx.LENGTH_UNITS, lx.ANGLE_UNITS, lx.SPEED_UNITS, lx.COMPASS, lx.SPATIAL_ADJECTIVES,
                  lx.DISTANCE_ADJECTIVES, lx.VERBS, lx.OBJECT_NOUNS, lx.DEEP_PLACES, lx.TIME_UNITS):
        words.update(table)
    for s in (lx.LEFT_WORDS, lx.RIGHT_WORDS, lx.CANYON_NOUNS, lx.ENTRY_WORDS, lx.EXIT_WORDS, lx.HOME_WORDS,
              lx.SURFACE_NOUNS, lx.AREA_NOUNS, lx.PRONOUNS, lx.IMPOSSIBLE_PLACES, lx.CAMERA_NOUNS,
              lx.LOOK_NOUNS, lx.OBSTACLE_NOUNS, lx.FORWARD_WORDS, lx.BACKWARD_WORDS, lx.NEGATIONS,
              lx.SLOW_WORDS, lx.FAST_WORDS, lx.SEQUENCE_FILLERS, lx.UNSAFE_VERBS, lx.FILLER_WORDS, lx.VAGUE_WORDS,
              lx.LEADING_FILLERS, lx.FAR_PLACES, lx.GEO_NOUNS, lx.INDEFINITE_PLACES, lx.GRATITUDE_WORDS):
        words.update(s)
    words.update(w for pair in lx.FAR_PLACE_PAIRS for w in pair)
    words.update({"opposite", "around", "times", "heading", "bearing", "degrees", "speed", "altitude",
                  "enter", "uturn", "photos", "spacing", "apart", "lines", "radius", "seabed", "seafloor",
                  "bottom", "above", "below", "deeper", "shallower", "exceed", "clear", "away", "closer",
                  "face", "towards", "toward", "through", "across", "along", "again", "square", "side",
                  "minimum", "limit", "least", "most", "course", "aground", "tenth", "tenths", "thirds", "quarters",
                  # prepositions of place, never the name of a thing ('approach to within 2 m')
                  "within", "inside", "beneath", "underneath",
                  # a direction of depth ('go donw 5 m' had been a 5 m step forward)
                  "down"})
    words.update(lx.MANIPULATION_VERBS)
    return words


def _small_value(t: Tok) -> float | None:
    if t.text in lx.SMALL_NUMBERS:
        return float(lx.SMALL_NUMBERS[t.text])
    if t.text in lx.TENS:
        return float(lx.TENS[t.text])
    return None


_FRACTIONS: dict[str, float] = {"half": 0.5, "quarter": 0.25, "third": 1.0 / 3.0, "tenth": 0.1, "fifth": 0.2}
_FRACTIONS_PLURAL: dict[str, float] = {"quarters": 0.25, "thirds": 1.0 / 3.0, "tenths": 0.1, "fifths": 0.2}
# units that "a" / "an" counts as one of (not single letters, which are also words)
_ONE_UNITS = frozenset(u for u in (*lx.LENGTH_UNITS, *lx.SPEED_UNITS) if len(u) > 2)


def _merge_numbers(toks: list[Tok]) -> list[Tok]:
    """Turn number words into number tokens: 'a hundred and fifty' -> 150, 'twenty five' -> 25,
    'one point five' -> 1.5, '2 thousand' -> 2000, 'two and a half' -> 2.5, 'a dozen' -> 12.
    An 'and' is part of a number only right after hundred/thousand and before a number word."""
    out: list[Tok] = []
    i = 0
    n = len(toks)
    while i < n:
        t = toks[i]
        nxt = toks[i + 1].text if i + 1 < n else ""
        starts = (
            t.is_num
            or (_small_value(t) is not None and t.text != "oh")
            or t.text in lx.SCALES
            or (t.text in ("a", "an") and nxt in (*lx.SCALES, "dozen"))
        )
        # "a quarter of a mile", "half of a nautical mile", "a tenth of a nautical mile", "three quarters of a
        # mile": the fraction, its "of" and its article
        frac = t.text if t.text in ("half", "quarter") else (nxt if t.text in ("a", "an", "one") and nxt in _FRACTIONS
                                                             else "")
        k = i + (1 if t.text in ("a", "an", "one") and frac == nxt else 0)
        if frac and k + 2 < n and toks[k + 1].text == "of" and toks[k + 2].text in ("a", "an"):
            value = float(_FRACTIONS[frac])
            out.append(Tok(_fmt(value), value))
            i = k + 3
            continue
        if (_small_value(t) or 0) > 1 and nxt in _FRACTIONS_PLURAL and i + 3 < n and toks[i + 2].text == "of" \
                and toks[i + 3].text in ("a", "an"):
            value = float(_small_value(t) or 0) * _FRACTIONS_PLURAL[nxt]  # "three quarters of a mile"
            out.append(Tok(_fmt(value), value))
            i += 4
            continue
        if t.text in ("a", "an", "one") and nxt in _ONE_UNITS:  # "a nautical mile", "a knot": one of the unit
            half = [x.text for x in toks[i + 2:i + 5]] == ["and", "a", "half"]  # "a knot and a half"
            out.append(Tok("1.5", 1.5) if half else Tok("1", 1.0))
            if half:
                out.append(toks[i + 1])
                i += 5
                continue
            i += 1
            continue
        if t.text == "a" and nxt == "couple" and i + 2 < n and toks[i + 2].text == "of":  # "a couple of pics"
            out.append(Tok("2", 2.0))
            i += 3
            continue
        if t.text in ("a", "an") and nxt in ("hour", "minute"):  # "for an hour": a duration of 1
            out.append(Tok("1", 1.0))
            i += 1
            continue
        if not starts:
            if t.text == "dozen" or (t.text == "half" and nxt != "of"):
                special = float(lx.SPECIAL_NUMBERS[t.text])
                out.append(Tok(_fmt(special), special))
                # "half a kilometre", "half a mile": the article belongs to the number
                if t.text == "half" and nxt in ("a", "an"):
                    i += 1
            else:
                out.append(t)
            i += 1
            continue
        total = 0.0
        current = 0.0
        last = ""  # "", "unit", "teen", "ten", "scale", "digit"
        j = i
        while j < n:
            tj = toks[j]
            v = _small_value(tj)
            if j == i and tj.text in ("a", "an"):
                current, last = 1.0, "unit"
                j += 1
                continue
            if tj.is_num:
                if j != i:
                    break
                current, last = float(tj.num) if tj.num is not None else 0.0, "digit"
                j += 1
                continue
            if v is not None:
                if last == "unit" and j == i + 1 and t.num is None and 1 <= current <= 9 and tj.text in lx.TENS \
                        and i > 0 and toks[i - 1].text in ("a", "an"):
                    # a turn named by its angle said digit by digit: "do a one-eighty" is 180, "a three-sixty" 360,
                    # "a one thirty five" 135 (without the article two numbers stay two: "five twenty")
                    current = current * 100 + v
                    last = "ten"
                    j += 1
                    continue
                if last in ("", "scale"):
                    current += v
                    last = "unit" if v < 10 else ("teen" if v < 20 else "ten")
                elif last == "ten" and v < 10:
                    current += v
                    last = "unit"
                else:
                    break
                j += 1
                continue
            if tj.text in lx.SCALES:
                scale = lx.SCALES[tj.text]
                current = (current or 1.0) * scale
                if scale >= 1000:
                    total += current
                    current = 0.0
                last = "scale"
                j += 1
                continue
            if tj.text == "dozen" and last in ("unit", "digit"):
                current *= 12
                last = "scale"
                j += 1
                continue
            if tj.text == "and" and last == "scale" and j + 1 < n and _small_value(toks[j + 1]) is not None:
                j += 1
                continue
            if tj.text == "point" and j + 1 < n and last in ("unit", "teen", "ten", "scale"):
                digits = ""
                k = j + 1
                while k < n and tj.text == "point" and (_small_value(toks[k]) or 10) < 10:
                    digits += str(int(_small_value(toks[k]) or 0))
                    k += 1
                if digits:
                    current += float("0." + digits)
                    j = k
                break
            break
        if j + 2 < n and toks[j].text == "and" and toks[j + 1].text == "a" and toks[j + 2].text == "half":
            current += 0.5
            j += 3
        value = total + current
        # a zero-padded course keeps its spelling ("steer 045"): the padding says it is a heading
        padded = j == i + 1 and t.is_num and len(t.text) > 1 and t.text[0] == "0" and t.text[1].isdigit()
        out.append(t if padded else Tok(_fmt(value), value))
        i = max(j, i + 1)
    return out


def _fmt(v: float) -> str:
    return str(int(v)) if float(v).is_integer() else repr(v)


def tokenize(text: str, speller: Speller | None = None, protected: Iterable[str] = (),
             first: Speller | None = None) -> list[Tok]:
    """Normalise, split, correct spelling (words in ``protected`` are never changed; a word ``speller`` does not
    know is tried against ``first``, e.g. the scene's own words, before ``speller``) and merge numbers."""
    s = normalize(text)
    protected_set = set(protected)
    raw: list[Tok] = []
    for m in _TOKEN_RE.finditer(s):
        piece = m.group(0)
        if piece[0].isdigit() or piece[0] == "." or (piece[0] == "-" and len(piece) > 1):
            if piece in {".", ","}:
                raw.append(Tok(piece))
                continue
            if "/" in piece:
                # a fraction ("1/2 km" is 500 m, not 2 km); after a whole number a mixed number ("1 1/2 miles")
                num, den = (int(x) for x in piece.split("/"))
                if den == 0:
                    raw.append(Tok(piece))
                    continue
                value = num / den
                if raw and raw[-1].is_num and float(raw[-1].num or 0.0).is_integer() and num < den \
                        and "/" not in raw[-1].text:
                    value += float(raw.pop().num or 0.0)
                raw.append(Tok(_fmt(value), value))
                continue
            try:
                value = float(piece.replace(",", ""))
            except ValueError:
                raw.append(Tok(piece))
                continue
            if not math.isfinite(value):  # "1e999": too big for a float, so beyond every range (refused)
                value = math.copysign(sys.float_info.max, value)
            raw.append(Tok(piece, value))
            continue
        if speller and piece.endswith("ing") and piece not in speller.keep and piece not in protected_set:
            lemma = _lemma_ing(piece, speller.keep)
            if lemma == piece and _ing_of_known(piece, speller.keep):
                raw.append(Tok(piece))  # "helping", "fixing": a known word's -ing form, not a typo of 'heading'
                continue
            piece = lemma
        if piece in protected_set or not speller:
            raw.append(Tok(piece))
            continue
        if "'" in piece and piece not in lx.COMMON_WORDS:
            piece = piece.replace("'s", "").replace("'", "")
        if first is not None and piece not in speller.keep:
            fixed = first.correct(piece)
            if fixed != piece:
                # the scene's word wins unless the base vocabulary has a closer one: 'cirle' is one letter
                # from 'circle' but only sounds like the scene's 'coral' (two letters off)
                other = speller.correct(piece)
                if other == piece or _osa_distance(piece, other, 3) >= _osa_distance(piece, fixed, 3):
                    raw.append(Tok(fixed))
                    continue
        raw.append(Tok(speller.correct(piece)))
    return _merge_numbers(_radio_digits(raw))


_RADIO_DIGITS: dict[str, int] = {"zero": 0, "one": 1, "two": 2, "three": 3, "four": 4, "five": 5, "six": 6,
                                 "seven": 7, "eight": 8, "nine": 9, "niner": 9, "tree": 3, "fife": 5}


_RADIO_UNITS = frozenset((*lx.LENGTH_UNITS, *lx.SPEED_UNITS, *lx.ANGLE_UNITS))


def _radio_digits(toks: list[Tok]) -> list[Tok]:
    """A number said digit by digit, as on the radio: 'two zero metres' is 20 m, 'heading zero niner zero' is
    090 (its zero padding kept, as a course). Only a run of three or more digit words, or of two that holds a
    'zero' / 'niner' or comes before a unit ('one five metres'): 'circle reef two three times' keeps its reef 2
    and its 3 turns."""
    out: list[Tok] = []
    i = 0
    while i < len(toks):
        j = i
        while j < len(toks) and toks[j].num is None and toks[j].text in _RADIO_DIGITS:
            j += 1
        run = [t.text for t in toks[i:j]]
        unit_next = j < len(toks) and toks[j].text in _RADIO_UNITS
        if j - i >= 3 or (j - i == 2 and (unit_next or {"zero", "niner"} & set(run))):
            digits = "".join(str(_RADIO_DIGITS[t.text]) for t in toks[i:j])
            out.append(Tok(digits, float(digits)))
            i = j
            continue
        out.append(toks[i])
        i += 1
    return out
