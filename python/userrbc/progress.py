"""One-line text progress bar with an ETA on stderr, for every long job of the package (sweep runs, analyses)."""
import sys
import time

__all__ = ["Progress"]


class Progress:
    """One-line text progress bar on stderr: cases done, current case and its step."""

    def __init__(self, n_cases, stream=None, width=30):
        self.n, self.stream, self.width = n_cases, stream or sys.stderr, width
        self.done = 0
        self.t0 = time.time()

    def show(self, name="", step=None, total=None, note=""):
        frac = self.done / max(1, self.n)
        if step is not None and total:
            frac += min(1.0, step / total) / max(1, self.n)
        k = int(round(frac * self.width))
        bar = "#" * k + "-" * (self.width - k)
        el = time.time() - self.t0
        eta = el / frac - el if frac > 0.01 else float("nan")
        cur = f" {name} step {step}/{total}" if step is not None else (f" {name}" if name else "")
        self.stream.write(f"\r[{bar}] {self.done}/{self.n}{cur}{(' ' + note) if note else ''}"
                          f" {el / 60:.1f} min" + (f" (~{eta / 60:.0f} min left)" if eta == eta else "") + "   ")
        self.stream.flush()

    def finish(self):
        self.stream.write("\n")
        self.stream.flush()
