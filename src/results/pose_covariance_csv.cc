#include "pgff/results/pose_covariance_csv.h"

#include <fmt/format.h>

#include "pgff/common/csv.h"
#include "pgff/common/error.h"
#include "pgff/results/atomic_file.h"

namespace pgff::results {

void WritePoseCovariancesCsv(const std::filesystem::path& path, const StampedPoseCovariances& c) {
  PGFF_CHECK(c.stamps_ns.size() == c.covariances.size(), "{} stamps but {} covariances", c.stamps_ns.size(),
             c.covariances.size());
  std::string out = "stamp_ns";
  for (int r = 0; r < 6; ++r)
    for (int col = r; col < 6; ++col) out += fmt::format(",c_{}_{}", r, col);
  out += '\n';
  for (std::size_t k = 0; k < c.stamps_ns.size(); ++k) {
    out += fmt::format("{}", c.stamps_ns[k]);
    for (int r = 0; r < 6; ++r)
      for (int col = r; col < 6; ++col) out += fmt::format(",{:.9g}", c.covariances[k](r, col));
    out += '\n';
  }
  WriteFileAtomic(path, out);
}

StampedPoseCovariances ReadPoseCovariancesCsv(const std::filesystem::path& path) {
  const CsvTable csv = ReadCsvTable(path);
  constexpr std::size_t kFields = 1 + 21;
  if (csv.header.size() != kFields || csv.header[0] != "stamp_ns") {
    throw InputError(
        fmt::format("{}:1: expected the header stamp_ns,c_0_0,...,c_5_5 ({} columns), got {} columns "
                    "starting '{}'",
                    path.string(), kFields, csv.header.size(), csv.header.empty() ? "" : csv.header[0]));
  }
  StampedPoseCovariances c;
  for (std::size_t k = 0; k < csv.rows.size(); ++k) {
    if (csv.rows[k].size() != kFields) {
      throw InputError(fmt::format("{}:{}: expected {} fields (stamp_ns and 21 covariance entries), got {}",
                                   path.string(), csv.line_numbers[k], kFields, csv.rows[k].size()));
    }
    c.stamps_ns.push_back(csv.Integer(k, 0));
    eval::PoseCovariance6 P;
    int column = 1;
    for (int r = 0; r < 6; ++r) {
      for (int col = r; col < 6; ++col) P(r, col) = P(col, r) = csv.Number(k, column++);
    }
    c.covariances.push_back(P);
  }
  return c;
}

}  // namespace pgff::results
