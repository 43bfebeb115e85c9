import numpy as np
import pytest

import rrss


@pytest.fixture(scope="session")
def robot() -> rrss.Robot:
    return rrss.Robot()


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20240607)


@pytest.fixture(scope="session")
def standard():
    return rrss.standard_move()
