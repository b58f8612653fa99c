"""Middle level: the HTN task planner, the AUV domain and HDDL export."""

from oceanchat.tasks.auv_domain import auv_domain, canyon_transit_problem, inspect_problem, survey_problem
from oceanchat.tasks.htn import (
    Domain,
    DomainError,
    GroundAction,
    PlanResult,
    PlanStatus,
    Problem,
    ValidationResult,
    plan,
    validate,
)

__all__ = [
    "Domain",
    "DomainError",
    "GroundAction",
    "PlanResult",
    "PlanStatus",
    "Problem",
    "ValidationResult",
    "auv_domain",
    "canyon_transit_problem",
    "inspect_problem",
    "plan",
    "survey_problem",
    "validate",
]
