import numpy as np
import pytest

from contcore import Settings, continuation
from contcore_ep import equilibrium_problem

from tests.plugins.ep.models import bratu, brusselator_with_slaved_chain

LAMBDA_STAR = 3.513830719125162  # fold of the continuous Bratu problem


def bratu_fold(n, max_steps=25):
    vf = bratu(n)
    br = continuation(equilibrium_problem(vf, np.zeros(n), [0.0]), ["lam"], bounds={"lam": (-0.1, 4.0)},
                      settings=Settings(h0=0.2, hmax=1.0, directions=(1,), max_steps=max_steps))
    sn = br.special("SN")
    assert len(sn) == 1, br.message
    return sn[0].params["lam"]


def test_bratu_fold_converges_at_second_order():
    sizes = [15, 31, 63]  # h halves: h = 1/16, 1/32, 1/64
    folds = np.array([bratu_fold(n) for n in sizes])
    errors = np.abs(folds - LAMBDA_STAR)
    orders = np.log2(errors[:-1] / errors[1:])
    np.testing.assert_allclose(orders, 2.0, atol=0.05)
    richardson = (4 * folds[-1] - folds[-2]) / 3  # removes the h^2 term of the error
    assert abs(richardson - LAMBDA_STAR) < 5e-6


def test_large_bratu_uses_sparse_stability_and_finds_the_fold():
    lam = bratu_fold(1023, max_steps=80)
    assert lam == pytest.approx(LAMBDA_STAR, abs=5e-6)


def test_hopf_of_a_large_system_without_dense_eigenproblem():
    n, A = 400, 1.0
    vf = brusselator_with_slaved_chain(n)
    x0 = np.concatenate([[A, 1.5 / A], np.zeros(n)])
    br = continuation(equilibrium_problem(vf, x0, [A, 1.5]), ["B"], bounds={"B": (1.5, 2.5)},
                      settings=Settings(h0=0.05, hmax=0.1, directions=(1,)))
    hb = br.special("HB")
    assert len(hb) == 1 and hb[0].params["B"] == pytest.approx(1 + A * A, abs=1e-7)
    assert br.columns["eigenvalues"].shape[1] < 20  # only a few eigenvalues were computed
