"""The tabletop from Python: actions, percepts, queries on the state after them, pictures."""

import xml.etree.ElementTree as ET

import pytest

import tablog
from conftest import ROOT

SCENE = ROOT / "examples" / "scene.pl"


def test_act_then_query_sees_the_effects():
    m = tablog.Model.load(SCENE)
    step = m.act("push(o1)")
    assert step.action == "push(o1)"
    assert step.displacements["o1"].mag > 1 and step.displacements["o1"].dy > 3
    assert ("o1", "o2") in step.contacts
    p = m.probabilities(queries=["tt_disp_mag(o1, M)", "tt_contact(o1, o2)"])
    assert p["tt_contact(o1,o2)"] == 1.0
    assert p[f"tt_disp_mag(o1,{step.displacements['o1'].mag})"] == 1.0
    assert m.actions == ["push(o1)"]


def test_scene_percepts_and_undo():
    m = tablog.Model.load(SCENE)
    before = m.scene()
    assert [o.name for o in before.objects] == ["o1", "o2", "o3"]
    assert before.object("o2").shape == "cylinder" and before.steps == []
    m.act("push(o1)")
    after = m.scene()
    assert after.object("o1").y > before.object("o1").y + 3
    assert m.scene(step=0).object("o1") == before.object("o1")
    assert len(after.steps) == 1
    assert m.undo() == "push(o1)" and m.actions == [] and m.undo() is None
    with pytest.raises(ValueError):
        m.scene(step=1)


def test_scene_is_an_svg_notebooks_show():
    m = tablog.Model.load(SCENE)
    m.act("tap(o2)")
    m.act("push(o1)")
    svg = m.scene()._repr_svg_()
    root = ET.fromstring(svg)
    assert root.tag.endswith("svg")
    assert svg.count("o1") >= 3  # the scene and both frames name the object


def test_bad_actions_are_errors_and_change_nothing():
    m = tablog.Model.load(SCENE)
    with pytest.raises(tablog.UserError) as e:
        m.act("jump(o1)")
    assert "tap(O), push(O)" in str(e.value)
    with pytest.raises(tablog.UserError):
        m.act("push(o9)")
    assert m.actions == []
    no_scene = tablog.Model.from_string("a. query(a).")
    with pytest.raises(tablog.TablogError):
        no_scene.act("push(o1)")
