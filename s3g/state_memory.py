"""Exact k-nearest-neighbour store of (state, action, value) triples for NNQL.

States are grouped by their argmax class ``p``. For a query ``s`` with argmax
``c``, every stored ``x`` in group ``p`` satisfies

- ``|x - s|^2 >= (x_p - s_p)^2 >= dist(s_p, [lo_p, hi_p])^2``, with ``[lo_p, hi_p]``
  the range of the group's top values, and
- for ``p != c``: ``|x - s|^2 >= (m_x + m_s)^2 / 2``, with ``m`` the gap between a
  vector's two largest entries (minimise ``u^2 + v^2`` over coordinates ``p`` and
  ``c`` subject to ``u - v >= m_x + m_s``).

Groups are read in order of that lower bound until, for every action, the
k-th distance found is no larger than the next group's bound: the result is
exact. For RR vectors (top value 1, gap 1/2) the bound is ``max(0.5, (1 - s_p)^2)``,
so a query usually reads one to three groups of about ``n / C`` rows instead of
all ``n``. When the bound is too weak (more than a quarter of the rows would be
read) it falls back to one brute-force pass. Distances use
``|x|^2 - 2 x.s + |s|^2`` in float32 with cached ``|x|^2``.

The loop's stopping test is monotone in the groups read, so whether it ends in the
fallback is decided by the test at the last group before the fallback point:
:meth:`StateMemory.knn` checks that once, on the same distances (and on the groups'
kept action counts), and goes to the brute-force pass at once when the loop would
have (in the demo's NNQL training, most queries): the same result as reading the
groups first, without the per-group merges.
"""

from __future__ import annotations

import numpy as np

__all__ = ["StateMemory"]


class _Rows:
    """A growable (n,) int64 array of row indices."""

    __slots__ = ("buf", "n")

    def __init__(self, rows: np.ndarray | None = None) -> None:
        rows = np.zeros(0, dtype=np.int64) if rows is None else rows.astype(np.int64)
        self.buf = np.resize(rows, max(16, rows.size))
        self.n = rows.size

    def append(self, i: int) -> None:
        if self.n == self.buf.size:
            self.buf = np.resize(self.buf, 2 * self.buf.size)
        self.buf[self.n] = i
        self.n += 1

    def view(self) -> np.ndarray:
        return self.buf[: self.n]


