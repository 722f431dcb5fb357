// A reader of Betaflight blackbox logs written for the tests from the format's definition (the
// header's field lines, the encodings and predictors), independent of neatpilot's writer: what
// the writer puts in a .bbl must come back out through it.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace nptest {

struct DecodedBlackbox {
  std::map<std::string, std::string> header;
  std::vector<std::string> fields;
  std::vector<std::vector<std::int64_t>> frames;  // I and P frames in order, predictors applied
  std::vector<char> frame_kinds;                  // 'I' or 'P' per frame
  bool ended = false;                             // the end-of-log event came
  int column(const std::string& field) const;     // -1 when absent
};

/// A CSV in blackbox_decode's layout (", " between cells): its column names and rows.
struct BlackboxCsv {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  int column(const std::string& name) const;  // -1 when absent
};
BlackboxCsv readBlackboxCsv(const std::string& path);

/// The first cell where two CSVs of blackbox_decode's layout differ by more than half a unit
/// of the log (0.01 V for the battery), as "column row: a vs b"; empty when none does (or when
/// their columns or row counts differ, said so).
std::string firstDifferenceBeyondRounding(const BlackboxCsv& a, const BlackboxCsv& b);

/// Throws std::runtime_error on anything that is not a well-formed log.
DecodedBlackbox readBlackbox(const std::string& bytes);
DecodedBlackbox readBlackboxFile(const std::string& path);

}  // namespace nptest
