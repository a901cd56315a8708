"""FILO2's short-run log, read for equal-time comparisons (the tables of docs/results import it).

Its progress lines are `% iterations objective routes iter/s ...` (11 fields): the core second of
a line is iterations / (iterations per second), the convention of
../shared/tools/peers/filo2_at.py. `/usr/bin/time -f "wall_s %e ..."` appends the wall seconds
of the whole run (reading, construction and the core optimisation); `obj = ...` is the cost of
the final solution."""


class Filo2Log:
    """The best cost over a FILO2 run: `points` (core second, cost), `wall` (wall seconds of
    the run), `final` (its final cost)."""

    def __init__(self, path):
        self.points, self.wall, self.final = [], None, None
        for line in open(path, errors="replace"):
            f = line.split()
            if len(f) == 11:
                try:
                    it, obj, rate = int(f[1]), float(f[2]), float(f[4])
                except ValueError:
                    continue
                if rate > 0:
                    self.points.append((it / rate, obj))
            elif line.startswith("obj ="):
                self.final = float(line.split()[2].rstrip(","))
            elif line.startswith("wall_s"):
                self.wall = float(f[1])
        if not self.points or self.wall is None:
            raise ValueError(f"{path}: no progress lines or no wall_s line")
        if self.final is None:
            self.final = self.points[-1][1]

    def at_core(self, seconds, default=None):
        """The best cost at core second `seconds` (`default` before the first progress line)."""
        return min((o for s, o in self.points if s <= seconds), default=default)

    def at_wall(self, seconds, default=None):
        """The best cost at wall second `seconds`: the core second less the time the run spent
        before its core optimisation (its wall time less its last core second)."""
        return self.at_core(seconds - (self.wall - self.points[-1][0]), default)
