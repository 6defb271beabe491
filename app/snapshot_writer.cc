#include "app/snapshot_writer.h"

#include "app/hdf5_quiet.h"

#include <hdf5.h>
#include <pugixml.hpp>

#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace hyflume::app {

namespace fs = std::filesystem;

SnapshotWriter::SnapshotWriter(const std::string &directory) : dir_(directory) {}

namespace {
void write_dataset(hid_t file, const char *name, hid_t mem_type, const void *data, hsize_t rows,
                   hsize_t cols)
{
  const hsize_t dims[2] = {rows, cols};
  const hid_t space = H5Screate_simple(cols > 1 ? 2 : 1, dims, nullptr);
  const hid_t set = H5Dcreate2(file, name, mem_type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const bool written = set >= 0 && H5Dwrite(set, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0;
  if (set >= 0) H5Dclose(set);
  H5Sclose(space);
  if (!written) throw std::runtime_error(std::string("HDF5 cannot write the dataset ") + name);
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
} // namespace

void SnapshotWriter::write(const ParticleSnapshot &s)
{
  char name[64];
  std::snprintf(name, sizeof name, "particles_%06zu.h5", entries_.size());
  const fs::path path = fs::path(dir_) / "snapshots" / name;
  const std::size_t n = s.x.size();
  const QuietHdf5Errors quiet; // a failure is reported by the exception, not by HDF5's dump
  Hdf5File h5(path);
  const hid_t file = h5.id();
  std::vector<double> pos(2 * n), vel(3 * n);
  for (std::size_t i = 0; i < n; ++i)
    {
      pos[2 * i] = s.x[i];
      pos[2 * i + 1] = s.z[i];
      vel[3 * i] = s.u[i];
      vel[3 * i + 1] = s.w[i];
      vel[3 * i + 2] = 0.0;
    }
  write_dataset(file, "position", H5T_NATIVE_DOUBLE, pos.data(), n, 2);
  write_dataset(file, "velocity", H5T_NATIVE_DOUBLE, vel.data(), n, 3);
  write_dataset(file, "pressure", H5T_NATIVE_DOUBLE, s.p.data(), n, 1);
  write_dataset(file, "density", H5T_NATIVE_DOUBLE, s.rho.data(), n, 1);
  write_dataset(file, "kind", H5T_NATIVE_INT32, s.kind.data(), n, 1);
  write_dataset(file, "id", H5T_NATIVE_UINT32, s.id.data(), n, 1);
  const hsize_t one = 1;
  const hid_t aspace = H5Screate_simple(1, &one, nullptr);
  const hid_t attr = H5Acreate2(file, "time", H5T_NATIVE_DOUBLE, aspace, H5P_DEFAULT, H5P_DEFAULT);
  const bool written = attr >= 0 && H5Awrite(attr, H5T_NATIVE_DOUBLE, &s.time) >= 0;
  if (attr >= 0) H5Aclose(attr);
  H5Sclose(aspace);
  if (!written) throw std::runtime_error("HDF5 cannot write the time of " + path.string());
  h5.close();
  entries_.push_back({s.time, std::string("snapshots/") + name, n});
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

std::vector<KeptSnapshot> keep_snapshots_until(const std::string &dir, const std::string &prefix, double t,
                                               const std::vector<std::string> &datasets)
{
  std::vector<KeptSnapshot> kept;
  const QuietHdf5Errors quiet; // a broken file ends the series taken over
  bool past = false;
  for (std::size_t k = 0;; ++k)
    {
      char number[16];
      std::snprintf(number, sizeof number, "%06zu", k);
      const std::string name = prefix + number + ".h5";
      const fs::path path = fs::path(dir) / "snapshots" / name;
      if (!fs::exists(path)) break;
      KeptSnapshot e{0.0, "snapshots/" + name, {}};
      const hid_t file = past ? -1 : H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
      bool readable = file >= 0;
      if (file >= 0)
        {
          const hid_t attr = H5Aopen(file, "time", H5P_DEFAULT);
          readable = attr >= 0 && H5Aread(attr, H5T_NATIVE_DOUBLE, &e.time) >= 0;
          if (attr >= 0) H5Aclose(attr);
          for (const std::string &set_name : datasets)
            {
              const hid_t set = readable ? H5Dopen2(file, set_name.c_str(), H5P_DEFAULT) : -1;
              hsize_t dims[2] = {0, 0};
              readable = set >= 0;
              if (set >= 0)
                {
                  const hid_t space = H5Dget_space(set);
                  const int nd = H5Sget_simple_extent_ndims(space);
                  readable = nd >= 1 && nd <= 2 && H5Sget_simple_extent_dims(space, dims, nullptr) >= 1;
                  H5Sclose(space);
                  H5Dclose(set);
                }
              e.rows.push_back(static_cast<std::size_t>(dims[0]));
            }
          H5Fclose(file);
        }
      past = past || !readable || e.time > t * (1 + 1e-12) + 1e-12;
      if (past)
        fs::remove(path);
      else
        kept.push_back(std::move(e));
    }
  return kept;
}

void SnapshotWriter::continue_series(double t)
{
  entries_.clear();
  for (const KeptSnapshot &k : keep_snapshots_until(dir_, "particles_", t, {"density"}))
    entries_.push_back({k.time, k.file, k.rows[0]});
  write_index();
}

void SnapshotWriter::write_index() const
{
  pugi::xml_document doc;
  doc.append_child(pugi::node_doctype).set_value("Xdmf SYSTEM \"Xdmf.dtd\" []");
  auto xdmf = doc.append_child("Xdmf");
  xdmf.append_attribute("Version") = "3.0";
  auto domain = xdmf.append_child("Domain");
  auto series = domain.append_child("Grid");
  series.append_attribute("Name") = "particles";
  series.append_attribute("GridType") = "Collection";
  series.append_attribute("CollectionType") = "Temporal";
  for (const Entry &e : entries_)
    {
      auto grid = series.append_child("Grid");
      grid.append_attribute("Name") = "particles";
      grid.append_attribute("GridType") = "Uniform";
      grid.append_child("Time").append_attribute("Value") = e.time;
      auto topo = grid.append_child("Topology");
      topo.append_attribute("TopologyType") = "Polyvertex";
      topo.append_attribute("NumberOfElements") = static_cast<unsigned long long>(e.n);
      auto item = [&](pugi::xml_node parent, const char *set, const char *type, int precision,
                      const std::string &dims) {
        auto d = parent.append_child("DataItem");
        d.append_attribute("Dimensions") = dims.c_str();
        d.append_attribute("NumberType") = type;
        d.append_attribute("Precision") = precision;
        d.append_attribute("Format") = "HDF";
        d.append_child(pugi::node_pcdata).set_value((e.file + ":/" + set).c_str());
      };
      const std::string n = std::to_string(e.n);
      auto geo = grid.append_child("Geometry");
      geo.append_attribute("GeometryType") = "XY";
      item(geo, "position", "Float", 8, n + " 2");
      auto attribute = [&](const char *name, const char *center_type, const char *set,
                           const char *type, int precision, const std::string &dims) {
        auto a = grid.append_child("Attribute");
        a.append_attribute("Name") = name;
        a.append_attribute("AttributeType") = center_type;
        a.append_attribute("Center") = "Node";
        item(a, set, type, precision, dims);
      };
      attribute("velocity", "Vector", "velocity", "Float", 8, n + " 3");
      attribute("pressure", "Scalar", "pressure", "Float", 8, n);
      attribute("density", "Scalar", "density", "Float", 8, n);
      attribute("kind", "Scalar", "kind", "Int", 4, n);
      attribute("id", "Scalar", "id", "UInt", 4, n);
    }
  const fs::path target = fs::path(dir_) / "particles.xdmf", tmp = fs::path(dir_) / "particles.xdmf.tmp";
  if (!doc.save_file(tmp.c_str(), "  "))
    {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw std::runtime_error("cannot write " + tmp.string() + " (is the disk full?)");
    }
  fs::rename(tmp, target);
}

} // namespace hyflume::app
