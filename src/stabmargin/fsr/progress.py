"""Early dismissal of a hopeless start: an IPOPT iteration callback (CasADi ``iteration_callback``).

A start is dismissed when its constraint violation has not once fallen to ``violation_below``
within its first ``after_iterations`` IPOPT iterations (callback calls: iteration 0 is the
initial point). The violation is the largest bound violation of the NLP constraints ``g`` at the
iterate (the interior-point iterates keep the variables inside their bounds), close to what IPOPT
prints as ``inf_pr``. The rule is applied to the double-support-phase structure only
(``ocp.ds_phase_dismissal``), where the iteration histories separate cleanly: of 30 such starts
of S, Pmid and Ppeak under the rules ``free`` and ``foot_at_rest`` (2026-12-18) the 12 that
converged had all reached <= 0.014 by iteration 30, the 18 that failed (each at the
150-iteration cap) had never gone below 8.5. For the lift-off-at-t0 structure there is no such
gap (a ``foot_at_rest`` start converged after 307 iterations from a smallest IPOPT ``inf_pr`` of
9.6 in its first 30; a failed one had reached 2.6), so no rule is applied there. A dismissed
start is a failed start: its status says so, its solution is never used.
"""
from __future__ import annotations

import casadi as ca
import numpy as np

DISMISSED = "dismissed: no progress"


class ProgressRule(ca.Callback):
    """Stops IPOPT (``User_Requested_Stop``) when a start makes no progress; see the module."""

    def __init__(self, name: str, nx: int, ng: int, n_par: int, lbg, ubg,
                 after_iterations: int, violation_below: float):
        ca.Callback.__init__(self)
        self.nx, self.ng, self.n_par = nx, ng, n_par
        self.lbg, self.ubg = np.asarray(lbg, float), np.asarray(ubg, float)
        self.after_iterations = int(after_iterations)
        self.violation_below = float(violation_below)
        self.reset()
        self.construct(name, {})

    def reset(self):
        """Call before each solve: a new start's count and smallest violation."""
        self.calls, self.smallest_violation, self.dismissed = 0, np.inf, False

    def get_n_in(self):
        return ca.nlpsol_n_out()

    def get_n_out(self):
        return 1

    def get_name_in(self, i):
        return ca.nlpsol_out(i)

    def get_name_out(self, i):
        return "ret"

    def get_sparsity_in(self, i):
        n = ca.nlpsol_out(i)
        if n in ("x", "lam_x"):
            return ca.Sparsity.dense(self.nx)
        if n in ("g", "lam_g"):
            return ca.Sparsity.dense(self.ng)
        if n == "f":
            return ca.Sparsity.dense(1)
        return ca.Sparsity.dense(self.n_par)  # lam_p

    def eval(self, arg):
        g = arg[ca.nlpsol_out().index("g")].full().ravel()
        viol = float(np.max(np.maximum(self.lbg - g, 0) + np.maximum(g - self.ubg, 0),
                            initial=0.0))
        self.smallest_violation = min(self.smallest_violation, viol)
        # the first call is IPOPT's iteration 0 (the initial point)
        it = self.calls
        self.calls += 1
        if it >= self.after_iterations and self.smallest_violation > self.violation_below:
            self.dismissed = True
            return [1]
        return [0]
