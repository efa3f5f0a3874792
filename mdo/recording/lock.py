"""Locks on an output file, held on the file itself: one writer for a whole run, and
each write kept apart from the readers, so that a reader never sees a write half done.

The case and sweep files are opened and closed for every write, so HDF5's own file
locking cannot keep a second writer out between two writes. These locks can: Linux
open-file-description locks (fcntl F_OFD_SETLK, byte ranges of the file, beyond its end:
they change no byte of it), which the kernel releases when their descriptor is closed or
its process dies, even by SIGKILL. So a killed run leaves no lock behind and nothing to
clean up, and the output file is the only file there is. They are independent of
HDF5's flock locks and of POSIX record locks, so h5py opening and closing the file in the
same process does not release them. The ranges:

    byte 0          the writer's lock (WriteLock), for its whole run; a second writer is
                    refused with a ValueError naming the file and the holder's process
    byte 1          the data: a writer write-locks it during each write (writing()), a
                    reader read-locks it while it reads (reading()), so each waits for the
                    other; a reader gives up after READ_WAIT s
    byte 2 + pid    held by the writer to say who it is (an OFD lock has no owner pid)

A WriteLock on a file that does not exist creates it empty; released before anything was
written into it, it removes it again. Without OFD locks (not Linux: macOS) a writer takes
an flock(2) on `<file>.lock` instead, which a killed writer leaves behind (the next one
takes it over and removes it), and reads are not kept apart from writes. Only a regular file is locked for writing: a
folder, a device (/dev/null, /dev/full) or a file without write permission (for root
too) is refused with a ValueError naming it and why.
"""

import contextlib
import errno
import fcntl
import os
import stat
import struct
import time
import weakref

_FLOCK = "hhqqi4x"  # struct flock: l_type, l_whence, l_start, l_len, l_pid (Linux)
_WRITER, _DATA, _OWNER = 0, 1, 2
READ_WAIT = 30.0  # s a reader waits for a write in progress before giving up
_POLL = 0.005  # s between a reader's attempts
_BUSY = (errno.EAGAIN, errno.EACCES)  # what F_OFD_SETLK sets when another holds the lock
# Linux; elsewhere (macOS) a writer flocks `<file>.lock`, which a killed writer leaves
# behind (the next takes it over and removes it), and reads are not kept apart from writes
_OFD = hasattr(fcntl, "F_OFD_SETLK")


def _lock(descriptor, kind, start, length=1, wait=False):
    """Set (kind F_RDLCK or F_WRLCK) or clear (F_UNLCK) an OFD lock on a byte range;
    without wait, an OSError (EAGAIN) when another holds a conflicting one."""
    command = fcntl.F_OFD_SETLKW if wait else fcntl.F_OFD_SETLK
    fcntl.fcntl(descriptor, command, struct.pack(_FLOCK, kind, os.SEEK_SET, start, length, 0))


def _conflict(descriptor, kind, start, length=1):
    """The start of a lock that conflicts with kind on the range, or None."""
    answer = fcntl.fcntl(descriptor, fcntl.F_OFD_GETLK,
                         struct.pack(_FLOCK, kind, os.SEEK_SET, start, length, 0))
    found, _, where, _, _ = struct.unpack(_FLOCK, answer)
    return None if found == fcntl.F_UNLCK else where


def writable_problem(path):
    """Why the existing file at path cannot be written as an output, or None (also None
    when there is no file there)."""
    try:
        status = os.stat(path)
    except OSError:
        return None
    if stat.S_ISDIR(status.st_mode):
        return "it is a folder"
    if not stat.S_ISREG(status.st_mode):
        return "it is not a regular file (a device, a pipe or a socket)"
    if not status.st_mode & 0o222:
        return f"it is read-only (mode {stat.S_IMODE(status.st_mode):04o})"
    return None


