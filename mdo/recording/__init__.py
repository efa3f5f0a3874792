"""Case recording in HDF5: the recorder OpenMDAO drives, and a reader in CaseReader terms."""

from mdo.recording.hdf5_recorder import HDF5Recorder
from mdo.recording.lock import writable_problem
from mdo.recording.reader import HDF5Case, HDF5CaseReader, case_reader

__all__ = ["HDF5Recorder", "HDF5Case", "HDF5CaseReader", "case_reader", "writable_problem"]
