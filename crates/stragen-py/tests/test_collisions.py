"""Plans with collisions on from Python (issue 33): Map.plan(collisions=True, …),
Map.collisions(rows), CollisionError."""

import numpy as np
import pytest
import stragen
from conftest import ROOT

PANDA = ROOT / "fixtures/robots/panda/panda.urdf"
PACKAGES = [ROOT / "fixtures/robots/packages"]


@pytest.fixture(scope="module")
def panda():
    data, layout = stragen.generate_urdf(PANDA, mode="babble", n=1500, seed=0)
    m = stragen.train(data, layout, p=0.05, zeta="angles", eta="angles")
    return m, data


def test_collisions_of_rows_and_a_collision_free_plan(panda):
    m, data = panda
    found = m.collisions(data, package_paths=PACKAGES)
    assert len(found) == len(data)
    hit = [k for k, c in enumerate(found) if c]
    free = [k for k, c in enumerate(found) if not c]
    assert hit and free
    first = found[hit[0]][0]
    assert set(first) == {"a", "b", "depth", "point"} and first["depth"] > 0
    start, target = data[free[0]], data[free[-1]]
    t = m.plan(start, target, planner="optimal", criterion="angles", collisions=True, package_paths=PACKAGES)
    assert all(not c for c in m.collisions(t.rows, package_paths=PACKAGES))
    np.testing.assert_array_equal(t.rows[0], start)
    np.testing.assert_array_equal(t.rows[-1], target)
    # The same options reuse the same planner; a batch plans the same.
    [b] = m.plan_batch([(start, target)], planner="optimal", criterion="angles", collisions=True, package_paths=PACKAGES)
    np.testing.assert_array_equal(b.rows, t.rows)


def test_an_end_in_collision_raises_collision_error_naming_the_pair(panda):
    m, data = panda
    found = m.collisions(data, package_paths=PACKAGES)
    hit = next(k for k, c in enumerate(found) if c)
    free = next(k for k, c in enumerate(found) if not c)
    with pytest.raises(stragen.CollisionError) as e:
        m.plan(data[hit], data[free], collisions=True, package_paths=PACKAGES)
    assert e.value.which == "start"
    assert e.value.pair == f"{found[hit][0]['a']} × {found[hit][0]['b']}"


def test_collision_options_need_collisions_true(panda):
    m, data = panda
    with pytest.raises(stragen.ParameterError) as e:
        m.plan(data[0], data[1], scene="scene.json")
    assert e.value.parameter == "collisions"


def test_the_hands_fist_is_in_collision(pruned, sim1):
    _, data, _ = sim1
    [contacts] = pruned.collisions(data[:1])
    assert {(c["a"], c["b"]) for c in contacts} >= {("A_phalanx2", "C_phalanx2")}
    with pytest.raises(stragen.CollisionError) as e:
        pruned.plan(data[0], data[-1], collisions=True)
    assert e.value.which == "start"


def test_collision_free_data_has_no_row_in_collision():
    data, layout = stragen.generate_urdf(PANDA, mode="babble", n=400, seed=1, collision_free=True, package_paths=PACKAGES)
    assert data.shape == (400, len(layout))
    m = stragen.train(data, layout, p=0.05, zeta="angles", eta="angles")
    assert not any(m.collisions(data, package_paths=PACKAGES))
    # A sweep starts with every joint at its lower limit: for the Panda, in collision.
    with pytest.raises(stragen.ParameterError) as e:
        stragen.generate_urdf(PANDA, mode="sweep", n=50, collision_free=True, package_paths=PACKAGES)
    assert e.value.parameter == "mode" and "lower limit" in str(e.value)
    allegro = ROOT / "fixtures/robots/allegro/allegro_right_hand.urdf"
    swept, hand_layout = stragen.generate_urdf(allegro, mode="sweep", n=300, collision_free=True)
    assert 0 < len(swept) <= 300
    hand_map = stragen.train(swept, hand_layout, p=0.05, zeta="angles", eta="angles")
    assert not any(hand_map.collisions(swept))
    with pytest.raises(stragen.ParameterError) as e:
        stragen.generate_urdf(PANDA, n=50, package_paths=PACKAGES)
    assert e.value.parameter == "collision_free"
