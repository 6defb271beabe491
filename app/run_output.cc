#include "app/run_output.h"

#include "app/case_file.h"

#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>

namespace hyflume::app {

namespace fs = std::filesystem;

// program_version() is in the generated version.cc (app/version.cmake).

namespace {
/// The OutputError of a stream that failed to write `path`.
OutputError write_failure(const fs::path &path)
{
  const int e = errno;
  return OutputError("cannot write '" + path.string() + "'" +
                     (e != 0 ? std::string(": ") + std::strerror(e) : std::string(" (is the disk full?)")));
}
} // namespace

nlohmann::json run_record(const CaseFile &cf)
{
  const RunSettings &rs = cf.settings();
  nlohmann::json run;
  run["program"] = "hyflume";
  run["version"] = program_version();
  run["case_file"] = cf.path();
  run["case"] = rs.name;
  run["description"] = rs.description;
  run["solver"] = rs.solver;
  run["status"] = "running";
  run["message"] = "";
  run["parameters"] = cf.parameters_json();
  run["notes"] = rs.notes;
  return run;
}

std::string default_run_directory(const std::string &case_name)
{
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  std::ostringstream os;
  os << "runs/" << case_name << "-" << std::put_time(&tm, "%Y%m%d-%H%M%S");
  return os.str();
}

RunOutput::RunOutput(const std::string &directory) : dir_(directory)
{
  std::error_code ec;
  if (fs::exists(dir_) && !fs::is_directory(dir_))
    throw InputError("output folder '" + dir_ + "' exists and is not a folder");
  fs::create_directories(fs::path(dir_) / "snapshots", ec);
  if (ec) throw InputError("cannot create the output folder '" + dir_ + "': " + ec.message());
  log_.open(fs::path(dir_) / "log.txt", std::ios::app);
  if (!log_) throw InputError("cannot write to the output folder '" + dir_ + "'");
}

void RunOutput::log(const std::string &line, bool echo)
{
  log_ << line << '\n';
  log_.flush();
  if (echo && echo_) std::cout << line << std::endl;
}

namespace {
/// The header row of probes.csv: "t,<names...>".
std::string probes_header(const std::vector<std::string> &names)
{
  std::string header = "t";
  for (const auto &n : names) header += "," + n;
  return header;
}
} // namespace

void RunOutput::open_probes(const std::vector<std::string> &names)
{
  errno = 0;
  probes_.open(fs::path(dir_) / "probes.csv");
  if (!probes_.is_open() && !scratch_) throw write_failure(fs::path(dir_) / "probes.csv");
  probes_ << probes_header(names) << '\n';
  flush_probes();
}

void RunOutput::check_csv_resumable(const std::string &file, const std::string &header, const char *what)
{
  std::ifstream in(file);
  if (!in) throw InputError("cannot resume: '" + file + "' is missing");
  std::string line;
  if (!std::getline(in, line) || line != header)
    throw InputError("cannot resume: the columns of '" + file + "' are not this case's " + what + " ('" + header + "')");
}

void RunOutput::check_probes_resumable(const std::string &directory, const std::vector<std::string> &names)
{
  check_csv_resumable((fs::path(directory) / "probes.csv").string(), probes_header(names), "probes");
}

void RunOutput::keep_rows_until(const std::string &file, double t)
{
  const fs::path path(file), tmp = fs::path(file + ".tmp");
  std::ifstream in(path);
  if (!in) throw InputError("cannot resume: '" + path.string() + "' is missing");
  std::string line;
  std::getline(in, line); // the header
  std::ofstream out(tmp);
  out << line << '\n';
  // The rows carry t to 10 digits or more; a row after the checkpoint is at least a time step later.
  // A last row without its newline was cut off by a kill: it goes (its t may be cut short too).
  while (std::getline(in, line) && !in.eof())
    {
      const double tr = std::strtod(line.c_str(), nullptr);
      if (tr > t * (1 + 1e-9) + 1e-12) break;
      out << line << '\n';
    }
  out.close();
  in.close();
  fs::rename(tmp, path);
}

void RunOutput::continue_probes(const std::vector<std::string> &names, double t)
{
  check_probes_resumable(dir_, names);
  const fs::path path = fs::path(dir_) / "probes.csv";
  keep_rows_until(path.string(), t);
  probes_.open(path, std::ios::app);
  if (!probes_) throw InputError("cannot append to '" + path.string() + "'");
}


void RunOutput::flush_probes()
{
  if (!probes_.is_open()) return;
  errno = 0;
  probes_.flush();
  if (!probes_ && !scratch_) throw write_failure(fs::path(dir_) / "probes.csv");
}

void RunOutput::write_probes(double t, const std::vector<double> &values)
{
  // The row is formatted in a buffer with std::to_chars, which writes what the stream's
  // setprecision(10) wrote (printf's %.10g) without the stream's per-number locale work.
  row_.resize(24 * (values.size() + 1));
  char *p = row_.data(), *const end = p + row_.size();
  auto put = [&](double v) { p = std::to_chars(p, end, v, std::chars_format::general, 10).ptr; };
  put(t);
  for (double v : values)
    {
      *p++ = ',';
      put(v);
    }
  *p++ = '\n';
  probes_.write(row_.data(), p - row_.data());
  // Flushed once a second rather than at every row: a run that probes every step wrote a row per
  // step, and the write per row cost 3 % of its time (docs/performance.md). write_run_json, which
  // ends every run, flushes the rest.
  const auto now = std::chrono::steady_clock::now();
  if (now - probes_flushed_ >= std::chrono::seconds(1))
    {
      flush_probes();
      probes_flushed_ = now;
    }
  else if (!probes_ && !scratch_)
    throw write_failure(fs::path(dir_) / "probes.csv");
}

void RunOutput::write_run_json(const nlohmann::json &j)
{
  // run.json tells how far a run got: probes.csv holds every row up to then. If probes.csv cannot
  // be written, the run has failed: run.json says so (unless it already records a failure), and
  // the error goes on to the caller once run.json is written.
  std::optional<OutputError> probes_failure;
  try
    {
      flush_probes();
    }
  catch (const OutputError &e)
    {
      probes_failure = e;
    }
  const bool failed_here = probes_failure && j.value("status", "") != "failed";
  nlohmann::json record = j;
  if (failed_here)
    {
      record["status"] = "failed";
      record["message"] = std::string("output failure: ") + probes_failure->what();
    }
  const fs::path target = fs::path(dir_) / "run.json", tmp = fs::path(dir_) / "run.json.tmp";
  errno = 0;
  std::ofstream out(tmp);
  out << std::setw(2) << record << '\n';
  out.close();
  if (!out && scratch_) return;
  if (!out)
    {
      const OutputError e = write_failure(target);
      std::error_code ec;
      fs::remove(tmp, ec);
      throw e;
    }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec && !scratch_) throw OutputError("cannot write '" + target.string() + "': " + ec.message());
  if (failed_here) throw *probes_failure;
}

} // namespace hyflume::app
