"""A kinematic kitchen-task simulator that executes a symbolic plan and logs an episode."""

from __future__ import annotations

from .day import generate_day as generate_day
from .planner import BASE_HALF_EXTENT_M as BASE_HALF_EXTENT_M
from .planner import BASE_RADIUS_M as BASE_RADIUS_M
from .planner import BasePlanner as BasePlanner
from .planner import NoPathError as NoPathError
from .planner import StandPose as StandPose
from .planner import base_corners as base_corners
from .profiles import SAMPLE_RATE_HZ as SAMPLE_RATE_HZ
from .run import scenario_kitchen as scenario_kitchen
from .run import simulate as simulate
from .run import simulate_scenario as simulate_scenario
from .scenario import SIMULATED_ACTIONS as SIMULATED_ACTIONS
from .scenario import CausalSpec as CausalSpec
from .scenario import FailureSpec as FailureSpec
from .scenario import Scenario as Scenario
from .scenario import ScenarioError as ScenarioError
from .scenario import StepSpec as StepSpec
from .scenario import available_scenarios as available_scenarios
from .scenario import load_scenario as load_scenario
from .scenario import scenario_dir as scenario_dir
from .start import CONTINUE_GAP_S as CONTINUE_GAP_S
from .start import WorldStart as WorldStart

__all__ = [
    "BASE_HALF_EXTENT_M",
    "BASE_RADIUS_M",
    "BasePlanner",
    "CONTINUE_GAP_S",
    "CausalSpec",
    "FailureSpec",
    "NoPathError",
    "SAMPLE_RATE_HZ",
    "SIMULATED_ACTIONS",
    "Scenario",
    "ScenarioError",
    "StandPose",
    "StepSpec",
    "WorldStart",
    "available_scenarios",
    "base_corners",
    "generate_day",
    "load_scenario",
    "scenario_dir",
    "scenario_kitchen",
    "simulate",
    "simulate_scenario",
]
