"""The estimators beyond least squares: pseudo-inertia LMIs (icaro.identification.consistent), the
three estimators side by side (estimators), validation on unseen motions (holdout) and the
Monte-Carlo study (monte_carlo)."""

from __future__ import annotations

import numpy as np
import pytest

from icaro.errors import InputError
from icaro.identification import consistent as cs
from icaro.identification import experiment as ex
from icaro.identification.estimators import estimate_all
from icaro.identification.excitation import optimise_excitation
from icaro.identification.monte_carlo import run_trials, summarise
from icaro.identification.study import find_base, paper_bodies
from icaro.paper.regressor import STANDARD_NAMES, standard_parameters

pytest.importorskip("cvxpy")
pin = pytest.importorskip("pinocchio")
from icaro.icaro_robot.pinocchio import inverse_dynamics as engine_inverse_dynamics  # noqa: E402


@pytest.fixture(scope="module")
def base(params):
    return find_base(params)[0]


@pytest.fixture(scope="module")
def motion(params, base):
    return optimise_excitation(params, base, starts=1, max_iterations=15)[0]


@pytest.fixture(scope="module")
def prior(params):
    return standard_parameters(params)


def closed_form_realisable(beta: np.ndarray) -> bool:
    """I.Ca.Ro.'s realisable base parameters (experiment.boundary_plant): M > 0 and
    I_R >= (|h_1| + sqrt(3) |h_2|)^2 / M, written without any programme."""
    M, h1, I_R, h2 = beta[0], beta[1:3], beta[3], beta[4:6]
    return bool(M > 0 and I_R >= (np.linalg.norm(h1) + np.sqrt(3.0) * np.linalg.norm(h2)) ** 2 / M)


def test_pseudo_inertia_of_known_bodies():
    # A point mass m at c: J = m [c; 1][c; 1]^T, rank 1, on the boundary of the cone.
    m, c = 2.0, np.array([0.1, -0.2, 0.3])
    I_O = m * (c @ c * np.eye(3) - np.outer(c, c))
    pi = np.array([m, *(m * c), I_O[0, 0], I_O[0, 1], I_O[1, 1], I_O[0, 2], I_O[1, 2], I_O[2, 2]])
    v = np.append(c, 1.0)
    np.testing.assert_allclose(cs.pseudo_inertia(pi), m * np.outer(v, v), atol=1e-15)
    np.testing.assert_allclose(cs.parameters_from_pseudo_inertia(cs.pseudo_inertia(pi)), pi, atol=1e-15)
    # A negative mass, or an inertia breaking the triangle inequality, is not PSD.
    bodies = [("b", slice(0, 10))]
    assert cs.min_eigenvalues(-pi, bodies)["b"] < 0
    bad = pi.copy()
    bad[4] = 10.0  # I_xx > I_yy + I_zz
    assert cs.min_eigenvalues(bad, bodies)["b"] < 0


def test_reference_and_plant_sets_are_realisable(params, prior):
    for pi in (prior, standard_parameters(ex.plant_params(params))):
        assert min(cs.min_eigenvalues(pi, paper_bodies()).values()) > 0


def test_realisability_agrees_with_the_closed_form(base, prior):
    """The programme against the robot's closed-form condition, on either side of the boundary."""
    true = base.values(prior)
    M, h1, h2 = true[0], true[1:3], true[4:6]
    bound = (np.linalg.norm(h1) + np.sqrt(3.0) * np.linalg.norm(h2)) ** 2 / M
    rng = np.random.default_rng(3)
    for factor in (0.9, 0.99, 1.01, 1.2, 2.0):
        beta = true.copy()
        beta[3] = factor * bound
        beta[[1, 2, 4, 5]] *= rng.uniform(0.98, 1.02, 4)
        beta[3] = factor * (np.linalg.norm(beta[1:3]) + np.sqrt(3.0) * np.linalg.norm(beta[4:6])) ** 2 / M
        real = cs.realisability(base.K, beta, paper_bodies(), prior)
        assert real.all == closed_form_realisable(beta) == (factor > 1), (factor, real)
        if not real.all:  # what is not realisable is link 1 or link 2 (the only bodies that rotate)
            assert not (real.realisable["link1"] and real.realisable["link2"])
    beta = true.copy()
    beta[0] = -1.0  # a negative total mass
    assert not cs.realisability(base.K, beta, paper_bodies(), prior).all


