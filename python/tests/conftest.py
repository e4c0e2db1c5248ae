# The package from this source tree (python/hfx), unless PYTHONPATH names another.
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
