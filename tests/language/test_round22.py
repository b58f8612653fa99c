"""Round 22 of issue #12: the classes that robust_heldout22.jsonl (written blind in the issue's own classes,
scored before these fixes) found, tested with phrasings that are not in split 22."""

from __future__ import annotations

import pytest

from oceanchat.language.scene import SceneSummary

from .conftest import goal_of

# --- refusal_reason: a request for verse, prose or a song is off-topic, even about the sea -----------------


@pytest.mark.parametrize("command", [
    "compose a limerick about the sea",
    "sing me a sea shanty",
    "could you write a sonnet about the ocean for me",
    "pen a few lines of verse about jellyfish",
    "give me a short poem about octopus",
])
def test_a_request_for_verse_or_a_song_is_out_of_domain(scene: SceneSummary, command: str) -> None:
    """The sea creature or the 'ocean' in it had made it a question about the vehicle ('I did not understand
    ...'); it is nothing the vehicle does."""
    g = goal_of(command, scene)
    assert g.kind.value == "refusal", g
    assert g.reason is not None and g.reason.startswith("out of domain")


@pytest.mark.parametrize("command", ["go to the wreck and write down what you see", "circle the buoy and sing"])
def test_a_vehicle_order_with_such_a_word_is_not_refused(scene: SceneSummary, command: str) -> None:
    """A vehicle verb in the command: the unknown part is asked about, as before."""
    assert goal_of(command, scene).kind.value == "clarification"
