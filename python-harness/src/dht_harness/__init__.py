"""dht-harness: FMPy co-simulation master, metrics, reports and plots for the DHT mode-switching FMUs."""

__version__ = "0.1.0"

from .cycle import Cycle, CycleError, load_cycle, load_wltc  # noqa: F401
from .master import FmuError, SimulationResult, simulate  # noqa: F401
