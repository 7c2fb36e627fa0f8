# The package holds a compiled extension (built by CMake, not by setuptools): say so, so that
# the wheel is tagged for this Python and platform instead of "any".
from setuptools import setup
from setuptools.dist import Distribution


class BinaryDistribution(Distribution):
    def has_ext_modules(self):
        return True


setup(distclass=BinaryDistribution)
