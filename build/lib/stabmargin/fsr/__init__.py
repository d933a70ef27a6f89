"""Direct-collocation feasible stability regions (Inkol 2018, Study 2)."""
import os

# One NLP per worker process: the FSR's parallelism is across processes. OpenBLAS (inside
# CasADi's IPOPT/MUMPS) otherwise starts a thread per core in every process, and the threads of
# the two workers compete for the same cores: with 1 thread the whole FSR took 10-15 % less wall
# time on 2 cores, with identical iterates (bench/bench_fsr.py, 2026-12-18). Set before CasADi
# loads its IPOPT plugin; a value set by the user wins.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
