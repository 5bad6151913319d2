"""Where job batches run: khepmj.backends.local (this process, all cores) or khepmj.backends.ray
(a Ray cluster); the same jobs give the same answers on either."""

from khepmj.backends.local import BACKENDS, LocalBackend, make_backend

__all__ = ["BACKENDS", "LocalBackend", "make_backend"]
