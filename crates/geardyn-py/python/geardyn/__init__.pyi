"""Type stubs of the geardyn package."""
import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Union

from . import apvsa as apvsa
from . import mechanism as mechanism
from . import planetary as planetary
from . import roller_screw as roller_screw
from . import spur_pair as spur_pair
from ._geardyn import InputError as InputError
from ._geardyn import InternalError as InternalError
from ._geardyn import RunError as RunError
from ._geardyn import Scenario as Scenario
from ._result import Comparison as Comparison
from ._result import Record as Record
from ._result import Result as Result
from ._result import Section as Section

__version__: str

def models() -> Dict[str, Dict[str, Any]]: ...
def example(name: str) -> Scenario: ...
def loads(model: str, text: str, label: str = "string") -> Scenario: ...
def load(model: str, path: Union[str, "os.PathLike[str]"]) -> Scenario: ...
def spectrum(x: Any, sample_rate_hz: float, window: str = "hann", mesh_hz: Optional[float] = None) -> Result: ...
def modes_compare(reference: Any, model: Any, relative_to: str = "model") -> Result: ...
def reproduce(target: str = "all") -> List[Section]: ...
