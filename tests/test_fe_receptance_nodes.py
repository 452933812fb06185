"""``fe_receptance`` returns several faces from one solve, as one face at a time would."""

from __future__ import annotations

import numpy as np
import pytest

import wavenb as wn
from wavenb import paper

OMEGA = 2 * np.pi * np.geomspace(1.0, 1.0e4, 7)


def test_several_faces_are_the_one_at_a_time_values_bit_for_bit():
    structure = paper.beam()
    faces = [3, 0, 10, 7]          # any order, the clamped face N = 10 included
    together = wn.fe_receptance(structure, OMEGA, node=faces)
    alone = np.stack([wn.fe_receptance(structure, OMEGA, node=k) for k in faces], axis=-1)
    assert together.shape == OMEGA.shape + (len(faces),)
    assert np.array_equal(together, alone)
    assert np.all(together[:, 2] == 0)


def test_each_face_is_its_own_dof_of_the_static_solution():
    # at ω = 0 the receptance of face k is entry (2k, 0) of the compliance K⁻¹ (the beam
    # has two DOFs a face, y first)
    structure = paper.beam()
    compliance = np.linalg.inv(wn.model.fe_dynamic_stiffness(structure, 0.0))
    got = wn.fe_receptance(structure, 0.0, node=[0, 3, 9])
    want = compliance[[0, 6, 18], 0]
    assert np.allclose(got, want, rtol=1e-12, atol=0)


def test_only_the_clamped_face_needs_no_solve():
    out = wn.fe_receptance(paper.beam(), OMEGA, node=np.array([10, 10]))
    assert out.shape == OMEGA.shape + (2,) and not np.any(out)


@pytest.mark.parametrize(("node", "message"), [
    ([0, 11], r"node\[1\] 11 is outside the structure \(0 … 10\)"),
    ([2, -1], r"node\[1\] must be a non-negative integer, got -1"),
    ("3", r"node must be a non-negative integer, got '3'"),
])
def test_a_bad_face_is_named(node, message):
    with pytest.raises(ValueError, match=message):
        wn.fe_receptance(paper.beam(), OMEGA, node=node)
