from ._lambert import NO_ID as NO_ID
from ._lambert import Camera as Camera
from ._lambert import Result as Result
from ._lambert import Scene as Scene
from ._lambert import __version__ as __version__
from ._lambert import load as load
from ._lambert import render as render
from ._lambert import settings as settings
