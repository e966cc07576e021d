// Compares the record.csv of two run directories: identical, or where they first differ (step,
// column, both values) and how many steps differ. What `armloop diff` reports.
#pragma once

#include <cstdint>
#include <string>

namespace armloop::supervisor {

struct RecordDiff {
  bool identical = false;
  std::uint64_t rows_a = 0, rows_b = 0;  // data rows (steps)
  bool same_columns = true;
  std::int64_t first_row = -1;  // 0-based data row of the first difference; -1 if none
  std::string column;           // its column name ("" if the row counts differ there)
  std::string value_a, value_b;
  std::uint64_t differing_rows = 0;  // over the rows both have
};

// Throws InputError naming the file when a record cannot be read.
RecordDiff diff_records(const std::string& record_a, const std::string& record_b);

}  // namespace armloop::supervisor
