"""The Python client against a real `metrodyn serve`, which .ci/clients starts: an open server
at METRODYN_URL and a keyed one at METRODYN_KEYED_URL with the key METRODYN_TOKEN."""

import os

import pytest

from metrodyn_client.convenience import Metrodyn, ProblemError
from metrodyn_client.models.rn_bound import RnBound
from metrodyn_client.models.study_status import StudyStatus
from metrodyn_client.models.variant import Variant
from metrodyn_client.types import UNSET

STUDY = {"speeds_kmh": [60, 80], "seed": 7}


def env(name: str) -> str:
    value = os.environ.get(name)
    assert value, f"{name} is not set: run these tests with .ci/clients, which starts the servers"
    return value


def round_trip(api: Metrodyn):
    """Submit, wait with a callback, fetch results, CSV and a chart; the results."""
    seen = []
    queued = api.submit(STUDY)
    assert queued.status == StudyStatus.QUEUED
    ended = api.wait(
        queued.id,
        on_progress=lambda study: seen.append((study.status.value, study.progress.to_dict())),
        interval_s=0.1,
        timeout_s=60,
    )
    assert ended.status == StudyStatus.SUCCEEDED
    assert seen, "the callback was called"
    assert seen[-1] == (
        "succeeded",
        {"pieces_done": 4, "pieces_running": 0, "pieces_total": 4, "percent": 100.0},
    )
    results = api.results(ended.id)
    assert [p.speed_kmh for p in results.power_curve] == [60, 80]
    assert results.to_dict()["power_curve"][0]["speed_kmh"] == 60
    lines = api.csv(ended.id).strip().split("\n")
    assert lines[0].startswith("speed_kmh,variant,")
    assert len(lines) == 1 + 4, "a row per speed and variant"
    svg = api.plot(ended.id, "smoothness.svg")
    assert svg.startswith("<svg")
    return results


def test_anonymous_round_trip():
    round_trip(Metrodyn(env("METRODYN_URL")))


def test_a_controlled_variant_reads_as_the_electromechanical_car_and_its_law():
    """`variant` is the released closed enum, which the generated model reads as an `Enum`: a
    control law's piece is the electromechanical car's, the law named in `control_law`."""
    api = Metrodyn(env("METRODYN_URL"))
    sky = {"name": "sky", "law": "skyhook", "c_sky_n_s_m": 60000, "r_min_ohm": 1,
           "r_max_ohm": 2000}
    queued = api.submit({"speeds_kmh": [80], "samples": 4096, "warmup_s": 1,
                         "variants": ["electromechanical"], "control_laws": [sky]})
    ended = api.wait(queued.id, interval_s=0.1, timeout_s=60)
    assert ended.status == StudyStatus.SUCCEEDED
    results = api.results(ended.id)
    named = [(p.variant, p.control_law) for p in results.pieces]
    assert named == [(Variant.ELECTROMECHANICAL, UNSET), (Variant.ELECTROMECHANICAL, "sky")]
    bounds = results.controlled_modal["sky"]
    assert (bounds.r_min.bound, bounds.r_min.r_n_ohm) == (RnBound.R_MIN, 1)
    assert (bounds.r_max.bound, bounds.r_max.r_n_ohm) == (RnBound.R_MAX, 2000)
    assert list(results.allowable_speed.additional_keys) == ["electromechanical"]
    assert list(results.controlled_allowable_speed.additional_keys) == ["sky"]


def test_a_study_that_cannot_be_run_is_a_problem_naming_its_field():
    api = Metrodyn(env("METRODYN_URL"))
    with pytest.raises(ProblemError) as caught:
        api.submit({"vehicle": {"preset": "metro-81-717", "overrides": {"body.mass": -3}}})
    problem = caught.value
    assert problem.status == 422
    assert problem.title == "The study cannot be run"
    assert problem.field == "vehicle.body.mass"
    assert "must be a finite number > 0, got -3" in problem.detail
    assert problem.errors == [("vehicle.body.mass", "must be a finite number > 0, got -3")]


def test_an_unknown_key_is_refused_by_name_not_dropped():
    with pytest.raises(ProblemError) as caught:
        Metrodyn(env("METRODYN_URL")).submit({"speeds_kmh": [60], "sped": 1})
    assert (caught.value.status, caught.value.field) == (422, "sped")


def test_an_unknown_study_is_a_404_problem():
    with pytest.raises(ProblemError) as caught:
        Metrodyn(env("METRODYN_URL")).study("019a2b3c-4d5e-7f60-8a9b-0c1d2e3f4a5b")
    assert caught.value.status == 404


def test_keyed_no_key_is_401_and_the_key_runs_the_round_trip():
    url = env("METRODYN_KEYED_URL")
    with pytest.raises(ProblemError) as caught:
        Metrodyn(url).submit(STUDY)
    assert caught.value.status == 401
    with pytest.raises(ProblemError) as caught:
        Metrodyn(url, token="not-a-key").study("x")
    assert caught.value.status == 401
    round_trip(Metrodyn(url, token=env("METRODYN_TOKEN")))
