#include "app/snapshot_writer.h"

#include "app/hdf5_quiet.h"

#include <hdf5.h>
#include <pugixml.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace hyflume::app {

namespace fs = std::filesystem;

namespace {

using Number = SnapshotLayout::Number;

hid_t hdf5_type(Number n)
{
  return n == Number::float64 ? H5T_NATIVE_DOUBLE : n == Number::int32 ? H5T_NATIVE_INT32 : H5T_NATIVE_UINT32;
}

/// A dataset of `rows` x `cols` values (1-D where cols is 1).
void write_dataset(hid_t file, const std::string &name, hid_t type, const void *data, hsize_t rows, hsize_t cols)
{
  const hsize_t dims[2] = {rows, cols};
  const hid_t space = H5Screate_simple(cols > 1 ? 2 : 1, dims, nullptr);
  const hid_t set = H5Dcreate2(file, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const bool written = set >= 0 && H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0;
  if (set >= 0) H5Dclose(set);
  H5Sclose(space);
  if (!written) throw std::runtime_error("HDF5 cannot write the dataset " + name);
}

/// An HDF5 file open for writing, closed however the writing ends: a file left open when an
/// error leaves write() (a full disk) is flushed again by the library at exit, which crashed.
class Hdf5File
{
public:
  explicit Hdf5File(const fs::path &path) : path_(path), id_(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT))
  {
    if (id_ < 0) throw std::runtime_error("HDF5 cannot create " + path.string());
  }
  Hdf5File(const Hdf5File &) = delete;
  Hdf5File &operator=(const Hdf5File &) = delete;
  ~Hdf5File()
  {
    if (id_ >= 0)
      {
        const QuietHdf5Errors quiet;
        close_hdf5_file(id_);
      }
  }
  hid_t id() const { return id_; }
  /// Closes the file, throwing if its last data cannot be written.
  void close()
  {
    const herr_t e = close_hdf5_file(id_);
    id_ = -1;
    if (e < 0) throw std::runtime_error("HDF5 cannot finish " + path_.string());
  }

private:
  fs::path path_;
  hid_t id_;
};

/// The first dimension of a dataset, -1 if it cannot be read.
long long rows_of(hid_t file, const std::string &name)
{
  const hid_t set = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  if (set < 0) return -1;
  const hid_t space = H5Dget_space(set);
  hsize_t dims[2] = {0, 0};
  const int nd = space >= 0 ? H5Sget_simple_extent_ndims(space) : -1;
  const bool ok = nd >= 1 && nd <= 2 && H5Sget_simple_extent_dims(space, dims, nullptr) >= 1;
  if (space >= 0) H5Sclose(space);
  H5Dclose(set);
  return ok ? static_cast<long long>(dims[0]) : -1;
}

} // namespace

SnapshotWriter::SnapshotWriter(const std::string &directory, SnapshotLayout layout)
  : dir_(directory), layout_(std::move(layout))
{
  fs::create_directories(fs::path(dir_) / "snapshots");
}

void SnapshotWriter::write(const SnapshotFrame &f)
{
  if (f.fields.size() != layout_.fields.size())
    throw std::logic_error("snapshot with " + std::to_string(f.fields.size()) + " fields for a layout of " +
                           std::to_string(layout_.fields.size()));
  char name[96];
  std::snprintf(name, sizeof name, "%s%06zu.h5", layout_.file_prefix.c_str(), entries_.size());
  const fs::path path = fs::path(dir_) / "snapshots" / name;
  const QuietHdf5Errors quiet; // a failure is reported by the exception, not by HDF5's dump
  Hdf5File h5(path);
  const hid_t file = h5.id();
  write_dataset(file, layout_.points, H5T_NATIVE_DOUBLE, f.xz, f.points, 2);
  if (layout_.quadrilaterals) write_dataset(file, "cells", H5T_NATIVE_UINT32, f.quads, f.cells, 4);
  for (std::size_t k = 0; k < layout_.fields.size(); ++k)
    {
      const auto &field = layout_.fields[k];
      write_dataset(file, field.name, hdf5_type(field.number), f.fields[k], f.points, field.components);
    }
  const hsize_t one = 1;
  const hid_t aspace = H5Screate_simple(1, &one, nullptr);
  const hid_t attr = H5Acreate2(file, "time", H5T_NATIVE_DOUBLE, aspace, H5P_DEFAULT, H5P_DEFAULT);
  const bool written = attr >= 0 && H5Awrite(attr, H5T_NATIVE_DOUBLE, &f.time) >= 0;
  if (attr >= 0) H5Aclose(attr);
  H5Sclose(aspace);
  if (!written) throw std::runtime_error("HDF5 cannot write the time of " + path.string());
  h5.close();
  entries_.push_back({f.time, std::string("snapshots/") + name, f.points, layout_.quadrilaterals ? f.cells : 0});
  write_index();
}

