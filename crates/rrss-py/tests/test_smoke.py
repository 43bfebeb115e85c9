import rrss

def test_version():
    assert rrss.__version__
