// Numeric tables from CSV files (time series of motions), read with libcsv. Lines starting with
// '#' are comments; a first row that is not numeric is taken as the header.
#pragma once

#include <string>
#include <vector>

namespace hyflume::app {

struct CsvTable
{
  std::vector<std::string> header;
  std::vector<std::vector<double>> columns;
};

/// Reads the file; throws std::runtime_error naming the file and the line of a malformed cell.
CsvTable read_csv_table(const std::string &path);

} // namespace hyflume::app
