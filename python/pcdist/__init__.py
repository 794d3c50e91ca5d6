"""pcdist: point-cloud distances from the C++ library pcdist::metrics, on NumPy arrays.

Metrics (one per entry of the C++ metric_specs(); definitions in docs/metrics.md):
    chamfer (cd), hausdorff (hd), emd (auction; exact=True: emd_exact), sinkhorn, swd, sgw,
    and distance(name, x, y, **options) for any of them.
Inputs are (N, 3) array-likes of real numbers (read as float32, as the C++ does; it accumulates in
double). Options are the metric's (metric_info(name)["options"]), checked by the C++ spec; bad input raises
ValueError with the reason. The GIL is released while the C++ runs. pcdist.torch has the same metrics as
torch.autograd Functions and pcdist.torch.nn the loss modules (import it explicitly; it imports torch);
pcdist.io reads and writes point files; evaluate_scan, evaluate_dataset and merge_shards score upsampled
scans as `pcdist evaluate` and `pcdist merge` do.
"""
from . import _pcdist
from ._pcdist import BatchResult, Result, get_num_threads, random_directions, set_num_threads
from .metrics import chamfer, distance, emd, evaluate, hausdorff, sgw, sinkhorn, swd
from .specs import default_metric_names, metric_info, metric_names
from . import io
from .evaluation import evaluate_dataset, evaluate_scan, merge_shards

__version__ = _pcdist.__version__  # the file VERSION, through CMake

__all__ = [
    "BatchResult", "Result", "chamfer", "evaluate_dataset", "evaluate_scan", "io", "merge_shards", "default_metric_names", "distance", "emd", "evaluate", "get_num_threads",
    "hausdorff", "metric_info", "metric_names", "random_directions", "set_num_threads", "sgw", "sinkhorn", "swd",
]
