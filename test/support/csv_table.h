// Tiny CSV reader for tests and tools: '#' lines are comments, the first other line names the
// columns, fields are separated by commas (no quoting; the project's data files need none).
#ifndef ENCODERLESS_TEST_SUPPORT_CSV_TABLE_H
#define ENCODERLESS_TEST_SUPPORT_CSV_TABLE_H

#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

namespace encoderless {
namespace testsupport {

class CsvTable {
 public:
  /// Reads the file; ok() is false when it cannot be opened or has no header.
  explicit CsvTable(const std::string& path) {
    std::ifstream in(path.c_str());
    std::string line;
    while (std::getline(in, line)) {
      if (!line.empty() && line[line.size() - 1] == '\r') line.erase(line.size() - 1);
      if (line.empty() || line[0] == '#') continue;
      std::vector<std::string> f = split(line);
      if (header_.empty()) header_ = f;
      else rows_.push_back(f);
    }
  }
  bool ok() const { return !header_.empty(); }
  size_t rows() const { return rows_.size(); }
  /// Index of a column by name, or -1.
  int column(const std::string& name) const {
    for (size_t i = 0; i < header_.size(); ++i)
      if (header_[i] == name) return int(i);
    return -1;
  }
  /// Field as text ("" when missing).
  std::string text(size_t row, int col) const {
    if (row >= rows_.size() || col < 0 || size_t(col) >= rows_[row].size()) return std::string();
    return rows_[row][size_t(col)];
  }
  /// Field as a number (NaN-free: 0 when missing or not a number).
  double number(size_t row, int col) const { return std::strtod(text(row, col).c_str(), nullptr); }

 private:
  static std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> out;
    std::string cur;
    for (char c : line) {
      if (c == ',') {
        out.push_back(trim(cur));
        cur.clear();
      } else {
        cur += c;
      }
    }
    out.push_back(trim(cur));
    return out;
  }
  static std::string trim(const std::string& s) {
    size_t a = 0, b = s.size();
    while (a < b && (s[a] == ' ' || s[a] == '\t')) ++a;
    while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t')) --b;
    return s.substr(a, b - a);
  }
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

}  // namespace testsupport
}  // namespace encoderless

#endif  // ENCODERLESS_TEST_SUPPORT_CSV_TABLE_H
