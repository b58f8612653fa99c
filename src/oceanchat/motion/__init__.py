"""Low-level motion planning: the paper's unicycle model, motion primitives and A* on the belief map."""

from oceanchat.motion.astar import (
    AStarConfig,
    AStarPlanner,
    MotionPlanResult,
    MotionStatus,
    plan_motion,
    warm_up,
)
from oceanchat.motion.heuristics import DijkstraHeuristic, EuclideanHeuristic
from oceanchat.motion.primitives import (
    MOVE_FORWARD,
    TURN_LEFT,
    TURN_RIGHT,
    MotionPrimitive,
    PrimitiveSet,
    move_forward,
    turn_left,
    turn_right,
)
from oceanchat.motion.unicycle import UnicycleModel, integrate_arc

__all__ = [
    "MOVE_FORWARD",
    "TURN_LEFT",
    "TURN_RIGHT",
    "AStarConfig",
    "AStarPlanner",
    "DijkstraHeuristic",
    "EuclideanHeuristic",
    "MotionPlanResult",
    "MotionPrimitive",
    "MotionStatus",
    "PrimitiveSet",
    "UnicycleModel",
    "integrate_arc",
    "move_forward",
    "plan_motion",
    "turn_left",
    "turn_right",
    "warm_up",
]
