"""A 2D pose graph optimised with GTSAM: nodes, chain edges, robust loop closures.

Node 0 is held at its first estimate by a tight prior (the map frame). `add_node` ties each
later node to its predecessor by the front end's scan-matched motion (Gaussian);
`add_closure` ties two nodes by a measured relative pose under the robust loss (Cauchy or
Huber, scale in σ of the closure), so one wrong closure pulls with a bounded force instead of
bending the map. `update` folds new nodes and edges in incrementally (iSAM2, a few extra
iterations after a closure); `finish` is the false-closure check: graduated non-convexity
(GTSAM's GNC, chain and prior known inliers, closures Gaussian under its truncated quadratic
at `reject_chi2`) decides which closures the rest of the graph contradicts, closures still
beyond `reject_chi2` after a Levenberg–Marquardt pass are dropped too, and a final
Levenberg–Marquardt optimises the graph without them.

Pure: no I/O, no clock; poses are numpy (x_m, y_m, yaw_rad).
"""

from __future__ import annotations

from dataclasses import dataclass

import gtsam
import numpy as np


@dataclass(frozen=True, slots=True)
class Closure:
    a: int
    b: int
    rel: tuple[float, float, float]  # measured pose of b in a's frame
    score: float


def _pose(p) -> gtsam.Pose2:
    return gtsam.Pose2(float(p[0]), float(p[1]), float(p[2]))


def _arr(p: gtsam.Pose2) -> np.ndarray:
    return np.array([p.x(), p.y(), p.theta()])


def whitened_chi2(pa: np.ndarray, pb: np.ndarray, rel, sigma: np.ndarray) -> float:
    """Squared whitened error of edge rel between poses pa, pb (σ per x, y, yaw)."""
    e = gtsam.Pose2.Logmap(_pose(rel).between(_pose(pa).between(_pose(pb))))
    return float(np.sum((np.asarray(e) / sigma) ** 2))


