from os import PathLike
from typing import Any, List, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

from ._lambert import NO_ID as NO_ID
from ._lambert import Camera as Camera
from ._lambert import Result as Result
from ._lambert import Scene as Scene
from ._lambert import __version__ as __version__
from ._lambert import load as load
from ._lambert import parse_setting as parse_setting
from ._lambert import render as render
from ._lambert import settings as settings

def turntable(
    scene: Scene,
    path: Union[None, str, "PathLike[str]"] = None,
    *,
    frames: int = 36,
    elevation: float = 20.0,
    distance: Optional[float] = None,
    center: Optional[Sequence[float]] = None,
    fov: Optional[float] = None,
    up: Sequence[float] = (0, 1, 0),
    fps: float = 12,
    loop: bool = True,
    **render_kwargs: Any,
) -> List[npt.NDArray[np.uint8]]: ...