def test_standard_set_of_the_prior_is_the_prior(base, prior):
    """K π = β reproduced exactly; for β of the prior itself, the closest set is the prior."""
    st = cs.standard_from_base(base.K, base.values(prior), paper_bodies(), prior)
    assert st.base_residual < 1e-9
    np.testing.assert_allclose(st.pi, prior, atol=1e-6)
    # Another β: reproduced, realisable, and only the parameters the base ones reach have moved.
    beta = base.values(prior) * np.array([1.05, 1.1, 1.0, 1.02, 0.9, 1.01])
    st = cs.standard_from_base(base.K, beta, paper_bodies(), prior)
    assert st.base_residual < 1e-8 and st.realisability.all
    assert min(st.min_eigenvalues.values()) > -st.realisability.tolerance
    # Closest in the pseudo-inertia's entries: the masses and second moments Σ = ∫ r rᵀ dm the
    # base parameters reach move, nothing else (Σ_xx of the links, the first moments h_x, the
    # translating bodies' inertias stay the prior's).
    J, J0 = cs.pseudo_inertia(st.pi[10:20]), cs.pseudo_inertia(prior[10:20])  # link 1
    moved = np.abs(J - J0) > 1e-9
    assert moved[3, 3] and moved[1, 1] and moved[2, 2] and not moved[0, 0] and not moved[0, 3]
    for k, name in enumerate(("slider", "cross", "platform")):
        s = dict(paper_bodies())[name]
        np.testing.assert_allclose(st.pi[s][1:], prior[s][1:], atol=1e-12)


def test_determined_by_data_of_a_known_map():
    K = np.array([[1.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]])
    assert cs.determined_by_data(K, ("a", "b", "c", "d")) == {
        "determined": ["c"], "in_combination": ["a", "b"], "prior_only": ["d"]}


def test_summary_rows_error_over_sigma(base, prior):
    """With the true base parameters, z = (β̂ - β_true)/σ and whether every |z| <= 3; without, neither."""
    from icaro.identification.estimators import EstimatorResult, summary_rows

    true = base.values(prior)
    sigma = np.full(base.rank, 0.5)
    beta = true + sigma * np.array([1.0, -2.0, 0.0, 3.0, 0.5, -0.5])
    results = {"near": EstimatorResult(beta, sigma, np.diag(sigma**2), np.zeros(3), 0.0, None, 0.0),
               "far": EstimatorResult(beta + 2 * sigma, sigma, np.diag(sigma**2), np.zeros(3), 0.0, None, 0.0)}
    rows = summary_rows(base, results, STANDARD_NAMES, prior, true)
    np.testing.assert_allclose(rows["near"]["error_over_sigma"], [1.0, -2.0, 0.0, 3.0, 0.5, -0.5], atol=1e-9)
    assert rows["near"]["within_3sigma_of_true"] and not rows["far"]["within_3sigma_of_true"]
    assert "error_over_sigma" not in summary_rows(base, results, STANDARD_NAMES, prior)["near"]


def test_consistent_estimate_bad_input(base, prior):
    with pytest.raises(InputError, match="'information'"):
        cs.consistent_estimate(base.K, np.eye(3), np.zeros(6), paper_bodies(), prior)
    with pytest.raises(InputError, match="'prior'"):
        cs.realisability(base.K, np.zeros(6), paper_bodies(), prior[:10])
    with pytest.raises(InputError, match="'bodies'"):
        cs.realisability(base.K, np.zeros(6), [("x", slice(0, 5))], prior)


@pytest.fixture(scope="module")
def boundary_experiment(params, motion):
    plant = ex.boundary_plant(params)
    return plant, ex.record(engine_inverse_dynamics, plant, motion, periods=1, noise=ex.Noise(force=10.0), seed=0)


def test_boundary_plant_is_just_inside(params, base, prior, boundary_experiment):
    plant, _ = boundary_experiment
    true = base.values(standard_parameters(plant))
    M, h1, h2 = true[0], true[1:3], true[4:6]
    margin = true[3] - (np.linalg.norm(h1) + np.sqrt(3.0) * np.linalg.norm(h2)) ** 2 / M
    assert 0 < margin < 2e-3, margin
    assert cs.realisability(base.K, true, paper_bodies(), prior).all


def test_consistent_estimator_repairs_a_short_noisy_experiment(params, base, prior, boundary_experiment):
    """Least squares lands outside the realisable set on some draws; the consistent estimate is
    realisable on every draw, equals wls when wls is realisable, is within 3 sigma, and is never
    farther from the truth in the weighted norm (a projection onto a convex set holding the truth)."""
    plant, exp = boundary_experiment
    true = base.values(standard_parameters(plant))
    repaired = 0
    for seed in (3, 4, 6):  # of seeds 0-7, 4 and 6 cross the boundary (3 does not: the other branch)
        data = ex.measure(exp.exact, ex.Noise(force=10.0), seed)
        W_b, tau, _ = ex.base_regressor(params, base, data)
        r = estimate_all(W_b, tau, base, paper_bodies(), prior)
        wls, pc = r["wls"], r["pc_wls"]
        assert closed_form_realisable(wls.beta) == wls.standard.realisability.all
        assert pc.standard.realisability.all and closed_form_realisable(pc.beta)
        F = np.linalg.inv(wls.covariance)
        dist = {k: float((r[k].beta - true) @ F @ (r[k].beta - true)) for k in ("wls", "pc_wls")}
        assert dist["pc_wls"] <= dist["wls"] * (1 + 1e-6), dist
        assert np.all(np.abs(pc.beta - true) <= 3 * pc.sigma)
        if wls.standard.realisability.all:
            assert np.max(np.abs(pc.beta - wls.beta) / wls.sigma) < 1e-4
            assert pc.chi2_increase < 1e-8
        else:
            repaired += 1
            assert pc.chi2_increase > 0
            assert r["ols"].standard.realisability.all == closed_form_realisable(r["ols"].beta)
    assert repaired == 2  # the plant is close enough to the boundary for draws to cross it


