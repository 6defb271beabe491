#include "app/checkpoint.h"

#include "app/case_file.h"
#include "app/hdf5_quiet.h"
#include "app/run_output.h"

#include <hdf5.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <stdexcept>
#include <vector>

namespace hyflume::app {

namespace fs = std::filesystem;

namespace {
volatile std::sig_atomic_t stop_signal = 0; // the signal that asked the run to stop, 0 none
extern "C" void on_stop_signal(int sig) { stop_signal = sig; }

// One-dimensional datasets of doubles, in two groups: "arrays" and "scalars" (one value each);
// the texts are string attributes of the group "texts", the parameters and the version string
// attributes of the file. Every dataset carries HDF5's Fletcher-32 checksum (a filter, so the
// data is chunked: chunks of up to 2^20 values), which H5Dread verifies: a damaged checkpoint is
// refused by --resume instead of resumed into a wrong state. The file's own metadata (object
// headers) is checksummed too by the 1.8 file format and later (H5Pset_libver_bounds).
void write_doubles(hid_t group, const std::string &name, const std::vector<double> &v, const std::string &file)
{
  const hsize_t n = v.size(), chunk = std::min<hsize_t>(n, hsize_t(1) << 20);
  const hid_t space = H5Screate_simple(1, &n, nullptr);
  const hid_t properties = H5Pcreate(H5P_DATASET_CREATE);
  // An empty dataset cannot be chunked: it has no data to check.
  const bool filtered = n > 0 && H5Pset_chunk(properties, 1, &chunk) >= 0 && H5Pset_fletcher32(properties) >= 0;
  const hid_t set = (n == 0 || filtered) ? H5Dcreate2(group, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT,
                                                      properties, H5P_DEFAULT)
                                         : -1;
  const bool ok = set >= 0 && H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) >= 0;
  if (set >= 0) H5Dclose(set);
  H5Pclose(properties);
  H5Sclose(space);
  if (!ok) throw std::runtime_error("HDF5: cannot write the dataset " + name + " of " + file);
}

/// Whether a dataset was written with the Fletcher-32 checksum (checkpoints of versions before
/// 2026-12-22 were not).
bool has_checksum(hid_t set)
{
  const hid_t properties = H5Dget_create_plist(set);
  if (properties < 0) return false;
  unsigned flags = 0;
  size_t n_values = 0;
  char name[64];
  unsigned config = 0;
  const bool found = H5Pget_filter_by_id2(properties, H5Z_FILTER_FLETCHER32, &flags, &n_values, nullptr, sizeof name,
                                          name, &config) >= 0;
  H5Pclose(properties);
  return found;
}

void write_string_attribute(hid_t file, const std::string &name, const std::string &text, const std::string &path)
{
  const hid_t str = H5Tcopy(H5T_C_S1);
  H5Tset_size(str, text.size() + 1);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(file, name.c_str(), str, space, H5P_DEFAULT, H5P_DEFAULT);
  const bool ok = attr >= 0 && H5Awrite(attr, str, text.c_str()) >= 0;
  if (attr >= 0) H5Aclose(attr);
  H5Sclose(space);
  H5Tclose(str);
  if (!ok) throw std::runtime_error("HDF5: cannot write the attribute " + name + " of " + path);
}

std::string read_string_attribute(hid_t file, const std::string &name, const std::string &path)
{
  const hid_t attr = H5Aopen(file, name.c_str(), H5P_DEFAULT);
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
      if (set < 0)
        throw fail(std::string("cannot open ") + group_name + "/" + name +
                   " (the file is damaged); resume from an intact copy or start the run afresh");
      const hid_t space = H5Dget_space(set);
      const hssize_t n = space >= 0 ? H5Sget_simple_extent_npoints(space) : -1;
      std::vector<double> v(n > 0 ? static_cast<std::size_t>(n) : 0);
      const bool ok = n >= 0 && (n == 0 || H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) >= 0);
      if (space >= 0) H5Sclose(space);
      if (!ok)
        {
          const bool checked = has_checksum(set);
          H5Dclose(set);
          throw fail(std::string("cannot read ") + group_name + "/" + name +
                     (checked ? ": its data fails its checksum" : "") +
                     " (the file is damaged or cut short); resume from an intact copy or start the run afresh");
        }
      H5Dclose(set);
      out.emplace_back(name, std::move(v));
    }
  H5Gclose(group);
  return out;
}
/// The string attributes of the group "texts" (checkpoints of SPH runs have none to read).
std::vector<std::pair<std::string, std::string>> read_texts(hid_t file, const std::string &path)
{
  std::vector<std::pair<std::string, std::string>> out;
  if (H5Lexists(file, "texts", H5P_DEFAULT) <= 0) return out;
  const hid_t group = H5Gopen2(file, "texts", H5P_DEFAULT);
  if (group < 0) throw InputError("checkpoint '" + path + "': cannot open its group 'texts'");
  H5O_info_t info;
  if (H5Oget_info(group, &info) < 0)
    {
      H5Gclose(group);
      throw InputError("checkpoint '" + path + "': cannot list its group 'texts'");
    }
  try
    {
      for (hsize_t k = 0; k < info.num_attrs; ++k)
        {
          char name[256];
          if (H5Aget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, k, name, sizeof name, H5P_DEFAULT) < 0)
            throw InputError("checkpoint '" + path + "': cannot list its group 'texts'");
          out.emplace_back(name, read_string_attribute(group, name, path));
        }
    }
  catch (...)
    {
      H5Gclose(group);
      throw;
    }
  H5Gclose(group);
  return out;
}

