"""The mission harness: the only code besides ``world/`` and ``sim/`` that may touch ground truth.

It owns the simulator, services the payload requests of the executive (photos), records the run and
verifies every task of the goal against truth (:mod:`oceanchat.harness.evaluator`)."""