class WriteLock:
    """The writer's lock of the file at path, held by one writer at a time. After
    acquire(), created tells whether this lock made the file (it did not exist)."""

    def __init__(self, path):
        self.path = str(path)
        self.created = False
        self._descriptor = None
        self._close = None

    @property
    def held(self):
        """Whether this object holds the lock."""
        return self._descriptor is not None

    def _cannot(self, why):
        return ValueError(f"cannot write {self.path}: {why}")

    def _open(self):
        """(descriptor open for writing, whether this call created the file)."""
        while True:
            problem = writable_problem(self.path)
            if problem:
                raise self._cannot(problem)
            try:
                return os.open(self.path, os.O_RDWR | os.O_CREAT | os.O_EXCL | os.O_CLOEXEC,
                               0o644), True
            except FileExistsError:
                pass
            except OSError as error:
                raise self._cannot(error.strerror) from None
            try:
                return os.open(self.path, os.O_RDWR | os.O_CLOEXEC), False
            except FileNotFoundError:  # removed in between: create it
                continue
            except OSError as error:
                raise self._cannot(error.strerror) from None

    def _busy(self, owner):
        return ValueError(f"{self.path} is being written by another run (process {owner}): "
                          "wait for it to end or choose another file")

    def acquire(self):
        """Take the lock (nothing to do when held); a ValueError naming the file when
        another writer holds it or the file cannot be written."""
        if not _OFD:
            self._acquire_lock_file()
            return
        while not self.held:
            descriptor, created = self._open()
            if not stat.S_ISREG(os.fstat(descriptor).st_mode):  # replaced in between
                os.close(descriptor)
                raise self._cannot("it is not a regular file")
            try:
                _lock(descriptor, fcntl.F_WRLCK, _WRITER)
            except OSError as error:
                if error.errno not in _BUSY:
                    os.close(descriptor)
                    raise self._cannot(f"{error.strerror} (locking it)") from None
                owner = _conflict(descriptor, fcntl.F_WRLCK, _OWNER, 0)
                os.close(descriptor)
                raise self._busy("?" if owner is None else owner - _OWNER) from None
            if not self._still_linked(descriptor):  # removed by its last writer: again
                os.close(descriptor)
                continue
            _lock(descriptor, fcntl.F_WRLCK, _OWNER + os.getpid())
            self._descriptor, self.created = descriptor, created
            # released with the object too, should it be dropped while held
            self._close = weakref.finalize(self, os.close, descriptor)

    def _acquire_lock_file(self):
        """Without OFD locks: flock(2) on `<path>.lock`, held on an open descriptor."""
        lock_path = f"{self.path}.lock"
        while not self.held:
            problem = writable_problem(self.path)
            if problem:
                raise self._cannot(problem)
            try:
                descriptor = os.open(lock_path, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o644)
            except OSError as error:
                raise self._cannot(f"{error.strerror} (creating its lock file "
                                   f"{lock_path})") from None
            try:
                fcntl.flock(descriptor, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                owner = os.read(descriptor, 32).decode(errors="replace").strip() or "?"
                os.close(descriptor)
                raise self._busy(owner) from None
            if not self._still_linked(descriptor, lock_path):  # removed by its holder
                os.close(descriptor)
                continue
            os.ftruncate(descriptor, 0)
            os.write(descriptor, f"{os.getpid()}\n".encode())
            self._descriptor, self.created = descriptor, not os.path.exists(self.path)
            self._close = weakref.finalize(self, os.close, descriptor)

    def _still_linked(self, descriptor, path=None):
        """Whether the locked descriptor is still the file at path (default: the
        output's)."""
        try:
            return os.path.samestat(os.fstat(descriptor), os.stat(path or self.path))
        except FileNotFoundError:
            return False

    def release(self):
        """Release the lock (nothing to do when not held); the file goes too when this
        lock created it and nothing was written into it."""
        if not self.held:
            return
        if not _OFD:
            if self._still_linked(self._descriptor, f"{self.path}.lock"):
                os.unlink(f"{self.path}.lock")  # while held: no one locks the old file
        elif (self.created and os.fstat(self._descriptor).st_size == 0
                and self._still_linked(self._descriptor)):
            os.unlink(self.path)  # while held: a writer that opened it will see it gone
        self._close()
        self._descriptor = self._close = None

    def __enter__(self):
        self.acquire()
        return self

    def __exit__(self, *exc):
        self.release()


@contextlib.contextmanager
def writing(path):
    """Keep readers (reading()) out of the file at path during the block, waiting for
    those reading it now; any writer of the file may use it, holder of the WriteLock or
    not. A file that cannot be opened is left to the block to report."""
    try:
        if not _OFD:
            raise OSError("no OFD locks")
        descriptor = os.open(path, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o644)
    except OSError:
        yield
        return
    try:
        with contextlib.suppress(OSError):  # a file system without these locks: unguarded
            _lock(descriptor, fcntl.F_WRLCK, _DATA, wait=True)
        yield
    finally:
        os.close(descriptor)


@contextlib.contextmanager
def reading(path, wait=READ_WAIT):
    """Keep writers (writing()) out of the file at path during the block, waiting up to
    wait s for a write in progress to end (then a ValueError naming the file). A file
    that cannot be opened is left to the block to report."""
    try:
        if not _OFD:
            raise OSError("no OFD locks")
        descriptor = os.open(path, os.O_RDONLY | os.O_CLOEXEC)
    except OSError:
        yield
        return
    try:
        deadline = time.monotonic() + wait
        while True:
            try:
                _lock(descriptor, fcntl.F_RDLCK, _DATA)
                break
            except OSError as error:
                if error.errno not in _BUSY:
                    break  # a file system without these locks: read unguarded
                if time.monotonic() > deadline:
                    raise ValueError(f"{path} is being written: a write has held it for "
                                     f"over {wait:g} s") from None
                time.sleep(_POLL)
        yield
    finally:
        os.close(descriptor)