/// Every entry of a parameters tree (run.json's "parameters") as "Section/entry" -> value.
void flatten(const nlohmann::json &j, const std::string &prefix, std::vector<std::pair<std::string, std::string>> &out)
{
  for (auto it = j.begin(); it != j.end(); ++it)
    {
      const std::string path = prefix.empty() ? it.key() : prefix + "/" + it.key();
      if (it->is_object())
        flatten(*it, path, out);
      else
        out.emplace_back(path, it->is_string() ? it->get<std::string>() : it->dump());
    }
}

/// A resumed run must be the checkpointed one: every parameter the same but those that only say
/// how far to run and where the outputs go.
void check_resumable(const CaseFile &cf, const std::string &checkpoint_parameters, const std::string &checkpoint)
{
  std::vector<std::pair<std::string, std::string>> now, then;
  flatten(cf.parameters_json(), "", now);
  nlohmann::json stored;
  try
    {
      stored = nlohmann::json::parse(checkpoint_parameters);
    }
  catch (const std::exception &)
    {
      throw InputError("checkpoint '" + checkpoint + "': its parameters are not readable");
    }
  flatten(stored, "", then);
  auto may_differ = [](const std::string &entry) {
    return entry == "Time/End time" || entry == "Time/Checkpoint interval" || entry == "Output/Directory";
  };
  for (const auto &[entry, value] : now)
    {
      if (may_differ(entry)) continue;
      const auto it = std::find_if(then.begin(), then.end(), [&](const auto &e) { return e.first == entry; });
      const std::string was = it == then.end() ? "(absent)" : it->second;
      if (was != value)
        throw InputError("case file '" + cf.path() + "': entry '" + entry + "' is " + value + " here but " + was +
                         " in the checkpoint '" + checkpoint + "'; a resumed run keeps the checkpointed run's "
                         "parameters (only Time/End time, Time/Checkpoint interval and Output/Directory may change)");
    }
}
} // namespace

