// While a QuietHdf5Errors lives, HDF5 prints no error stack of its own: the reader that holds it
// reports a missing or broken file with a message that names the file (checkpoints, snapshots).
#pragma once

#include <hdf5.h>

namespace hyflume::app {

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
