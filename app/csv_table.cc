#include "app/csv_table.h"

#include <csv.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace hyflume::app {

namespace {
struct Reader
{
  std::vector<std::string> row;
  std::vector<std::vector<std::string>> rows;
};
void on_field(void *s, size_t len, void *data)
{
  static_cast<Reader *>(data)->row.emplace_back(static_cast<const char *>(s), len);
}
void on_row(int, void *data)
{
  auto *r = static_cast<Reader *>(data);
  r->rows.push_back(std::move(r->row));
  r->row.clear();
}
bool numeric(const std::string &s, double &v)
{
  // strtod also reads hexadecimal ("0x10" as 16), which the case files do not take either.
  if (s.find_first_of("xX") != std::string::npos) return false;
  const char *b = s.c_str();
  char *e = nullptr;
  v = std::strtod(b, &e);
  while (e && (*e == ' ' || *e == '\t' || *e == '\r')) ++e;
  return e != b && e && *e == '\0';
}
} // namespace

CsvTable read_csv_table(const std::string &path)
{
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  // Comment lines are dropped before parsing; their count keeps line numbers right.
  std::string text, line;
  std::vector<std::size_t> line_of_row;
  std::size_t lineno = 0;
  while (std::getline(in, line))
    {
      ++lineno;
      if (line.empty() || line[0] == '#') continue;
      text += line + '\n';
      line_of_row.push_back(lineno);
    }
  csv_parser p;
  if (csv_init(&p, CSV_APPEND_NULL) != 0) throw std::runtime_error("libcsv: cannot initialise");
  Reader r;
  if (csv_parse(&p, text.data(), text.size(), on_field, on_row, &r) != text.size())
    {
      const std::string err = csv_strerror(csv_error(&p));
      csv_free(&p);
      throw std::runtime_error("'" + path + "': " + err);
    }
  csv_fini(&p, on_field, on_row, &r);
  csv_free(&p);
  CsvTable t;
  std::size_t first = 0;
  double v;
  if (!r.rows.empty() && !r.rows[0].empty() && !numeric(r.rows[0][0], v))
    {
      t.header = r.rows[0];
      first = 1;
    }
  for (std::size_t k = first; k < r.rows.size(); ++k)
    {
      const auto &row = r.rows[k];
      if (t.columns.empty()) t.columns.resize(row.size());
      if (row.size() != t.columns.size())
        throw std::runtime_error("'" + path + "', line " + std::to_string(line_of_row[k]) + ": " +
                                 std::to_string(row.size()) + " cells where the table has " +
                                 std::to_string(t.columns.size()));
      for (std::size_t c = 0; c < row.size(); ++c)
        {
          if (!numeric(row[c], v))
            throw std::runtime_error("'" + path + "', line " + std::to_string(line_of_row[k]) +
                                     ": '" + row[c] + "' is not a number");
          // strtod reads "nan" and "inf": a motion through them would fill the run with NaN.
          if (!std::isfinite(v))
            throw std::runtime_error("'" + path + "', line " + std::to_string(line_of_row[k]) + ": '" + row[c] +
                                     "' is not a finite number");
          t.columns[c].push_back(v);
        }
    }
  if (t.columns.empty()) throw std::runtime_error("'" + path + "' holds no data");
  return t;
}

} // namespace hyflume::app
