import numpy as np

from khepmj.evolution import ga


def test_truncation_keeps_the_best_fifth():
    scores = np.array([3.0, 9.0, 1.0, 7.0, 5.0, 8.0, 2.0, 0.0, 4.0, 6.0])
    np.testing.assert_array_equal(ga.truncation(scores, 0.2), [1, 5])


def test_two_point_crossover_takes_one_segment():
    rng = np.random.default_rng(0)
    a, b = np.zeros(50), np.ones(50)
    for _ in range(20):
        child = ga.two_point_crossover(a, b, rng)
        changes = np.count_nonzero(np.diff(child))
        assert changes <= 2


def test_mutation_rate_per_weight():
    rng = np.random.default_rng(1)
    ops = ga.Operators(0.2, 0.8, 0.002, 1.0)
    genes = np.zeros((1000, 323))
    hit = np.count_nonzero(ga.mutate(genes, ops, rng))
    assert 0.0015 * genes.size < hit < 0.0025 * genes.size


def test_elites_survive_and_origin_says_who():
    rng = np.random.default_rng(2)
    pop = rng.normal(size=(10, 5))
    scores = np.arange(10.0)
    new, origin = ga.next_generation(pop, scores, ga.Operators(0.2, 0.8, 0.1, 1.0), rng)
    np.testing.assert_array_equal(origin[:2], [9, 8])
    np.testing.assert_array_equal(new[:2], pop[[9, 8]])
    assert (origin[2:] == -1).all() and len(new) == 10