class StateMemory:
    """States (n, D) float32 with their action (n,) int64, value (n,) float64 and update count (n,) int64.

    Args:
        dim: D.
        num_actions: A.
    """

    def __init__(self, dim: int, num_actions: int) -> None:
        self.dim = int(dim)
        self.num_actions = int(num_actions)
        self.set_all(np.zeros((0, dim), np.float32), np.zeros(0, np.int64), np.zeros(0))

    def __len__(self) -> int:
        return self.n

    def set_all(self, x: np.ndarray, action: np.ndarray, q: np.ndarray, visits: np.ndarray | None = None) -> None:
        """Replace the contents with ``x`` (n, D), ``action`` (n,), ``q`` (n,) and ``visits`` (n,)."""
        x = np.array(x, dtype=np.float32, order="C").reshape(-1, self.dim)
        action = np.asarray(action, dtype=np.int64)
        self.n = n = x.shape[0]
        if action.shape != (n,) or np.shape(q) != (n,):
            raise ValueError(f"StateMemory: x {x.shape}, action {action.shape}, q {np.shape(q)} disagree")
        if n and (action.min() < 0 or action.max() >= self.num_actions):
            raise ValueError(f"StateMemory: actions must lie in 0..{self.num_actions - 1}")
        cap = max(64, n)
        self.x = np.resize(x, (cap, self.dim))
        self.sq = np.resize(np.einsum("ij,ij->i", x, x), cap)
        self.q = np.resize(np.asarray(q, dtype=np.float64), cap)
        self.act = np.resize(action, cap)
        self.visits = np.resize(np.ones(n, np.int64) if visits is None else np.asarray(visits, np.int64), cap)
        top = np.argmax(x, axis=1) if n else np.zeros(0, np.int64)
        if self.dim > 1 and n:
            two = np.partition(x, self.dim - 2, axis=1)[:, -2:]
            self.min_margin = float((two[:, 1] - two[:, 0]).min())
        else:
            self.min_margin = 0.0 if n else np.inf
        self.groups = [_Rows(np.flatnonzero(top == c)) for c in range(self.dim)]
        # Each group's rows also live in one contiguous block, so a group is read
        # without a gather copy.
        self.gx = [np.resize(x[g.view()], (max(16, g.n), self.dim)) for g in self.groups]
        self.gsq = [np.resize(self.sq[g.view()], max(16, g.n)) for g in self.groups]
        self.by_action = [_Rows(np.flatnonzero(action == a)) for a in range(self.num_actions)]
        self.counts = np.bincount(action, minlength=self.num_actions).astype(np.int64)
        self.gsize = np.array([g.n for g in self.groups], dtype=np.int64)
        self.gact = np.zeros((self.dim, self.num_actions), dtype=np.int64)  # states per (group, action)
        np.add.at(self.gact, (top, action), 1)
        self.lo = np.full(self.dim, np.inf)
        self.hi = np.full(self.dim, -np.inf)
        if n:
            topval = x[np.arange(n), top]
            np.minimum.at(self.lo, top, topval)
            np.maximum.at(self.hi, top, topval)

    def add(self, state: np.ndarray, action: int, value: float) -> int:
        """Store one triple; returns its row index."""
        i = self.n
        if i == self.x.shape[0]:
            grow = 2 * i
            self.x = np.resize(self.x, (grow, self.dim))
            self.sq, self.q, self.act, self.visits = (
                np.resize(a, grow) for a in (self.sq, self.q, self.act, self.visits)
            )
        row = self.x[i]
        row[:] = state
        self.sq[i] = np.dot(row, row)
        self.q[i] = value
        self.act[i] = action
        self.visits[i] = 1
        c = int(np.argmax(row))
        if self.dim > 1:
            two = np.partition(row, self.dim - 2)[-2:]
            self.min_margin = min(self.min_margin, float(two[1] - two[0]))
        else:
            self.min_margin = 0.0
        v = float(row[c])
        self.lo[c], self.hi[c] = min(self.lo[c], v), max(self.hi[c], v)
        g = self.groups[c]
        if g.n == self.gx[c].shape[0]:
            self.gx[c] = np.resize(self.gx[c], (2 * g.n, self.dim))
            self.gsq[c] = np.resize(self.gsq[c], 2 * g.n)
        self.gx[c][g.n] = row
        self.gsq[c][g.n] = self.sq[i]
        g.append(i)
        self.gsize[c] += 1
        self.gact[c, action] += 1
        self.by_action[action].append(i)
        self.counts[action] += 1
        self.n += 1
        return i

    def _select(self, rows: np.ndarray, d2: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
        """Per-action k nearest among candidate ``rows``: (A, k) rows (-1 pad), d2 (inf pad)."""
        a_n = self.num_actions
        if rows.size == 0:
            return np.full((a_n, k), -1, dtype=np.int64), np.full((a_n, k), np.inf)
        acts = self.act[rows]
        m = 8 * k * a_n
        if rows.size > m:
            # Sorting only the rows within the m-th smallest distance is exact when every
            # action keeps min(k, its candidates) rows there; else sort them all.
            thr = np.partition(d2, m - 1)[m - 1]
            sub = np.flatnonzero(d2 <= thr)
            need = np.minimum(np.bincount(acts, minlength=a_n), k)
            if np.all(np.bincount(acts[sub], minlength=a_n) >= need):
                rows, d2, acts = rows[sub], d2[sub], acts[sub]
        by_d = np.argsort(d2, kind="stable")
        order = by_d[np.argsort(acts[by_d], kind="stable")]  # by action, then distance
        found = np.bincount(acts, minlength=a_n)
        starts = np.cumsum(found) - found
        valid = np.arange(k)[None, :] < np.minimum(found, k)[:, None]
        pos = np.where(valid, starts[:, None] + np.arange(k)[None, :], 0)
        return np.where(valid, rows[order][pos], -1), np.where(valid, d2[order][pos], np.inf)

    def knn(self, state: np.ndarray, k: int, shortcut: bool = True) -> tuple[np.ndarray, np.ndarray]:
        """Exact k nearest stored states of each action.

        Args:
            state: (D,) float32.
            k: neighbours per action.
            shortcut: go to the brute-force pass at once when the group search is bound to fall back to it
                (module docstring); ``False`` reads the groups first (the same result, slower).

        Returns:
            ``(rows, d2)``: (A, k) int64 row indices, -1 where an action holds fewer
            than k states, and (A, k) float64 squared L2 distances, inf there.
        """
        ss = float(np.dot(state, state))
        lb = self._group_bounds(state)
        order = np.argsort(lb, kind="stable")
        need = np.minimum(self.counts, k)
        if shortcut and self._must_fall_back(order, lb, need, state, ss):
            return self._brute(state, ss, k)
        found = np.zeros(self.num_actions, dtype=np.int64)
        read = 0
        idx = np.full((self.num_actions, k), -1, dtype=np.int64)
        dd = np.full((self.num_actions, k), np.inf)
        for j, p in enumerate(order):
            if not np.isfinite(lb[p]):
                break
            gn = self.groups[p].n
            read += gn
            if read > self.n // 4 and read < self.n:
                return self._brute(state, ss, k)
            g_rows = self.groups[p].view()
            g_d2 = self.gsq[p][:gn] - 2.0 * (self.gx[p][:gn] @ state) + ss
            found += np.bincount(self.act[g_rows], minlength=self.num_actions)
            # The union's k nearest lie among the previous k nearest and this group.
            keep = idx >= 0
            idx, dd = self._select(np.concatenate([idx[keep], g_rows]), np.concatenate([dd[keep], g_d2]), k)
            nxt = lb[order[j + 1]] if j + 1 < order.size else np.inf
            kth = np.where(need > 0, dd[np.arange(self.num_actions), np.maximum(need - 1, 0)], -np.inf)
            if np.all((found == self.counts) | ((found >= need) & (kth <= nxt))):
                break
        return idx, dd

    def _group_bounds(self, state: np.ndarray) -> np.ndarray:
        """(D,) lower bounds of the squared distance from ``state`` to each group's states (module docstring)."""
        gap = np.maximum(self.lo - state, 0.0) + np.maximum(state - self.hi, 0.0)
        lb = gap * gap  # inf for empty groups
        if self.dim > 1:
            c = int(np.argmax(state))
            m_s = float(np.diff(np.partition(state, self.dim - 2)[-2:])[0])
            own = lb[c]
            lb = np.maximum(lb, 0.5 * (self.min_margin + m_s) ** 2)
            lb[c] = own
        return lb

    def _must_fall_back(self, order: np.ndarray, lb: np.ndarray, need: np.ndarray, state, ss: float) -> bool:
        """Whether :meth:`knn`'s group loop over ``order`` surely ends in its brute-force fallback.

        The loop falls back before reading group ``order[J]``, the first at which more than ``n // 4``
        (and fewer than ``n``) rows would have been read. Its stopping test after group ``j`` holds for
        every action with all its states read, or with ``need`` of them read and its ``need``-th
        distance at most the next group's bound; the counts read grow with ``j``, the ``need``-th
        distance shrinks and the next bound grows, so the test holds at some ``j < J`` exactly when it
        holds at ``J - 1``. That is checked on the same float32 distances the loop computes (a group's
        rows times the query, as the loop does), without the loop's per-group merges.
        """
        sizes = self.gsize[order]
        read = np.cumsum(sizes)
        live = np.isfinite(lb[order])  # the loop stops at the first empty group (bound inf)
        late = (read > self.n // 4) & (read < self.n) & np.logical_and.accumulate(live)
        if not late.any():
            return False
        j = int(np.argmax(late))  # the fallback point J: groups order[:J] are read before it
        if j == 0:
            return True
        found = self.gact[order[:j]].sum(axis=0)
        if not np.all(found >= need):
            return True
        groups = order[:j]
        d2 = np.concatenate(
            [self.gsq[p][: self.gsize[p]] - 2.0 * (self.gx[p][: self.gsize[p]] @ state) + ss for p in groups]
        )
        acts = np.concatenate([self.act[self.groups[p].view()] for p in groups])
        by = np.lexsort((d2, acts))  # by action, then distance
        starts = np.cumsum(found) - found
        pos = np.minimum(starts + np.maximum(need - 1, 0), d2.size - 1)  # clipped where need is 0 (kth unused)
        kth = np.where(need > 0, d2[by][pos].astype(np.float64), -np.inf)
        nxt = lb[order[j]]
        return not bool(np.all((found == self.counts) | (kth <= nxt)))

    def _brute(self, state: np.ndarray, ss: float, k: int) -> tuple[np.ndarray, np.ndarray]:
        d2_all = self.sq[: self.n] - 2.0 * (self.x[: self.n] @ state) + ss
        idx = np.full((self.num_actions, k), -1, dtype=np.int64)
        dd = np.full((self.num_actions, k), np.inf)
        for a in range(self.num_actions):
            rows = self.by_action[a].view()
            d2 = d2_all[rows]
            sel = np.argpartition(d2, k - 1)[:k] if d2.size > k else np.arange(d2.size)
            sel = sel[np.argsort(d2[sel], kind="stable")]
            idx[a, : sel.size], dd[a, : sel.size] = rows[sel], d2[sel]
        return idx, dd

    def knn_brute(self, state: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
        """Same as :meth:`knn` by one brute-force pass (the reference)."""
        return self._brute(state, float(np.dot(state, state)), k)
