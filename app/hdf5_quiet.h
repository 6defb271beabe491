// While a QuietHdf5Errors lives, HDF5 prints no error stack of its own: the reader that holds it
// reports a missing or broken file with a message that names the file (checkpoints, snapshots).
#pragma once

#include <hdf5.h>

#include <atomic>

namespace hyflume::app {

/// Set when HDF5 may not end cleanly, so that the program then ends with quick_exit (app/main.cc):
/// - an HDF5 file could not be closed (its last data not written: a full disk); HDF5 keeps such a
///   file in its tables and crashes in its exit handler flushing it again, even where the run
///   went on (a checkpoint it logged);
/// - a damaged file failed to read (a checkpoint with a corrupted object header): HDF5 1.10 then
///   reports "infinite loop closing library" from its exit handler.
inline std::atomic<bool> hdf5_left_unclean{false};
/// H5Fclose, noting a failure in hdf5_left_unclean.
inline herr_t close_hdf5_file(hid_t file)
{
  const herr_t e = H5Fclose(file);
  if (e < 0) hdf5_left_unclean = true;
  return e;
}

class QuietHdf5Errors
{
public:
  QuietHdf5Errors()
  {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietHdf5Errors() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  QuietHdf5Errors(const QuietHdf5Errors &) = delete;
  QuietHdf5Errors &operator=(const QuietHdf5Errors &) = delete;

private:
  H5E_auto2_t func_ = nullptr;
  void *data_ = nullptr;
};

} // namespace hyflume::app
