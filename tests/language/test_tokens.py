from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from oceanchat.language.tokens import Speller, base_vocabulary, tokenize

ONES = "zero one two three four five six seven eight nine ten eleven twelve thirteen fourteen fifteen sixteen " \
       "seventeen eighteen nineteen".split()
TENS = "_ _ twenty thirty forty fifty sixty seventy eighty ninety".split()


def words(n: int) -> str:
    """Reference spelling of 0 <= n < 1e6 (British 'and')."""
    if n < 20:
        return ONES[n]
    if n < 100:
        return TENS[n // 10] + ("" if n % 10 == 0 else "-" + ONES[n % 10])
    if n < 1000:
        rest = n % 100
        return ONES[n // 100] + " hundred" + ("" if rest == 0 else " and " + words(rest))
    rest = n % 1000
    return words(n // 1000) + " thousand" + ("" if rest == 0 else (" and " if rest < 100 else " ") + words(rest))


def nums(text: str) -> list[float]:
    return [t.num for t in tokenize(text) if t.num is not None]


@given(st.integers(min_value=0, max_value=999_999))
def test_number_words_round_trip(n: int) -> None:
    assert nums(f"move forward {words(n)} metres") == [float(n)]


def test_number_forms() -> None:
    assert nums("a hundred and fifty") == [150.0]
    assert nums("one point five") == [1.5]
    assert nums("two and a half km") == [2.5]
    assert nums("1,200 ft") == [1200.0]
    assert nums("2 thousand") == [2000.0]
    assert nums("a dozen") == [12.0]
    assert nums("rise to -5 m") == [-5.0]
    # two separate numbers stay separate, and 'and' between actions is not part of a number
    assert nums("five twenty") == [5.0, 20.0]
    toks = [t.text for t in tokenize("move forward twenty and turn left")]
    assert toks == ["move", "forward", "20", "and", "turn", "left"]


def test_units_and_symbols_normalised() -> None:
    assert [t.text for t in tokenize("turn 90° at 1 m/s for 20m")] == [
        "turn", "90", "degrees", "at", "1", "mps", "for", "20", "m"]


def test_speller_fixes_typos_but_not_ordinary_words() -> None:
    sp = Speller(base_vocabulary())
    assert sp.correct("canyn") == "canyon"
    assert sp.correct("trun") == "turn"  # a transposition beats the deletion 'run'
    assert sp.correct("navigte") == "navigate"
    assert sp.correct("sandwich") == "sandwich"
    assert sp.correct("the") == "the"


@given(st.integers(1, 3), st.sampled_from(["twenty", "thirty", "forty", "fifty", "sixty", "seventy", "eighty",
                                           "ninety"]), st.sampled_from(["", " five"]), st.booleans())
def test_an_angle_said_digit_by_digit_after_an_article(h: int, tens: str, unit: str, hyphen: bool) -> None:
    """Property: 'a one-eighty', 'a two seventy', 'a one thirty five' are 180, 270, 135 (a turn named by its
    angle); without the article the words stay two numbers ('five twenty')."""
    value = h * 100 + TENS.index(tens) * 10 + (5 if unit else 0)
    assert nums(f"do a {ONES[h]}{'-' if hyphen else ' '}{tens}{unit}") == [float(value)]
    assert nums(f"{ONES[h]} {tens}") == [float(h), float(TENS.index(tens) * 10)]


def test_cables_and_carrying_on() -> None:
    assert [(t.text, t.num) for t in tokenize("go fwd 2 cables")][-2:] == [("2", 2.0), ("cables", None)]
    assert [t.text for t in tokenize("3 cable lengths")] == ["3", "cables"]
    assert [t.text for t in tokenize("carry on for 40 m")] == ["continue", "for", "40", "m"]
    assert [t.text for t in tokenize("carry on, go home")][:2] == ["carry", "on"]  # discourse, dropped later


def test_a_three_letter_typo_of_a_scene_noun_only() -> None:
    """'rok' is the scene's 'rock' (a letter lost), but only against the scene's object nouns, and the base
    speller never corrects three-letter words ('bot' is not 'boat')."""
    scene = Speller({"rock", "reef", "boat", "wreck"}, short_targets={"rock", "reef"})
    assert scene.correct("rok") == "rock"
    assert scene.correct("bot") == "bot"
    assert Speller(base_vocabulary()).correct("rok") == "rok"
