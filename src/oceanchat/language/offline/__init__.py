"""The offline interpreter: a deterministic semantic parser from English commands to a :class:`Goal`.

Pipeline: tokenizer (normalisation, spelling correction against the vocabulary and the scene's
words, number words) -> sequence split (``X and Y``, ``X then Y``, ``X, Y`` keep order; ``X after Y``
puts Y first; ``after X, Y`` keeps order) -> one clause at a time: repetition suffix (``twice``,
``thrice``, ``N times``), verb class, quantities with units, direction modifiers, and a reference
resolver against the scene -> expansion into the ordered task list -> compass headings turned into
relative turns using the running heading -> end state, start state and action set -> grounding.

Manoeuvre grammar (a SCAN-like composition; "X" is any action):

* ``turn left|right [A]`` (A defaults to 90°); ``turn around`` (no side) is a U-turn (turn right 180°);
  ``turn opposite left`` = turn left twice; ``turn around left`` = turn left four times;
* ``X left`` = turn left 90°, then X; ``X opposite left`` = turn left twice, then X;
  ``X around left`` = four times (turn left, then X);
* ``X twice`` / ``thrice`` / ``N times`` binds tighter than ``and`` / ``then`` / ``after``.

Depth phrases: ``dive to D`` / ``rise to D`` are absolute depths, ``dive D deeper``, ``descend by D``,
``rise by D`` and a bare ``descend D`` are relative to the running depth.

Nothing is silently dropped (issue #12): a depth phrase ("at 35 m", "at a depth of 25 m") attaches to
its clause's travelling task as ``depth_m``; constraint clauses ("without going deeper than 60 m",
"keeping above 10 m", "at two knots") go to the goal's constraints; an out-of-envelope quantity is
refused wherever it sits; and every number with a unit must have gone into the goal, or the answer is
a question naming the part not understood. Refusals start with their kind: ``unsafe:``,
``impossible:`` or ``out of domain:``.

Modules, in the order of their layers (each imports only those above it):

* :mod:`.core`: the small core types (the parse context, a resolved target, the clarification and refusal
  signals) and the word sets the stages share;
* :mod:`.verbs`: a clause's verb class; :mod:`.quantities`: lengths, angles, headings, survey sizes;
* :mod:`.references`: references to objects and places in the scene;
* :mod:`.refusals`: refusals and safety checks; :mod:`.cleanup`: what is not the order, taken out first;
* :mod:`.constraints`: depth phrases and limits; :mod:`.repetition`: 'twice', 'N times', repeated blocks;
* :mod:`.splitting`: the command split into ordered clauses;
* :mod:`.assembly`: the task list turned into a :class:`Goal` (:func:`build_goal`);
* :mod:`.handlers`: the verb handlers, one per verb class;
* :mod:`.interpreter`: :class:`OfflineInterpreter`, which runs the pipeline.
"""

from oceanchat.language.offline.assembly import build_goal, derive_end_state, normalise_tasks
from oceanchat.language.offline.core import MAX_TASKS, REFUSAL_KINDS
from oceanchat.language.offline.interpreter import OfflineInterpreter

__all__ = ["MAX_TASKS", "REFUSAL_KINDS", "OfflineInterpreter", "build_goal", "derive_end_state", "normalise_tasks"]
