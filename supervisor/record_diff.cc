#include "supervisor/record_diff.h"

#include <fstream>
#include <sstream>
#include <vector>

#include "common/errors.h"

namespace armloop::supervisor {

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) cells.push_back(cell);
  return cells;
}

std::ifstream open(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open (is it a run directory's record.csv?)");
  return in;
}

}  // namespace

RecordDiff diff_records(const std::string& record_a, const std::string& record_b) {
  std::ifstream a = open(record_a), b = open(record_b);
  std::string header_a, header_b;
  if (!std::getline(a, header_a)) throw InputError(record_a + ": empty, no header");
  if (!std::getline(b, header_b)) throw InputError(record_b + ": empty, no header");
  RecordDiff d;
  d.same_columns = header_a == header_b;
  const std::vector<std::string> names = split(header_a);
  std::string la, lb;
  bool more_a = static_cast<bool>(std::getline(a, la));
  bool more_b = static_cast<bool>(std::getline(b, lb));
  std::uint64_t row = 0;
  while (more_a && more_b) {
    if (la != lb) {
      ++d.differing_rows;
      if (d.first_row < 0) {
        d.first_row = static_cast<std::int64_t>(row);
        const auto ca = split(la), cb = split(lb);
        for (std::size_t c = 0; c < std::max(ca.size(), cb.size()); ++c) {
          const std::string va = c < ca.size() ? ca[c] : "", vb = c < cb.size() ? cb[c] : "";
          if (va != vb) {
            d.column = c < names.size() ? names[c] : "column " + std::to_string(c + 1);
            d.value_a = va;
            d.value_b = vb;
            break;
          }
        }
      }
    }
    ++row;
    more_a = static_cast<bool>(std::getline(a, la));
    more_b = static_cast<bool>(std::getline(b, lb));
  }
  d.rows_a = d.rows_b = row;
  while (more_a) {
    ++d.rows_a;
    more_a = static_cast<bool>(std::getline(a, la));
  }
  while (more_b) {
    ++d.rows_b;
    more_b = static_cast<bool>(std::getline(b, lb));
  }
  if (d.first_row < 0 && d.rows_a != d.rows_b) d.first_row = static_cast<std::int64_t>(row);
  d.identical = d.same_columns && d.first_row < 0;
  return d;
}

}  // namespace armloop::supervisor
