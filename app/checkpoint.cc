#include "app/checkpoint.h"

#include "app/case_file.h"
#include "app/hdf5_quiet.h"

#include <hdf5.h>

#include <filesystem>
#include <stdexcept>
#include <vector>

namespace hyflume::app {

namespace fs = std::filesystem;

namespace {
// One-dimensional datasets of doubles, in two groups: "arrays" (per particle) and "scalars" (one
// value each); the parameters are the string attribute "parameters" of the file.
void write_doubles(hid_t group, const std::string &name, const std::vector<double> &v, const std::string &file)
{
  const hsize_t n = v.size();
  const hid_t space = H5Screate_simple(1, &n, nullptr);
  const hid_t set = H5Dcreate2(group, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const bool ok = set >= 0 && H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) >= 0;
  if (set >= 0) H5Dclose(set);
  H5Sclose(space);
  if (!ok) throw std::runtime_error("HDF5: cannot write the dataset " + name + " of " + file);
}

void write_string_attribute(hid_t file, const char *name, const std::string &text, const std::string &path)
{
  const hid_t str = H5Tcopy(H5T_C_S1);
  H5Tset_size(str, text.size() + 1);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(file, name, str, space, H5P_DEFAULT, H5P_DEFAULT);
  const bool ok = attr >= 0 && H5Awrite(attr, str, text.c_str()) >= 0;
  if (attr >= 0) H5Aclose(attr);
  H5Sclose(space);
  H5Tclose(str);
  if (!ok) throw std::runtime_error(std::string("HDF5: cannot write the attribute ") + name + " of " + path);
}

std::string read_string_attribute(hid_t file, const char *name, const std::string &path)
{
  const hid_t attr = H5Aopen(file, name, H5P_DEFAULT);
  if (attr < 0) throw InputError("checkpoint '" + path + "' has no attribute '" + name + "'");
  const hid_t type = H5Aget_type(attr);
  std::vector<char> text(H5Tget_size(type) + 1, '\0');
  const bool ok = H5Aread(attr, type, text.data()) >= 0;
  H5Tclose(type);
  H5Aclose(attr);
  if (!ok) throw InputError("checkpoint '" + path + "': cannot read its attribute '" + name + "'");
  return text.data();
}

std::vector<std::pair<std::string, std::vector<double>>> read_group(hid_t file, const char *group_name,
                                                                    const std::string &path)
{
  const hid_t group = H5Gopen2(file, group_name, H5P_DEFAULT);
  if (group < 0) throw InputError("checkpoint '" + path + "' has no group '" + group_name + "'");
  std::vector<std::pair<std::string, std::vector<double>>> out;
  auto fail = [&](const std::string &what) {
    H5Gclose(group);
    return InputError("checkpoint '" + path + "': " + what);
  };
  H5G_info_t info;
  if (H5Gget_info(group, &info) < 0) throw fail(std::string("cannot list the group '") + group_name + "'");
  for (hsize_t k = 0; k < info.nlinks; ++k)
    {
      char name[256];
      if (H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, k, name, sizeof name, H5P_DEFAULT) < 0)
        throw fail(std::string("cannot list the group '") + group_name + "'");
      const hid_t set = H5Dopen2(group, name, H5P_DEFAULT);
      if (set < 0) throw fail(std::string("cannot open ") + group_name + "/" + name);
      const hid_t space = H5Dget_space(set);
      const hssize_t n = space >= 0 ? H5Sget_simple_extent_npoints(space) : -1;
      std::vector<double> v(n > 0 ? static_cast<std::size_t>(n) : 0);
      const bool ok = n >= 0 && (n == 0 || H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) >= 0);
      if (space >= 0) H5Sclose(space);
      H5Dclose(set);
      if (!ok) throw fail(std::string("cannot read ") + group_name + "/" + name);
      out.emplace_back(name, std::move(v));
    }
  H5Gclose(group);
  return out;
}
} // namespace

void write_checkpoint(const std::string &directory, const Checkpoint &c)
{
  const fs::path target = fs::path(directory) / checkpoint_file_name;
  const fs::path tmp = fs::path(directory) / (std::string(checkpoint_file_name) + ".tmp");
  const hid_t file = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file < 0) throw std::runtime_error("HDF5: cannot create " + tmp.string());
  try
    {
      for (const char *group_name : {"arrays", "scalars"})
        {
          const hid_t group = H5Gcreate2(file, group_name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
          if (group < 0) throw std::runtime_error("HDF5: cannot create a group in " + tmp.string());
          try
            {
              if (std::string(group_name) == "arrays")
                for (const auto &[name, v] : c.state.arrays) write_doubles(group, name, v, tmp.string());
              else
                for (const auto &[name, v] : c.state.scalars) write_doubles(group, name, {v}, tmp.string());
            }
          catch (...)
            {
              H5Gclose(group);
              throw;
            }
          H5Gclose(group);
        }
      write_string_attribute(file, "parameters", c.parameters, tmp.string());
      write_string_attribute(file, "version", c.version, tmp.string());
    }
  catch (...)
    {
      H5Fclose(file);
      std::error_code ec;
      fs::remove(tmp, ec);
      throw;
    }
  if (H5Fclose(file) < 0) throw std::runtime_error("HDF5: cannot close " + tmp.string());
  fs::rename(tmp, target);
}

Checkpoint read_checkpoint(const std::string &path)
{
  if (!fs::exists(path))
    throw InputError("no checkpoint '" + path + "' to resume from (a run writes one when its Time/Checkpoint interval is positive)");
  const QuietHdf5Errors quiet; // our messages, not HDF5's stack dump
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  Checkpoint c;
  try
    {
      if (file < 0) throw InputError("checkpoint '" + path + "' is not an HDF5 file");
      c.state.arrays = read_group(file, "arrays", path);
      for (auto &[name, v] : read_group(file, "scalars", path))
        {
          if (v.size() != 1) throw InputError("checkpoint '" + path + "': scalar '" + name + "' is not one value");
          c.state.scalars.emplace_back(name, v[0]);
        }
      c.parameters = read_string_attribute(file, "parameters", path);
      c.version = read_string_attribute(file, "version", path);
      H5Fclose(file);
    }
  catch (...)
    {
      if (file >= 0) H5Fclose(file);
      throw;
    }
  return c;
}

} // namespace hyflume::app
