"""Settings shared by every test process.

The tests run in two processes (``pytest -n 2``) on two cores.  OpenBLAS would start a thread
per core in each of them, and its threads spin on the small matrices of reduced models: the
shell's FRC-PO takes five times the CPU (15-18 s instead of 3 s).  One BLAS thread per process
keeps both cores busy with tests instead.  This must run before numpy is first imported.
"""

import os

for _name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_name, "1")
