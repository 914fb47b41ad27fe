"""Typed study results: claims with stable ids, their JSON form, a study's result."""

import json

import pytest

from fuzzyarm.experiments.results import Claim, StudyResult, by_id, claims_from_json
from fuzzyarm.infra.errors import InputError

CLAIM = Claim("friction.ordering.j1.5s", "Joint 1, 5 s: fuzzy < PID < PD", "simulated …",
              False, "the unmeasured plant parameters", margin=-0.2)


def test_a_claim_judged_at_a_parameter_set_keeps_its_base_id():
    at = CLAIM.at("default set", "default")
    assert at.id == "friction.ordering.j1.5s@default" and at.base_id == CLAIM.id == CLAIM.base_id
    assert at.text == "Joint 1, 5 s: fuzzy < PID < PD [default set]"
    assert CLAIM.text == CLAIM.statement


def test_json_keeps_the_saved_field_names_and_round_trips():
    data = json.loads(json.dumps(CLAIM.at("default set", "default").to_json()))
    assert {"claim", "reproduced", "detail", "margin", "reason", "id"} <= set(data)
    assert data["detail"] == CLAIM.measured and data["reason"] == CLAIM.depends_on
    assert Claim.from_json(data) == CLAIM.at("default set", "default")
    assert claims_from_json({data["id"]: data}) == claims_from_json([data])
    with pytest.raises(InputError, match="not a saved claim"):
        Claim.from_json({"claim": "no id"})


def test_ids_are_unique_within_a_result():
    with pytest.raises(InputError, match="share the id"):
        StudyResult("friction", (CLAIM, CLAIM))
    assert list(by_id([CLAIM, CLAIM.at("x set", "x")])) == [CLAIM.id, f"{CLAIM.id}@x"]


def test_a_result_is_found_by_id_and_its_json_keys_claims_by_id():
    result = StudyResult("friction", [CLAIM.at("default set", "default")], {"t": "| a |"},
                         figures=["f.png"], seconds=1.5, config={"quick": True},
                         data={"discussion": ["x"]})
    assert result.claim("friction.ordering.j1.5s@default").reproduced is False
    assert result.judged_at("default set") == result.claims and not result.judged_at("")
    with pytest.raises(InputError, match="no claim"):
        result.claim("friction.ordering.j1.5s")
    data = result.to_json()
    assert list(data["claims"]) == ["friction.ordering.j1.5s@default"]
    assert data["quick"] is True and data["discussion"] == ["x"]  # the study's own fields
    with pytest.raises(InputError, match="given twice"):
        StudyResult("x", config={"claims": 1}).to_json()
