"""The one way every model module runs an analysis."""
from __future__ import annotations

from typing import Any, Mapping, Optional

from ._geardyn import InputError, Scenario
from ._result import Result


def scenario_for(model: str, scenario: Optional[Scenario], overrides: Optional[Mapping[str, Any]]) -> Scenario:
    """``scenario`` (default: the model's built-in one) with ``overrides`` applied (a new object)."""
    if scenario is None:
        scenario = Scenario.example(model)
    if not isinstance(scenario, Scenario):
        raise TypeError(f"expected a geardyn.Scenario of the {model} model, got {type(scenario).__name__}")
    if scenario.model != model:
        raise InputError(f"expected a scenario of the {model} model, got one of the {scenario.model} model")
    if overrides:
        scenario = scenario.with_overrides(dict(overrides))
    return scenario


def run(model: str, analysis: str, scenario: Optional[Scenario], overrides: Optional[Mapping[str, Any]]) -> Result:
    """Runs ``analysis`` of ``model`` on the scenario (see ``scenario_for``)."""
    return scenario_for(model, scenario, overrides).run(analysis)