void write_checkpoint(const std::string &directory, const Checkpoint &c)
{
  const fs::path target = fs::path(directory) / checkpoint_file_name;
  const fs::path tmp = fs::path(directory) / (std::string(checkpoint_file_name) + ".tmp");
  const hid_t access = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_libver_bounds(access, H5F_LIBVER_V18, H5F_LIBVER_LATEST); // checksummed object headers
  const hid_t file = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access);
  H5Pclose(access);
  if (file < 0) throw std::runtime_error("HDF5: cannot create " + tmp.string());
  try
    {
      for (const char *group_name : {"arrays", "scalars", "texts"})
        {
          const hid_t group = H5Gcreate2(file, group_name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
          if (group < 0) throw std::runtime_error("HDF5: cannot create a group in " + tmp.string());
          try
            {
              if (std::string(group_name) == "arrays")
                for (const auto &[name, v] : c.arrays) write_doubles(group, name, v, tmp.string());
              else if (std::string(group_name) == "scalars")
                for (const auto &[name, v] : c.scalars) write_doubles(group, name, {v}, tmp.string());
              else
                for (const auto &[name, v] : c.texts) write_string_attribute(group, name, v, tmp.string());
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
      close_hdf5_file(file);
      std::error_code ec;
      fs::remove(tmp, ec);
      throw;
    }
  if (close_hdf5_file(file) < 0)
    {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw std::runtime_error("HDF5: cannot close " + tmp.string());
    }
  fs::rename(tmp, target);
}

Checkpoint read_checkpoint(const std::string &path)
{
  if (!fs::exists(path))
    throw InputError("no checkpoint '" + path + "' to resume from (a run writes one when its Time/Checkpoint interval is positive)");
  const QuietHdf5Errors quiet; // our messages, not HDF5's stack dump
  // Closing the file closes whatever a failed read left open in it (H5F_CLOSE_STRONG).
  const hid_t access = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_fclose_degree(access, H5F_CLOSE_STRONG);
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, access);
  H5Pclose(access);
  Checkpoint c;
  try
    {
      if (file < 0)
        throw InputError("checkpoint '" + path + "' is not an HDF5 file, or is damaged or cut short; resume from an "
                         "intact copy or start the run afresh");
      c.arrays = read_group(file, "arrays", path);
      for (auto &[name, v] : read_group(file, "scalars", path))
        {
          if (v.size() != 1) throw InputError("checkpoint '" + path + "': scalar '" + name + "' is not one value");
          c.scalars.emplace_back(name, v[0]);
        }
      c.texts = read_texts(file, path);
      c.parameters = read_string_attribute(file, "parameters", path);
      c.version = read_string_attribute(file, "version", path);
      close_hdf5_file(file);
    }
  catch (...)
    {
      // A damaged file leaves HDF5 unable to end cleanly (hdf5_left_unclean: the program ends by
      // quick_exit, app/main.cc).
      if (file >= 0)
        {
          close_hdf5_file(file);
          hdf5_left_unclean = true;
        }
      throw;
    }
  return c;
}

std::optional<Checkpoint> checkpoint_to_resume(const CaseFile &cf, const RunOptions &opt, const std::string &dir)
{
  const std::string path = (fs::path(dir) / checkpoint_file_name).string();
  if (!opt.resume)
    {
      if (fs::exists(path))
        throw InputError("output folder '" + dir + "' holds the checkpoint of an earlier run (" + path +
                         "): continue it with --resume, or remove the file (or choose another --out) to start afresh");
      return std::nullopt;
    }
  if (opt.output_directory.empty() && cf.settings().output_directory.empty())
    throw InputError("--resume continues the run in an output folder: give it with --out DIR (or the case "
                     "file's Output/Directory)");
  Checkpoint ck = read_checkpoint(path);
  check_resumable(cf, ck.parameters, path);
  return ck;
}

std::vector<std::string> check_resume(const CaseFile &cf, const Checkpoint &ck, const std::string &dir,
                         const std::vector<std::string> &probe_names, double t,
                         const std::vector<std::pair<std::string, std::string>> &other_csv)
{
  RunOutput::check_probes_resumable(dir, probe_names);
  for (const auto &[file, header] : other_csv)
    RunOutput::check_csv_resumable((fs::path(dir) / file).string(), header, "columns");
  if (!(cf.settings().end_time > t + 1e-12))
    throw InputError("case file '" + cf.path() + "': entry 'Time/End time' is " + std::to_string(cf.settings().end_time) +
                     " s, not after the checkpoint's t = " + std::to_string(t) +
                     " s (--resume continues to a later end time)");
  std::vector<std::string> notes;
  if (ck.version != program_version())
    notes.push_back("the checkpoint was written by hyflume " + ck.version + ", this is " + program_version() +
                    ": the run goes on, but not bit for bit as the stopped one would have");
  if (!(cf.settings().checkpoint_interval > 0))
    notes.push_back("Time/Checkpoint interval is 0 here: no checkpoints along the way; the checkpoint is written "
                    "again when this part ends or is interrupted");
  return notes;
}

InputError checkpoint_misfit(const std::string &dir, const std::string &what)
{
  return InputError("checkpoint '" + (fs::path(dir) / checkpoint_file_name).string() + "' does not fit this case: " + what);
}

StopSignals::StopSignals()
{
  stop_signal = 0;
  previous_int_ = std::signal(SIGINT, on_stop_signal);
  previous_term_ = std::signal(SIGTERM, on_stop_signal);
}

StopSignals::~StopSignals()
{
  std::signal(SIGINT, previous_int_);
  std::signal(SIGTERM, previous_term_);
}

int StopSignals::caught() const { return stop_signal; }

std::string StopSignals::message(int signal, double t)
{
  return std::string(signal == SIGTERM ? "terminated (SIGTERM)" : "interrupted by the user") + " at t = " +
         std::to_string(t) + " s";
}

} // namespace hyflume::app
