"""A writer's lock on an output file, so that two runs never write one file.

The case and sweep files are opened and closed for every write, so HDF5's own file
locking cannot keep a second writer out between two writes. This lock can: an advisory
flock(2) on `<file>.lock`, taken when the writer starts and held on an open descriptor
for its whole life. The kernel releases it when the writer releases it, or when the
writer dies, even by SIGKILL: a lock file left behind by a killed writer never blocks
the next one. Readers take no lock.
"""

import fcntl
import os
import weakref


class WriteLock:
    """The lock of the file at path, held by one writer at a time."""

    def __init__(self, path):
        self.path = str(path)
        self.lock_path = f"{self.path}.lock"
        self._descriptor = None
        self._close = None

    @property
    def held(self):
        """Whether this object holds the lock."""
        return self._descriptor is not None

    def acquire(self):
        """Take the lock (nothing to do when held); a ValueError naming the file when
        another writer holds it or the lock file cannot be created."""
        while not self.held:
            try:
                descriptor = os.open(self.lock_path, os.O_RDWR | os.O_CREAT, 0o644)
            except OSError as error:
                raise ValueError(f"cannot write {self.path}: {error.strerror} "
                                 f"(creating its lock file {self.lock_path})") from None
            try:
                fcntl.flock(descriptor, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                owner = os.read(descriptor, 32).decode(errors="replace").strip() or "?"
                os.close(descriptor)
                raise ValueError(f"{self.path} is being written by another run (process "
                                 f"{owner}, lock {self.lock_path}): wait for it to end or "
                                 "choose another file") from None
            if self._still_linked(descriptor):
                os.ftruncate(descriptor, 0)
                os.write(descriptor, f"{os.getpid()}\n".encode())
                self._descriptor = descriptor
                # released with the object too, should it be dropped while held
                self._close = weakref.finalize(self, os.close, descriptor)
            else:  # its holder removed it while releasing: lock the new one
                os.close(descriptor)

    def _still_linked(self, descriptor):
        """Whether the locked descriptor is still the file at lock_path."""
        try:
            return os.path.samestat(os.fstat(descriptor), os.stat(self.lock_path))
        except FileNotFoundError:
            return False

    def release(self):
        """Remove the lock file and release the lock (nothing to do when not held)."""
        if not self.held:
            return
        if self._still_linked(self._descriptor):  # not if someone removed it meanwhile
            os.unlink(self.lock_path)  # while held, so that no one locks the old file
        self._close()
        self._descriptor = self._close = None

    def __enter__(self):
        self.acquire()
        return self

    def __exit__(self, *exc):
        self.release()