void remove_earlier_run_outputs(const std::string &dir)
{
  std::error_code ec;
  if (!fs::exists(fs::path(dir) / "run.json", ec)) return;
  for (const auto &f : fs::directory_iterator(fs::path(dir) / "snapshots", ec))
    {
      const std::string name = f.path().filename().string();
      if ((name.rfind("particles_", 0) == 0 || name.rfind("fnpt_", 0) == 0) && f.path().extension() == ".h5")
        fs::remove(f.path(), ec);
    }
  for (const char *file : {"particles.xdmf", "fields.xdmf", "steps.csv"}) fs::remove(fs::path(dir) / file, ec);
}

void SnapshotWriter::continue_series(double t)
{
  entries_.clear();
  const QuietHdf5Errors quiet; // a broken file ends the series taken over
  bool past = false;
  for (std::size_t k = 0;; ++k)
    {
      char name[96];
      std::snprintf(name, sizeof name, "%s%06zu.h5", layout_.file_prefix.c_str(), k);
      const fs::path path = fs::path(dir_) / "snapshots" / name;
      if (!fs::exists(path)) break;
      Entry e{0.0, std::string("snapshots/") + name, 0, 0};
      const hid_t file = past ? -1 : H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
      bool readable = file >= 0;
      if (file >= 0)
        {
          const hid_t attr = H5Aopen(file, "time", H5P_DEFAULT);
          readable = attr >= 0 && H5Aread(attr, H5T_NATIVE_DOUBLE, &e.time) >= 0;
          if (attr >= 0) H5Aclose(attr);
          // The sizes the index gives; every field must be there for ParaView.
          const long long points = rows_of(file, layout_.points), cells = layout_.quadrilaterals ? rows_of(file, "cells") : 0;
          readable = readable && points >= 0 && cells >= 0;
          for (const auto &field : layout_.fields) readable = readable && rows_of(file, field.name) == points;
          e.points = static_cast<std::size_t>(std::max(points, 0LL));
          e.cells = static_cast<std::size_t>(std::max(cells, 0LL));
          H5Fclose(file);
        }
      past = past || !readable || e.time > t * (1 + 1e-12) + 1e-12;
      if (past)
        fs::remove(path);
      else
        entries_.push_back(std::move(e));
    }
  // An index naming no snapshot is none (a run without snapshots has no index).
  if (!entries_.empty())
    write_index();
  else
    {
      std::error_code ec;
      fs::remove(fs::path(dir_) / layout_.index_name, ec);
    }
}

void SnapshotWriter::write_index() const
{
  pugi::xml_document doc;
  doc.append_child(pugi::node_doctype).set_value("Xdmf SYSTEM \"Xdmf.dtd\" []");
  auto xdmf = doc.append_child("Xdmf");
  xdmf.append_attribute("Version") = "3.0";
  auto domain = xdmf.append_child("Domain");
  auto series = domain.append_child("Grid");
  series.append_attribute("Name") = layout_.grid_name.c_str();
  series.append_attribute("GridType") = "Collection";
  series.append_attribute("CollectionType") = "Temporal";
  for (const Entry &e : entries_)
    {
      auto grid = series.append_child("Grid");
      grid.append_attribute("Name") = layout_.grid_name.c_str();
      grid.append_attribute("GridType") = "Uniform";
      grid.append_child("Time").append_attribute("Value") = e.time;
      auto item = [&](pugi::xml_node parent, const std::string &set, Number number, const std::string &dims) {
        auto d = parent.append_child("DataItem");
        d.append_attribute("Dimensions") = dims.c_str();
        d.append_attribute("NumberType") = number == Number::float64 ? "Float" : number == Number::int32 ? "Int" : "UInt";
        d.append_attribute("Precision") = number == Number::float64 ? 8 : 4;
        d.append_attribute("Format") = "HDF";
        d.append_child(pugi::node_pcdata).set_value((e.file + ":/" + set).c_str());
      };
      const std::string n = std::to_string(e.points);
      auto topo = grid.append_child("Topology");
      if (layout_.quadrilaterals)
        {
          topo.append_attribute("TopologyType") = "Quadrilateral";
          topo.append_attribute("NumberOfElements") = static_cast<unsigned long long>(e.cells);
          item(topo, "cells", Number::uint32, std::to_string(e.cells) + " 4");
        }
      else
        {
          topo.append_attribute("TopologyType") = "Polyvertex";
          topo.append_attribute("NumberOfElements") = static_cast<unsigned long long>(e.points);
        }
      auto geo = grid.append_child("Geometry");
      geo.append_attribute("GeometryType") = "XY";
      item(geo, layout_.points, Number::float64, n + " 2");
      for (const auto &field : layout_.fields)
        {
          auto a = grid.append_child("Attribute");
          a.append_attribute("Name") = field.name.c_str();
          a.append_attribute("AttributeType") = field.components == 1 ? "Scalar" : "Vector";
          a.append_attribute("Center") = "Node";
          item(a, field.name, field.number, field.components == 1 ? n : n + " " + std::to_string(field.components));
        }
    }
  const fs::path target = fs::path(dir_) / layout_.index_name, tmp = fs::path(dir_) / (layout_.index_name + ".tmp");
  if (!doc.save_file(tmp.c_str(), "  "))
    {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw std::runtime_error("cannot write " + tmp.string() + " (is the disk full?)");
    }
  fs::rename(tmp, target);
}

} // namespace hyflume::app