def test_prior_bound_keeps_the_estimate_near_the_prior(params, base, prior, boundary_experiment):
    plant, exp = boundary_experiment
    W_b, tau, _ = ex.base_regressor(params, base, exp.measured)
    wls = ex.weighted_least_squares(W_b, tau)
    F = np.linalg.inv(wls.covariance)
    pc = cs.consistent_estimate(base.K, F, wls.beta, paper_bodies(), prior, prior_bound=0.05)
    tol = cs.realisable_tolerance(prior, paper_bodies())  # the solver's feasibility, as for the cones
    for name, s in paper_bodies():
        J, J0 = cs.pseudo_inertia(pc.pi[s]), cs.pseudo_inertia(prior[s])
        assert np.linalg.norm(J - J0) <= 0.05 * np.linalg.norm(J0) + tol
    assert pc.chi2_increase > 1.0  # the boundary plant is far from the prior: the bound costs fit


def test_monte_carlo_summary_of_known_draws():
    rng = np.random.default_rng(0)
    T, r = 4000, 3
    true = np.array([1.0, 2.0, 3.0])
    sigma = np.tile([0.1, 0.2, 0.3], (T, 1))
    beta = true + 0.05 + sigma * rng.normal(size=(T, r))
    rows = summarise(("a", "b", "c"), true, beta, sigma)
    for k, row in enumerate(rows):
        assert abs(row["bias"] - 0.05) < 4 * sigma[0, k] / np.sqrt(T)
        assert abs(row["std"] / row["mean_sigma"] - 1) < 0.05
        assert abs(row["mean_z2"] - (1 + (0.05 / sigma[0, k]) ** 2)) < 0.1
    # A sigma reported twice too small: mean z² near 4, far fewer inside 3 sigma.
    rows = summarise(("a", "b", "c"), true, true + sigma * rng.normal(size=(T, r)), sigma / 2)
    assert all(3.5 < row["mean_z2"] < 4.5 and row["within_3sigma"] < 0.9 for row in rows)


def test_trials_do_not_depend_on_the_processes(params, base, motion):
    plant = ex.plant_params(params)
    exp = ex.record(engine_inverse_dynamics, plant, motion, periods=1, seed=3)
    one = run_trials(params, base, exp, trials=2, seed=10, jobs=1)
    two = run_trials(params, base, exp, trials=2, seed=10, jobs=2)
    np.testing.assert_array_equal(one["beta"], two["beta"])
    np.testing.assert_array_equal(one["sigma"], two["sigma"])
    assert two["jobs"] == 2 and one["beta"].shape == (2, 2, base.rank)
    with pytest.raises(InputError, match="'trials'"):
        run_trials(params, base, exp, trials=0, seed=0)


def test_validation_predicts_within_the_noise_with_the_true_parameters(params, base, prior, motion):
    from icaro.identification.holdout import CASES, SECOND_MOTION, validate, validation_motions

    plant = ex.plant_params(params)
    true = base.values(standard_parameters(plant))
    motions = validation_motions(params, base, seed=1, motion=motion)
    assert list(motions) == [SECOND_MOTION, *CASES]
    # Sampled at 1 kHz: a case's duration is not a whole number of milliseconds, so its step is
    # duration / round(1000 duration), within half a sample over the duration (< 1e-3 relative).
    assert all(np.allclose(np.diff(m[0]), 1e-3, rtol=1e-3, atol=0) for m in motions.values())
    motions = {k: motions[k] for k in (SECOND_MOTION, "fast_circle")}  # the (long) circle left to the study
    wrong = true * np.array([1.0, 1.0, 1.0, 1.01, 1.0, 1.0])  # 1 % on Ixx_link1_R
    summary, traces = validate(params, base, engine_inverse_dynamics, plant, motions, {"true": true, "wrong": wrong},
                               base.values(prior), seed=5)
    for name, v in summary.items():
        # The true parameters leave the noise (2 N) and the filter's error; the prior 12 N and more.
        assert np.all(np.array(v["true"]["rms_n"]) < 1.1 * np.array(v["noise_rms_n"]) + 0.2), (name, v)
        assert min(v["prior"]["rms_n"]) > 3 * max(v["true"]["rms_n"])
        assert max(v["true"]["eq48_max"]) < 1e-9  # exact states, exact parameters: the plant itself
        assert max(v["wrong"]["eq48_max"]) > 1e-4
        assert traces[name]["measured"].shape == traces[name]["true"].shape
    assert max(summary[SECOND_MOTION]["wrong"]["rms_n"]) > max(summary[SECOND_MOTION]["true"]["rms_n"])
