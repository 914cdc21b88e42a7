"""porient: photogrammetric orientation (Förstner's procedures) — Python binding.

A thin ctypes layer over libporient: numpy arrays in and out, exceptions from the status
codes. The library is found through $PORIENT_LIBRARY, then beside the package (the wheel of
`pip install .`), then a build*/ tree of the source checkout, then the system SONAME; it
must have the package's own version. Conventions (row-major matrices, x1ᵀ F x2 = 0, Plücker
order, T(i,j,k)) are those of the C library: see README.md.
"""

from __future__ import annotations

import ctypes as _ctypes

from ._lib import *  # noqa: F401,F403  (the exception hierarchy)
from ._lib import fn as _fn, strerror  # noqa: F401
from .geometry import *  # noqa: F401,F403
from .exchange import *  # noqa: F401,F403
from .distortion import *  # noqa: F401,F403
from .colmap import *  # noqa: F401,F403
from .camera import *  # noqa: F401,F403
from .one_image import *  # noqa: F401,F403
from .resection import *  # noqa: F401,F403
# porient.resection is the function (po_resection), which shadows its module's name here
from .resection import __all__ as _resection_all
from .robust import *  # noqa: F401,F403
from .two_images import *  # noqa: F401,F403
from .relative import *  # noqa: F401,F403
from .three_images import *  # noqa: F401,F403
from .uncertainty import *  # noqa: F401,F403
from .residuals import *  # noqa: F401,F403
from .uncertain3 import *  # noqa: F401,F403
from .homography import *  # noqa: F401,F403
from . import opencv  # noqa: F401  (porient.opencv: OpenCV's conventions, cv2-shaped calls)
from . import (_lib, camera, colmap, distortion, exchange, geometry, one_image, relative,
               residuals, robust, three_images, two_images, uncertain3, uncertainty)

# the package's names: every module's own, and these (the form `__all__ += m.__all__` is the
# one type checkers follow)
__all__ = ["version", "strerror", "opencv"]
__all__ += _lib.__all__
__all__ += geometry.__all__
__all__ += exchange.__all__
__all__ += distortion.__all__
__all__ += colmap.__all__
__all__ += camera.__all__
__all__ += one_image.__all__
__all__ += _resection_all
__all__ += robust.__all__
__all__ += two_images.__all__
__all__ += relative.__all__
__all__ += three_images.__all__
__all__ += uncertainty.__all__
__all__ += residuals.__all__
__all__ += uncertain3.__all__
# the module homography's names spelled out: its function homography shadows the module
# (porient.homography is the function), so `homography.__all__` is not reachable here
__all__ += ["homography", "refine_homography", "ransac_homography", "homography_to_pose",
            "homography_decompose"]

_version = _fn("po_version", _ctypes.c_char_p)


def version() -> str:
    """The library's version string "MAJOR.MINOR.PATCH".

    Returns
    -------
    str
        po_version() of the loaded library; the package only loads a library of its own
        version, so this is also the package's (``porient.__version__``).
    """
    return _version().decode("ascii")


__version__ = version()
