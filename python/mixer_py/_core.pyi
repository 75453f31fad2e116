import numpy as np
from numpy.typing import NDArray

def allocation_matrix(
    positions: NDArray[np.float64],
    axes: NDArray[np.float64],
    k_f: NDArray[np.float64],
    k_tau: NDArray[np.float64],
    spin: NDArray[np.int32],
) -> NDArray[np.float64]: ...
