#include "app/checkpoint.h"

#include "app/case_file.h"

#include <hdf5.h>

#include <filesystem>
#include <stdexcept>
#include <vector>

namespace hyflume::app {

namespace fs = std::filesystem;

namespace {
// One-dimensional datasets of doubles, in two groups: "arrays" (per particle) and "scalars" (one
// value each); the parameters are the string attribute "parameters" of the file.
void write_doubles(hid_t group, const std::string &name, const std::vector<double> &v)
{
  const hsize_t n = v.size();
  const hid_t space = H5Screate_simple(1, &n, nullptr);
  const hid_t set = H5Dcreate2(group, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (set < 0 || H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    throw std::runtime_error("HDF5: cannot write the checkpoint's dataset " + name);
  H5Dclose(set);
  H5Sclose(space);
}

std::vector<std::pair<std::string, std::vector<double>>> read_group(hid_t file, const char *group_name,
                                                                    const std::string &path)
{
  const hid_t group = H5Gopen2(file, group_name, H5P_DEFAULT);
  if (group < 0) throw InputError("checkpoint '" + path + "' has no group '" + group_name + "'");
  H5G_info_t info;
  H5Gget_info(group, &info);
  std::vector<std::pair<std::string, std::vector<double>>> out;
  for (hsize_t k = 0; k < info.nlinks; ++k)
    {
      char name[256];
      H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, k, name, sizeof name, H5P_DEFAULT);
      const hid_t set = H5Dopen2(group, name, H5P_DEFAULT);
      const hid_t space = H5Dget_space(set);
      const hssize_t n = H5Sget_simple_extent_npoints(space);
      std::vector<double> v(static_cast<std::size_t>(n));
      if (H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
        throw InputError("checkpoint '" + path + "': cannot read " + group_name + "/" + name);
      H5Sclose(space);
      H5Dclose(set);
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
  const hid_t arrays = H5Gcreate2(file, "arrays", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  for (const auto &[name, v] : c.state.arrays) write_doubles(arrays, name, v);
  H5Gclose(arrays);
  const hid_t scalars = H5Gcreate2(file, "scalars", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  for (const auto &[name, v] : c.state.scalars) write_doubles(scalars, name, {v});
  H5Gclose(scalars);
  const hid_t str = H5Tcopy(H5T_C_S1);
  H5Tset_size(str, c.parameters.size() + 1);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(file, "parameters", str, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(attr, str, c.parameters.c_str());
  H5Aclose(attr);
  H5Sclose(space);
  H5Tclose(str);
  if (H5Fclose(file) < 0) throw std::runtime_error("HDF5: cannot close " + tmp.string());
  fs::rename(tmp, target);
}

Checkpoint read_checkpoint(const std::string &path)
{
  if (!fs::exists(path))
    throw InputError("no checkpoint '" + path + "' to resume from (a run writes one when its Time/Checkpoint interval is positive)");
  H5E_auto2_t old_func;
  void *old_data;
  H5Eget_auto2(H5E_DEFAULT, &old_func, &old_data);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); // our messages, not HDF5's stack dump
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
      const hid_t attr = H5Aopen(file, "parameters", H5P_DEFAULT);
      if (attr < 0) throw InputError("checkpoint '" + path + "' has no parameters");
      const hid_t type = H5Aget_type(attr);
      std::vector<char> text(H5Tget_size(type) + 1, '\0');
      H5Aread(attr, type, text.data());
      c.parameters = text.data();
      H5Tclose(type);
      H5Aclose(attr);
      H5Fclose(file);
    }
  catch (...)
    {
      if (file >= 0) H5Fclose(file);
      H5Eset_auto2(H5E_DEFAULT, old_func, old_data);
      throw;
    }
  H5Eset_auto2(H5E_DEFAULT, old_func, old_data);
  return c;
}

} // namespace hyflume::app
