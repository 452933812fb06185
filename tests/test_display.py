"""wavenb.paper.display: the LaTeX the notebooks show for hand-computed matrices."""

import numpy as np
import pytest

from wavenb.paper.display import latex_matrix, latex_number, max_difference


def test_latex_number_formats_parts_and_drops_round_off() -> None:
    assert latex_number(2.0) == "2"
    assert latex_number(-1j) == "-j"
    assert latex_number(0.5 + 1j) == "0.5 + j"
    assert latex_number(1.23456 - 7.0e-9j, digits=3) == r"1.23 - 7\times 10^{-9}\,j"
    # an imaginary part at round-off level of a real entry is not shown
    assert latex_number(3.0 + 3e-16j) == "3"
    assert latex_number(1e20) == r"1\times 10^{20}"


def test_latex_number_refuses_bad_digits() -> None:
    with pytest.raises(ValueError, match="digits must be a positive integer"):
        latex_number(1.0, digits=0)


def test_latex_matrix_shapes_and_row_tolerances() -> None:
    assert latex_matrix(1.5) == r"\begin{bmatrix} 1.5 \end{bmatrix}"
    assert latex_matrix([1, 2]) == r"\begin{bmatrix} 1 \\ 2 \end{bmatrix}"
    m = np.array([[1.0, 1e-9], [1e-12, 5e6]])
    # one tolerance per row: 1e-9 is far above row 0's scale 1e-12 and stays, 1e-12 is below
    # row 1's scale 5e-6 and is shown as 0 (a single tolerance for the matrix would drop both)
    tol = 1e-12 * np.abs(m).max(axis=1, keepdims=True)
    assert latex_matrix(m, atol=tol) == (
        r"\begin{bmatrix} 1 & 1\times 10^{-9} \\ 0 & 5\times 10^{6} \end{bmatrix}")
    with pytest.raises(ValueError, match="a must be a scalar, a vector or a matrix"):
        latex_matrix(np.zeros((2, 2, 2)))


def test_max_difference_is_relative_to_the_hand_result() -> None:
    hand = np.array([1.0, -4.0j])
    assert max_difference(hand, hand) == 0.0
    assert max_difference(hand, hand + np.array([0.0, 1e-3])) == pytest.approx(2.5e-4, rel=1e-12)
    assert max_difference(hand, hand + 1e-3, relative=False) == pytest.approx(1e-3, rel=1e-12)
    with pytest.raises(ValueError, match="same shape"):
        max_difference(hand, hand[:1])


def test_resolution_keeps_only_the_digits_above_the_round_off() -> None:
    # An entry 266.9 - 2.66e-5 j computed in a row of size 1.7e7: round-off about 1e-6 there.
    z = 266.9 - 2.6634e-5j
    assert latex_number(z) == r"266.9 - 2.663\times 10^{-5}\,j"
    assert latex_number(z, resolution=1.7e-6) == r"266.9 - 2.7\times 10^{-5}\,j"
    assert latex_number(z + 2e-8j, resolution=1.7e-6) == latex_number(z, resolution=1.7e-6)  # CPUs
    assert latex_number(1e-9 + 1.0j, resolution=1e-6) == r"1\times 10^{-9} + j"  # at least 1
    m = latex_matrix([[1.23456, 1.23456]], resolution=[[0.0, 1e-2]])
    assert m == r"\begin{bmatrix} 1.235 & 1.23 \end{bmatrix}"
    with pytest.raises(ValueError, match=r"resolution must be a non-negative number"):
        latex_number(1.0, resolution=-1.0)