class PoseGraph:
    def __init__(
        self,
        chain_sigma: tuple[float, float, float],
        loop_sigma: tuple[float, float, float],
        robust_loss: str = "cauchy",
        robust_k: float = 1.0,
        reject_chi2: float = 16.0,
        iterations: int = 5,
    ) -> None:
        self.iterations = iterations
        self.chain_noise = gtsam.noiseModel.Diagonal.Sigmas(np.asarray(chain_sigma, float))
        self.loop_sigma = np.asarray(loop_sigma, float)
        self.robust = robust_loss
        base = gtsam.noiseModel.Diagonal.Sigmas(self.loop_sigma)
        if robust_loss == "cauchy":
            self.loop_noise = gtsam.noiseModel.Robust.Create(
                gtsam.noiseModel.mEstimator.Cauchy.Create(robust_k), base
            )
        elif robust_loss == "huber":
            self.loop_noise = gtsam.noiseModel.Robust.Create(
                gtsam.noiseModel.mEstimator.Huber.Create(robust_k), base
            )
        else:
            self.loop_noise = base
        self.loop_plain = base
        self.reject_chi2 = reject_chi2
        params = gtsam.ISAM2Params()
        params.setRelinearizeThreshold(0.01)
        params.relinearizeSkip = 1
        self.isam = gtsam.ISAM2(params)
        # every factor, closures Gaussian (the batch at the end weighs them itself)
        self.graph = gtsam.NonlinearFactorGraph()
        self._new = gtsam.NonlinearFactorGraph()
        self._values = gtsam.Values()
        self.closures: list[Closure] = []
        self._closure_factor: list[int] = []  # index of each closure's factor in self.graph
        self.n = 0
        self.chain: list[np.ndarray] = []  # chain[k] = measured motion from node k to k + 1
        self._est: list[np.ndarray] = []

    def add_node(self, initial: np.ndarray, motion: np.ndarray | None = None) -> int:
        """Add the next node; `motion` (its pose in the previous node's frame) unless first."""
        k = self.n
        if k == 0:
            f = gtsam.PriorFactorPose2(0, _pose(initial), gtsam.noiseModel.Isotropic.Sigma(3, 1e-6))
        else:
            assert motion is not None
            f = gtsam.BetweenFactorPose2(k - 1, k, _pose(motion), self.chain_noise)
            self.chain.append(np.asarray(motion, float).copy())
        self._new.add(f)
        self.graph.add(f)
        self._values.insert(k, _pose(initial))
        self._est.append(np.asarray(initial, float).copy())
        self.n += 1
        return k

    def add_closure(self, a: int, b: int, rel: np.ndarray, score: float) -> None:
        c = Closure(a, b, (float(rel[0]), float(rel[1]), float(rel[2])), float(score))
        self._new.add(gtsam.BetweenFactorPose2(a, b, _pose(rel), self.loop_noise))
        self._closure_factor.append(self.graph.size())
        self.graph.add(gtsam.BetweenFactorPose2(a, b, _pose(rel), self.loop_plain))
        self.closures.append(c)

    def update(self, full: bool) -> None:
        """Fold the pending nodes and edges into iSAM2; with `full`, refresh every estimate
        (after a closure), else only the new nodes'."""
        if self._new.size() == 0 and self._values.size() == 0:
            return
        self.isam.update(self._new, self._values)
        self._new = gtsam.NonlinearFactorGraph()
        self._values = gtsam.Values()
        if full:
            # a closure may move the graph far: iterate (each update is one Gauss–Newton step,
            # and the robust weights grow as the closure's residual shrinks)
            for _ in range(self.iterations):
                self.isam.update()
            est = self.isam.calculateEstimate()
            self._est = [_arr(est.atPose2(k)) for k in range(self.n)]

    def estimate(self, k: int) -> np.ndarray:
        return self._est[k]

    def predict(self, motion: np.ndarray) -> np.ndarray:
        """The estimate the next node would get: the last node's ⊕ motion."""
        return _arr(_pose(self._est[-1]).compose(_pose(motion)))

    def finish(self) -> tuple[np.ndarray, np.ndarray]:
        """Batch-optimise with graduated non-convexity (closures weighed from all-in to a
        truncated quadratic, the chain and the prior known inliers), then drop the closures
        it weighed out or whose whitened squared error exceeds `reject_chi2` and polish with
        Levenberg–Marquardt: (poses (n,3), kept (m,))."""
        self.update(full=False)
        if self.n == 0:
            return np.zeros((0, 3)), np.zeros(0, bool)
        init = self.isam.calculateEstimate()
        kept = np.ones(len(self.closures), dtype=bool)
        if self.closures and self.robust != "none":
            params = gtsam.GncLMParams()
            closure_idx = set(self._closure_factor)
            params.setKnownInliers([i for i in range(self.graph.size()) if i not in closure_idx])
            gnc = gtsam.GncLMOptimizer(self.graph, init, params)
            gnc.setInlierCostThresholds(0.5 * self.reject_chi2)
            res = gnc.optimize()
            w = np.asarray(gnc.getWeights())
            kept = w[self._closure_factor] > 0.5
            init = res
        est = self._batch(self._without(~kept), init)
        kept &= np.array(
            [
                whitened_chi2(est[c.a], est[c.b], c.rel, self.loop_sigma) <= self.reject_chi2
                for c in self.closures
            ],
            dtype=bool,
        )
        return self._batch(self._without(~kept), init), kept

    def _without(self, drop_mask: np.ndarray) -> gtsam.NonlinearFactorGraph:
        drop = {self._closure_factor[j] for j in np.flatnonzero(drop_mask)}
        g = gtsam.NonlinearFactorGraph()
        for i in range(self.graph.size()):
            if i not in drop:
                g.add(self.graph.at(i))
        return g

    def _batch(self, graph, init) -> np.ndarray:
        params = gtsam.LevenbergMarquardtParams()
        params.setMaxIterations(100)
        res = gtsam.LevenbergMarquardtOptimizer(graph, init, params).optimize()
        return np.array([_arr(res.atPose2(k)) for k in range(self.n)])
