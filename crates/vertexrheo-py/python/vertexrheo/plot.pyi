from typing import Any, Optional

from ._core import FitResult, SweepResult, Tissue

NEIGHBOUR_COLOURS: dict[int, str]
FEW_COLOUR: str
MANY_COLOUR: str

def neighbour_colour(n: int) -> str: ...
def moduli(
    result: SweepResult, ax: Any = None, fit: Optional[FitResult] = None, label: Optional[str] = None
) -> Any: ...
def tissue(t: Tissue, ax: Any = None, edgecolor: str = "black", linewidth: float = 0.5) -> Any: ...
